#pragma once
/// A whole run: the Stepper from t0 to t0 + duration, with monitors.
#include <atomic>
#include <span>

#include "ptnsb/sim/monitor.hpp"
#include "ptnsb/sim/plant.hpp"

namespace ptnsb {

struct RunOptions {
  /// Set (e.g. from a signal handler) to stop after the current step with RunStatus::interrupted.
  const std::atomic<bool>* stop_requested = nullptr;
  /// Threads for the controller's loop over followers (0: the hardware concurrency). Results are
  /// bit-identical for any value.
  int threads = 1;
};

/// Runs `model` on `plant` for model.step_count() steps (Stepper::step, in order). Every monitor
/// sees step_count() + 1 snapshots (t0 .. t0 + duration; the last one's commands are not applied)
/// unless the run stops earlier, then on_end() with the state where it stopped. A monitor's
/// non-empty reply stops the run as failed. The Box2D run is run_simulation(model, monitors) in
/// ptnsb/plant/box2d_simulation.hpp.
RunEnd run_simulation(const Model& model, Plant& plant, std::span<Monitor* const> monitors,
                      const RunOptions& options = {});

}  // namespace ptnsb
