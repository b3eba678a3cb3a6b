#include "ptnsb/sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>

#include "ptnsb/plant/box2d_plant.hpp"
#include "ptnsb/plant/contact_listener.hpp"
#include "ptnsb/plant/formation_plugin.hpp"

namespace ptnsb {
namespace {

// w_i(t) for every follower; formulas that do not use i are evaluated once.
void evaluate_disturbance(const Model& model, bool per_follower, double t, std::vector<Vec2>& out) {
  if (!per_follower) {
    const Vec2 common((*model.disturbance.x)(t), (*model.disturbance.y)(t));
    std::fill(out.begin(), out.end(), common);
    return;
  }
  for (int i = 0; i < model.follower_count(); ++i) {
    const VectorExpression& w = model.disturbance_of(i);
    const double number = static_cast<double>(i + 1);
    out[i] = Vec2((*w.x)(t, number), (*w.y)(t, number));
  }
}

// The formulas are checked by sampling before a run (check_model), but a sampled check can miss
// an isolated point: each step's values are checked again here, before anything uses them, so a
// formula that gives NaN or infinity stops the run naming itself rather than as a non-finite
// position one step later. Returns the reason, empty if every value is finite.
std::string check_inputs(const Model& model, long k, double t, const Vec2& leader_input,
                         const std::vector<Vec2>& w) {
  auto where = [&](const std::string& what, double value, const Expression& formula) {
    std::ostringstream msg;
    msg << "non-finite " << what << " = "
        << (std::isnan(value) ? "NaN"
            : value > 0       ? "inf"
                              : "-inf")
        << " at step " << k << " (t = " << t << "): formula '" << formula.text() << "'";
    return msg.str();
  };
  for (int c = 0; c < 2; ++c) {
    if (!std::isfinite(leader_input[c])) {
      const Expression& f = c == 0 ? *model.leader_input.x : *model.leader_input.y;
      return where(std::string("leader input u_L,") + (c == 0 ? "x" : "y"), leader_input[c], f);
    }
  }
  for (int i = 0; i < model.follower_count(); ++i) {
    for (int c = 0; c < 2; ++c) {
      if (std::isfinite(w[i][c])) continue;
      const VectorExpression& e = model.disturbance_of(i);
      return where(std::string("disturbance w_") + (c == 0 ? "x" : "y") + " of follower '" +
                       model.followers[i].name + "'",
                   w[i][c], c == 0 ? *e.x : *e.y);
    }
  }
  return {};
}

}  // namespace

RunEnd run_simulation(const Model& model, std::span<Monitor* const> monitors,
                      const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  Box2DPlant plant(model);
  ContactListener listener(plant.bodies());
  plant.world().SetContactListener(&listener);
  FormationPlugin plugin(model, plant.bodies(), options.threads);

  std::vector<Vec2> disturbance(model.follower_count(), Vec2::Zero());
  const bool per_follower_disturbance = model.disturbance_per_follower();  // O(N): once per run
  Vec2 leader = model.leader_start;
  const long steps = model.step_count();
  RunEnd end;

  for (long k = 0;; ++k) {
    const double t = model.time_at(k);
    const Vec2 leader_input((*model.leader_input.x)(t), (*model.leader_input.y)(t));
    evaluate_disturbance(model, per_follower_disturbance, t, disturbance);
    if (std::string reason = check_inputs(model, k, t, leader_input, disturbance);
        !reason.empty()) {
      end.status = RunStatus::failed;
      end.reason = std::move(reason);
      end.steps = k;
      break;
    }
    const auto commands = plugin.before_step(leader, disturbance);
    const Snapshot snapshot{model,        plugin.state(),    commands,
                            leader_input, listener.events(), disturbance};
    for (Monitor* m : monitors) {
      std::string reason = m->on_step(snapshot);
      if (!reason.empty() && end.status == RunStatus::completed) {
        end.status = RunStatus::failed;
        end.reason = std::move(reason);
      }
    }
    end.steps = k;
    if (end.status != RunStatus::completed || k == steps) break;
    if (options.stop_requested != nullptr && options.stop_requested->load()) {
      end.status = RunStatus::interrupted;
      end.reason = "interrupted by a signal after step " + std::to_string(k);
      break;
    }
    listener.set_step(k, model.time_at(k + 1));
    plant.step(model.dt);
    leader += model.dt * leader_input;  // (2), zero-order hold on u_L
  }

  end.threads = plugin.threads();
  end.clipped_steps = plugin.clipped_steps();
  end.max_step_displacement = plugin.max_step_displacement();
  end.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const Vec2 leader_input((*model.leader_input.x)(plugin.state().time),
                          (*model.leader_input.y)(plugin.state().time));
  const Snapshot final_snapshot{model, plugin.state(), plugin.commands(), leader_input,
                                listener.events()};
  for (Monitor* m : monitors) m->on_end(final_snapshot, end);
  return end;
}

}  // namespace ptnsb
