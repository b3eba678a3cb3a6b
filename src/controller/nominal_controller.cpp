#include "ptnsb/controller/nominal_controller.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "base/thread_pool.hpp"
#include "ptnsb/controller/cbf_qp.hpp"
#include "ptnsb/controller/observer.hpp"
#include "ptnsb/controller/orca.hpp"
#include "ptnsb/safety/nearest_obstacle.hpp"

namespace ptnsb {

void PaperController::compute(const Model& model, const State& state,
                              ControllerWorkspace& workspace, std::span<FollowerCommand> out) {
  compute_commands(model, state, workspace, out);
}

std::shared_ptr<NominalController> make_controller(const Model& model) {
  switch (model.params.controller) {
    case ControllerKind::orca:
      return std::make_shared<OrcaController>();
    case ControllerKind::cbf:
      return std::make_shared<CbfQpController>();
    case ControllerKind::paper:
      break;
  }
  return std::make_shared<PaperController>();
}

void describe_followers(const Model& model, const State& state, ControllerWorkspace& workspace,
                        std::span<FollowerCommand> out) {
  const int n = model.follower_count();
  const auto count = static_cast<std::size_t>(n);
  if (out.size() != count || state.position.size() != count || state.estimate.size() != count) {
    throw std::invalid_argument("describe_followers: expected the model's " + std::to_string(n) +
                                " followers in every span, got out " + std::to_string(out.size()) +
                                ", positions " + std::to_string(state.position.size()) +
                                ", estimates " + std::to_string(state.estimate.size()));
  }
  const Parameters& p = model.params;
  // A few followers: each nearest by a scan, the grid's neighbour bit for bit, without the grid.
  const bool by_scan = count <= kNearestByScanMax;
  if (n > 1 && !by_scan) workspace.grid.build(state.position, p.R);
  const double decay = observer_unit_decay(p, state.time, model.dt);
  const NeighbourGrid& grid = workspace.grid;
  for_each_follower(workspace.pool.get(), n, [&](std::int64_t begin, std::int64_t end) {
    for (auto i = static_cast<int>(begin); i < static_cast<int>(end); ++i) {
      FollowerCommand cmd;
      cmd.next_estimate = observer_step_with_decay(model, state, i, decay);
      if (n > 1) {
        const NeighbourGrid::Nearest nearest =
            by_scan ? nearest_by_scan(state.position, i) : grid.nearest(i);
        if (nearest.index >= 0) {
          cmd.nearest = nearest.index;
          cmd.nearest_distance = nearest.distance;
          cmd.contact = nearest.distance <=
                        model.followers[i].extent() + model.followers[nearest.index].extent();
        }
      }
      if (model.has_obstacles()) {
        // The same query as (6)'s, so the safety stage may skip its own when none is within R.
        observe_nearest_obstacle(model, state, i, cmd);
      }
      out[i] = cmd;
    }
  });
}

ExternalCommands::ExternalCommands(int follower_count)
    : velocities_(static_cast<std::size_t>(follower_count < 0 ? 0 : follower_count), Vec2::Zero()) {
}

void ExternalCommands::set(std::span<const Vec2> velocities) {
  if (velocities.size() != velocities_.size()) {
    throw std::invalid_argument("ExternalCommands::set: expected one velocity per follower (" +
                                std::to_string(velocities_.size()) + "), got " +
                                std::to_string(velocities.size()));
  }
  for (std::size_t i = 0; i < velocities.size(); ++i) {
    if (!velocities[i].allFinite()) {
      throw std::invalid_argument("ExternalCommands::set: expected finite velocities, got (" +
                                  std::to_string(velocities[i].x()) + ", " +
                                  std::to_string(velocities[i].y()) + ") for follower " +
                                  std::to_string(i));
    }
  }
  velocities_.assign(velocities.begin(), velocities.end());
}

void ExternalCommands::compute(const Model& model, const State& state,
                               ControllerWorkspace& workspace, std::span<FollowerCommand> out) {
  if (velocities_.size() != out.size()) {
    throw std::invalid_argument("ExternalCommands: made for " + std::to_string(velocities_.size()) +
                                " followers, stepping a model of " + std::to_string(out.size()));
  }
  describe_followers(model, state, workspace, out);
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].input = velocities_[i];
    out[i].formation = velocities_[i];
  }
}

}  // namespace ptnsb
