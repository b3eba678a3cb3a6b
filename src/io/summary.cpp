#include "ptnsb/io/summary.hpp"

#include <cmath>

#include "ptnsb/base/atomic_file.hpp"
#include "ptnsb/base/scene_label.hpp"
#include "ptnsb/base/version.hpp"
#include "ptnsb/io/check_report.hpp"
#include "ptnsb/io/peak_memory.hpp"
#include "ptnsb/model/compile.hpp"
#include "ptnsb/safety/safety_stage.hpp"

namespace ptnsb {
namespace {

nlohmann::json optional_number(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

// A limit that may be infinite (no limit): null then.
nlohmann::json limit_json(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json delay_json(const MessageDelay& delay) {
  return {{"min", delay.min}, {"max", delay.max}};
}

nlohmann::json loss_json(const MessageLoss& loss) {
  switch (loss.kind) {
    case MessageLoss::Kind::none:
      return {{"model", "none"}, {"mean", 0.0}};
    case MessageLoss::Kind::bernoulli:
      return {
          {"model", "bernoulli"}, {"probability", loss.probability}, {"mean", loss.mean_loss()}};
    case MessageLoss::Kind::gilbert_elliott:
      break;
  }
  return {{"model", "gilbert_elliott"},          {"p_good_to_bad", loss.p_good_to_bad},
          {"p_bad_to_good", loss.p_bad_to_good}, {"loss_good", loss.loss_good},
          {"loss_bad", loss.loss_bad},           {"mean", loss.mean_loss()}};
}

// The network's verdicts and its settings as given (docs/outputs.md), for a scene with one.
void add_network_summary(const Model& model, const RunEnd& end, nlohmann::json& summary) {
  const NetworkTotals& totals = end.network;
  summary["messages_sent"] = totals.sent;
  summary["messages_delivered"] = totals.delivered;
  summary["messages_dropped"] = totals.dropped;
  summary["max_message_age"] = static_cast<double>(totals.max_age_steps) * model.dt;
  summary["leader_unreachable_time"] =
      static_cast<double>(totals.leader_unreachable_steps) * model.dt;
  summary["network"] = network_json(model);
}

// A measurement noise of `sensing:`: its kind, bound and sigma (null where it has none).
template <class Noise>
nlohmann::json noise_json(const Noise& noise, const char* kind) {
  using nlohmann::json;
  const auto finite_or_null = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  return {{"kind", noise.active() ? kind : "none"},
          {"bound", noise.active() ? finite_or_null(noise.bound) : json(nullptr)},
          {"sigma", noise.active() && noise.sigma > 0 ? json(noise.sigma) : json(nullptr)}};
}

// `sensing:` as run (docs/imperfect-information.md), with the safety layer's inflation E.
nlohmann::json sensing_json(const Model& model) {
  const Sensing& s = model.sensing;
  const LocalisationNoise& own = s.localisation_noise;
  const PositionNoise& seen = s.position_noise;
  const char* own_kind = own.kind == LocalisationNoise::Kind::uniform ? "uniform" : "gaussian";
  const char* seen_kind = seen.kind == PositionNoise::Kind::uniform      ? "uniform"
                          : seen.kind == PositionNoise::Kind::worst_case ? "worst_case"
                                                                         : "gaussian";
  const char* cap = s.gain_cap.kind == GainCap::Kind::none        ? "none"
                    : s.gain_cap.kind == GainCap::Kind::automatic ? "auto"
                                                                  : "value";
  return {{"localisation_delay", s.localisation_delay},
          {"localisation_noise", noise_json(own, own_kind)},
          {"gain_cap", cap},
          {"delay", s.delay},
          {"delay_steps", sensing_delay_steps(s, model.dt)},
          {"position_noise", noise_json(seen, seen_kind)},
          {"inflate", s.inflate},
          {"inflation", sensing_inflation(model)},
          {"seed", s.seed}};
}

// `actuation:` as run.
nlohmann::json actuation_json(const Model& model) {
  const Actuation& a = model.actuation;
  return {{"noise", a.noise},
          {"lag", a.lag},
          {"lag_factor", lag_factor(a, model.dt)},
          {"seed", a.seed}};
}

}  // namespace

nlohmann::json network_json(const Model& model) {
  const NetworkModel& net = model.network;
  if (!net.present) return nullptr;
  nlohmann::json edges = nlohmann::json::array();
  for (const LinkOverride& o : net.def.edges) {
    nlohmann::json e = {
        {"from", o.sender == kLeader ? std::string("L") : model.followers[o.sender].name},
        {"to", model.followers[o.receiver].name}};
    if (o.delay) e["delay"] = delay_json(*o.delay);
    if (o.loss) e["loss"] = loss_json(*o.loss);
    edges.push_back(std::move(e));
  }
  return {{"delay", delay_json(net.def.delay)},
          {"loss", loss_json(net.def.loss)},
          {"rate", limit_json(net.def.rate)},
          {"trigger", net.def.trigger},
          {"range", limit_json(net.def.range)},
          {"line_of_sight", net.def.line_of_sight},
          {"seed", net.def.seed},
          {"edges", std::move(edges)},
          {"links", net.links.size()},
          {"broadcast_period_steps", net.broadcast_period_steps},
          {"max_delay_steps", net.max_delay_steps}};
}

nlohmann::json make_summary(const Model& model, const RunMetrics& metrics, const RunEnd& end,
                            const std::vector<Finding>& findings, const RunProvenance& provenance) {
  using nlohmann::json;
  json violations = json::array();
  for (const Finding& f : findings) {
    if (f.severity != Severity::note) violations.push_back(f.message);
  }
  const Parameters& p = model.params;
  // A count of follower-samples as a share of all of them.
  auto per_follower_sample = [&](long count) {
    return metrics.follower_samples > 0
               ? static_cast<double>(count) / static_cast<double>(metrics.follower_samples)
               : 0.0;
  };
  json deadlocks = json::array();
  for (const RunMetrics::Deadlock& d : metrics.deadlocks) {
    deadlocks.push_back({{"follower", d.follower}, {"t", d.time}});
  }
  json summary = {
      {"schema_version", kSummarySchemaVersion},
      {"ptnsb_version", version()},
      {"git_commit", git_commit()},
      {"command_line", provenance.command_line},
      {"overrides", provenance.overrides},
      {"status", to_string(end.status)},
      {"reason", end.reason},
      {"scene", model.name},
      {"scene_label", scene_label(model.name, provenance.overrides)},
      {"source", model.source},
      {"followers", model.follower_count()},
      {"contacts", metrics.contacts},
      {"obstacle_contacts", metrics.obstacle_contacts},
      {"collision_free", metrics.contacts == 0 && metrics.controller_contact_samples == 0 &&
                             metrics.obstacle_contacts == 0 &&
                             metrics.controller_obstacle_contact_samples == 0},
      {"time_to_formation", optional_number(metrics.time_to_formation)},
      {"formation_lower_bound", optional_number(metrics.formation_lower_bound)},
      {"efficiency", optional_number(metrics.efficiency())},
      {"deadlock_events", metrics.deadlock_events},
      {"deadlocks", deadlocks},
      {"unresolved_deadlock_followers", metrics.unresolved_deadlock_followers},
      {"deadlocks_resolved", metrics.unresolved_deadlock_followers == 0},
      {"safety_active_fraction", per_follower_sample(metrics.safety_active_samples)},
      {"safety_infeasible_samples", metrics.safety_infeasible_samples},
      {"max_safety_violation", metrics.max_safety_violation},
      {"saturated_fraction", per_follower_sample(metrics.saturated_samples)},
      {"min_distance", metrics.min_distance},
      {"min_clearance", metrics.min_clearance},
      {"formation_error_at_prescribed_time",
       optional_number(metrics.formation_error_at_prescribed_time)},
      {"max_formation_error_after_prescribed_time",
       metrics.formation_error_at_prescribed_time
           ? json(metrics.max_formation_error_after_prescribed_time)
           : json(nullptr)},
      {"observer_error_at_prescribed_time", optional_number(metrics.observer_error_at_T)},
      {"max_observer_error_after_prescribed_time",
       metrics.observer_error_at_T ? json(metrics.max_observer_error_after_T) : json(nullptr)},
      // Robots that turn (docs/robots.md): the errors above are of the controlled point q_i, these
      // of the body's axle point p_i (the same for point robots).
      {"body_formation_error_at_prescribed_time",
       optional_number(metrics.body_formation_error_at_prescribed_time)},
      {"max_body_formation_error_after_prescribed_time",
       metrics.body_formation_error_at_prescribed_time
           ? json(metrics.max_body_formation_error_after_prescribed_time)
           : json(nullptr)},
      {"max_wheel_speed_used", metrics.max_wheel_speed_used},
      {"wheel_limit_exceeded_samples", metrics.wheel_limit_exceeded_samples},
      {"max_angular_speed", metrics.max_angular_speed},
      {"formation_error_final", metrics.max_formation_error_final},
      {"followers_away_final", metrics.followers_away_final},
      {"max_input_norm", metrics.max_input_norm},
      {"nonfinite_values", metrics.nonfinite_values},
      {"conflict_followers", metrics.conflict_followers},
      {"converged_fraction_at_prescribed_time",
       optional_number(metrics.converged_fraction_at_prescribed_time)},
      {"peak_rss_bytes", peak_rss_bytes()},
      {"threads", end.threads},
      {"controller_contact_samples", metrics.controller_contact_samples},
      {"controller_obstacle_contact_samples", metrics.controller_obstacle_contact_samples},
      {"obstacle_count", model.obstacles.size()},
      // Infinite until a follower comes within R of an obstacle: null then, in memory as in the
      // file.
      {"min_obstacle_clearance", std::isfinite(metrics.min_obstacle_clearance)
                                     ? json(metrics.min_obstacle_clearance)
                                     : json(nullptr)},
      {"clipped_steps", end.clipped_steps},
      {"clipped_turn_steps", end.clipped_turn_steps},
      {"max_step_turn", end.max_step_turn},
      {"max_step_displacement", end.max_step_displacement},
      {"steps", end.steps},
      {"final_time", metrics.final_time},
      {"dt", model.dt},
      {"duration", model.duration},
      {"prescribed_times",
       {{"observer", p.prescribed_time(1)},
        {"avoidance", p.prescribed_time(2)},
        {"formation", p.prescribed_time(3)}}},
      {"parameters", parameters_json(p)},
      {"wall_seconds", end.wall_seconds},
      {"assumption_violations", violations},
      {"findings", findings_json(findings)},
  };
  if (model.network.present) add_network_summary(model, end, summary);
  if (model.sensing.given) summary["sensing"] = sensing_json(model);
  if (model.actuation.given) summary["actuation"] = actuation_json(model);
  // Obstacles of scenes with few, for Fig. 2 drawn later from the run directory alone.
  if (!model.obstacles.empty() && model.obstacles.size() <= kMaxObstaclesListed) {
    json list = json::array();
    for (const Obstacle& o : model.obstacles) {
      list.push_back(obstacle_json(o));
    }
    summary["obstacle_geometry"] = list;
  }
  // Radii of small scenes, for figures drawn later from the run directory alone.
  if (model.follower_count() <= kMaxFollowersWithRadii) {
    json radii = json::array();
    for (const Follower& f : model.followers) radii.push_back(f.radius);
    summary["radii"] = radii;
    // Beside the radii, in the same order; followers.csv has them for every scene.
    json times = json::array();
    for (const RunMetrics::FollowerOutcome& o : metrics.follower_outcomes) {
      times.push_back(optional_number(o.time_to_target));
    }
    summary["time_to_target"] = times;
  }
  return summary;
}

nlohmann::json obstacle_json(const Obstacle& o) {
  nlohmann::json entry = {{"type", std::string(to_string(o.shape))}};
  if (o.shape == ObstacleShape::circle) {
    entry["center"] = {o.center.x(), o.center.y()};
    entry["radius"] = o.radius;
  } else {
    nlohmann::json points = nlohmann::json::array();
    for (const Vec2& q : o.points) points.push_back({q.x(), q.y()});
    entry["points"] = points;
  }
  return entry;
}

namespace {

// A JSON value in an error message: short, whatever the file holds.
std::string shown(const nlohmann::json& value) {
  std::string text = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  constexpr std::size_t kShown = 80;
  if (text.size() > kShown) {
    text = text.substr(0, kShown) + "... (" + std::to_string(text.size()) + " characters)";
  }
  return text;
}

double finite_number(const nlohmann::json& value, const std::string& path) {
  if (!value.is_number() || !std::isfinite(value.get<double>())) {
    throw std::invalid_argument(path + ": expected a finite number, got " + shown(value));
  }
  return value.get<double>();
}

Vec2 point_of(const nlohmann::json& value, const std::string& path) {
  if (!value.is_array() || value.size() != 2) {
    throw std::invalid_argument(path + ": expected a point [x, y], got " + shown(value));
  }
  return Vec2(finite_number(value[0], path + "[0]"), finite_number(value[1], path + "[1]"));
}

const nlohmann::json& member(const nlohmann::json& object, const char* key,
                             const std::string& path) {
  const auto found = object.find(key);
  if (found == object.end()) throw std::invalid_argument(path + ": has no '" + key + "'");
  return *found;
}

// summary[key], refused unless it is an array of at most `most` entries (counted before anything
// is made for them).
const nlohmann::json& bounded_array(const nlohmann::json& summary, const char* key,
                                    std::size_t most, const char* entries) {
  const nlohmann::json& list = summary.at(key);
  if (!list.is_array() || list.size() > most) {
    throw std::invalid_argument(
        std::string(key) + ": expected an array of at most " + std::to_string(most) + " " +
        entries + ", got " +
        (list.is_array() ? std::to_string(list.size()) + " of them" : shown(list)));
  }
  return list;
}

}  // namespace

std::vector<Obstacle> read_summary_obstacles(const nlohmann::json& summary) {
  std::vector<Obstacle> obstacles;
  if (!summary.is_object() || !summary.contains("obstacle_geometry")) return obstacles;
  const nlohmann::json& list =
      bounded_array(summary, "obstacle_geometry", kMaxObstaclesListed, "obstacles");
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string path = "obstacle_geometry[" + std::to_string(k) + "]";
    const nlohmann::json& o = list[k];
    if (!o.is_object()) throw std::invalid_argument(path + ": expected an object, got " + shown(o));
    const nlohmann::json& type = member(o, "type", path);
    Obstacle obstacle;
    if (type == "circle") {
      obstacle = Obstacle::circle(point_of(member(o, "center", path), path + ".center"),
                                  finite_number(member(o, "radius", path), path + ".radius"));
    } else if (type == "segment" || type == "polygon") {
      const nlohmann::json& points = member(o, "points", path);
      if (!points.is_array()) {
        throw std::invalid_argument(path + ".points: expected an array of points, got " +
                                    shown(points));
      }
      std::vector<Vec2> vertices;
      vertices.reserve(points.size());
      for (std::size_t j = 0; j < points.size(); ++j) {
        vertices.push_back(point_of(points[j], path + ".points[" + std::to_string(j) + "]"));
      }
      if (type == "segment") {
        if (vertices.size() != 2) {
          throw std::invalid_argument(path + ".points: expected a segment of 2 points, got " +
                                      std::to_string(vertices.size()));
        }
        obstacle = Obstacle::segment(vertices[0], vertices[1]);
      } else {
        obstacle = Obstacle::polygon(std::move(vertices));
      }
    } else {
      throw std::invalid_argument(path + ".type: expected \"circle\", \"segment\" or " +
                                  "\"polygon\", got " + shown(type));
    }
    check_obstacle(obstacle, path);  // the scene's own checks (model/compile.hpp)
    obstacles.push_back(std::move(obstacle));
  }
  return obstacles;
}

std::vector<double> read_summary_radii(const nlohmann::json& summary) {
  std::vector<double> radii;
  if (!summary.is_object() || !summary.contains("radii")) return radii;
  const nlohmann::json& list =
      bounded_array(summary, "radii", static_cast<std::size_t>(kMaxFollowersWithRadii), "radii");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "radii[" + std::to_string(i) + "]";
    const double r = finite_number(list[i], path);
    if (!(r > 0)) {
      throw std::invalid_argument(path + ": expected a finite number > 0, got " + shown(list[i]));
    }
    radii.push_back(r);
  }
  return radii;
}

nlohmann::json summary_check_json(const Model& model, const CheckReport& report) {
  nlohmann::json check = check_report_json(model, report);
  for (const char* key : {"scene", "source", "findings", "parameters"}) check.erase(key);
  return check;
}

void write_summary(const std::filesystem::path& path, const nlohmann::json& summary) {
  write_file_atomically(path, summary.dump(2) + "\n");
}

}  // namespace ptnsb
