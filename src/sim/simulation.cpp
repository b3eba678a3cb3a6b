#include "ptnsb/sim/simulation.hpp"

#include <chrono>
#include <string>

#include "ptnsb/sim/stepper.hpp"

namespace ptnsb {

RunEnd run_simulation(const Model& model, Plant& plant, std::span<Monitor* const> monitors,
                      const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  Stepper stepper(model, plant, options.threads);
  RunEnd end;
  for (;;) {
    const Stepper::Outcome outcome = stepper.step(monitors, options.stop_requested);
    if (outcome.stop) {
      end.status = outcome.status;
      end.reason = outcome.reason;
      break;
    }
  }
  end.steps = stepper.state().step;
  end.threads = stepper.threads();
  end.clipped_steps = stepper.clipped_steps();
  end.clipped_turn_steps = stepper.clipped_turn_steps();
  end.max_step_turn = stepper.max_step_turn();
  end.max_step_displacement = stepper.max_step_displacement();
  end.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const Snapshot final_snapshot = stepper.snapshot();
  for (Monitor* m : monitors) m->on_end(final_snapshot, end);
  return end;
}

}  // namespace ptnsb
