#include "ptnsb/model/compile.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "ptnsb/base/number_format.hpp"
#include "ptnsb/geometry/disc_overlap.hpp"
#include "ptnsb/model/parameter_table.hpp"

namespace ptnsb {
namespace {

std::string follower_path(int i, const char* key) {
  return "followers[" + std::to_string(i) + "]." + key;
}

void check_finite(const Vec2& v, const std::string& path) {
  for (int c = 0; c < 2; ++c) {
    if (!std::isfinite(v[c])) {
      throw ModelError(path + "[" + std::to_string(c) + "]", "expected a finite number",
                       format_number(v[c]));
    }
  }
}

void check_parameters(const Parameters& p) {
  if (!std::isfinite(p.t0))
    throw ModelError("time.t0", "expected a finite number", format_number(p.t0));
  for (const ParameterSpec& spec : parameter_table()) {
    const auto* member = std::get_if<double Parameters::*>(&spec.member);
    if (member == nullptr) continue;
    const double value = p.**member;
    if (const std::string_view expected = bound_violation(spec.bound, value); !expected.empty()) {
      throw ModelError("parameters." + std::string(spec.name), std::string(expected),
                       format_number(value));
    }
  }
}

// Two followers whose bodies overlap at t0 make (6) undefined from the first step.
void check_starts(const Model& m) {
  if (m.follower_count() < 2) return;
  std::vector<Vec2> starts;
  std::vector<double> radii;
  starts.reserve(m.followers.size());
  radii.reserve(m.followers.size());
  for (const Follower& f : m.followers) {
    starts.push_back(f.start);
    radii.push_back(f.radius);
  }
  if (const auto overlap = first_disc_overlap(starts, radii, m.max_radius())) {
    std::ostringstream msg;
    msg << "follower '" << m.followers[overlap->i].name << "' starts overlapping follower '"
        << m.followers[overlap->j].name << "': distance " << overlap->distance
        << " <= r_i + r_j = " << overlap->limit;
    throw ModelError(follower_path(overlap->i, "start"), msg.str());
  }
}

std::string obstacle_path(std::size_t k) {
  return "obstacles[" + std::to_string(k) + "]";
}

// A follower that starts inside or touching an obstacle is pushed out by a contact impulse before
// any controller step, and (6) is undefined there.
void check_obstacle_starts(const Model& m) {
  for (int i = 0; i < m.follower_count(); ++i) {
    const Follower& f = m.followers[i];
    std::size_t worst = 0;
    double worst_distance = kInfinity;
    double worst_limit = 0;
    m.obstacle_index.for_each_near(f.start, f.radius + kPolygonSkin, [&](int k) {
      const double d = surface_point(m.obstacles[k], f.start).distance;
      const double limit = obstacle_contact_distance(m.obstacles[k], f.radius);
      if (d <= limit &&
          (d - limit < worst_distance - worst_limit ||
           (d - limit == worst_distance - worst_limit && static_cast<std::size_t>(k) < worst))) {
        worst_distance = d;
        worst_limit = limit;
        worst = static_cast<std::size_t>(k);
      }
    });
    if (worst_distance <= worst_limit) {
      const Obstacle& o = m.obstacles[worst];
      std::ostringstream msg;
      const char* how = worst_distance < 0             ? "inside"
                        : worst_distance < worst_limit ? "overlapping"
                                                       : "touching";
      msg << "follower '" << f.name << "' starts " << how << " obstacles[" << worst << "] ("
          << to_string(o.shape) << "): distance from its centre to the surface " << worst_distance
          << " <= r_i" << (o.shape == ObstacleShape::circle ? "" : " + Box2D's skin 0.01") << " = "
          << worst_limit;
      throw ModelError(follower_path(i, "start"), msg.str());
    }
  }
}

constexpr double kMinLookahead = 1e-6, kMaxRobotLength = 1e6, kMaxWheelSpeed = 1e6;

// Follower i as a robot: what its scene entry said, else the parameters; a point robot has no
// lookahead, so that q_i = p_i. The heading defaults towards the first target, p_L(t0) + delta_i.
Robot resolve_robot(const Model& m, const Follower& f) {
  const RobotDef& def = f.robot_def;
  Robot robot;
  robot.model = def.model.value_or(m.params.robot);
  if (!robot.turns()) return robot;
  robot.lookahead = def.lookahead.value_or(m.params.lookahead);
  robot.wheel_base = def.wheel_base.value_or(m.params.wheel_base);
  robot.max_wheel_speed = def.max_wheel_speed.value_or(m.params.max_wheel_speed);
  if (def.heading) {
    // Any finite angle, kept in [-pi, pi] (Box2D stores it as a float).
    robot.heading =
        std::isfinite(*def.heading) ? std::remainder(*def.heading, 2 * M_PI) : *def.heading;
  } else {
    const Vec2 to_target = m.leader_start + f.offset - f.start;
    robot.heading = to_target.squaredNorm() > 0 ? std::atan2(to_target.y(), to_target.x()) : 0.0;
  }
  return robot;
}

void check_robot(const Model& m, int i) {
  const Follower& f = m.followers[i];
  const Robot& robot = f.robot;
  if (!robot.turns()) return;
  const RobotDef& def = f.robot_def;
  const std::string name = " (follower '" + f.name + "', robot " +
                           std::string(to_name<RobotModel>(kRobotModelNames, robot.model)) + ")";
  // The key the value came from: the follower's own, else the parameter.
  const auto key = [&](const std::optional<double>& own, const char* k) {
    return own ? follower_path(i, k) : "parameters." + std::string(k);
  };
  // omega = u / l: below a micrometre a command's turn rate could leave float's range (Box2D
  // keeps it as a float), beyond 1e6 m q_i would leave the coordinates'.
  if (!(robot.lookahead >= kMinLookahead && robot.lookahead <= kMaxRobotLength)) {
    throw ModelError(key(def.lookahead, "lookahead"),
                     "expected a number from 1e-06 to 1e+06 m: the controlled point lies that far "
                     "ahead of the axle, and omega = u / l" +
                         name,
                     format_number(robot.lookahead));
  }
  if (!std::isfinite(robot.heading)) {
    throw ModelError(follower_path(i, "heading"), "expected a finite angle in radians" + name,
                     format_number(robot.heading));
  }
  const bool wheels = robot.model == RobotModel::diff_drive;
  if (wheels && !(robot.wheel_base > 0 && robot.wheel_base <= kMaxRobotLength)) {
    throw ModelError(key(def.wheel_base, "wheel_base"),
                     "expected a number > 0 and <= 1e+06 m" + name,
                     format_number(robot.wheel_base));
  }
  if (wheels && !(robot.max_wheel_speed > 0 &&
                  (robot.max_wheel_speed <= kMaxWheelSpeed || std::isinf(robot.max_wheel_speed)))) {
    throw ModelError(key(def.max_wheel_speed, "max_wheel_speed"),
                     "expected a number > 0 and <= 1e+06 m/s (absent means unlimited)" + name,
                     format_number(robot.max_wheel_speed));
  }
  if (wheels && m.params.controller != ControllerKind::paper) {
    throw ModelError(
        "parameters.controller",
        "expected paper with diff_drive robots: the baselines (orca, cbf) keep the "
        "speed disk, not the wheel limit" +
            name,
        std::string(to_name<ControllerKind>(kControllerKindNames, m.params.controller)));
  }
  // The safety layer bounds how far q_i leaves the chord over a step by S^2 dt / (2 l): it needs
  // a finite S (docs/robots.md).
  const bool limited =
      std::isfinite(m.params.max_speed) || (wheels && std::isfinite(robot.max_wheel_speed));
  if (m.params.safety && !limited) {
    throw ModelError("parameters.max_speed",
                     "expected a finite max_speed (or, for diff_drive, max_wheel_speed) with "
                     "safety: true and robots that turn: the layer's bound on the arc a turning "
                     "robot's controlled point makes over one step grows with the speed squared" +
                         name,
                     "unlimited");
  }
}

// `offsets:`: times that increase, blends of positive length that end before the next shape's
// time, one finite offset per follower in every shape; and offsets from one place only.
void check_offset_schedule(const Model& m) {
  const OffsetSchedule& schedule = m.offset_schedule;
  const auto n = static_cast<std::size_t>(m.follower_count());
  for (std::size_t k = 0; k < schedule.keys.size(); ++k) {
    const ShapeKey& key = schedule.keys[k];
    const std::string path = "offsets[" + std::to_string(k) + "]";
    if (!std::isfinite(key.time)) {
      throw ModelError(path + ".t", "expected a finite time", format_number(key.time));
    }
    if (k == 0 && key.over != 0) {
      throw ModelError(path + ".over",
                       "expected no 'over' on the first shape: there is nothing to blend from");
    }
    if (k > 0) {
      const ShapeKey& before = schedule.keys[k - 1];
      if (!(key.over > 0) || !std::isfinite(key.over)) {
        throw ModelError(path + ".over",
                         "expected a finite number of seconds > 0 for the blend from the shape "
                         "before (delta_i' must stay bounded)",
                         format_number(key.over));
      }
      if (!(key.time >= before.time + before.over)) {
        throw ModelError(path + ".t",
                         "expected a time at or after " + format_number(before.time + before.over) +
                             " (offsets[" + std::to_string(k - 1) +
                             "] and the end of its blend): times increase and blends do not "
                             "overlap",
                         format_number(key.time));
      }
    }
    if (key.shape.size() != n) {
      throw ModelError(path + ".shape", "expected one offset [x, y] per follower (" +
                                            std::to_string(n) + "), got " +
                                            std::to_string(key.shape.size()));
    }
    for (std::size_t i = 0; i < n; ++i) {
      check_finite(key.shape[i], path + ".shape[" + std::to_string(i) + "]");
    }
  }
  if (schedule.empty()) return;
  for (int i = 0; i < m.follower_count(); ++i) {
    if (m.followers[i].offset_formula.x) {
      throw ModelError(follower_path(i, "offset"),
                       "given twice: here and by offsets (the schedule of shapes); remove one");
    }
  }
}

}  // namespace

void check_obstacle(const Obstacle& o, const std::string& path) {
  switch (o.shape) {
    case ObstacleShape::circle:
      check_finite(o.center, path + ".center");
      if (!(o.radius > 0) || !std::isfinite(o.radius)) {
        throw ModelError(path + ".radius", "expected a number > 0", format_number(o.radius));
      }
      return;
    case ObstacleShape::segment:
      if (o.points.size() != 2) {
        throw ModelError(path, "expected a segment of 2 points (from, to), got " +
                                   std::to_string(o.points.size()));
      }
      check_finite(o.points[0], path + ".from");
      check_finite(o.points[1], path + ".to");
      if (!((o.points[1] - o.points[0]).norm() > 0)) {
        throw ModelError(path + ".to", "degenerate segment: 'from' and 'to' are the same point");
      }
      return;
    case ObstacleShape::polygon: {
      for (std::size_t j = 0; j < o.points.size(); ++j) {
        check_finite(o.points[j], path + ".points[" + std::to_string(j) + "]");
      }
      bool reversed = false;
      if (std::string problem = polygon_problem(o.points, &reversed); !problem.empty()) {
        throw ModelError(path + ".points", problem);
      }
      if (reversed) {
        throw ModelError(path + ".points",
                         "expected counter-clockwise points (compile() turns clockwise ones)");
      }
      return;
    }
  }
}

double obstacle_cell_size(const Model& m) {
  return std::max(m.params.R, 2 * m.max_radius() + m.params.safety_margin);
}

void check_unique_names(const std::vector<Follower>& followers) {
  std::map<std::string, int> by_name;
  for (int i = 0; i < static_cast<int>(followers.size()); ++i) {
    const std::string& name = followers[i].name;
    if (auto [it, fresh] = by_name.emplace(name, i); !fresh) {
      throw ModelError(follower_path(i, "name"), "duplicate follower name '" + name +
                                                     "' (also followers[" +
                                                     std::to_string(it->second) + "])");
    }
  }
}

void validate(const Model& m) {
  const int n = m.follower_count();
  if (n == 0) throw ModelError("followers", "expected at least one follower");
  check_parameters(m.params);
  if (!(m.dt > 0) || !std::isfinite(m.dt)) {
    throw ModelError("time.dt", "expected a number > 0", format_number(m.dt));
  }
  if (!(m.duration >= 0) || !std::isfinite(m.duration)) {
    throw ModelError("time.duration", "expected a number >= 0", format_number(m.duration));
  }
  // The duration is what makes a run long (dt has its own bounds, docs/checks.md): it is named.
  if (m.duration / m.dt > 1e9) {
    throw ModelError(
        "time.duration",
        "duration / dt is " + format_number(m.duration / m.dt) +
            " steps, more than 1e9: expected a duration <= " + format_number(1e9 * m.dt) +
            " s for time.dt = " + format_number(m.dt) + " s",
        format_number(m.duration));
  }
  check_sensing(m.sensing, m.dt, m.duration);
  check_actuation(m.actuation);
  if (m.has_turning_robots() && (m.actuation.active() || senses_neighbours(m.sensing, m.dt))) {
    throw ModelError(m.actuation.active() ? "actuation" : "sensing",
                     "expected point robots: a lagged or noisy actuation and late or noisy "
                     "measurements of the neighbours are modelled for point robots only");
  }
  check_finite(m.leader_start, "leader.start");
  for (const VectorExpression* f : {&m.leader_input, &m.disturbance}) {
    if (!f->x || !f->y) {
      throw ModelError(f == &m.leader_input ? "leader.input" : "disturbance",
                       "expected two formulas [x(t), y(t)]; a Model from compile() has them");
    }
  }
  check_unique_names(m.followers);
  for (int i = 0; i < n; ++i) {
    const Follower& f = m.followers[i];
    check_finite(f.start, follower_path(i, "start"));
    check_finite(f.offset, follower_path(i, "offset"));
    check_finite(f.initial_estimate, follower_path(i, "initial_estimate"));
    if (!(f.radius > 0) || !std::isfinite(f.radius)) {
      throw ModelError(follower_path(i, "radius"), "expected a number > 0",
                       format_number(f.radius));
    }
    if (static_cast<bool>(f.offset_formula.x) != static_cast<bool>(f.offset_formula.y)) {
      throw ModelError(follower_path(i, "offset"), "expected both formulas or neither");
    }
    if (static_cast<bool>(f.disturbance.x) != static_cast<bool>(f.disturbance.y)) {
      throw ModelError(follower_path(i, "disturbance"), "expected both formulas or neither");
    }
    check_robot(m, i);
  }
  if (m.graph.follower_count() != n) {
    throw ModelError("graph", "expected a graph of the model's " + std::to_string(n) +
                                  " followers, got one of " +
                                  std::to_string(m.graph.follower_count()));
  }
  check_offset_schedule(m);
  check_starts(m);
  for (std::size_t k = 0; k < m.obstacles.size(); ++k)
    check_obstacle(m.obstacles[k], obstacle_path(k));
  if (m.obstacle_index.size() != m.obstacles.size()) {
    throw ModelError("obstacles", "expected the obstacle index built for them (" +
                                      std::to_string(m.obstacles.size()) +
                                      "); a Model from compile() has it");
  }
  check_obstacle_starts(m);
}

Model compile(ModelDef def) {
  Model m;
  m.name = std::move(def.name);
  m.source = std::move(def.source);
  m.params = def.params;
  // One tolerance, the one used: absent (or 0, as older scene files wrote it) means R / 10, and
  // the Model, summary.json's parameters and the check report all carry that value.
  if (m.params.convergence_tolerance == 0) m.params.convergence_tolerance = m.params.R / 10;
  m.dt = def.dt;
  m.duration = def.duration;
  m.sensing = def.sensing;
  m.actuation = def.actuation;
  m.leader_start = def.leader_start;
  const auto zero = std::make_shared<const Expression>("0");
  auto or_zero = [&](std::shared_ptr<const Expression> f) { return f ? f : zero; };
  m.leader_input = {or_zero(def.leader_input.x), or_zero(def.leader_input.y)};
  m.disturbance = {or_zero(def.disturbance.x), or_zero(def.disturbance.y)};
  m.followers = std::move(def.followers);
  m.leader_path = std::move(def.leader_path);
  if (m.leader_path) m.leader_start = m.leader_path->position(m.params.t0);
  m.offset_schedule = std::move(def.offset_schedule);
  if (!m.offset_schedule.empty()) check_offset_schedule(m);  // before it is evaluated
  const bool offsets_vary = m.offsets_vary();
  for (std::size_t i = 0; i < m.followers.size(); ++i) {
    if (m.followers[i].name.empty()) m.followers[i].name = std::to_string(i + 1);  // as scenes do
    // delta_i(t0), which the starts' heading, the checks and the pictures of t0 use.
    if (offsets_vary) m.followers[i].offset = m.offset_at(static_cast<int>(i), m.params.t0);
    m.followers[i].robot = resolve_robot(m, m.followers[i]);
  }
  m.graph = Graph(m.follower_count(), def.edges);  // checks its own edges
  if (def.network) m.network = compile_network(*def.network, m);
  if (def.obstacles.size() > kMaxObstacles) {
    throw ModelError("obstacles",
                     "expected at most " + std::to_string(kMaxObstacles) +
                         " obstacles (explicit and generated together; 1e5 take about 130 MB and "
                         "3 s to set up, docs/bounds.md)",
                     std::to_string(def.obstacles.size()));
  }
  m.obstacles = std::move(def.obstacles);
  // Either orientation is accepted and normalised to counter-clockwise; anything else is left for
  // validate() to name. The index is built only from obstacles that pass.
  for (std::size_t k = 0; k < m.obstacles.size(); ++k) {
    Obstacle& o = m.obstacles[k];
    if (o.shape == ObstacleShape::polygon) {
      bool finite = true;
      for (const Vec2& q : o.points) finite = finite && q.allFinite();
      bool reversed = false;
      if (finite && polygon_problem(o.points, &reversed).empty() && reversed) {
        std::reverse(o.points.begin(), o.points.end());
      }
    }
    check_obstacle(o, obstacle_path(k));
  }
  if (!m.obstacles.empty()) {
    // Any cell is correct; R or a body's reach makes a query visit a handful. (A bad R or radius
    // is validate()'s to report.)
    const double cell = obstacle_cell_size(m);
    m.obstacle_index = ObstacleIndex(m.obstacles, cell > 0 && std::isfinite(cell) ? cell : 1.0);
  }
  validate(m);
  return m;
}

}  // namespace ptnsb
