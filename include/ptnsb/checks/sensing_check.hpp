#pragma once
/// What the pre-run check finds of a late own position (`sensing.localisation_delay`,
/// docs/imperfect-information.md): before each prescribed time t0 + l T of (7) the per-step gain
/// kappa_k = 1 - decay_k rises to 1, above the Levin-May bound of the delayed loop.
#include <vector>

#include "ptnsb/model/model.hpp"

namespace ptnsb {

/// The steps before tau = t0 + l T whose kappa exceeds levin_may_bound(d): the loop
/// x_{k+1} = x_k - kappa_k x_{k-d} is unstable there.
struct LatencyWindow {
  int l = 2;         ///< which scale function of (7): 2 (before a follower's first conflict), 3
  double tau = 0;    ///< t0 + l T (s)
  double start = 0;  ///< t_a (s): the window is [t_a, tau)
  long steps = 0;    ///< steps in it
  /// max |x_k| / |x_0| of the recurrence started at t_a with x = 1 over the d steps before
  /// (kappa_k as the law makes it), through t_a ... tau + 2 d dt: how much the window multiplies
  /// an error.
  double growth = 0;
  bool removed_by_cap = false;  ///< sensing.gain_cap keeps every kappa_k of it below the bound
  /// The same growth with kappa_k capped (1 when the cap removes the window; equal to `growth`
  /// without a cap).
  double growth_with_cap = 0;
};

/// The numbers behind the check's sensing findings.
struct SensingReport {
  bool given = false;    ///< the scene has a `sensing:` section
  long delay_steps = 0;  ///< d = round(localisation_delay / dt)
  double bound = 2;      ///< levin_may_bound(d)
  double kappa_cap = 0;  ///< the cap on kappa (infinite: none)
  /// G = sum_k |h_k|, the l1 norm of the impulse response of x_{k+1} = x_k - kappa x_{k-d} + r_k
  /// with kappa frozen at the cap: |x| <= G sup |r| (docs/imperfect-information.md, "The gain
  /// cap"); infinite without a cap or with one at or above the bound.
  double cap_l1_gain = kInfinity;
  std::vector<LatencyWindow> windows;  ///< one per tau = t0 + 2T, t0 + 3T with a window in the run
  /// round(sensing.delay / dt): the age of the neighbours' and obstacles' measurements (steps)
  long neighbour_delay_steps = 0;
  /// E of sensing_inflation(): the safety layer keeps a pair 2 E and an obstacle E farther (m)
  double inflation = 0;
  /// The centre distance the safety layer keeps between two followers of the largest radius, as
  /// exactly measured: 2 r_max + safety_margin + 2 E (m)
  double pair_separation = 0;
  /// Gaps on the way (ObstacleGap) that a follower passes without the inflation and not with it:
  /// gap in (body_width, body_width + 2 E]
  long gaps_closed_by_inflation = 0;
};

/// The recurrence x_{k+1} = x_k - kappa_k x_{k-d} from step `first` (x = 1 at it and on the d
/// steps before) to step `last`, kappa_k = min(1 - decay of (7)'s gain l at t_k, cap): the largest
/// |x_k|. The check's growth factor; tests compare runs with it.
double latency_growth(const Model& model, int l, long delay_steps, long first, long last,
                      double cap);

/// sum_k |h_k| for x_{k+1} = x_k - kappa x_{k-d} + delta_{k,0}: 1 / kappa at d = 0; infinite
/// when kappa is not inside (0, levin_may_bound(d)).
double delayed_loop_l1_gain(double kappa, long delay_steps);

/// The window before t0 + l T, for a delay of d steps and kappa capped at `cap` (infinite: none):
/// its first step, or -1 when no kappa_k exceeds the bound.
long latency_window_start(const Model& model, int l, long delay_steps, double cap);

}  // namespace ptnsb
