#pragma once
/// Measures what Theorem 1 promises, step by step, and stops the run at the first non-finite value.
#include <optional>
#include <string>
#include <vector>

#include "ptnsb/sim/monitor.hpp"

namespace ptnsb {

/// What a run achieved; every field is measured from the snapshots the monitor saw.
struct RunMetrics {
  long contacts = 0;           ///< Box2D touching contacts begun between two followers
  long obstacle_contacts = 0;  ///< ... between a follower and an obstacle
  /// Follower-samples where the controller saw a follower's body reach an obstacle's surface.
  long controller_obstacle_contact_samples = 0;
  double min_obstacle_clearance = kInfinity;  ///< min of surface distance - r_i (obstacles only)
  double min_distance = kInfinity;            ///< min over time and followers of |p_i - p*_i|
  double min_clearance = kInfinity;           ///< min of |p_i - p*_i| - (r_i + r_*)
  /// max_i |p_i - p_L - delta_i| at the first sample at or after t0 + 3T (none if not reached)
  std::optional<double> formation_error_at_prescribed_time;
  double max_formation_error_after_prescribed_time = 0;
  /// max_i |phat_i - p_L| at the first sample at or after t0 + T
  std::optional<double> observer_error_at_T;
  double max_observer_error_after_T = 0;
  double max_input_norm = 0;    ///< max over time and followers of |u_i|
  long nonfinite_values = 0;    ///< non-finite numbers seen in positions, estimates, inputs
  long conflict_followers = 0;  ///< followers that ever had J_io != 0
  /// Share of followers with |p_i - p_L - delta_i| <= convergence_tolerance at the first sample at
  /// or after t0 + 3T (none if not reached)
  std::optional<double> converged_fraction_at_prescribed_time;
  double convergence_tolerance = 0;     ///< the tolerance used (parameters, default R / 10)
  long controller_contact_samples = 0;  ///< follower-samples where the controller saw d <= r_ij
  double final_time = 0;                ///< time of the state the run ended in
  /// The first sample time from which every follower stayed within convergence_tolerance to the
  /// end (none if the last sample is outside it).
  std::optional<double> time_to_formation;
  // The safety layer and the speed limit (docs/safety.md).
  long follower_samples = 0;           ///< followers x samples seen
  long follower_samples_seen = 0;      ///< samples seen
  long safety_active_samples = 0;      ///< follower-samples in which the layer changed u_i
  long safety_infeasible_samples = 0;  ///< ... in which no u_i met every constraint
  double max_safety_violation = 0;     ///< largest violation of those (m/s)
  long saturated_samples = 0;          ///< ... in which the speed limit scaled u_i
  long deadlock_events = 0;            ///< deadlocks detected (each resolved by the turn rule)
  struct Deadlock {
    std::string follower;
    double time = 0;
  };
  std::vector<Deadlock> deadlocks;  ///< the first kMaxDeadlocksListed of them
  /// Followers that had a deadlock event and end the run outside the convergence tolerance: the
  /// rule did not resolve their deadlock (docs/obstacles.md). Counted at the end of the run.
  long unresolved_deadlock_followers = 0;
  double max_formation_error_final = 0;
  /// Followers outside the convergence tolerance at the end of the run (0 when formed).
  long followers_away_final = 0;

  // Robots that turn (docs/robots.md). The formation errors above are of the point the law
  // controls, q_i (p_i for a point robot); these are of the body's axle point p_i.
  std::optional<double> body_formation_error_at_prescribed_time;
  double max_body_formation_error_after_prescribed_time = 0;
  /// max over time and diff_drive followers of |v| + |omega| b / 2 (m/s), the (v, omega) the
  /// step's final u_i asks of the wheels; 0 without diff_drive followers.
  double max_wheel_speed_used = 0;
  /// Follower-samples in which that exceeded the follower's max_wheel_speed (beyond 1e-9 of it).
  long wheel_limit_exceeded_samples = 0;
  double max_angular_speed = 0;  ///< max over time and turning followers of |omega_i| (rad/s)
  /// Samples in which some non-finite heading was read from the plant.
  long nonfinite_headings = 0;

