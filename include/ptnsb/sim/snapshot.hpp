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

/// The corners still ahead of follower i on the way the way-finding layer steers it along at
/// this step (a new plan, or the state's), nearest first, ending at its target: what ways.csv
/// records of the step. Empty where (7) heads straight for the target.
inline std::span<const Vec2> way_ahead(const Snapshot& snapshot, std::size_t i) {
  if (i >= snapshot.commands.size()) return {};
  const FollowerCommand& c = snapshot.commands[i];
  if (!c.way_steered || c.way_next < 0) return {};
  const WayPlan* way = c.way_update == WayUpdate::planned   ? c.way_plan.get()
                       : i < snapshot.state.way_plan.size() ? snapshot.state.way_plan[i].get()
                                                            : nullptr;
  const auto next = static_cast<std::size_t>(c.way_next);
  if (way == nullptr || next > way->points.size()) return {};
  return std::span<const Vec2>(way->points).subspan(next);
}

}  // namespace ptnsb
