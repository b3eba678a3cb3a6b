#include "ptnsb/controller/baseline.hpp"

#include <algorithm>
#include <cmath>

#include "ptnsb/controller/observer.hpp"
#include "ptnsb/controller/scale.hpp"
#include "ptnsb/safety/nearest_obstacle.hpp"

namespace ptnsb {

double baseline_speed_bound(const Model& model) {
  const Parameters& p = model.params;
  if (std::isfinite(p.max_speed)) return p.max_speed;
  return std::max(0.0, kMaxTranslationPerStep / model.dt - p.k_w);
}

double baseline_formation_gain(const Model& model, const State& state) {
  return PrescribedGain{model.params.c_if, model.params.k_if, 3}.sampled(model.params, state.time,
                                                                         model.dt);
}

Vec2 preferred_velocity(const Model& model, const State& state, const Vec2& leader_input, int i,
                        double gain, double speed_bound) {
  const Vec2 target = state.leader_position + target_offset(model, state, i);
  // The target moves with u_L and, for a formation that changes shape, delta_i'.
  const Vec2 target_rate =
      state.offset_rate.empty() ? leader_input : Vec2(leader_input + state.offset_rate[i]);
  const Vec2 v = target_rate + gain * (target - state.position[i]);
  const double speed = v.norm();
  return speed > speed_bound ? Vec2(v * (speed_bound / speed)) : v;
}

void observe_for_baseline(const Model& model, const State& state, const NeighbourGrid& grid,
                          double observer_unit_decay, int i, FollowerCommand& command) {
  const Parameters& p = model.params;
  const double r_i = model.followers[i].extent();
  command.next_estimate = observer_step_with_decay(model, state, i, observer_unit_decay);
  if (model.follower_count() > 1) {
    const NeighbourGrid::Nearest nearest = grid.nearest(i);
    if (nearest.index >= 0) {
      command.nearest = nearest.index;
      command.nearest_distance = nearest.distance;
      command.contact = nearest.distance <= r_i + model.followers[nearest.index].extent();
      command.conflict = nearest.distance <= p.R;
    }
  }
  if (model.has_obstacles()) {
    const NearestObstacle obstacle = nearest_obstacle_by_gap(model, state.position[i], r_i, p.R);
    command.nearest_obstacle = obstacle.index;
    if (obstacle.index >= 0) {
      command.obstacle_distance = obstacle.surface.distance;
      command.obstacle_contact = obstacle.surface.distance <= obstacle.contact_distance;
      command.conflict = true;
    }
  }
}

}  // namespace ptnsb