  /// What each follower achieved, in scene order (followers.csv, docs/outputs.md).
  struct FollowerOutcome {
    /// The first sample time from which |p_i - p_L - delta_i| stayed within the convergence
    /// tolerance to the end (none if the last sample is outside it). time_to_formation is the
    /// largest of these when every follower has one.
    std::optional<double> time_to_target;
    double final_formation_error = 0;  ///< |p_i - p_L - delta_i| at the last sample
    long deadlock_events = 0;          ///< deadlock events of this follower
  };
  std::vector<FollowerOutcome> follower_outcomes;

  /// The straight-line (geodesic) bound on the time to formation, in s after t0: the largest over
  /// followers of the earliest t - t0 at which |p_L(t) + delta_i - p_i(t0)| - convergence_tolerance
  /// <= max_speed (t - t0), that is, at which a follower that had gone straight at max_speed from
  /// its start could be within the tolerance of its moving target. The leader moves in straight
  /// lines between samples (u_L is held over each step), so the time is exact for its path.
  /// Among obstacles, where the segment from the start to the target is blocked by the obstacles
  /// inflated by the follower's clearance (way_clearance()), the distance is the geodesic, the
  /// length of the shortest way in their free space (plan_way(), an any-angle search on a grid: at
  /// most about 1% longer than the exact one), and the time is that of the first sample at which
  /// it is within reach. A target with no way to it is not within reach. Among obstacles, too, the
  /// bound is at least the last sample time (less t0) at which some follower's target lies deeper
  /// than the tolerance inside an obstacle grown by the body's contact distance: no follower can
  /// be within the tolerance of it then, so the formation cannot yet be one that holds to the end.
  /// None when max_speed is unlimited (the bound would be 0 and say nothing) or some follower
  /// could not be within reach by the end of the run.
  std::optional<double> formation_lower_bound;
  double time_origin = 0;  ///< t0, from which formation_lower_bound counts
  /// (time_to_formation - t0) / formation_lower_bound: 1 is as fast as straight lines at the speed
  /// limit allow. None when either is none or the bound is 0.
  std::optional<double> efficiency() const;
};

/// The run's verdict in words, for the result line: "formed at t = 4.23 s" when every follower
/// was within the convergence tolerance from that sample to the end (", efficiency 1.23x the
/// shortest-path bound" when it is known: the straight line, or the geodesic among obstacles, ",
/// but C contacts" when Box2D reported any), else "not formed: K followers away, D unresolved
/// deadlocks, C contacts" (C counts follower and obstacle contacts).
std::string formation_verdict(const RunMetrics& metrics);

/// Deadlock events listed one by one in the metrics (all are counted).
inline constexpr std::size_t kMaxDeadlocksListed = 1000;

class MetricsMonitor : public Monitor {
 public:
  std::string on_step(const Snapshot& snapshot) override;
  void on_end(const Snapshot& final_snapshot, const RunEnd& end) override;
  const RunMetrics& metrics() const { return metrics_; }

 private:
  void count_contacts(std::span<const ContactEvent> contacts);
  void update_lower_bound(const Snapshot& snapshot);
  RunMetrics metrics_;
  std::size_t contacts_seen_ = 0;
  std::vector<std::uint8_t> had_conflict_;
  std::optional<double> in_formation_since_;
  // The straight-line bound: the followers not yet within reach, and the previous sample, whose
  // step to this one the leader made in a straight line.
  std::vector<int> out_of_reach_;
  // Per follower, how much longer than its reach its way round the obstacles was when last
  // measured (infinite: the straight bound applies); empty until the first such follower.
  std::vector<double> geodesic_deficit_;
  bool lower_bound_started_ = false;
  double lower_bound_ = 0;
  double previous_time_ = 0;
  Vec2 previous_leader_position_{0, 0}, previous_leader_input_{0, 0};
  // delta_i and delta_i' of the previous sample, when the formation changes shape (else empty).
  std::vector<Vec2> previous_offsets_, previous_offset_rates_;
};

}  // namespace ptnsb
