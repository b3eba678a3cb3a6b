#pragma once
/// A read-only view of one step, handed to every monitor and recorder (CSV, summary, renderer).
#include <span>

#include "ptnsb/model/command.hpp"
#include "ptnsb/model/contact_event.hpp"
#include "ptnsb/model/state.hpp"

namespace ptnsb {

/// State at time t together with the commands computed from it. Monitors must not keep the spans
/// past the call: copy what is needed.
struct Snapshot {
  const Model& model;
  const State& state;                         ///< positions, estimates, leader at time t
  std::span<const FollowerCommand> commands;  ///< u_i(t) etc., computed from `state`
  Vec2 leader_input{0, 0};                    ///< u_L(t)
  std::span<const ContactEvent> contacts;     ///< every Box2D contact begun so far, oldest first
  std::span<const Vec2> disturbance = {};     ///< w_i(t), applied with u_i (empty if unknown)
};

}  // namespace ptnsb
