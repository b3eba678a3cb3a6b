#include "ptnsb/controller/controller.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

#include "base/shared_step_values.hpp"
#include "base/thread_pool.hpp"
#include "ptnsb/controller/behaviours.hpp"
#include "ptnsb/controller/observer.hpp"
#include "ptnsb/controller/scale.hpp"
#include "ptnsb/controller/wayfinding.hpp"
#include "ptnsb/safety/nearest_obstacle.hpp"
#include "ptnsb/safety/safe_velocity.hpp"

namespace ptnsb {
namespace {

// Neighbours within R whose directions bound the formation velocity's cone under
// `neighbours: all` (in the plane, a handful already leave only the zero velocity).
constexpr std::size_t kMaxStackedNeighbours = 16;

// The sampled gains of one step; the same for every follower.
struct StepGains {
  double observer_unit_decay;  // (5), for in-weight 1
  double avoidance;            // c_io + k_io mu_2
  double formation_free;       // psi before the first conflict: c_if + k_if mu_2
  double formation_latched;    // psi from the first conflict on: c_if + k_if mu_3
};

StepGains gains_at(const Model& model, double t) {
  const Parameters& p = model.params;
  const double dt = model.dt;
  StepGains gains{observer_unit_decay(p, t, dt),
                  PrescribedGain{p.c_io, p.k_io, 2}.sampled(p, t, dt),
                  PrescribedGain{p.c_if, p.k_if, 2}.sampled(p, t, dt),
                  PrescribedGain{p.c_if, p.k_if, 3}.sampled(p, t, dt)};
  // sensing.gain_cap: (7)'s per-step gain kappa = dt psi at most the cap, which keeps the loop
  // with a late own position stable near t0 + lT (docs/imperfect-information.md, "The gain cap").
  if (model.sensing.gain_cap.kind != GainCap::Kind::none) {
    const double cap = kappa_cap(model.sensing, localisation_delay_steps(model.sensing, dt)) / dt;
    gains.formation_free = std::min(gains.formation_free, cap);
    gains.formation_latched = std::min(gains.formation_latched, cap);
  }
  return gains;
}

// Whether compute_commands finds each nearest follower by nearest_by_scan() (a few followers, and
// no `neighbours: all`, whose within-R query needs the grid) rather than by the grid, which is
// then not built: the same neighbour, bit for bit.
bool nearest_by_scan_only(const Model& model) {
  const Parameters& p = model.params;
  const bool all = p.neighbours == NeighbourRule::all && p.avoidance;
  return !all && static_cast<std::size_t>(model.follower_count()) <= kNearestByScanMax;
}

// gains_at(model, state.time), read from `shared` when another world of the Model has reached
// this step (with state.time = model.time_at(state.step): the same t, so the same bits).
StepGains shared_gains_at(const Model& model, const State& state, SharedStepValues& shared) {
  const SharedStepValues::Values v = shared.get(state.step, [&] {
    const StepGains g = gains_at(model, state.time);
    return SharedStepValues::Values{g.observer_unit_decay, g.avoidance, g.formation_free,
                                    g.formation_latched};
  });
  return {v[0], v[1], v[2], v[3]};
}

FollowerCommand command_for(const Model& model, const State& state, const NeighbourGrid& grid,
                            bool by_scan, const StepGains& gains, int i) {
  const Parameters& p = model.params;
  const double dt = model.dt;
  FollowerCommand cmd;
  // The liveness rule's yield of follower i's zone (docs/liveness.md): 0 is the paper's R.
  const double yield = state.zone_yield.empty() ? 0.0 : state.zone_yield[i];

  // (5): the observer, from the snapshot estimates.
  cmd.next_estimate = observer_step_with_decay(model, state, i, gains.observer_unit_decay);
  const Vec2 estimate_rate = (cmd.next_estimate - state.estimate[i]) / dt;

  // (6): collision avoidance against the nearest other follower p*_i (the paper's rule), or
  // against every follower within R (below).
  AvoidanceVelocity avoidance;
  const NeighbourGrid::Nearest nearest = model.follower_count() <= 1 ? NeighbourGrid::Nearest{}
                                         : by_scan ? nearest_by_scan(state.position, i)
                                                   : grid.nearest(i);
  // No neighbour: N = 1, or positions that are not finite (the run's check reports those).
  if (nearest.index >= 0) {
    cmd.nearest = nearest.index;
    cmd.nearest_distance = nearest.distance;
    const int j = nearest.index;
    const Vec2 diff = state.position[i] - state.position[j];
    // Coincident centres have no direction: split them along x, in opposite senses for i and j.
    const Vec2 direction =
        nearest.distance > 0 ? Vec2(diff / nearest.distance) : Vec2(i < j ? 1.0 : -1.0, 0.0);
    const double r_ij = model.followers[i].extent() + model.followers[j].extent();
    avoidance = avoidance_velocity(p, {.distance = nearest.distance,
                                       .direction = direction,
                                       .contact_distance = r_ij,
                                       .gain = gains.avoidance,
                                       .dt = dt,
                                       .zone = zone_radius(p, yield, r_ij)});
    cmd.conflict = avoidance.conflict;
    cmd.contact = avoidance.contact;
  }

  // (6) against obstacles (docs/obstacles.md): d is the distance from p_i to the surface and r_i
  // (plus Box2D's skin on segments and polygons) takes the place of r_ij. Under `nearest` the
  // nearer of the nearest follower and the nearest obstacle is avoided, nearer by the gap d - r;
  // under `all`, every obstacle within R is one more stacked task (below).
  const bool all = p.neighbours == NeighbourRule::all && p.avoidance;
  if (model.has_obstacles()) {
    const NearestObstacle obstacle = observe_nearest_obstacle(model, state, i, cmd);
    if (obstacle.index >= 0) {
      const double neighbour_gap = nearest.index >= 0
                                       ? nearest.distance - model.followers[i].extent() -
                                             model.followers[nearest.index].extent()
                                       : kInfinity;
      if (!all && obstacle.gap < neighbour_gap) {
        avoidance =
            avoidance_velocity(p, {.distance = obstacle.surface.distance,
                                   .direction = obstacle.surface.normal,
                                   .contact_distance = obstacle.contact_distance,
                                   .gain = gains.avoidance,
                                   .dt = dt,
                                   .zone = zone_radius(p, yield, obstacle.contact_distance)});
        avoidance.contact = false;  // cmd.contact is the followers' own overlap record
        cmd.conflict = avoidance.conflict;
        cmd.avoiding_obstacle = true;
      } else if (all) {
        cmd.conflict = true;  // an obstacle within R is a task: (7)'s gain switches as for (6)
      }
    }
  }

  // (7): formation, with the per-follower gain switch latched at the first conflict.
  const bool latched = state.conflict_latch[i] != 0 || cmd.conflict;
  const double psi = latched ? gains.formation_latched : gains.formation_free;
  // f~_if = phat_i + delta_i - p_i with p_i as follower i measures it (`sensing:`; the true
  // position without it): (6) above and the safety stage read relative positions.
  const Vec2 target = state.estimate[i] + target_offset(model, state, i);
  const Vec2 formation_error = target - own_position(state, i);
  // The way-finding layer (docs/obstacles.md, "Way-finding"): with the segment to the target
  // blocked, (7) steers towards the next corner of a shortest way, by an error as long as the way
  // and without the target's feed-forward (which points through the obstacle); otherwise the
  // paper's (7) below.
  const WaySteer way = p.wayfinding && model.has_obstacles()
                           ? steer_way(model, state, i, own_position(state, i), target, cmd)
                           : WaySteer{};
  // The target phat_i + delta_i moves with phat_i' and, for a formation that changes shape, with
  // delta_i' too: both are fed forward (delta_i bounded with a bounded derivative keeps Theorem
  // 1's argument, docs/implementation.md).
  const Vec2 formation =
      way.steered ? formation_velocity(p, way.error, Vec2::Zero(), psi, dt)
      : state.offset_rate.empty()
          ? formation_velocity(p, formation_error, estimate_rate, psi, dt)
          : formation_velocity(p, formation_error, estimate_rate + state.offset_rate[i], psi, dt);
  cmd.formation = formation;

  if (all && (cmd.nearest >= 0 || cmd.nearest_obstacle >= 0)) {
    // Every follower within R is a task. Their (6) velocities are stacked; with two or more
    // independent directions in the plane the equality null space of (8) is empty, so the
    // formation velocity is projected set-based instead: onto the cone of velocities that move
    // towards none of them (a constraint acts only when the formation velocity would enter its
    // neighbour's zone), which keeps formation motion along every free direction.
    Vec2 stacked = Vec2::Zero();
    std::array<Vec2, kMaxStackedNeighbours> normals;
    std::size_t count = 0;
    bool contact = false;
    if (cmd.nearest >= 0) {
      grid.for_each_within(i, p.R, [&](int j, double d) {
        const Vec2 diff = state.position[i] - state.position[j];
        const Vec2 direction = d > 0 ? Vec2(diff / d) : Vec2(i < j ? 1.0 : -1.0, 0.0);
        const double r_ij = model.followers[i].extent() + model.followers[j].extent();
        const AvoidanceVelocity v = avoidance_velocity(p, {.distance = d,
                                                           .direction = direction,
                                                           .contact_distance = r_ij,
                                                           .gain = gains.avoidance,
                                                           .dt = dt,
                                                           .zone = zone_radius(p, yield, r_ij)});
        if (!v.conflict) return;
        stacked += v.velocity;
        contact = contact || v.contact;
        // More neighbours within R than bodies fit around one: the closest ones bound the cone.
        if (count < normals.size()) normals[count++] = direction;
      });
    }
    if (cmd.nearest_obstacle >= 0) {
      // Every obstacle within R, in the index's (fixed) order.
      const Vec2& p_i = state.position[i];
      model.obstacle_index.for_each_surface_near(
          model.obstacles, p_i, p.R, [&](int, ObstacleShape shape, const SurfacePoint& sp) {
            if (!(sp.distance <= p.R)) return;
            const double contact_distance =
                obstacle_contact_distance(shape, model.followers[i].extent());
            const AvoidanceVelocity v =
                avoidance_velocity(p, {.distance = sp.distance,
                                       .direction = sp.normal,
                                       .contact_distance = contact_distance,
                                       .gain = gains.avoidance,
                                       .dt = dt,
                                       .zone = zone_radius(p, yield, contact_distance)});
            if (!v.conflict) return;
            stacked += v.velocity;
            if (count < normals.size()) normals[count++] = sp.normal;
          });
    }
    cmd.contact = cmd.contact || contact;
    cmd.avoidance = stacked;
    cmd.input = stacked + project_to_cone(std::span<const Vec2>(normals.data(), count), formation);
    return cmd;
  }

  // (8): null-space composition.
  cmd.avoidance = avoidance.velocity;
  cmd.input = compose(avoidance, formation);
  return cmd;
}

}  // namespace

NearestObstacle observe_nearest_obstacle(const Model& model, const State& state, int i,
                                         FollowerCommand& cmd) {
  const NearestObstacle obstacle = nearest_obstacle_by_gap(
      model, state.position[i], model.followers[i].extent(), model.params.R);
  cmd.nearest_obstacle = obstacle.index;
  if (obstacle.index >= 0) {
    cmd.obstacle_distance = obstacle.surface.distance;
    cmd.obstacle_contact = obstacle.surface.distance <= obstacle.contact_distance;
  }
  return obstacle;
}

void compute_commands(const Model& model, const State& state, ControllerWorkspace& workspace,
                      std::span<FollowerCommand> out) {
  const int n = model.follower_count();
  const auto count = static_cast<std::size_t>(n);
  if (out.size() != count || state.position.size() != count || state.estimate.size() != count ||
      state.conflict_latch.size() != count ||
      (!state.own_position.empty() && state.own_position.size() != count)) {
    throw std::invalid_argument("compute_commands: expected the model's " + std::to_string(n) +
                                " followers in every span, got out " + std::to_string(out.size()) +
                                ", positions " + std::to_string(state.position.size()) +
                                ", estimates " + std::to_string(state.estimate.size()) +
                                ", latches " + std::to_string(state.conflict_latch.size()) +
                                ", own positions " + std::to_string(state.own_position.size()) +
                                " (or none)");
  }
  const bool by_scan = nearest_by_scan_only(model);
  if (n > 1 && !by_scan) workspace.grid.build(state.position, model.params.R);
  const StepGains gains = workspace.shared_gains && state.time == model.time_at(state.step)
                              ? shared_gains_at(model, state, *workspace.shared_gains)
                              : gains_at(model, state.time);
  const NeighbourGrid& grid = workspace.grid;
  auto block = [&](std::int64_t begin, std::int64_t end) {
    for (auto i = static_cast<int>(begin); i < static_cast<int>(end); ++i) {
      out[i] = command_for(model, state, grid, by_scan, gains, i);
    }
  };
  for_each_follower(workspace.pool.get(), n, block);
}

void commit_commands(std::span<const FollowerCommand> commands, State& state) {
  if (commands.size() != state.estimate.size()) {
    throw std::invalid_argument("commit_commands: expected one command per follower (" +
                                std::to_string(state.estimate.size()) + "), got " +
                                std::to_string(commands.size()));
  }
  for (std::size_t i = 0; i < commands.size(); ++i) {
    state.estimate[i] = commands[i].next_estimate;
    if (commands[i].conflict) state.conflict_latch[i] = 1;
  }
  commit_ways(commands, state);
}

}  // namespace ptnsb
