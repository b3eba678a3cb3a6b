#pragma once
/// The prescribed-time NSB controller: a pure function of (model, state) -> commands.
#include <memory>
#include <span>
#include <vector>

#include "ptnsb/geometry/neighbour_grid.hpp"
#include "ptnsb/model/command.hpp"
#include "ptnsb/model/state.hpp"
#include "ptnsb/safety/nearest_obstacle.hpp"

namespace ptnsb {

/// The controller's threads (internal: src/base/thread_pool.hpp). Stepper (and so
/// FormationPlugin) makes one from its thread count; a workspace without one runs on the caller.
class ThreadPool;

/// Values that every world of one Model has at one step, computed by the first world that reaches
/// the step (internal: src/base/shared_step_values.hpp). A Batch gives one to the worlds that
/// share a Model.
class SharedStepValues;

/// Scratch memory reused across steps (the neighbour grid) and the threads the per-follower loop
/// runs on. Holds no state of the run: the commands depend only on the model and the state, and are
/// bit-identical for any thread count.
struct ControllerWorkspace {
  NeighbourGrid grid;
  /// Threads for the loop over followers; null runs it on the calling thread.
  std::shared_ptr<ThreadPool> pool;
  /// The prescribed gains of each step, shared by the worlds of one Model (the same bits as
  /// computing them: they are a pure function of the Model and the step); null: computed.
  std::shared_ptr<SharedStepValues> shared_gains;
};

/// The nearest obstacle of follower i by gap within R (nearest_obstacle_by_gap), recorded in cmd:
/// nearest_obstacle, and when one is within R obstacle_distance and obstacle_contact. The one
/// query (6) and every other law's report use.
NearestObstacle observe_nearest_obstacle(const Model& model, const State& state, int i,
                                         FollowerCommand& cmd);

/// Computes every follower's command from one snapshot (RVO2's two-phase step: nothing is written
/// to the state here, so the result does not depend on follower order or on how the loop over
/// followers is split across threads). `out`, and the state's positions, estimates and latches,
/// must have N elements: std::invalid_argument otherwise.
void compute_commands(const Model& model, const State& state, ControllerWorkspace& workspace,
                      std::span<FollowerCommand> out);

/// The second phase for the controller's own part of the state: estimates and latches.
/// Positions and time are advanced by the plant; the safety stage commits its own state
/// (SafetyStage::commit()).
void commit_commands(std::span<const FollowerCommand> commands, State& state);

}  // namespace ptnsb
