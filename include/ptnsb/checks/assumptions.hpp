#pragma once
/// The paper's assumptions and parameter bounds, checked against a compiled model before a run.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "ptnsb/base/enum_names.hpp"
#include "ptnsb/checks/sensing_check.hpp"
#include "ptnsb/model/model.hpp"

namespace ptnsb {

enum class Severity {
  error,    ///< the run cannot be meaningful (refused)
  warning,  ///< outside the paper's assumptions: the theorem does not apply (run, but recorded)
  note,     ///< worth knowing, e.g. followers that start inside each other's zone
};
inline constexpr EnumName<Severity> kSeverityNames[] = {
    {Severity::error, "error"}, {Severity::warning, "warning"}, {Severity::note, "note"}};
inline std::string_view to_string(Severity severity) {
  return to_name<Severity>(kSeverityNames, severity);
}

struct Finding {
  Severity severity = Severity::warning;
  std::string code;     ///< stable identifier, e.g. "gamma_below_leader_input"
  std::string message;  ///< one sentence that says what was found and what was expected
};

/// Lemma 1 for H = L + B: P = diag((H^T)^-1 1), Q = P H + H^T P, and the observer gain bounds.
struct Lemma1 {
  bool computed = false;  ///< false when H is singular (Assumption 1 fails) or N is too large
  std::string why_not;    ///< reason when not computed
  Eigen::VectorXd p;      ///< diagonal of P
  Eigen::VectorXd q_eigenvalues;  ///< eigenvalues of Q, ascending
  double lambda_max_P = 0, lambda_min_Q = 0, lambda_max_Q = 0;
  bool Q_positive_definite = false;
  double alpha_bound_paper = 0;  ///< lambda_max(P)/lambda_max(Q), as printed
  double alpha_bound_usual = 0;  ///< lambda_max(P)/lambda_min(Q), the usual form
};
/// Dense computation: done for N <= max_followers only.
Lemma1 compute_lemma1(const Model& model, int max_followers = 2000);

/// The first sample at which a formula gave NaN or infinity.
struct NonFiniteSample {
  std::string key;  ///< scene key of the formula: "leader.input[0]", "followers[2].disturbance[1]"
  std::string formula;   ///< its text
  std::string follower;  ///< follower name for a disturbance, empty for the leader input
  long step = 0;
  double time = 0, value = 0;
};

/// Sampled suprema over the run's sample times t0 + k dt (at most `max_samples` of them, so with
/// more steps than that an isolated bad point can be missed; the run checks every step again).
struct SampledBounds {
  double leader_input_x = 0, leader_input_y = 0;   ///< sup |u_L,x|, sup |u_L,y|
  double leader_speed = 0;                         ///< sup |u_L| (sigma_2)
  double disturbance = 0;                          ///< sup_i |w_i| (sigma_1)
  long stride = 1;                                 ///< every stride-th step was sampled
  long samples = 0;                                ///< sample times evaluated
  bool finite = true;                              ///< false if a formula gave NaN or infinity
  std::optional<NonFiniteSample> first_nonfinite;  ///< set when !finite
};
/// Sample times the check evaluates the formulas at, at most: 200000 evaluations of each formula
/// take about 0.1 s, whatever the run's length (docs/bounds.md).
inline constexpr long kMaxFormulaSamples = 200000;
SampledBounds sample_bounds(const Model& model, long max_samples = kMaxFormulaSamples);

/// A follower whose target p_L(t) + delta_i lies inside an obstacle, or so close that its body
/// would touch it (surface distance <= r_i + Box2D's skin), at sampled times along the leader's
/// path (docs/obstacles.md).
struct BlockedTarget {
  int follower = 0;
  int obstacle = 0;       ///< the obstacle at the first blocked sample
  double first_time = 0;  ///< first blocked sample
  double duration = 0;    ///< total sampled time blocked (samples x their spacing)
};

/// A follower whose target at the end of the run has no way to it from its start: it is cut off
/// by obstacles inflated by its clearance (docs/obstacles.md, "Way-finding").
struct UnreachableTarget {
  int follower = 0;
  double time = 0;    ///< the end of the leader's path
  Vec2 target{0, 0};  ///< p_L(time) + delta_i(time)
};

/// Two obstacles the leader passes between whose gap is narrower than the formation is wide
/// across the leader's direction of motion there (docs/obstacles.md, "Doorways").
struct NarrowDoorway {
  int a = 0, b = 0;  ///< obstacles, a < b
  double gap = 0;    ///< smallest surface-to-surface distance between them
  double width = 0;  ///< formation width across the leader's direction when it passes
  double time = 0;   ///< first sample at which the leader is in the doorway
  Vec2 where{0, 0};  ///< the leader's position then
};

/// A gap between two obstacles on the way of the followers (docs/obstacles.md, "Gaps that R
/// closes"): its midpoint lies within R of a follower's straight path from its start to its
/// target at t0 + 3T, or of the leader's path.
struct ObstacleGap {
  int a = 0, b = 0;       ///< obstacles, a < b
  double gap = 0;         ///< smallest surface-to-surface distance between them (m)
  double body_width = 0;  ///< 2 r_max + Box2D's skins + safety_margin: what the largest body needs
  Vec2 where{0, 0};       ///< the middle of the gap (between the two closest points)
  int first_follower = -1;  ///< the first follower whose straight path passes it; -1: the leader's
  long followers_passing = 0;   ///< followers whose straight path passes it
  bool on_leader_path = false;  ///< the leader's path passes it too
};

/// Probe points the gap check walks along the followers' straight paths and the leader's path, at
/// most: the spacing grows beyond R to keep within it (the query radius grows with it).
inline constexpr long kMaxGapProbes = 1000000;

/// The leader's path is sampled once, over the whole run (to t0 + 3T when a speed limit needs it
/// there and the run ends before), at most this many times: every check that follows it (the
/// speed limit, targets, doorways, gaps) reads that one sampling.
inline constexpr long kMaxPathSamples = 20000;
/// The most times the check samples a formation that changes shape (every pair of targets at
/// each, by a grid of cell R), besides each shape's time and the middle and end of its blend.
inline constexpr long kMaxShapeSamples = 2000;

/// The check of a scene with the numbers behind every verdict, for `ptnsb check` (text and
/// --json) and summary.json.
struct CheckReport {
  std::vector<int> unreachable;  ///< followers the leader cannot reach (Assumption 1)
  Lemma1 lemma1;
  SampledBounds bounds;
  double max_rij = 0;                      ///< largest r_i + r_j (0 with one follower)
  double min_offset_distance = kInfinity;  ///< min_{i != j} |delta_i - delta_j|
  int offset_pair[2] = {-1, -1};           ///< the followers that achieve it
  /// Pairs of followers whose offsets are within R of each other: the formation keeps them in
  /// each other's zone (the paper assumes none).
  long offset_pairs_within_zone = 0;
  std::vector<int> start_in_zone;  ///< followers starting within R of another
  /// Followers that cannot reach their target by t0 + 3T at max_speed (empty when unlimited).
  std::vector<int> speed_limited_followers;
  double first_step_speed = 0;                 ///< estimated largest |u_i + w_i| on the first step
  double first_step_move = 0;                  ///< first_step_speed * dt
  double max_translation = 0;                  ///< Box2D's b2_maxTranslation, m per step
  std::vector<BlockedTarget> blocked_targets;  ///< targets inside obstacles (followers in order)
  std::vector<NarrowDoorway> narrow_doorways;  ///< in the order the leader reaches them
  std::vector<UnreachableTarget> unreachable_targets;  ///< followers in order
  /// Gaps on the way with body_width < gap < 2R: wide enough for the bodies, but a follower in
  /// them is within R of both sides, so (6) holds it out (docs/liveness.md).
  std::vector<ObstacleGap> gaps_closed_by_zone;
  std::vector<ObstacleGap> impassable_gaps;  ///< gaps on the way with gap <= body_width
  /// With a network (docs/imperfect-information.md): the mean age of what each follower's
  /// estimate is built from, in s (the leader's position reaches it that late on average), the
  /// largest of them and its follower, and the formation lag it costs, sup |u_L| times it.
  std::vector<double> network_lag;
  /// The mean age (s) of what each link holds, in NetworkModel::links order (infinite for a link
  /// that never delivers).
  std::vector<double> network_link_mean_age;
  int network_lag_follower = -1;
  double network_max_lag = 0, network_lag_error = 0;
  /// The same with every link holding its oldest value at once (the largest delay, a whole
  /// broadcast period's hold): the bound of the lag and of the formation error it costs, infinite
  /// with losses, a trigger, or range or sight (a link may hold its value as long as they last).
  double network_worst_lag = 0, network_worst_lag_error = 0;
  /// Followers with no path from the leader over links within range and sight at t0.
  std::vector<int> network_unreachable_at_start;
  SensingReport sensing;  ///< a late or noisy own position (`sensing:`)
  std::vector<Finding> findings;
};
/// `max_samples` bounds the formula samples (sample_bounds). Throws ModelError if `model` is not
/// valid (validate()).
CheckReport check_scene(const Model& model, long max_samples = kMaxFormulaSamples);

/// Every check of the parameters against the paper's assumptions (see docs/checks.md): the
/// findings of check_scene().
std::vector<Finding> check_model(const Model& model, long max_samples = kMaxFormulaSamples);

}  // namespace ptnsb
