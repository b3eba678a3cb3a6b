#pragma once
/// The parameters of the paper's equations (3)-(8), with the Sec. IV values as defaults.
#include <limits>
#include <span>
#include <string>
#include <string_view>

#include "ptnsb/base/enum_names.hpp"

namespace ptnsb {

/// How the discontinuous sign() terms of (5), (6) and (7) are evaluated in discrete time.
enum class SignMode {
  sign,            ///< the paper's sign(): chatters with amplitude ~ gain * dt
  implicit,        ///< implicit (set-valued) discretization: sign resolved against the next error
  boundary_layer,  ///< sat(x / boundary_layer): continuous, leaves an O(boundary_layer) band
};

inline constexpr EnumName<SignMode> kSignModeNames[] = {
    {SignMode::sign, "sign"},
    {SignMode::implicit, "implicit"},
    {SignMode::boundary_layer, "boundary_layer"}};
inline std::string_view to_string(SignMode mode) {
  return to_name<SignMode>(kSignModeNames, mode);
}
/// Parses "sign", "implicit" or "boundary_layer"; returns false on anything else.
inline bool parse_sign_mode(std::string_view text, SignMode* mode) {
  return parse_name<SignMode>(kSignModeNames, text, mode);
}

/// Which followers (6) avoids.
enum class NeighbourRule {
  nearest,  ///< the paper's rule: the nearest other follower only, composed by (8)
  all,      ///< every follower within R: their (6) velocities stacked, the formation velocity
            ///< projected onto the cone they leave free (set-based null space, docs/safety.md)
};
inline constexpr EnumName<NeighbourRule> kNeighbourRuleNames[] = {
    {NeighbourRule::nearest, "nearest"}, {NeighbourRule::all, "all"}};

/// The nominal law the stepper runs (docs/baselines.md).
enum class ControllerKind {
  paper,  ///< the paper's (5)-(8), then the safety stage when it is on
  orca,   ///< ORCA (van den Berg et al. 2011): each follower's own LP, decentralized
  cbf,    ///< the CBF-QP of Wang, Ames and Egerstedt (2017): one central QP over all pairs
};
inline constexpr EnumName<ControllerKind> kControllerKindNames[] = {
    {ControllerKind::paper, "paper"}, {ControllerKind::orca, "orca"}, {ControllerKind::cbf, "cbf"}};

/// What a follower is as a robot (docs/robots.md): the disc whose velocity is set directly, or a
/// body that turns, steered through the point q_i = p_i + l (cos theta_i, sin theta_i) ahead of
/// its axle.
enum class RobotModel {
  point,       ///< a disc whose velocity is set in any direction (the paper's (1))
  unicycle,    ///< forward speed v_i along the heading theta_i and turn rate omega_i
  diff_drive,  ///< a unicycle driven by two wheels: |v| + |omega| b / 2 <= max_wheel_speed
};
inline constexpr EnumName<RobotModel> kRobotModelNames[] = {{RobotModel::point, "point"},
                                                            {RobotModel::unicycle, "unicycle"},
                                                            {RobotModel::diff_drive, "diff_drive"}};

/// The names table of each enum a parameter can hold.
inline std::span<const EnumName<SignMode>> enum_names(SignMode) {
  return kSignModeNames;
}
inline std::span<const EnumName<NeighbourRule>> enum_names(NeighbourRule) {
  return kNeighbourRuleNames;
}
inline std::span<const EnumName<ControllerKind>> enum_names(ControllerKind) {
  return kControllerKindNames;
}
inline std::span<const EnumName<RobotModel>> enum_names(RobotModel) {
  return kRobotModelNames;
}

/// Every constant of (3)-(8). Defaults are the paper's Sec. IV values (gamma as printed, 3).
struct Parameters {
  double t0 = 0.0;    ///< initial time of (3)
  double T = 1.0;     ///< prescribed-time unit: observer by t0+T, avoidance t0+2T, formation t0+3T
  double h = 2.0;     ///< exponent of the scale function (3), h > 1 (not given in the paper)
  double alpha = 13;  ///< observer gain (5)
  double c = 1.3;     ///< observer constant gain (5)
  double gamma = 3;   ///< observer sign gain (5); must bound every component of u_L
  double c_io = 1.8;  ///< collision-avoidance constant gain (6)
  double k_io = 2.5;  ///< collision-avoidance prescribed-time gain (6), > 1
  double R = 0.5;     ///< activation radius of the collision-avoidance behaviour
  double k_w = 2;     ///< disturbance-rejection gain of (6) and (7), >= sigma_1
  double c_if = 4.2;  ///< formation constant gain (7)
  double k_if = 3;    ///< formation prescribed-time gain (7), > 1
  SignMode sign_mode = SignMode::sign;
  double boundary_layer = 1e-2;  ///< width used by SignMode::boundary_layer
  bool avoidance = true;  ///< false switches (6) off: only for showing that contacts are caught
  /// A follower counts as converged when its formation error is within this (m); 0 means R / 10,
  /// which compile() writes in, so that a compiled Model holds the tolerance it uses.
  double convergence_tolerance = 0;

