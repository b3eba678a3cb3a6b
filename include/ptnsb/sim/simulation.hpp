#pragma once
/// The closed loop of (1)-(8) on Box2D: leader, disturbance, controller plug-in, world step.
#include <atomic>
#include <span>

#include "ptnsb/model/monitor.hpp"

namespace ptnsb {

struct RunOptions {
  /// Set (e.g. from a signal handler) to stop after the current step with RunStatus::interrupted.
  const std::atomic<bool>* stop_requested = nullptr;
  /// Threads for the controller's loop over followers (0: the hardware concurrency). Results are
  /// bit-identical for any value.
  int threads = 1;
};

/// Runs `model` for model.step_count() steps. Every monitor sees step_count() + 1 snapshots
/// (t0 .. t0 + duration; the last one's commands are not applied). A monitor's non-empty reply
/// stops the run as failed.
///
/// Per step: u_L(t) and w_i(t) are evaluated (a non-finite value stops the run as failed, naming
/// the step, the leader input or the follower's disturbance, and the formula); the plug-in reads
/// positions from Box2D, computes every command from that one snapshot and sets the velocities
/// u_i + w_i; monitors see the snapshot (and may stop the run before the step); the world steps by
/// dt; the leader moves by dt u_L(t) (zero-order hold).
RunEnd run_simulation(const Model& model, std::span<Monitor* const> monitors,
                      const RunOptions& options = {});

}  // namespace ptnsb
