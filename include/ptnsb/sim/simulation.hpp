#pragma once
/// A whole run: the Stepper from t0 to t0 + duration, with monitors.
#include <atomic>
#include <memory>
#include <span>
#include <string>

#include "ptnsb/controller/nominal_controller.hpp"

#include "ptnsb/sim/monitor.hpp"
#include "ptnsb/sim/plant.hpp"

namespace ptnsb {

struct RunOptions {
  /// Set (e.g. from a signal handler) to stop after the current step with RunStatus::interrupted.
  const std::atomic<bool>* stop_requested = nullptr;
  /// Threads for the controller's loop over followers (0: the hardware concurrency). Results are
  /// bit-identical for any value.
  int threads = 1;
  /// The nominal law of stage 2 (Stepper's `controller`); null: the one parameters.controller
  /// names (make_controller()), as `ptnsb run` runs it. Python's ptnsb.run(controller=f) gives
  /// its own.
  std::shared_ptr<NominalController> controller;
};

class Stepper;

/// What a run has done so far, from its stepper: steps taken, threads, the plant's clipped moves
/// and turns (with `status` and `reason`; wall_seconds is left 0). run_simulation's RunEnd, and
/// Python's Simulation.summary() for a run that is still going.
RunEnd run_end_of(const Stepper& stepper, RunStatus status, std::string reason);

/// Runs `model` on `plant` for model.step_count() steps (Stepper::step, in order). Every monitor
/// sees step_count() + 1 snapshots (t0 .. t0 + duration; the last one's commands are not applied)
/// unless the run stops earlier, then on_end() with the state where it stopped. A monitor's
/// non-empty reply stops the run as failed. The Box2D run is run_simulation(model, monitors) in
/// ptnsb/plant/box2d_simulation.hpp.
RunEnd run_simulation(const Model& model, Plant& plant, std::span<Monitor* const> monitors,
                      const RunOptions& options = {});

}  // namespace ptnsb
