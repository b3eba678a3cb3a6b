#include "checks/sensing_checks.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "checks/check_support.hpp"
#include "ptnsb/controller/scale.hpp"
#include "ptnsb/safety/safety_stage.hpp"

namespace ptnsb {
namespace {

// kappa_k = 1 - decay of (7)'s gain c_if + k_if mu_l over step k, capped: dt times the gain the
// law applies (controller.cpp's gains_at()).
double formation_kappa(const Model& m, int l, long k, double cap) {
  const Parameters& p = m.params;
  const double kappa = 1.0 - PrescribedGain{p.c_if, p.k_if, l}.decay(p, m.time_at(k), m.dt);
  return std::min(kappa, cap);
}

// The first step at or after t0 + l T (the step before it is the one that reaches it).
long first_step_from(const Model& m, int l) {
  const double tau = m.params.prescribed_time(l);
  long k = std::max(0L, static_cast<long>(std::floor((tau - m.params.t0) / m.dt)) - 2);
  while (!has_reached(m.time_at(k), tau, m.dt)) ++k;
  return k;
}

}  // namespace

double latency_growth(const Model& m, int l, long d, long first, long last, double cap) {
  // x_j = x_{first + j}: 1 for j = -d ... 0. A ring of d + 1 values holds x_{j-d} ... x_j; x_{j-d}
  // sits where x_{j+1} goes.
  const auto slots = static_cast<std::size_t>(d) + 1;
  std::vector<double> ring(slots, 1.0);
  double x = 1.0, largest = 1.0;
  for (long k = first; k < last; ++k) {
    double& oldest = ring[static_cast<std::size_t>(k - first + 1) % slots];
    x -= formation_kappa(m, l, k, cap) * oldest;
    oldest = x;
    largest = std::max(largest, std::abs(x));
  }
  return largest;
}

double delayed_loop_l1_gain(double kappa, long d) {
  if (!(kappa > 0 && kappa < levin_may_bound(d))) return kInfinity;
  // h_1 = 1, then h_{k+1} = h_k - kappa h_{k-d}: summed until a whole block of d + 1 terms is
  // below 1e-16 of the sum (the response decays geometrically inside the bound).
  const auto slots = static_cast<std::size_t>(d) + 1;
  std::vector<double> ring(slots, 0.0);
  double h = 1.0, sum = 1.0, block = 0.0;
  ring[0] = h;
  constexpr long kMaxTerms = 100000000;
  for (long k = 0; k < kMaxTerms; ++k) {
    double& oldest = ring[static_cast<std::size_t>(k + 1) % slots];  // h_{k-d}
    h -= kappa * oldest;
    oldest = h;
    sum += std::abs(h);
    block = std::max(block, std::abs(h));
    if ((k + 1) % static_cast<long>(slots) == 0) {
      if (block < 1e-16 * sum) break;
      block = 0.0;
    }
  }
  return sum;
}

long latency_window_start(const Model& m, int l, long d, double cap) {
  const double bound = levin_may_bound(d);
  long k = first_step_from(m, l);
  long start = -1;
  // kappa_k rises monotonically towards tau: the window is every step back from tau above it.
  while (k > 0 && formation_kappa(m, l, k - 1, cap) > bound) start = --k;
  return start;
}

namespace detail {

void check_sensing(const Model& m, CheckReport& report) {
  const Sensing& s = m.sensing;
  SensingReport& out = report.sensing;
  out.given = s.given;
  if (!s.given) return;
  const auto add = finding_adder(report);
  const long d = localisation_delay_steps(s, m.dt);
  out.delay_steps = d;
  out.bound = levin_may_bound(d);
  out.kappa_cap = kappa_cap(s, d);
  if (std::isfinite(out.kappa_cap)) out.cap_l1_gain = delayed_loop_l1_gain(out.kappa_cap, d);
  if (std::abs(static_cast<double>(d) * m.dt - s.localisation_delay) > 1e-9 * m.dt) {
    add(Severity::note, "localisation_delay_rounded",
        "sensing.localisation_delay = " + fmt(s.localisation_delay) + " s is " +
            fmt(s.localisation_delay / m.dt) + " steps of dt = " + fmt(m.dt) + " s; the run uses " +
            std::to_string(d) + " (" + fmt(static_cast<double>(d) * m.dt) + " s)");
  }
  const LocalisationNoise& noise = s.localisation_noise;
  if (noise.kind == LocalisationNoise::Kind::gaussian && noise.active() &&
      !std::isfinite(noise.bound)) {
    add(Severity::warning, "localisation_noise_unbounded",
        "sensing.localisation_noise is Gaussian (sigma " + fmt(noise.sigma) +
            " m) without a bound: no error bound holds, as any step's error may be arbitrarily "
            "large; give {gaussian: " +
            fmt(noise.sigma) + ", bound: b} for one");
  }
  if (d == 0) return;
  const long steps = m.step_count();
  for (int l : {2, 3}) {
    const long first = latency_window_start(m, l, d, kInfinity);
    if (first < 0 || first > steps) continue;
    LatencyWindow w;
    w.l = l;
    w.tau = m.params.prescribed_time(l);
    w.start = m.time_at(first);
    const long end = first_step_from(m, l);
    w.steps = end - first;
    // Through the d steps the window's samples still reach after tau, and d more for the
    // transient they leave.
    const long last = end + 2 * d;
    w.growth = latency_growth(m, l, d, first, last, kInfinity);
    w.removed_by_cap =
        std::isfinite(out.kappa_cap) && latency_window_start(m, l, d, out.kappa_cap) < 0;
    w.growth_with_cap = std::isfinite(out.kappa_cap)
                            ? latency_growth(m, l, d, first, last, out.kappa_cap)
                            : w.growth;
    out.windows.push_back(w);
    const std::string which = l == 2 ? "before a follower's first conflict (mu_2)"
                                     : "after a follower's first conflict (mu_3)";
    const std::string window =
        "with each follower's own position " + std::to_string(d) + " steps (" +
        fmt(static_cast<double>(d) * m.dt) + " s) late, (7)'s per-step gain kappa, " + which +
        ", exceeds the Levin-May bound 2 cos(d pi / (2d + 1)) = " + fmt(out.bound) + " on [" +
        fmt(w.start) + ", " + fmt(w.tau) + ") s, " + std::to_string(w.steps) +
        " steps before t0 + " + std::to_string(l) +
        "T: there x_{k+1} = x_k - kappa_k x_{k-d} "
        "grows by up to " +
        fmt(w.growth);
    if (w.removed_by_cap) {
      add(Severity::note, "localisation_delay_window_capped",
          window + "; sensing.gain_cap keeps kappa at most " + fmt(out.kappa_cap) +
              ", below the bound, which removes it (growth " + fmt(w.growth_with_cap) +
              "): the error is no longer driven to zero at t0 + " + std::to_string(l) +
              "T but stays bounded (docs/imperfect-information.md)");
    } else {
      add(Severity::warning, "localisation_delay_unstable_window",
          window +
              (std::isfinite(out.kappa_cap)
                   ? "; sensing.gain_cap = " + fmt(out.kappa_cap) +
                         " is above the bound and leaves it (growth " + fmt(w.growth_with_cap) + ")"
                   : std::string("; sensing.gain_cap: auto keeps kappa below the bound")) +
              " (docs/imperfect-information.md)");
    }
  }
}

void check_sensing_inflation(const Model& m, CheckReport& report) {
  const Sensing& s = m.sensing;
  SensingReport& out = report.sensing;
  if (!s.given || !senses_neighbours(s, m.dt)) return;
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  out.neighbour_delay_steps = sensing_delay_steps(s, m.dt);
  out.inflation = sensing_inflation(m);
  out.pair_separation = 2 * m.max_radius() + p.safety_margin + 2 * out.inflation;
  if (std::abs(static_cast<double>(out.neighbour_delay_steps) * m.dt - s.delay) > 1e-9 * m.dt) {
    add(Severity::note, "sensing_delay_rounded",
        "sensing.delay = " + fmt(s.delay) + " s is " + fmt(s.delay / m.dt) + " steps of dt = " +
            fmt(m.dt) + " s; the run uses " + std::to_string(out.neighbour_delay_steps));
  }
  const PositionNoise& noise = s.position_noise;
  if (noise.kind == PositionNoise::Kind::gaussian && noise.active() &&
      !std::isfinite(noise.bound)) {
    add(Severity::warning, "position_noise_unbounded",
        "sensing.position_noise is Gaussian (sigma " + fmt(noise.sigma) +
            " m) without a bound: the safety layer has no error to widen its separations by, "
            "and no step is guaranteed free of contact; give {gaussian: " +
            fmt(noise.sigma) + ", bound: b} for one");
  }
  if (!p.safety) {
    add(Severity::warning, "sensing_without_safety_layer",
        "the neighbours are seen late or noisy and parameters.safety is off: nothing widens the "
        "separations by the measurements' error, and no step is guaranteed free of contact");
    return;
  }
  if (!s.inflate) {
    add(Severity::warning, "sensing_inflation_off",
        "sensing.inflate is false: the safety layer does not widen its separations by the "
        "measurements' error, and its zero-contact guarantee does not hold with late or noisy "
        "neighbours (docs/imperfect-information.md)");
    return;
  }
  const std::string inflation =
      "the safety layer keeps each pair 2 E = " + fmt(2 * out.inflation) +
      " m and each obstacle E = " + fmt(out.inflation) +
      " m farther (E: the position noise's bound plus the sensing delay times the body speed "
      "bound " +
      fmt(body_speed_bound(m)) + " m/s)";
  if (out.pair_separation >= p.R) {
    add(Severity::warning, "sensing_inflation_beyond_R",
        inflation + ": followers of the largest radius then keep " + fmt(out.pair_separation) +
            " m apart, at least parameters.R = " + fmt(p.R) +
            ": the layer holds pairs outside (6)'s zone, where (6) never acts");
  }
  for (const std::vector<ObstacleGap>* list :
       {&report.impassable_gaps, &report.gaps_closed_by_zone}) {
    for (const ObstacleGap& g : *list) {
      if (g.gap > g.body_width && g.gap <= g.body_width + 2 * out.inflation) {
        ++out.gaps_closed_by_inflation;
      }
    }
  }
  if (out.gaps_closed_by_inflation > 0) {
    add(Severity::warning, "gap_closed_by_inflation",
        inflation + ": " + std::to_string(out.gaps_closed_by_inflation) +
            " gap(s) on the way between obstacles that the largest follower passes without it "
            "are too narrow with it");
  }
}

void check_actuation_lag(const Model& m, CheckReport& report) {
  const Actuation& a = m.actuation;
  if (!(a.lag > 0) || !m.params.safety) return;
  const double share = 1 - lag_factor(a, m.dt);
  const double counter = share * command_speed_bound(m);
  const double push = m.params.k_w + a.noise;
  if (push <= counter) return;
  finding_adder(report)(
      Severity::warning, "actuation_lag_band_infeasible",
      "with actuation.lag = " + fmt(a.lag) + " s only 1 - a = " + fmt(share) +
          " of a command reaches the velocity within a step: the safety layer can counter " +
          fmt(counter) +
          " m/s of it there, less than the disturbance bound k_w plus the "
          "actuation noise, " +
          fmt(push) +
          " m/s; within its band of a neighbour or an obstacle its program is then infeasible, "
          "and the zero-contact guarantee holds only as far as the disturbance stays below " +
          fmt(counter) + " m/s (docs/imperfect-information.md)");
}

}  // namespace detail
}  // namespace ptnsb
