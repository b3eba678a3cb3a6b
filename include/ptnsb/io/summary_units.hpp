#pragma once
/// The unit of every numeric field of summary.json: the one table that docs/outputs.md's
/// "Units of `summary.json`" prints (the test Schema.UnitsTableIsTheCodes compares the two) and
/// that `ptnsb collect --plot` labels its axes with.
#include <string_view>

#include "ptnsb/model/parameter_table.hpp"

namespace ptnsb {

/// A field of summary.json by its path ("check.box2d.dt"; "[]" for every element of an array)
/// and its unit: SI, "1" for a pure number, "count" for a number of things.
struct SummaryFieldUnit {
  std::string_view field;
  std::string_view unit;
};

inline constexpr SummaryFieldUnit kSummaryFieldUnits[] = {
    {"schema_version", "version number"},
    {"followers", "count"},
    {"contacts", "count"},
    {"obstacle_contacts", "count"},
    {"deadlock_events", "count"},
    {"unresolved_deadlock_followers", "count"},
    {"followers_away_final", "count"},
    {"conflict_followers", "count"},
    {"nonfinite_values", "count"},
    {"obstacle_count", "count"},
    {"steps", "count"},
    {"clipped_steps", "count"},
    {"clipped_turn_steps", "count"},
    {"threads", "count"},
    {"safety_infeasible_samples", "count"},
    {"controller_contact_samples", "count"},
    {"controller_obstacle_contact_samples", "count"},
    {"wheel_limit_exceeded_samples", "count"},
    {"min_distance", "m"},
    {"min_clearance", "m"},
    {"min_obstacle_clearance", "m"},
    {"formation_error_at_prescribed_time", "m"},
    {"max_formation_error_after_prescribed_time", "m"},
    {"formation_error_final", "m"},
    {"observer_error_at_prescribed_time", "m"},
    {"max_observer_error_after_prescribed_time", "m"},
    {"max_step_displacement", "m"},
    {"body_formation_error_at_prescribed_time", "m"},
    {"max_body_formation_error_after_prescribed_time", "m"},
    {"max_input_norm", "m/s"},
    {"max_safety_violation", "m/s"},
    {"max_wheel_speed_used", "m/s"},
    {"max_angular_speed", "rad/s"},
    {"max_step_turn", "rad"},
    {"time_to_formation", "s"},
    {"time_to_target[]", "s"},
    {"formation_lower_bound", "s"},
    {"final_time", "s"},
    {"dt", "s"},
    {"duration", "s"},
    {"wall_seconds", "s"},
    {"render_seconds", "s"},
    {"efficiency", "1"},
    {"safety_active_fraction", "1"},
    {"saturated_fraction", "1"},
    {"converged_fraction_at_prescribed_time", "1"},
    {"peak_rss_bytes", "bytes"},
    {"prescribed_times.observer", "s"},
    {"prescribed_times.avoidance", "s"},
    {"prescribed_times.formation", "s"},
    {"parameters.t0", "s"},
    {"deadlocks[].t", "s"},
    {"radii[]", "m"},
    {"obstacle_geometry[].center[]", "m"},
    {"obstacle_geometry[].radius", "m"},
    {"obstacle_geometry[].points[][]", "m"},
    {"check.sampling.samples", "count"},
    {"check.sampling.stride", "count"},
    {"check.lemma1.alpha", "1"},
    {"check.lemma1.alpha_bound_paper", "1"},
    {"check.lemma1.alpha_bound_usual", "1"},
    {"check.lemma1.lambda_max_p", "1"},
    {"check.lemma1.lambda_max_q", "1"},
    {"check.lemma1.lambda_min_q", "1"},
    {"check.lemma1.p_diagonal[]", "1"},
    {"check.lemma1.q_eigenvalues[]", "1"},
    {"check.leader_input.gamma", "m/s"},
    {"check.leader_input.sup_abs_x", "m/s"},
    {"check.leader_input.sup_abs_y", "m/s"},
    {"check.leader_input.sup_norm", "m/s"},
    {"check.disturbance.k_w", "m/s"},
    {"check.disturbance.sup_norm", "m/s"},
    {"check.box2d.first_step_speed", "m/s"},
    {"check.avoidance_zone.radius", "m"},
    {"check.avoidance_zone.max_rij", "m"},
    {"check.avoidance_zone.min_offset_distance", "m"},
    {"check.box2d.first_step_move", "m"},
    {"check.box2d.max_translation", "m"},
    {"check.box2d.dt", "s"},
    {"check.obstacles.count", "count"},
    {"check.obstacles.blocked_targets[].obstacle", "count"},
    {"check.obstacles.narrow_doorways[].obstacles[]", "count"},
    {"check.obstacles.closed_gaps[].obstacles[]", "count"},
    {"check.obstacles.impassable_gaps[].obstacles[]", "count"},
    {"check.avoidance_zone.offset_pairs_within_radius", "count"},
    {"check.obstacles.closed_gaps[].followers_passing", "count"},
    {"check.obstacles.impassable_gaps[].followers_passing", "count"},
    {"check.obstacles.blocked_targets[].first_time", "s"},
    {"check.obstacles.blocked_targets[].duration", "s"},
    {"check.obstacles.narrow_doorways[].time", "s"},
    {"check.obstacles.narrow_doorways[].gap", "m"},
    {"check.obstacles.narrow_doorways[].formation_width", "m"},
    {"check.obstacles.narrow_doorways[].leader[]", "m"},
    {"check.obstacles.unreachable_targets[].time", "s"},
    {"check.obstacles.unreachable_targets[].target[]", "m"},
    {"check.obstacles.closed_gaps[].gap", "m"},
    {"check.obstacles.closed_gaps[].body_width", "m"},
    {"check.obstacles.closed_gaps[].where[]", "m"},
    {"check.obstacles.impassable_gaps[].gap", "m"},
    {"check.obstacles.impassable_gaps[].body_width", "m"},
    {"check.obstacles.impassable_gaps[].where[]", "m"},
    {"check.sensing.localisation_delay", "s"},
    {"check.sensing.delay_steps", "count"},
    {"check.sensing.levin_may_bound", "1"},
    {"check.sensing.kappa_cap", "1"},
    {"check.sensing.cap_l1_gain", "1"},
    {"check.sensing.localisation_noise.bound", "m"},
    {"check.sensing.localisation_noise.sigma", "m"},
    {"check.sensing.seed", "1"},
    {"check.sensing.windows[].l", "1"},
    {"check.sensing.windows[].prescribed_time", "s"},
    {"check.sensing.windows[].start", "s"},
    {"check.sensing.windows[].steps", "count"},
    {"check.sensing.windows[].growth", "1"},
    {"check.sensing.windows[].growth_with_cap", "1"},
    {"messages_sent", "count"},
    {"messages_delivered", "count"},
    {"messages_dropped", "count"},
    {"max_message_age", "s"},
    {"leader_unreachable_time", "s"},
    {"network.delay.min", "s"},
    {"network.delay.max", "s"},
    {"network.loss.probability", "1"},
    {"network.loss.p_good_to_bad", "1"},
    {"network.loss.p_bad_to_good", "1"},
    {"network.loss.loss_good", "1"},
    {"network.loss.loss_bad", "1"},
    {"network.loss.mean", "1"},
    {"network.rate", "Hz"},
    {"network.trigger", "m"},
    {"network.range", "m"},
    {"network.seed", "1"},
    {"network.links", "count"},
    {"network.broadcast_period_steps", "count"},
    {"network.max_delay_steps", "count"},
    {"network.edges[].delay.min", "s"},
    {"network.edges[].delay.max", "s"},
    {"network.edges[].loss.probability", "1"},
    {"network.edges[].loss.p_good_to_bad", "1"},
    {"network.edges[].loss.p_bad_to_good", "1"},
    {"network.edges[].loss.loss_good", "1"},
    {"network.edges[].loss.loss_bad", "1"},
    {"network.edges[].loss.mean", "1"},
    {"check.network.max_lag", "s"},
    {"check.network.worst_lag", "s"},
    {"check.network.lag_formation_error", "m"},
    {"check.network.worst_lag_formation_error", "m"},
};

/// The unit of summary.json's field `field` ("min_distance" -> "m"), of a parameter
/// ("parameters.R" or "R" -> the parameter table's unit) or of a scene's time or network key
/// ("time.dt", "network.delay" -> "s"); "" when there is none.
inline std::string_view summary_field_unit(std::string_view field) {
  for (const SummaryFieldUnit& entry : kSummaryFieldUnits)
    if (entry.field == field) return entry.unit;
  if (field == "time.dt" || field == "time.duration" || field == "time.t0") return "s";
  // A sweep's network axes (sweeps/delay-loss.yaml): the scene keys of docs/scenes.md.
  if (field == "network.delay") return "s";
  if (field == "network.loss") return "1";
  if (field == "network.trigger") return "m";
  if (field.starts_with("parameters.")) field.remove_prefix(std::string_view("parameters.").size());
  if (const ParameterSpec* spec = find_parameter(field)) return spec->unit;
  return {};
}

}  // namespace ptnsb
