#pragma once
/// The prescribed-time NSB controller: a pure function of (model, state) -> commands.
#include <memory>
#include <span>
#include <vector>

#include "ptnsb/controller/neighbours.hpp"
#include "ptnsb/controller/thread_pool.hpp"
#include "ptnsb/model/state.hpp"

namespace ptnsb {

/// What the controller decides for one follower at one step.
struct FollowerCommand {
  Vec2 input{0, 0};          ///< u_i of (8)
  Vec2 next_estimate{0, 0};  ///< phat_i at t + dt, the observer (5)
  int nearest = -1;          ///< p*_i: nearest other follower (-1 if N = 1)
  double nearest_distance = kInfinity;  ///< |p_i - p*_i|
  bool conflict = false;     ///< J_io != 0 (d <= R): sets the latch, psi switches to mu_3
  bool contact = false;      ///< the controller saw d <= r_i + r_j (Box2D's listener is the check)
};

/// Scratch memory reused across steps (the neighbour grid) and the threads the per-follower loop
/// runs on. Holds no state of the run: the commands depend only on the model and the state, and are
/// bit-identical for any thread count.
struct ControllerWorkspace {
  NeighbourGrid grid;
  /// Threads for the loop over followers; null runs it on the calling thread.
  std::shared_ptr<ThreadPool> pool;
};

/// Computes every follower's command from one snapshot (RVO2's two-phase step: nothing is written
/// to the state here, so the result does not depend on follower order or on how the loop over
/// followers is split across threads). `out` must have N elements.
void compute_commands(const Model& model, const State& state, ControllerWorkspace& workspace,
                      std::span<FollowerCommand> out);

/// The second phase for the controller's own part of the state: estimates and latches.
/// Positions and time are advanced by the plant.
void commit_commands(std::span<const FollowerCommand> commands, State& state);

}  // namespace ptnsb
