#include "ptnsb/sim/simulation.hpp"

#include <chrono>
#include <string>
#include <utility>

#include "ptnsb/sim/stepper.hpp"

namespace ptnsb {

RunEnd run_end_of(const Stepper& stepper, RunStatus status, std::string reason) {
  RunEnd end;
  end.status = status;
  end.reason = std::move(reason);
  end.steps = stepper.state().step;
  end.threads = stepper.threads();
  end.clipped_steps = stepper.clipped_steps();
  end.clipped_turn_steps = stepper.clipped_turn_steps();
  end.max_step_turn = stepper.max_step_turn();
  end.max_step_displacement = stepper.max_step_displacement();
  if (stepper.network_stage().active()) {
    end.network = stepper.network_stage().totals();
    const auto links = stepper.network_stage().links();
    end.links.assign(links.begin(), links.end());
  }
  return end;
}

RunEnd run_simulation(const Model& model, Plant& plant, std::span<Monitor* const> monitors,
                      const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  Stepper stepper(model, plant, options.threads, options.controller);
  Stepper::Outcome outcome;
  do {
    outcome = stepper.step(monitors, options.stop_requested);
  } while (!outcome.stop);
  RunEnd end = run_end_of(stepper, outcome.status, std::move(outcome.reason));
  end.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const Snapshot final_snapshot = stepper.snapshot();
  for (Monitor* m : monitors) m->on_end(final_snapshot, end);
  return end;
}

}  // namespace ptnsb