  // Beyond the paper: crowds (docs/safety.md).
  NeighbourRule neighbours = NeighbourRule::nearest;  ///< which followers (6) avoids
  /// The sampled-data safety layer: no centre distance below r_i + r_j + safety_margin after any
  /// step, whatever the disturbance within k_w does.
  bool safety = false;
  double safety_margin = 0.01;  ///< metres beyond r_i + r_j the safety layer keeps
  double safety_gain = 1.0;     ///< kappa in (0, 1]: the share of the gap a pair may close per step
  /// Largest |u_i| (m/s); infinite means unlimited. The disturbance adds up to k_w on top.
  double max_speed = std::numeric_limits<double>::infinity();
  /// A follower is deadlocked when, held by a constraint or avoidance now, and away from its
  /// target (error above the convergence tolerance) for at least this long (s), it neither came
  /// closer to its target nor moved by deadlock_speed per second (docs/safety.md).
  double deadlock_window = 0.5;
  double deadlock_speed = 0.05;  ///< m/s of net approach and of net motion
  /// The deadlock rule: the nominal velocity is turned this far to the right (rad) for one
  /// deadlock_window.
  double deadlock_turn = 2.0;
  /// The liveness rule (docs/liveness.md): while a follower is held away from its target, (6)'s
  /// zone yields from R towards r_ij + safety_margin over yield_time, and the pair constraints
  /// are shared by priority (steps away from the target, then index), with followers in a held
  /// one's way moving aside. false: the layer as before (symmetric shares, the full R).
  bool liveness = true;
  double yield_time = 0.25;  ///< seconds for (6)'s zone to yield fully while held (and to regrow)
  /// The way-finding layer (docs/obstacles.md, "Way-finding"): when the segment from a follower to
  /// its target comes within its clearance of an obstacle, (7) steers along a shortest way round
  /// them instead. Without obstacles, or with the segment clear, (7) is the paper's.
  bool wayfinding = true;

  // Baselines on the same plant (docs/baselines.md).
  /// Which law makes the commands: the paper's, or a baseline that replaces both the paper's law
  /// and the safety layer (the deadlock check still runs, detecting only).
  ControllerKind controller = ControllerKind::paper;
  double orca_time_horizon =
      2.0;                 ///< tau of ORCA's velocity obstacles (s), for neighbours and obstacles
  double cbf_gamma = 100;  ///< gamma of the CBF condition -grad h . u <= gamma h^3 (Robotarium's)

  // Robots that turn (docs/robots.md): every follower's default; followers[i] may override each.
  RobotModel robot = RobotModel::point;  ///< point (the paper's), unicycle or diff_drive
  double lookahead = 0.05;  ///< l (m): the controlled point q_i is l ahead of the axle point p_i
  double wheel_base = 0.1;  ///< b (m): distance between a diff_drive robot's wheels
  /// Largest wheel rim speed of a diff_drive robot (m/s): |v| + |omega| b / 2 <= it.
  double max_wheel_speed = std::numeric_limits<double>::infinity();

  double convergence_tolerance_or_default() const {
    return convergence_tolerance > 0 ? convergence_tolerance : R / 10;
  }

  /// Prescribed time t0 + l T of the scale function eta_l.
  double prescribed_time(int l) const { return t0 + l * T; }
};

}  // namespace ptnsb
