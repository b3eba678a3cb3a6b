#include "ptnsb/io/check_report.hpp"

#include <cmath>
#include <sstream>

#include "ptnsb/model/parameter_table.hpp"

namespace ptnsb {
namespace {

// JSON has no infinity or NaN: those become null.
nlohmann::json number(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

nlohmann::json numbers(const Eigen::VectorXd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index k = 0; k < v.size(); ++k) out.push_back(number(v[k]));
  return out;
}

nlohmann::json names(const Model& m, const std::vector<int>& indices) {
  nlohmann::json out = nlohmann::json::array();
  for (int i : indices) out.push_back(m.followers[i].name);
  return out;
}

std::string fmt(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

const char* mark(bool ok) {
  return ok ? "ok" : "VIOLATED";
}

}  // namespace

std::string_view verdict(const std::vector<Finding>& findings) {
  bool warning = false, note = false;
  for (const Finding& f : findings) {
    if (f.severity == Severity::error) return "errors";
    warning = warning || f.severity == Severity::warning;
    note = note || f.severity == Severity::note;
  }
  return warning ? "warnings" : note ? "notes" : "ok";
}

nlohmann::json parameters_json(const Parameters& params) {
  nlohmann::json out = {{"t0", params.t0}};
  for (const ParameterSpec& spec : parameter_table()) {
    const std::string name(spec.name);
    if (const auto* number = std::get_if<double Parameters::*>(&spec.member)) {
      out[name] = std::isfinite(params.**number) ? nlohmann::json(params.**number) : nullptr;
    } else if (const auto* flag = std::get_if<bool Parameters::*>(&spec.member)) {
      out[name] = params.**flag;
    } else {
      out[name] = parameter_text(spec, params);
    }
  }
  return out;
}

nlohmann::json findings_json(const std::vector<Finding>& findings) {
  nlohmann::json out = nlohmann::json::array();
  for (const Finding& f : findings) {
    out.push_back({{"severity", to_string(f.severity)}, {"code", f.code}, {"message", f.message}});
  }
  return out;
}

namespace {

nlohmann::json lemma1_json(const Parameters& p, const Lemma1& l) {
  nlohmann::json lemma1 = {{"computed", l.computed}, {"why_not", l.why_not}, {"alpha", p.alpha}};
  if (l.computed) {
    lemma1["p_diagonal"] = numbers(l.p);
    lemma1["lambda_max_p"] = number(l.lambda_max_P);
    lemma1["q_eigenvalues"] = numbers(l.q_eigenvalues);
    lemma1["lambda_min_q"] = number(l.lambda_min_Q);
    lemma1["lambda_max_q"] = number(l.lambda_max_Q);
    lemma1["q_positive_definite"] = l.Q_positive_definite;
    lemma1["alpha_bound_paper"] = number(l.alpha_bound_paper);
    lemma1["alpha_bound_usual"] = number(l.alpha_bound_usual);
  }
  return lemma1;
}

nlohmann::json sampling_json(const SampledBounds& b) {
  using nlohmann::json;
  json first_nonfinite = nullptr;
  if (b.first_nonfinite) {
    const NonFiniteSample& s = *b.first_nonfinite;
    first_nonfinite = {{"key", s.key},
                       {"formula", s.formula},
                       {"follower", s.follower},
                       {"step", s.step},
                       {"t", s.time}};
  }
  return {{"samples", b.samples},
          {"stride", b.stride},
          {"finite", b.finite},
          {"first_nonfinite", first_nonfinite}};
}

nlohmann::json gaps_json(const Model& m, const std::vector<ObstacleGap>& gaps) {
  using nlohmann::json;
  json list = json::array();
  for (const ObstacleGap& g : gaps) {
    list.push_back(
        {{"obstacles", json::array({g.a, g.b})},
         {"gap", g.gap},
         {"body_width", g.body_width},
         {"where", json::array({g.where.x(), g.where.y()})},
         {"first_follower",
          g.first_follower >= 0 ? json(m.followers[g.first_follower].name) : json(nullptr)},
         {"followers_passing", g.followers_passing},
         {"on_leader_path", g.on_leader_path}});
  }
  return list;
}

nlohmann::json obstacles_json(const Model& m, const CheckReport& r) {
  using nlohmann::json;
  json blocked = json::array();
  for (const BlockedTarget& t : r.blocked_targets) {
    blocked.push_back({{"follower", m.followers[t.follower].name},
                       {"obstacle", t.obstacle},
                       {"first_time", t.first_time},
                       {"duration", t.duration}});
  }
  json doorways = json::array();
  for (const NarrowDoorway& d : r.narrow_doorways) {
    doorways.push_back({{"obstacles", json::array({d.a, d.b})},
                        {"gap", d.gap},
                        {"formation_width", d.width},
                        {"time", d.time},
                        {"leader", json::array({d.where.x(), d.where.y()})}});
  }
  json unreachable = json::array();
  for (const UnreachableTarget& u : r.unreachable_targets) {
    unreachable.push_back({{"follower", m.followers[u.follower].name},
                           {"time", u.time},
                           {"target", json::array({u.target.x(), u.target.y()})}});
  }
  return {{"count", m.obstacles.size()},
          {"blocked_targets", blocked},
          {"unreachable_targets", unreachable},
          {"narrow_doorways", doorways},
          {"closed_gaps", gaps_json(m, r.gaps_closed_by_zone)},
          {"impassable_gaps", gaps_json(m, r.impassable_gaps)}};
}

nlohmann::json avoidance_zone_json(const Model& m, const CheckReport& r) {
  using nlohmann::json;
  return {
      {"radius", m.params.R},
      {"max_rij", number(r.max_rij)},
      {"min_offset_distance", number(r.min_offset_distance)},
      {"min_offset_pair", r.offset_pair[0] >= 0 ? json::array({m.followers[r.offset_pair[0]].name,
                                                               m.followers[r.offset_pair[1]].name})
                                                : json(nullptr)},
      {"offset_pairs_within_radius", r.offset_pairs_within_zone},
      {"start_in_zone", names(m, r.start_in_zone)}};
}

// The network's lag and reachability at t0 (docs/imperfect-information.md); null without one.
nlohmann::json network_check_json(const Model& m, const CheckReport& r) {
  if (!m.network.present) return nullptr;
  return {{"max_lag", number(r.network_max_lag)},
          {"max_lag_follower", r.network_lag_follower >= 0
                                   ? nlohmann::json(m.followers[r.network_lag_follower].name)
                                   : nlohmann::json(nullptr)},
          {"lag_formation_error", number(r.network_lag_error)},
          {"worst_lag", number(r.network_worst_lag)},
          {"worst_lag_formation_error", number(r.network_worst_lag_error)},
          {"unreachable_at_start", names(m, r.network_unreachable_at_start)}};
}

// `sensing.position_noise` as the run uses it.
nlohmann::json position_noise_json(const PositionNoise& noise) {
  using nlohmann::json;
  const char* kind = !noise.active()                                 ? "none"
                     : noise.kind == PositionNoise::Kind::uniform    ? "uniform"
                     : noise.kind == PositionNoise::Kind::worst_case ? "worst_case"
                                                                     : "gaussian";
  return {
      {"kind", kind},
      {"bound", noise.active() ? number(noise.bound) : json(nullptr)},
      {"sigma", noise.active() && noise.kind == PositionNoise::Kind::gaussian ? json(noise.sigma)
                                                                              : json(nullptr)}};
}

// `sensing:` as the run uses it and the windows before the prescribed times where a late own
// position makes (7)'s loop unstable (docs/imperfect-information.md).
nlohmann::json sensing_json(const Model& m, const SensingReport& r) {
  using nlohmann::json;
  const Sensing& s = m.sensing;
  const LocalisationNoise& noise = s.localisation_noise;
  const char* kind = !noise.active()                                  ? "none"
                     : noise.kind == LocalisationNoise::Kind::uniform ? "uniform"
                                                                      : "gaussian";
  json windows = json::array();
  for (const LatencyWindow& w : r.windows) {
    windows.push_back({{"l", w.l},
                       {"prescribed_time", w.tau},
                       {"start", w.start},
                       {"steps", w.steps},
                       {"growth", number(w.growth)},
                       {"removed_by_cap", w.removed_by_cap},
                       {"growth_with_cap", number(w.growth_with_cap)}});
  }
  const char* cap = s.gain_cap.kind == GainCap::Kind::none        ? "none"
                    : s.gain_cap.kind == GainCap::Kind::automatic ? "auto"
                                                                  : "value";
  return {{"localisation_delay", s.localisation_delay},
          {"delay_steps", r.delay_steps},
          {"levin_may_bound", r.bound},
          {"gain_cap", cap},
          {"kappa_cap", number(r.kappa_cap)},
          {"cap_l1_gain", number(r.cap_l1_gain)},
          {"localisation_noise",
           {{"kind", kind},
            {"bound", noise.active() ? number(noise.bound) : json(nullptr)},
            {"sigma", noise.active() && noise.kind == LocalisationNoise::Kind::gaussian
                          ? json(noise.sigma)
                          : json(nullptr)}}},
          {"seed", s.seed},
          {"windows", windows},
          {"neighbour_delay", s.delay},
          {"neighbour_delay_steps", r.neighbour_delay_steps},
          {"position_noise", position_noise_json(s.position_noise)},
          {"inflate", s.inflate},
          {"inflation", r.inflation},
          {"pair_separation", r.pair_separation},
          {"gaps_closed_by_inflation", r.gaps_closed_by_inflation}};
}

}  // namespace

nlohmann::json check_report_json(const Model& m, const CheckReport& r) {
  const Parameters& p = m.params;
  const SampledBounds& b = r.bounds;
  nlohmann::json out = {
      {"scene", m.name},
      {"obstacles", obstacles_json(m, r)},
      {"source", m.source},
      {"verdict", verdict(r.findings)},
      {"findings", findings_json(r.findings)},
      {"assumption1", {{"holds", r.unreachable.empty()}, {"unreachable", names(m, r.unreachable)}}},
      {"lemma1", lemma1_json(p, r.lemma1)},
      {"sampling", sampling_json(b)},
      {"leader_input",
       {{"gamma", p.gamma},
        {"sup_abs_x", number(b.leader_input_x)},
        {"sup_abs_y", number(b.leader_input_y)},
        {"sup_norm", number(b.leader_speed)}}},
      {"disturbance", {{"k_w", p.k_w}, {"sup_norm", number(b.disturbance)}}},
      {"parameters", parameters_json(p)},
      {"avoidance_zone", avoidance_zone_json(m, r)},
      {"box2d",
       {{"dt", m.dt},
        {"first_step_speed", number(r.first_step_speed)},
        {"first_step_move", number(r.first_step_move)},
        {"max_translation", r.max_translation}}},
      {"network", network_check_json(m, r)},
  };
  out["sensing"] = r.sensing.given ? sensing_json(m, r.sensing) : nlohmann::json(nullptr);
  // Only for a scene with the section: the reports of every other scene are unchanged.
  if (m.actuation.given) {
    out["actuation"] = {{"noise", m.actuation.noise},
                        {"lag", m.actuation.lag},
                        {"lag_factor", lag_factor(m.actuation, m.dt)},
                        {"seed", m.actuation.seed}};
  }
  return out;
}

std::string check_report_text(const Model& m, const CheckReport& r) {
  const Parameters& p = m.params;
  const Lemma1& l = r.lemma1;
  const SampledBounds& b = r.bounds;
  std::ostringstream o;
  o << "scene '" << m.name << "' (" << m.source << "): " << m.follower_count() << " followers, dt "
    << fmt(m.dt) << ", " << m.step_count() << " steps\n";
  o << "  Assumption 1 (leader reaches every follower): "
    << (r.unreachable.empty() ? "ok" : "VIOLATED") << "\n";
  if (l.computed) {
    o << "  Lemma 1: lambda_max(P) = " << fmt(l.lambda_max_P) << ", lambda(Q) in ["
      << fmt(l.lambda_min_Q) << ", " << fmt(l.lambda_max_Q)
      << "], Q > 0: " << (l.Q_positive_definite ? "yes" : "NO") << "\n";
    o << "    alpha = " << fmt(p.alpha)
      << " vs lambda_max(P)/lambda_max(Q) = " << fmt(l.alpha_bound_paper)
      << " (paper): " << mark(p.alpha >= l.alpha_bound_paper)
      << "; vs lambda_max(P)/lambda_min(Q) = " << fmt(l.alpha_bound_usual)
      << " (usual): " << mark(p.alpha >= l.alpha_bound_usual) << "\n";
  } else {
    o << "  Lemma 1: not computed: " << l.why_not << "\n";
  }
  // A recorded path's suprema are its own, not sampled (docs/checks.md).
  o << "  gamma = " << fmt(p.gamma)
    << (m.leader_path ? " vs the recorded path's sup |u_L,x| = " : " vs sampled sup |u_L,x| = ")
    << fmt(b.leader_input_x) << ", sup |u_L,y| = " << fmt(b.leader_input_y) << ": "
    << mark(p.gamma >= std::max(b.leader_input_x, b.leader_input_y)) << "\n";
  o << "  k_w = " << fmt(p.k_w) << " vs sampled sup |w_i| = " << fmt(b.disturbance) << ": "
    << mark(p.k_w >= b.disturbance) << "\n";
  o << "  h = " << fmt(p.h) << ", k_io = " << fmt(p.k_io) << ", k_if = " << fmt(p.k_if)
    << " (each > 1): " << mark(p.h > 1 && p.k_io > 1 && p.k_if > 1) << "; c = " << fmt(p.c)
    << ", c_io = " << fmt(p.c_io) << ", c_if = " << fmt(p.c_if)
    << " (each > 0): " << mark(p.c > 0 && p.c_io > 0 && p.c_if > 0) << "\n";
  o << "  R = " << fmt(p.R) << " vs max r_ij = " << fmt(r.max_rij) << ": "
    << mark(m.follower_count() < 2 || p.R > r.max_rij)
    << "; vs min |delta_i - delta_j| = " << fmt(r.min_offset_distance) << ": "
    << mark(p.R < r.min_offset_distance);
  if (r.offset_pairs_within_zone > 0)
    o << " (" << r.offset_pairs_within_zone << " pair(s) within R)";
  o << "\n";
  o << "  first step: ~" << fmt(r.first_step_speed) << " m/s * dt = " << fmt(r.first_step_move)
    << " m vs Box2D's " << fmt(r.max_translation)
    << " m per step: " << mark(r.first_step_move <= r.max_translation) << "\n";
  if (m.network.present) {
    o << "  network: " << m.network.links.size() << " links; estimates trail the leader by ~"
      << fmt(r.network_max_lag) << " s on average (~" << fmt(r.network_lag_error)
      << " m of formation error), "
      << (std::isinf(r.network_worst_lag)
              ? std::string("with no bound (losses, a trigger or a range)")
              : "at most " + fmt(r.network_worst_lag) + " s (" + fmt(r.network_worst_lag_error) +
                    " m)")
      << "; followers out of the leader's reach at t0: " << r.network_unreachable_at_start.size()
      << "\n";
  }
  if (m.has_obstacles()) {
    o << "  obstacles: " << m.obstacles.size()
      << "; targets inside one: " << r.blocked_targets.size()
      << " follower(s); doorways narrower than the formation: " << r.narrow_doorways.size()
      << "; gaps on the way that R closes: " << r.gaps_closed_by_zone.size()
      << ", impassable: " << r.impassable_gaps.size() << "\n";
  }
  if (r.sensing.given) {
    o << "  sensing: " << sensing_text(m.sensing, m.dt) << "; Levin-May bound on kappa "
      << fmt(r.sensing.bound);
    if (std::isfinite(r.sensing.cap_l1_gain)) {
      o << "; capped at " << fmt(r.sensing.kappa_cap) << ", l1 gain of the loop "
        << fmt(r.sensing.cap_l1_gain);
    }
    o << "\n";
    for (const LatencyWindow& w : r.sensing.windows) {
      o << "    kappa of mu_" << w.l << " above it on [" << fmt(w.start) << ", " << fmt(w.tau)
        << ") s (" << w.steps << " steps): growth " << fmt(w.growth);
      if (std::isfinite(r.sensing.kappa_cap)) {
        o << ", " << fmt(w.growth_with_cap) << " with gain_cap "
          << (w.removed_by_cap ? "(removed)" : "(VIOLATED)") << "\n";
      } else {
        o << " (VIOLATED; no gain_cap)\n";
      }
    }
  }
  if (r.sensing.given && senses_neighbours(m.sensing, m.dt)) {
    o << "  sensing of the neighbours: " << neighbour_sensing_text(m.sensing, m.dt)
      << "; safety layer inflation E = " << fmt(r.sensing.inflation)
      << " m per end, pair separation " << fmt(r.sensing.pair_separation) << " m (R "
      << fmt(m.params.R) << "), gaps closed by it " << r.sensing.gaps_closed_by_inflation << "\n";
  }
  if (m.actuation.given) o << "  actuation: " << actuation_text(m.actuation, m.dt) << "\n";
  o << "  sampled " << b.samples << " times (every " << b.stride << " step"
    << (b.stride > 1 ? "s" : "") << ")\n";
  for (const Finding& f : r.findings) {
    o << to_string(f.severity) << ": " << f.message << " [" << f.code << "]\n";
  }
  o << "verdict: " << verdict(r.findings) << "\n";
  return o.str();
}

}  // namespace ptnsb
