#include "ptnsb/controller/wayfinding.hpp"

#include <algorithm>
#include <cstddef>

namespace ptnsb {
namespace {

// Corners of a kept plan, from the last one steered towards, that are tested for sight: the
// farthest in sight is steered towards.
constexpr int kWayLookahead = 3;

// The segment test's piece length for follower i: about one cell of the obstacle index.
double way_piece(const Model& model, const Clearance& clearance) {
  return std::max(model.params.R, 2 * clearance.max());
}

}  // namespace

Clearance way_clearance(const Model& model, int i) {
  const double r = model.followers[i].extent();
  const double margin = model.params.safety_margin;
  return {obstacle_contact_distance(ObstacleShape::circle, r) + margin,
          obstacle_contact_distance(ObstacleShape::polygon, r) + margin};
}

WayPlannerDef way_planner_def(const Model& model, int i) {
  WayPlannerDef def;
  def.clearance = way_clearance(model, i);
  // Half the clearance apart: a passage a cell wider than the follower's inflated body has a grid
  // point in it.
  def.cell = std::max(0.02, 0.5 * def.clearance.max());
  def.piece = way_piece(model, def.clearance);
  return def;
}

WaySteer steer_way(const Model& model, const State& state, int i, const Vec2& p, const Vec2& target,
                   FollowerCommand& cmd) {
  WaySteer out;
  const Clearance clearance = way_clearance(model, i);
  const double piece = way_piece(model, clearance);
  const auto blocked = [&](const Vec2& a, const Vec2& b) {
    return way_blocked(model.obstacles, model.obstacle_index, clearance, a, b, piece);
  };
  cmd.way_update = WayUpdate::none;
  if (!blocked(p, target)) return out;  // the paper's (7), bit for bit
  const WayPlan* plan = state.way_plan.empty() ? nullptr : state.way_plan[i].get();
  // A target within R of an obstacle is one the paper's (6) keeps the follower off: such a follower
  // is held, not lost (docs/obstacles.md), and the way to a target that slides along a thin wall
  // may jump from one side to the other (a 25 m detour round a block in corridor-single-file). So
  // no way is started towards such a target: (7) is the paper's. A way already followed is kept
  // (and replanned) while the target passes near an obstacle, as among pillars.
  if (plan == nullptr || !plan->reachable) {
    bool target_near = false;
    model.obstacle_index.for_each_surface_near(model.obstacles, target, model.params.R,
                                               [&](int, ObstacleShape, const SurfacePoint& sp) {
                                                 if (sp.distance <= model.params.R)
                                                   target_near = true;
                                               });
    if (target_near) return out;
  }
  const auto steer_to = [&](const WayPlan& way, int from) {
    // The farthest of the next corners in sight; the last one also needs the target in sight.
    const int size = static_cast<int>(way.points.size());
    int chosen = -1;
    for (int j = from; j < std::min(size, from + kWayLookahead); ++j) {
      if (!blocked(p, way.points[j])) chosen = j;
    }
    if (chosen < 0) return false;
    if (chosen == size - 1 && blocked(way.goal, target)) return false;
    double rest = (way.points[chosen] - p).norm();
    for (int j = chosen + 1; j < size; ++j) rest += (way.points[j] - way.points[j - 1]).norm();
    rest += (target - way.goal).norm();
    const Vec2 towards = way.points[chosen] - p;
    const double length = towards.norm();
    if (!(length > 0)) return false;
    out.steered = true;
    out.error = towards * (rest / length);
    cmd.way_next = chosen;
    cmd.way_steered = true;
    return true;
  };
  if (plan != nullptr && (plan->goal - target).norm() <= model.params.R) {
    if (!plan->reachable) {
      cmd.way_update = WayUpdate::kept;
      cmd.way_unreachable = true;
      return out;
    }
    const int from = state.way_next.empty() ? 0 : state.way_next[i];
    if (steer_to(*plan, from)) {
      cmd.way_update = WayUpdate::kept;
      return out;
    }
  }
  // Replan from here to the target as it is now.
  const WaySearch search =
      plan_way(model.obstacles, model.obstacle_index, obstacles_bounding_box(model.obstacles),
               way_planner_def(model, i), p, target);
  auto fresh = std::make_shared<WayPlan>();
  fresh->goal = target;
  fresh->reachable = search.result == WaySearch::Result::found;
  fresh->points = search.points;
  cmd.way_update = WayUpdate::planned;
  cmd.way_plan = fresh;
  if (!fresh->reachable || !steer_to(*fresh, 0)) {
    cmd.way_unreachable = !fresh->reachable;
    out = WaySteer{};
    cmd.way_steered = false;
  }
  return out;
}

void commit_ways(std::span<const FollowerCommand> commands, State& state) {
  if (state.way_plan.size() != commands.size()) return;
  for (std::size_t i = 0; i < commands.size(); ++i) {
    switch (commands[i].way_update) {
      case WayUpdate::none:
        state.way_plan[i].reset();
        state.way_next[i] = 0;
        break;
      case WayUpdate::kept:
        state.way_next[i] = commands[i].way_next;
        break;
      case WayUpdate::planned:
        state.way_plan[i] = commands[i].way_plan;
        state.way_next[i] = commands[i].way_next;
        break;
    }
  }
}

}  // namespace ptnsb
