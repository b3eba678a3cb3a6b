#pragma once
/// The immutable model of a run, as MuJoCo's mjModel: compiled once from a scene, then read-only.
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ptnsb/geometry/obstacle.hpp"
#include "ptnsb/model/actuation.hpp"
#include "ptnsb/model/expression.hpp"
#include "ptnsb/model/graph.hpp"
#include "ptnsb/model/moving_targets.hpp"
#include "ptnsb/model/network.hpp"
#include "ptnsb/model/parameters.hpp"
#include "ptnsb/model/sensing.hpp"
#include "ptnsb/model/types.hpp"

namespace ptnsb {

/// What a scene says of one follower as a robot; absent fields take the scene's parameters
/// (robot, lookahead, wheel_base, max_wheel_speed) and the heading towards the first target.
struct RobotDef {
  std::optional<RobotModel> model;
  std::optional<double> lookahead, heading, wheel_base, max_wheel_speed;
};

/// One follower as a robot, resolved by compile() (docs/robots.md). A point robot has l = 0, so
/// that q_i = p_i and every formula of the law and the safety layer is the paper's, bit for bit.
struct Robot {
  RobotModel model = RobotModel::point;
  double lookahead = 0;                ///< l (m): q_i = p_i + l (cos theta_i, sin theta_i)
  double heading = 0;                  ///< theta_i(t0) (rad)
  double wheel_base = 0;               ///< b (m), diff_drive
  double max_wheel_speed = kInfinity;  ///< (m/s), diff_drive: |v| + |omega| b / 2 <= it
  bool turns() const { return model != RobotModel::point; }
  /// A diff_drive robot with a finite max_wheel_speed: the wheel limit applies (WheelLimit).
  bool wheel_limited() const {
    return model == RobotModel::diff_drive && max_wheel_speed < kInfinity;
  }
};

/// The unit vector of heading theta: (cos theta, sin theta).
inline Vec2 heading_vector(double theta) {
  return {std::cos(theta), std::sin(theta)};
}

/// What a robot that turns is asked for: forward speed v (m/s) and turn rate omega (rad/s).
struct UnicycleCommand {
  double linear_speed = 0;
  double angular_velocity = 0;
};

/// (R1) of docs/robots.md: the one (v, omega) that moves the point `lookahead` ahead of the axle
/// with velocity u, for the unit heading vector e: v = e.u, omega = e_perp.u / l. The Stepper
/// applies it, the run metrics check the wheels with it.
inline UnicycleCommand unicycle_command(const Vec2& heading, const Vec2& u, double lookahead) {
  return {heading.dot(u), (heading.x() * u.y() - heading.y() * u.x()) / lookahead};
}

/// One follower: a circular rigid body of radius r_i with its formation offset delta_i. For a
/// robot that turns, the law steers the point q_i ahead of its axle point p_i (docs/robots.md).
struct Follower {
  std::string name;   ///< as written in the scene ("1", "2", ... by default)
  Vec2 start{0, 0};   ///< p_i(t0)
  Vec2 offset{0, 0};  ///< delta_i: desired position relative to the leader (at t0)
  /// delta_i(t) as two formulas of t and i (docs/scenes.md); null: `offset` (or the model's
  /// offset schedule) holds. compile() sets `offset` to delta_i(t0).
  VectorExpression offset_formula;
  Vec2 initial_estimate{0, 0};  ///< phat_i(t0), not given by the paper: default 0
  double radius = 0.1;          ///< r_i
  /// w_i(t) of (1); empty pointers mean the scene-wide disturbance.
  VectorExpression disturbance;
  RobotDef robot_def;  ///< what the scene said of it as a robot
  Robot robot;         ///< resolved by compile() from robot_def and the parameters

