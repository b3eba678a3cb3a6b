#include "ptnsb/checks/assumptions.hpp"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "checks/check_support.hpp"
#include "checks/leader_path.hpp"
#include "checks/obstacle_checks.hpp"
#include "checks/sensing_checks.hpp"
#include "ptnsb/controller/scale.hpp"
#include "ptnsb/geometry/disc_overlap.hpp"
#include "ptnsb/geometry/neighbour_grid.hpp"
#include "ptnsb/model/compile.hpp"
#include "ptnsb/safety/safety_stage.hpp"
#include "ptnsb/safety/wheel_limit.hpp"

namespace ptnsb {

namespace {

using detail::finding_adder;
using detail::fmt;
using detail::what_the_run_does;

std::string names(const Model& m, const std::vector<int>& indices, std::size_t limit = 10) {
  std::string out;
  for (std::size_t k = 0; k < indices.size() && k < limit; ++k) {
    out += (k ? ", '" : "'") + m.followers[indices[k]].name + "'";
  }
  if (indices.size() > limit) out += " and " + std::to_string(indices.size() - limit) + " more";
  return out;
}

}  // namespace

Lemma1 compute_lemma1(const Model& model, int max_followers) {
  Lemma1 out;
  const int n = model.follower_count();
  if (n > max_followers) {
    out.why_not = "N = " + std::to_string(n) + " > " + std::to_string(max_followers) +
                  ": the dense eigenvalue computation is skipped";
    return out;
  }
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (const Edge& e : model.graph.edges()) {
    H(e.receiver, e.receiver) += e.weight;
    if (e.sender != kLeader) H(e.receiver, e.sender) -= e.weight;
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(H.transpose());
  if (!lu.isInvertible()) {
    out.why_not = "H = L + B is singular (some follower is not reachable from the leader)";
    return out;
  }
  out.p = lu.solve(Eigen::VectorXd::Ones(n));
  // P is diagonal: P H scales H's rows and H^T P its columns, each entry p_i H_ij as the dense
  // product gives it (the other terms are zeros), without the dense product's n^3.
  const Eigen::MatrixXd Q = out.p.asDiagonal() * H + H.transpose() * out.p.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> q_eigen(Q, Eigen::EigenvaluesOnly);
  out.q_eigenvalues = q_eigen.eigenvalues();
  out.lambda_max_P = out.p.maxCoeff();
  out.lambda_min_Q = q_eigen.eigenvalues().minCoeff();
  out.lambda_max_Q = q_eigen.eigenvalues().maxCoeff();
  out.Q_positive_definite = out.lambda_min_Q > 0 && out.p.minCoeff() > 0;
  out.alpha_bound_paper = out.lambda_max_P / out.lambda_max_Q;
  out.alpha_bound_usual = out.Q_positive_definite ? out.lambda_max_P / out.lambda_min_Q : kInfinity;
  out.computed = true;
  return out;
}

SampledBounds sample_bounds(const Model& model, long max_samples) {
  SampledBounds b;
  const long steps = model.step_count();
  const int n = model.follower_count();
  // Rounded up: steps + 1 sample times in strides of `stride` give at most max_samples samples.
  const long budget = std::max(1L, max_samples);
  const long stride = std::max(1L, (steps + budget) / budget);
  b.stride = stride;
  long k = 0;
  double t = 0;
  // Records the first non-finite value with the formula that gave it.
  auto track = [&](double value, double& sup, const char* key, const Expression& formula,
                   int follower) {
    if (!std::isfinite(value) && b.finite) {
      b.finite = false;
      b.first_nonfinite = NonFiniteSample{
          key, formula.text(), follower >= 0 ? model.followers[follower].name : "", k, t, value};
    }
    if (std::isfinite(value)) sup = std::max(sup, std::abs(value));
  };
  // Followers with their own disturbance, or a scene-wide one that depends on i, are sampled per
  // follower; the budget is shared so a swarm does not take minutes.
  const bool per_follower = model.disturbance_per_follower();
  const long follower_stride =
      per_follower ? std::max(1L, static_cast<long>(n) * ((steps + 1) / stride) / max_samples) : 1;
  std::string key;
  for (k = 0; k <= steps; k += stride) {
    t = model.time_at(k);
    ++b.samples;
    const double ux = (*model.leader_input.x)(t), uy = (*model.leader_input.y)(t);
    track(ux, b.leader_input_x, "leader.input[0]", *model.leader_input.x, -1);
    track(uy, b.leader_input_y, "leader.input[1]", *model.leader_input.y, -1);
    if (std::isfinite(ux) && std::isfinite(uy))
      b.leader_speed = std::max(b.leader_speed, std::hypot(ux, uy));
    const int count = per_follower ? n : 1;
    for (long i = (k / stride) % follower_stride; i < count; i += follower_stride) {
      const Follower& f = model.followers[i];
      const bool own = static_cast<bool>(f.disturbance.x);
      const VectorExpression& w = model.disturbance_of(static_cast<int>(i));
      const double number = static_cast<double>(i + 1);
      const double wx = (*w.x)(t, number), wy = (*w.y)(t, number);
      double unused = 0;
      for (int c = 0; c < 2 && b.finite; ++c) {
        key = (own ? "followers[" + std::to_string(i) + "].disturbance"
                   : std::string("disturbance")) +
              "[" + std::to_string(c) + "]";
        track(c == 0 ? wx : wy, unused, key.c_str(), c == 0 ? *w.x : *w.y,
              per_follower ? static_cast<int>(i) : -1);
      }
      if (std::isfinite(wx) && std::isfinite(wy))
        b.disturbance = std::max(b.disturbance, std::hypot(wx, wy));
    }
  }
  if (model.leader_path) {
    // A recorded path: its suprema exactly (the formulas of leader.input are not used).
    const Vec2 largest = model.leader_path->max_abs_velocity();
    b.leader_input_x = largest.x();
    b.leader_input_y = largest.y();
    b.leader_speed = model.leader_path->max_speed();
  }
  return b;
}

std::vector<Finding> check_model(const Model& m, long max_samples) {
  return check_scene(m, max_samples).findings;
}

namespace {

// Assumption 1: a directed spanning tree rooted at the leader.
void check_assumption1(const Model& m, CheckReport& report) {
  const auto add = finding_adder(report);
  report.unreachable = m.graph.unreachable_from_leader();
  const std::vector<int>& unreachable = report.unreachable;
  if (!unreachable.empty()) {
    add(Severity::warning, "assumption1_unreachable",
        "Assumption 1 fails: the leader cannot reach follower" +
            std::string(unreachable.size() > 1 ? "s " : " ") + names(m, unreachable) +
            " by a directed path; their estimates never converge");
  }
}

// The network (docs/imperfect-information.md). A delay on what a follower hears is a lag, never
// instability: with the leader moving at a steady velocity, follower i's estimate settles at the
// leader's position lag_i ago, w_i lag_i - sum_j a_ij lag_j = sum_j a_ij age_ij + b_i age_iL, age
// the age of what a link holds, one step more from a follower (its estimate is the output of the
// step before): H lag = the ages' weighted sum, H = L + B invertible under Assumption 1 and solved
// by sparse LU. With mean ages (the mean delay, half a broadcast period's hold, and the mean run
// of lost messages before now) it is the mean lag; with the largest (the largest delay and a whole
// period less a step), the lag when every link holds its oldest value at once: the formation
// error's bound, which losses, a trigger or links cut by range or sight leave without (a link may
// hold its value for as long as they last).

// The mean number of messages lost in a row before now on a link: sum over a >= 1 of P(the last a
// were lost) = pi D (P D)^(a-1) 1 for the loss chain (P its transitions, D the loss in each
// state, pi stationary; a two-state chain is reversible, so backwards is as forwards). p / (1 - p)
// for Bernoulli; infinite when a link can lose for ever (a run that does not end).
double mean_lost_run(const MessageLoss& loss) {
  switch (loss.kind) {
    case MessageLoss::Kind::none:
      return 0;
    case MessageLoss::Kind::bernoulli:
      return loss.probability >= 1 ? kInfinity : loss.probability / (1 - loss.probability);
    case MessageLoss::Kind::gilbert_elliott:
      break;
  }
  const double gb = loss.p_good_to_bad, bg = loss.p_bad_to_good;
  const double bad = gb + bg > 0 ? gb / (gb + bg) : 0;
  // v = pi D, then v <- v P D: row vectors over (good, bad).
  double v_good = (1 - bad) * loss.loss_good, v_bad = bad * loss.loss_bad;
  double sum = 0;
  for (long a = 1; a <= 10000000; ++a) {
    const double term = v_good + v_bad;
    sum += term;
    if (term <= 1e-15 * sum || term == 0) return sum;
    const double g = (v_good * (1 - gb) + v_bad * bg) * loss.loss_good;
    const double b = (v_good * gb + v_bad * (1 - bg)) * loss.loss_bad;
    v_good = g;
    v_bad = b;
  }
  return kInfinity;  // a run of losses that (nearly) never ends
}

// lag per follower for link ages `age` (s): infinite for a follower that hears, directly or
// through others, a link that never delivers; NaN for all when the leader does not reach every
// follower (Assumption 1 fails: no steady lag).
std::vector<double> network_lags(const Model& m, const std::vector<double>& age) {
  const Graph& g = m.graph;
  const NetworkModel& net = m.network;
  const int n = m.follower_count();
  std::vector<double> lag(static_cast<std::size_t>(n), 0.0);
  if (!g.unreachable_from_leader().empty()) {
    std::fill(lag.begin(), lag.end(), std::numeric_limits<double>::quiet_NaN());
    return lag;
  }
  // Followers a never-delivering link reaches hold a stale value for ever: infinite lag, and so
  // every follower that hears them.
  std::vector<std::uint8_t> live(net.links.size(), 1);
  for (std::size_t l = 0; l < net.links.size(); ++l) live[l] = std::isfinite(age[l]) ? 1 : 0;
  std::vector<std::uint8_t> stale(static_cast<std::size_t>(n), 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t l = 0; l < net.links.size(); ++l) {
      const NetworkLink& link = net.links[l];
      const bool bad = live[l] == 0 || (link.sender != kLeader && stale[link.sender] != 0);
      if (bad && stale[link.receiver] == 0) {
        stale[link.receiver] = 1;
        changed = true;
      }
    }
  }
  // The others: H lag = b over them alone (none of them hears a stale one).
  std::vector<int> index(static_cast<std::size_t>(n), -1);
  int count = 0;
  for (int i = 0; i < n; ++i) {
    if (stale[i] == 0) index[i] = count++;
  }
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(count);
  std::vector<Eigen::Triplet<double>> entries;
  for (int i = 0; i < n; ++i) {
    if (stale[i] != 0) continue;
    entries.emplace_back(index[i], index[i], g.in_weight(i));
    if (const int l = net.leader_link[i]; l >= 0) rhs[index[i]] += g.leader_weight(i) * age[l];
    const std::int64_t first = g.first_slot(i);
    for (auto* s = g.neighbours_begin(i); s != g.neighbours_end(i); ++s) {
      const auto slot = static_cast<std::size_t>(first + (s - g.neighbours_begin(i)));
      rhs[index[i]] += s->weight * age[slot];
      entries.emplace_back(index[i], index[s->sender], -s->weight);
    }
  }
  if (count == 0) {
    // Every follower is stale (every link loses every message): nothing to solve, and Eigen's
    // SparseLU divides by zero on an empty matrix.
    std::fill(lag.begin(), lag.end(), kInfinity);
    return lag;
  }
  Eigen::SparseMatrix<double> h(count, count);
  h.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> solver;
  solver.compute(h);
  const Eigen::VectorXd solution =
      solver.info() == Eigen::Success ? Eigen::VectorXd(solver.solve(rhs)) : Eigen::VectorXd();
  for (int i = 0; i < n; ++i) {
    if (stale[i] != 0 || solution.size() != count) {
      lag[i] = stale[i] != 0 ? kInfinity : std::numeric_limits<double>::quiet_NaN();
    } else {
      lag[i] = solution[index[i]];
    }
  }
  return lag;
}

void check_network(const Model& m, CheckReport& report) {
  if (!m.network.present) return;
  const auto add = finding_adder(report);
  const NetworkModel& net = m.network;
  const int n = m.follower_count();
  const double period = static_cast<double>(net.broadcast_period_steps);
  const double run_steps = static_cast<double>(m.step_count());
  std::vector<double> mean_age(net.links.size()), worst_age(net.links.size());
  // What leaves the lag without a bound: losses, a trigger's hold, links cut by range or sight.
  bool unbounded = net.def.trigger > 0 || net.switches();
  bool ideal = !unbounded && net.broadcast_period_steps == 1;
  for (std::size_t l = 0; l < net.links.size(); ++l) {
    const NetworkLink& link = net.links[l];
    unbounded = unbounded || link.loss.mean_loss() > 0;
    ideal = ideal && link.max_delay_steps == 0 && link.loss.mean_loss() == 0;
    // The leader sends every step; a follower every `period` steps.
    const double every = link.sender == kLeader ? 1.0 : period;
    // A follower's estimate is its observer's output of the step before: one step per hop, the
    // sampled observer's own lag, with or without a network.
    const double hop = link.sender == kLeader ? 0.0 : 1.0;
    // A link whose messages are all lost, or all due after the run, never delivers.
    const bool never = link.loss.mean_loss() >= 1 ||
                       static_cast<double>(link.min_delay_steps) > run_steps || every > run_steps;
    mean_age[l] =
        never ? kInfinity
              : m.dt * (0.5 * static_cast<double>(link.min_delay_steps + link.max_delay_steps) +
                        0.5 * (every - 1) + every * mean_lost_run(link.loss) + hop);
    worst_age[l] =
        never ? kInfinity : m.dt * (static_cast<double>(link.max_delay_steps) + every - 1 + hop);
  }
  report.network_link_mean_age = mean_age;
  std::vector<double> lag = network_lags(m, mean_age);
  const std::vector<double> worst = network_lags(m, worst_age);
  for (int i = 0; i < n; ++i) {
    if (lag[i] > report.network_max_lag) {
      report.network_max_lag = lag[i];
      report.network_lag_follower = i;
    }
    report.network_worst_lag = std::max(report.network_worst_lag, worst[i]);
  }
  report.network_lag = std::move(lag);
  report.network_lag_error = report.bounds.leader_speed * report.network_max_lag;
  if (unbounded) report.network_worst_lag = kInfinity;
  report.network_worst_lag_error =
      unbounded ? kInfinity : report.bounds.leader_speed * report.network_worst_lag;
  // An ideal network (nothing delayed, lost, held or cut) costs only the observer's own lag.
  if (report.network_lag_follower >= 0 && report.network_max_lag > 0 && !ideal) {
    const std::string& who = m.followers[report.network_lag_follower].name;
    if (std::isinf(report.network_max_lag)) {
      add(Severity::warning, "network_never_delivers",
          "follower " + who +
              " hears, directly or through others, a link that delivers nothing in the run (every "
              "message lost, or due after the end): its estimate keeps a stale value");
    } else {
      const Severity severity = report.network_lag_error > m.params.convergence_tolerance
                                    ? Severity::warning
                                    : Severity::note;
      add(severity, "network_lag",
          "the network's delays make follower " + who + "'s estimate trail the leader by about " +
              fmt(report.network_max_lag) + " s on average" +
              (unbounded ? std::string(" (losses, a trigger or a range give no bound)")
                         : " (at most " + fmt(report.network_worst_lag) + " s)") +
              ": with sup |u_L| = " + fmt(report.bounds.leader_speed) +
              " m/s its formation error stays about " + fmt(report.network_lag_error) + " m" +
              (unbounded ? std::string()
                         : " (up to " + fmt(report.network_worst_lag_error) + " m)") +
              " after t0 + 3T (convergence tolerance " + fmt(m.params.convergence_tolerance) +
              " m); a delay on what followers hear costs a lag, never stability");
    }
  }
  if (m.params.controller != ControllerKind::paper) {
    add(Severity::warning, "network_unused_by_baseline",
        "parameters.controller = " +
            std::string(to_name<ControllerKind>(kControllerKindNames, m.params.controller)) +
            " steers by the leader's true position and velocity, not by what the network "
            "delivers: the network changes nothing it reads");
  }
  if (!net.switches()) return;
  // Links in range (and in sight) at t0, as the run's first step finds them.
  std::vector<std::uint8_t> up(net.links.size(), 0);
  const auto position = [&](int who) {
    return who == kLeader ? m.leader_start : m.followers[who].controlled_start();
  };
  for (std::size_t l = 0; l < net.links.size(); ++l) {
    const Vec2 from = position(net.links[l].sender), to = position(net.links[l].receiver);
    up[l] = link_carries(net, m.obstacles, m.obstacle_index, from, to) ? 1 : 0;
  }
  const std::vector<std::uint8_t> reached = reached_over(net, n, up);
  for (int i = 0; i < n; ++i) {
    if (reached[i] == 0) report.network_unreachable_at_start.push_back(i);
  }
  const std::vector<int>& cut = report.network_unreachable_at_start;
  if (!cut.empty()) {
    add(Severity::warning, "network_unreachable_at_start",
        "at t0 the leader has no path over links within network.range = " + fmt(net.def.range) +
            " m" + (net.def.line_of_sight ? std::string(" and in sight") : std::string()) +
            " to follower" + std::string(cut.size() > 1 ? "s " : " ") + names(m, cut) +
            ": they hold what they last heard until a path forms");
  }
}

// Lemma 1 and the observer gain. Lemma 1 makes Q positive definite whenever H is invertible
// (Assumption 1 holds, which is when it is computed), so no finding guards it: the report still
// carries lambda_min(Q).
void check_lemma1(const Model& m, CheckReport& report) {
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  report.lemma1 = compute_lemma1(m);
  const Lemma1& lemma = report.lemma1;
  if (lemma.computed) {
    if (p.alpha < lemma.alpha_bound_paper) {
      add(Severity::warning, "alpha_below_paper_bound",
          "alpha = " + fmt(p.alpha) + " is below the paper's bound lambda_max(P)/lambda_max(Q) = " +
              fmt(lemma.alpha_bound_paper));
    }
    if (p.alpha < lemma.alpha_bound_usual) {
      add(Severity::warning, "alpha_below_usual_bound",
          "alpha = " + fmt(p.alpha) + " is below lambda_max(P)/lambda_min(Q) = " +
              fmt(lemma.alpha_bound_usual) + " (the usual form of the bound in Lemma 1)");
    }
  }
}

// Assumption 2 and the sign gains, from the formulas sampled at the run's sample times.
void check_sampled_inputs(const Model& m, long max_samples, CheckReport& report) {
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  report.bounds = sample_bounds(m, max_samples);
  const SampledBounds& bounds = report.bounds;
  if (!bounds.finite) {
    const NonFiniteSample& bad = *bounds.first_nonfinite;
    add(Severity::error, "formula_not_finite",
        bad.key + " '" + bad.formula + "' gives " + fmt(bad.value) + " at t = " + fmt(bad.time) +
            " (step " + std::to_string(bad.step) +
            (bad.follower.empty() ? std::string() : ", follower '" + bad.follower + "'") +
            "): expected a finite value at every sample time");
  }
  const double sup_component = std::max(bounds.leader_input_x, bounds.leader_input_y);
  if (p.gamma < sup_component) {
    add(Severity::warning, "gamma_below_leader_input",
        "gamma = " + fmt(p.gamma) + " is below sup_t |u_L,k(t)| = " + fmt(sup_component) +
            " (sampled): the observer (5) needs gamma >= every component of the leader input");
  }
  if (p.k_w < bounds.disturbance) {
    add(Severity::warning, "k_w_below_disturbance",
        "k_w = " + fmt(p.k_w) + " is below sup_t |w_i(t)| = " + fmt(bounds.disturbance) +
            " (sampled): (6) and (7) need k_w >= sigma_1");
  }
}

// Gains of (3)-(8).
void check_gains(const Model& m, CheckReport& report) {
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  if (!(p.h > 1)) add(Severity::warning, "h_not_above_1", "h = " + fmt(p.h) + ": (3) needs h > 1");
  if (!(p.k_io > 1)) {
    add(Severity::warning, "k_io_not_above_1", "k_io = " + fmt(p.k_io) + ": (6) needs k_io > 1");
  }
  if (!(p.k_if > 1)) {
    add(Severity::warning, "k_if_not_above_1", "k_if = " + fmt(p.k_if) + ": (7) needs k_if > 1");
  }
  for (auto [name, value] : {std::pair{"c", p.c}, {"c_io", p.c_io}, {"c_if", p.c_if}}) {
    if (!(value > 0)) {
      add(Severity::warning, std::string(name) + "_not_positive",
          std::string(name) + " = " + fmt(value) + ": the paper needs it > 0");
    }
  }
  if (!(p.alpha > 0)) add(Severity::warning, "alpha_not_positive", "alpha must be > 0");
}

// R against the bodies: every r_i + r_j must be below it (r_i + l_i for robots that turn: the
// disc about q_i the law keeps apart).
void check_radius_against_bodies(const Model& m, CheckReport& report) {
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  double max_rij = 0;
  {
    std::vector<double> radii;
    for (const Follower& f : m.followers) radii.push_back(f.extent());
    std::sort(radii.rbegin(), radii.rend());
    if (radii.size() >= 2) max_rij = radii[0] + radii[1];
  }
  report.max_rij = max_rij;
  if (m.follower_count() >= 2 && !(p.R > max_rij)) {
    add(Severity::error, "R_not_above_rij",
        "R = " + fmt(p.R) + " must exceed every r_i + r_j (largest " + fmt(max_rij) + ")" +
            (m.has_turning_robots() ? "; for a robot that turns r_i is r_i + l_i, the disc about "
                                      "the point it is steered by (docs/robots.md)"
                                    : ""));
  }
}

// R against the formation: the closest two offsets must be farther apart than R.
void check_radius_against_offsets(const Model& m, CheckReport& report) {
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  if (m.follower_count() < 2) return;
  std::vector<Vec2> offsets;
  for (const Follower& f : m.followers) offsets.push_back(f.offset);
  NeighbourGrid grid;
  grid.build(offsets, p.R);
  double min_offset = kInfinity;
  int a = 0, b = 0;
  for (int i = 0; i < m.follower_count(); ++i) {
    const auto nearest = grid.nearest(i);
    if (nearest.distance < min_offset) {
      min_offset = nearest.distance;
      a = i;
      b = nearest.index;
    }
  }
  report.min_offset_distance = min_offset;
  report.offset_pair[0] = a;
  report.offset_pair[1] = b;
  // Every pair within R, each once: O(N x offsets within R of one), with the grid's cells of R.
  long within = 0;
  for (int i = 0; i < m.follower_count(); ++i) {
    grid.for_each_within(i, p.R, [&](int j, double) { within += j > i ? 1 : 0; });
  }
  report.offset_pairs_within_zone = within;
  if (!(p.R < min_offset)) {
    add(Severity::warning, "R_not_below_offsets",
        "R = " + fmt(p.R) + " is not below min |delta_i - delta_j| = " + fmt(min_offset) +
            " (followers '" + m.followers[a].name + "' and '" + m.followers[b].name + "'; " +
            std::to_string(within) + " pair(s) of targets within R in all): the formation itself " +
            "keeps them in each other's avoidance zone, so they can reach their targets only "
            "when " +
            "(6)'s zone yields (docs/liveness.md); " + what_the_run_does(m));
  }
}

// A formation that changes shape (offsets: or offset formulas), sampled at most
// kMaxShapeSamples times over the run (and at every shape's time and the end of its blend): two
// targets closer than their bodies (r_i + r_j) or than R at some t, and a target that moves faster
// than max_speed (|u_L + delta_i'|, the speed the shape asks for once formed).
void check_moving_offsets(const Model& m, CheckReport& report) {
  if (!m.offsets_vary()) return;
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  const int n = m.follower_count();
  const long steps = m.step_count();
  const long stride = std::max(1L, (steps + kMaxShapeSamples - 1) / kMaxShapeSamples);
  std::vector<double> times;
  for (long k = 0; k <= steps; k += stride) times.push_back(m.time_at(k));
  const double end = m.time_at(steps);
  for (const ShapeKey& key : m.offset_schedule.keys) {
    for (double t : {key.time, key.time + key.over / 2, key.time + key.over}) {
      if (t >= p.t0 && t <= end) times.push_back(t);
    }
  }
  std::sort(times.begin(), times.end());
  // The closest pair of overlapping targets over the run, the first time two targets come
  // within R, and the fastest target.
  struct Close {
    bool found = false;
    double time = 0, distance = 0, limit = 0;
    int i = 0, j = 0;
  } overlap, within;
  struct Fast {
    bool found = false;
    double time = 0, speed = 0;
    int i = 0;
  } fast;
  const bool limited = std::isfinite(p.max_speed);
  std::vector<Vec2> targets(static_cast<std::size_t>(n));
  NeighbourGrid grid;
  for (double t : times) {
    for (int i = 0; i < n; ++i) targets[i] = m.offset_at(i, t);
    if (n >= 2) {
      grid.build(targets, p.R);
      Close now;
      for (int i = 0; i < n; ++i) {
        grid.for_each_within(i, p.R, [&](int j, double d) {
          if (j <= i) return;
          const double bodies = m.followers[i].extent() + m.followers[j].extent();
          if (d <= bodies && (!overlap.found || d < overlap.distance)) {
            overlap = {true, t, d, bodies, i, j};
          }
          if (!now.found || d < now.distance) now = {true, t, d, p.R, i, j};
        });
      }
      if (!within.found && now.found) within = now;
    }
    if (limited) {
      const Vec2 leader = m.leader_velocity(t);
      for (int i = 0; i < n; ++i) {
        const double speed = (leader + m.offset_rate_at(i, t)).norm();
        if (speed > p.max_speed && (!fast.found || speed > fast.speed)) fast = {true, t, speed, i};
      }
    }
  }
  const auto pair = [&](const Close& c) {
    return "followers '" + m.followers[c.i].name + "' and '" + m.followers[c.j].name + "'";
  };
  if (overlap.found) {
    add(Severity::warning, "moving_targets_overlap",
        "at t = " + fmt(overlap.time) + " the shape puts the targets of " + pair(overlap) + " " +
            fmt(overlap.distance) + " m apart, within their bodies' r_i + r_j = " +
            fmt(overlap.limit) + " m: the formation cannot be reached then (sampled)");
  }
  if (within.found) {
    add(Severity::warning, "moving_targets_within_radius",
        "from t = " + fmt(within.time) + " on the shape puts the targets of " + pair(within) + " " +
            fmt(within.distance) + " m apart, within R = " + fmt(p.R) +
            ": the formation itself keeps them in each other's avoidance zone then, so they reach "
            "their targets only when (6)'s zone yields (docs/liveness.md); " +
            what_the_run_does(m) + " (sampled)");
  }
  if (fast.found) {
    add(Severity::warning, "moving_targets_faster_than_speed_limit",
        "at t = " + fmt(fast.time) + " the target of follower '" + m.followers[fast.i].name +
            "' moves at |u_L + delta_i'| = " + fmt(fast.speed) + " m/s, above max_speed = " +
            fmt(p.max_speed) + " m/s: the follower cannot keep up with its shape then (sampled)");
  }
}

// Followers that start inside each other's zone: (6) is active from the first step.
void check_starts_in_zone(const Model& m, CheckReport& report) {
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  if (m.follower_count() < 2) return;
  NeighbourGrid grid;
  std::vector<Vec2> starts;
  for (const Follower& f : m.followers) starts.push_back(f.controlled_start());
  grid.build(starts, p.R);
  std::vector<int> in_zone;
  for (int i = 0; i < m.follower_count(); ++i) {
    if (grid.nearest(i).distance <= p.R) in_zone.push_back(i);
  }
  report.start_in_zone = in_zone;
  if (!in_zone.empty()) {
    add(Severity::note, "starts_in_zone",
        std::to_string(in_zone.size()) + " follower(s) start within R of another (" +
            names(m, in_zone) + "): collision avoidance is active from t0");
  }
}

// The ranges Box2D's floats can hold (below).
constexpr double kMaxCoordinate = 1e6;
constexpr double kMaxSpeed = 1e6, kMinDt = 1e-9, kMaxDt = 1e6;

// Box2D stores positions as float: beyond 1e6 m its resolution (1/16 m) is coarser than any
// body, and beyond FLT_MAX the conversion is undefined behaviour.
void check_coordinates(const Model& m, CheckReport& report) {
  const auto add = finding_adder(report);
  auto too_far = [&](const Vec2& v) { return v.cwiseAbs().maxCoeff() > kMaxCoordinate; };
  for (int i = 0; i < m.follower_count(); ++i) {
    const Follower& f = m.followers[i];
    for (auto [key, v] : {std::pair{"start", f.start},
                          {"offset", f.offset},
                          {"initial_estimate", f.initial_estimate}}) {
      if (!too_far(v)) continue;
      add(Severity::error, "coordinate_too_large",
          "followers[" + std::to_string(i) + "]." + key + " = (" + fmt(v.x()) + ", " + fmt(v.y()) +
              ") of follower '" + f.name + "': expected |x|, |y| <= " + fmt(kMaxCoordinate) +
              " m (Box2D stores positions as float)");
    }
  }
  if (too_far(m.leader_start)) {
    add(Severity::error, "coordinate_too_large",
        "leader.start = (" + fmt(m.leader_start.x()) + ", " + fmt(m.leader_start.y()) +
            "): expected |x|, |y| <= " + fmt(kMaxCoordinate) +
            " m (Box2D stores positions as float)");
  }
}

// Box2D keeps radii and velocities as float as well, and the controller's gains reach 1/dt, so
// its commands grow like (distance + run length x speed) / dt. Radii within the coordinates'
// bound, speeds within that bound per second and dt in [1e-9, 1e6] s keep every command many
// orders of magnitude inside float's range; beyond them a command can overflow to infinity,
// which Box2D's step turns into NaN positions.
void check_command_range(const Model& m, CheckReport& report) {
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  const SampledBounds& bounds = report.bounds;
  for (int i = 0; i < m.follower_count(); ++i) {
    const Follower& f = m.followers[i];
    if (f.radius <= kMaxCoordinate) continue;
    add(Severity::error, "radius_too_large",
        "followers[" + std::to_string(i) + "].radius = " + fmt(f.radius) + " of follower '" +
            f.name + "': expected at most " + fmt(kMaxCoordinate) +
            " m (Box2D stores radii as float)");
  }
  for (auto [what, value] :
       {std::pair{"sampled sup |u_L,x| (leader.input[0])", bounds.leader_input_x},
        {"sampled sup |u_L,y| (leader.input[1])", bounds.leader_input_y},
        {"sampled sup |w_i| (disturbance)", bounds.disturbance},
        {"parameters.gamma", p.gamma},
        {"parameters.k_w", p.k_w}}) {
    if (value <= kMaxSpeed) continue;
    add(Severity::error, "speed_too_large",
        std::string(what) + " = " + fmt(value) + " m/s: expected at most " + fmt(kMaxSpeed) +
            " m/s (Box2D keeps velocities as float, and the commands grow with the speeds)");
  }
  if (!(m.dt >= kMinDt && m.dt <= kMaxDt)) {
    add(Severity::error, "dt_out_of_range",
        "dt = " + fmt(m.dt) + " s: expected " + fmt(kMinDt) + " to " + fmt(kMaxDt) +
            " s (the gains reach 1/dt, and Box2D steps by dt as a float)");
  }
}

// Box2D moves a body at most kMaxTranslationPerStep (b2_maxTranslation) per step. The first
// step's speed is about the leader's plus k_w plus the disturbance plus the formation gain times
// the largest start error.
void check_first_step_translation(const Model& m, CheckReport& report) {
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  const SampledBounds& bounds = report.bounds;
  double max_start_error = 0;
  for (const Follower& f : m.followers) {
    max_start_error =
        std::max(max_start_error, (f.initial_estimate + f.offset - f.controlled_start()).norm());
  }
  const double g0 = PrescribedGain{p.c_if, p.k_if, 2}.sampled(p, p.t0, m.dt);
  // Under a speed limit the command is saturated before the disturbance is added.
  const double speed =
      std::min(bounds.leader_speed + p.k_w * std::sqrt(2.0) + g0 * max_start_error, p.max_speed) +
      bounds.disturbance;
  report.first_step_speed = speed;
  report.first_step_move = speed * m.dt;
  report.max_translation = kMaxTranslationPerStep;
  if (speed * m.dt > kMaxTranslationPerStep) {
    add(Severity::warning, "dt_exceeds_box2d_translation",
        "dt = " + fmt(m.dt) + " times the estimated first-step speed " + fmt(speed) +
            " m/s exceeds Box2D's limit of " + fmt(kMaxTranslationPerStep) +
            " m per step: Box2D would clip the motion; reduce dt");
  }
}

// Under a speed limit, prescribed time is feasible only if every target is reachable: follower
// i must cover |p_L(t0 + 3T) + delta_i - p_i(t0)| by t0 + 3T, and then keep up with the leader.
// A diff_drive robot's wheels bound its forward speed by max_wheel_speed as well: straight ahead
// both wheels turn at v (docs/robots.md). p_L(t0 + 3T) is read off the leader's path, which then
// reaches t0 + 3T.
void check_speed_limit(const Model& m, const detail::LeaderPath* leader_path, CheckReport& report) {
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  const SampledBounds& bounds = report.bounds;
  const auto own_limit = [&](const Follower& f) {
    const bool wheels = f.robot.model == RobotModel::diff_drive;
    return wheels ? std::min(p.max_speed, f.robot.max_wheel_speed) : p.max_speed;
  };
  if (!detail::any_speed_limit(m)) return;
  const double tau = p.prescribed_time(3);
  const Vec2 leader = leader_path->at_step(detail::prescribed_time_step(m));
  std::vector<int> unreachable_in_time, wheel_limited;
  double worst = 0, worst_wheels = 0;
  for (int i = 0; i < m.follower_count(); ++i) {
    const Follower& f = m.followers[i];
    const double path = (leader + m.offset_at(i, tau) - f.controlled_start()).norm();
    const double needed = path / (tau - p.t0);
    if (path > p.max_speed * (tau - p.t0)) {
      unreachable_in_time.push_back(i);
      worst = std::max(worst, needed);
    } else if (path > own_limit(f) * (tau - p.t0)) {
      wheel_limited.push_back(i);
      worst_wheels = std::max(worst_wheels, needed);
    }
  }
  report.speed_limited_followers = unreachable_in_time;
  report.speed_limited_followers.insert(report.speed_limited_followers.end(), wheel_limited.begin(),
                                        wheel_limited.end());
  if (!unreachable_in_time.empty()) {
    add(Severity::warning, "speed_limit_misses_prescribed_time",
        std::to_string(unreachable_in_time.size()) + " follower(s) (" +
            names(m, unreachable_in_time) +
            ") cannot reach their target p_L(t0+3T) + delta_i by t0 + 3T = " + fmt(tau) +
            " at max_speed = " + fmt(p.max_speed) + " m/s: it needs up to " + fmt(worst) +
            " m/s on a straight path; prescribed time cannot hold");
  }
  if (!wheel_limited.empty()) {
    add(Severity::warning, "wheel_limit_misses_prescribed_time",
        std::to_string(wheel_limited.size()) + " diff_drive follower(s) (" +
            names(m, wheel_limited) +
            ") cannot reach their target p_L(t0+3T) + delta_i by t0 + 3T = " + fmt(tau) +
            " with wheels of max_wheel_speed = " +
            fmt(m.followers[wheel_limited.front()].robot.max_wheel_speed) +
            " m/s (the most a robot drives straight ahead): it needs up to " + fmt(worst_wheels) +
            " m/s on a straight path; prescribed time cannot hold");
  }
  if (!std::isfinite(p.max_speed)) return;
  if (bounds.leader_speed > p.max_speed) {
    add(Severity::warning, "leader_faster_than_speed_limit",
        "sup |u_L| = " + fmt(bounds.leader_speed) + " m/s exceeds max_speed = " + fmt(p.max_speed) +
            " m/s: the formation cannot keep up with the leader");
  }
}

// A robot that turns is steered through a point l ahead of its axle, at omega = (the law's
// velocity across the heading) / l: a small l with a fast law turns the body more than Box2D
// integrates in one step (b2_maxRotation, a quarter turn), and Box2D clips the turn silently.
// The rate is the follower's own bound: its speed bound (max_speed, else the first step's
// estimated speed) over l, and for diff_drive at most 2 max_wheel_speed / b (the rhombus's
// corner across the heading). With the safety layer on, a clipped turn voids the layer's bound
// on the arc (docs/robots.md): an error then.
void check_robots(const Model& m, CheckReport& report) {
  if (!m.has_turning_robots()) return;
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  std::vector<int> too_short;
  double worst_turn = 0, worst_rate = 0;
  for (int i = 0; i < m.follower_count(); ++i) {
    const Robot& robot = m.followers[i].robot;
    if (!robot.turns()) continue;
    const double speed = std::isfinite(p.max_speed) ? p.max_speed : report.first_step_speed;
    double rate = speed / robot.lookahead;
    if (const WheelLimit wheels(robot); wheels.limited()) {
      rate = std::min(rate, wheels.max_turn_rate());
    }
    const double turn = rate * m.dt;
    if (turn > kMaxRotationPerStep) {
      too_short.push_back(i);
      if (turn > worst_turn) {
        worst_turn = turn;
        worst_rate = rate;
      }
    }
  }
  if (!too_short.empty()) {
    add(p.safety ? Severity::error : Severity::warning, "lookahead_too_small_for_dt",
        std::to_string(too_short.size()) + " turning follower(s) (" + names(m, too_short) +
            ") can be asked to turn at up to " + fmt(worst_rate) + " rad/s, " + fmt(worst_turn) +
            " rad in one step of dt = " + fmt(m.dt) +
            " s: Box2D turns a body at most a quarter turn (1.571 rad) per step and clips the "
            "rest" +
            (p.safety ? ", which voids the safety layer's bound on the arc" : "") +
            "; use a longer lookahead, a smaller dt or a lower max_speed (omega = u / l)");
  }
  // The discs about the controlled points, r_i + l_i, that the layer keeps apart: overlapping at
  // t0 (the bodies themselves do not, compile() checks that), the layer first pushes them apart.
  std::vector<Vec2> controlled;
  std::vector<double> extents;
  for (const Follower& f : m.followers) {
    controlled.push_back(f.controlled_start());
    extents.push_back(f.extent() + 0.5 * p.safety_margin);
  }
  if (const auto overlap =
          first_disc_overlap(controlled, extents, m.max_radius() + p.safety_margin)) {
    add(Severity::warning, "controlled_discs_overlap_at_start",
        "followers '" + m.followers[overlap->j].name + "' and '" + m.followers[overlap->i].name +
            "' start with the discs about their controlled points (radius r_i + l_i) " +
            fmt(overlap->distance) +
            " m apart, within r_i + l_i + r_j + l_j + safety_margin = " + fmt(overlap->limit) +
            " m: the safety layer pushes them apart from the first step (a heading away from "
            "each other, or a shorter lookahead, avoids it; docs/robots.md)");
  }
  // The disturbance bound with the arc term against the speed bound: a layer that must push
  // faster than any command can go holds no pair at its distance.
  if (p.safety) {
    const SafetyFilterDef def = safety_filter_def(m);
    const double speed_bound = command_speed_bound(m);
    if (def.k_w >= speed_bound) {
      add(Severity::warning, "arc_bound_exceeds_speed",
          "the safety layer's disturbance bound k_w + the arc of turning robots, " + fmt(def.k_w) +
              " m/s, is not below the speed bound S = " + fmt(speed_bound) +
              " m/s: pairs near their distance cannot be kept there (infeasible steps); use a "
              "longer lookahead, a smaller dt or a smaller k_w (docs/robots.md)");
    }
  }
}

}  // namespace

CheckReport check_scene(const Model& m, long max_samples) {
  validate(m);  // a Model built by hand gets a ModelError, not a dereferenced null formula
  CheckReport report;
  // In this order: the findings are listed as they are added.
  check_assumption1(m, report);
  check_lemma1(m, report);
  check_sampled_inputs(m, max_samples, report);
  check_network(m, report);  // after the sampled sup |u_L|, which the lag costs
  check_gains(m, report);
  check_radius_against_bodies(m, report);
  check_radius_against_offsets(m, report);
  check_moving_offsets(m, report);
  check_starts_in_zone(m, report);
  check_coordinates(m, report);
  check_command_range(m, report);
  check_first_step_translation(m, report);
  // The leader's path, sampled once for the checks that follow it.
  std::optional<detail::LeaderPath> path;
  if (m.has_obstacles() || detail::any_speed_limit(m)) path.emplace(m, detail::leader_path_end(m));
  check_speed_limit(m, path ? &*path : nullptr, report);
  check_robots(m, report);
  detail::check_sensing(m, report);
  if (path) {
    detail::check_obstacles(m, *path, report);
    detail::check_gaps(m, *path, report);
  }
  detail::check_sensing_inflation(m, report);
  detail::check_actuation_lag(m, report);
  return report;
}

}  // namespace ptnsb