  /// r_i + l_i: the radius of the disc about the controlled point q_i that holds the whole body
  /// (its disc of radius r_i about p_i, l_i behind q_i). The law, the safety layer and the checks
  /// keep these discs apart; for a point robot it is r_i.
  double extent() const { return radius + robot.lookahead; }
  /// q_i(t0) = p_i(t0) + l_i (cos theta_i(t0), sin theta_i(t0)); p_i(t0) for a point robot.
  Vec2 controlled_start() const {
    return robot.turns() ? Vec2(start + robot.lookahead * heading_vector(robot.heading)) : start;
  }
};

/// The surface distance at which a follower of radius r touches `obstacle` in the plant: r, plus
/// Box2D's skin for segments and polygons (kPolygonSkin).
inline double obstacle_contact_distance(ObstacleShape shape, double r) {
  return r + (shape == ObstacleShape::circle ? 0.0 : kPolygonSkin);
}
inline double obstacle_contact_distance(const Obstacle& obstacle, double r) {
  return obstacle_contact_distance(obstacle.shape, r);
}

/// Everything that does not change during a run. Controllers, plants and recorders take it by
/// const reference; the mutable part lives in State.
struct Model {
  std::string name;    ///< scene name
  std::string source;  ///< file the scene came from ("<built-in NAME>" for a shipped scene)
  Parameters params;
  std::vector<Follower> followers;
  Graph graph;
  Vec2 leader_start{0, 0};        ///< p_L(t0)
  VectorExpression leader_input;  ///< u_L(t) of (2), unless leader_path is set
  /// A recorded leader path (leader.path): p_L(t) and u_L(t) = p_L'(t) from it, and leader_input
  /// is not used. Null: the formulas.
  std::shared_ptr<const RecordedPath> leader_path;
  /// delta_i(t) of every follower as a schedule of shapes (`offsets:`); empty: each follower's
  /// own offset (or offset_formula).
  OffsetSchedule offset_schedule;
  VectorExpression disturbance;  ///< w_i(t) of (1) for followers without their own
  double dt = 1e-3;              ///< sampling period: controller and Box2D step
  double duration = 6.0;         ///< simulated time after t0
  /// Static convex obstacles (docs/obstacles.md); polygons counter-clockwise.
  std::vector<Obstacle> obstacles;
  /// The grid over `obstacles`, built once by compile() (validate() checks it matches).
  ObstacleIndex obstacle_index;
  /// What the graph's messages go through (`network:`); network.present false: nothing, every
  /// follower reads its senders' current values.
  NetworkModel network;
  /// What each follower's (7) knows of its own position (`sensing:`); default: the true one.
  Sensing sensing;
  /// How each body carries out its command (`actuation:`); default: exactly.
  Actuation actuation;

  int follower_count() const { return static_cast<int>(followers.size()); }
  /// Number of steps of a full run: round(duration / dt).
  long step_count() const;
  /// Time of step k: t0 + k dt (no accumulated round-off).
  double time_at(long step) const { return params.t0 + static_cast<double>(step) * dt; }
  /// Largest extent(): r_i for point robots, r_i + l_i for robots that turn.
  double max_radius() const;
  /// True if some follower is a robot that turns (unicycle or diff_drive).
  bool has_turning_robots() const;
  /// The formulas of w_i: follower i's own, else the scene-wide ones.
  const VectorExpression& disturbance_of(int i) const {
    return followers[i].disturbance.x ? followers[i].disturbance : disturbance;
  }
  /// True if w_i differs between followers (own formulas, or scene-wide ones that use i), so it
  /// must be evaluated per follower.
  bool disturbance_per_follower() const;
  bool has_obstacles() const { return !obstacles.empty(); }
  /// True if some delta_i changes with time (a schedule, or a follower's offset formulas): the
  /// Stepper then evaluates delta_i(t) and delta_i'(t) at every step (State::offset).
  bool offsets_vary() const;
  /// delta_i(t): the schedule's, the formulas' (at i + 1), else the constant offset. Thread-safe
  /// (formulas evaluate under their lock); a run's loop uses its own Evaluators (the Stepper).
  Vec2 offset_at(int i, double t) const;
  /// delta_i'(t): the exact derivative of the schedule's blend, central_derivative() of the
  /// formulas, else 0.
  Vec2 offset_rate_at(int i, double t) const;
  /// u_L(t): the recorded path's derivative, else the formulas of leader.input. Thread-safe.
  Vec2 leader_velocity(double t) const;
};

}  // namespace ptnsb
