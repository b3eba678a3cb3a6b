#pragma once
// The antipodal swap (RVO2's Circle) as the crowd tests build it, shared by the suite and the
// long tests.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace ptnsb::testing {

/// The circle the antipodal tests put N followers on: neighbours 0.6 m apart (more than
/// R = 0.5, so no target sits inside another's avoidance zone, as the paper assumes), and at
/// least the shipped scene's 2 m.
inline double antipodal_circle_radius(int n) {
  return std::max(2.0, 0.6 / (2 * std::sin(M_PI / n)));
}

/// Long enough for the crowd to cross at the 2 m/s limit and untangle: 2.5 times the time to
/// cross the circle's diameter, plus 5 s, and the shipped scene's 10 s at least. Measured at
/// dt = 1e-2: N = 32, 64, 256 form by 7.5, 14.2 and 49.8 s against 13.0, 20.3 and 66.1 s here.
inline double antipodal_duration(int n) {
  return std::max(10.0, 2.5 * 2 * antipodal_circle_radius(n) / 2.0 + 5);
}

/// The shipped antipodal scene with N followers of mixed radii, the layer and a 2 m/s limit on.
inline Model antipodal(int n, double dt, std::vector<Override> extra = {}) {
  std::vector<Override> o = {
      {"generate.followers.count", std::to_string(n)},
      {"generate.followers.radius", "[0.05, 0.15]"},
      {"generate.followers.starts.radius", std::to_string(antipodal_circle_radius(n))},
      {"time.dt", std::to_string(dt)},
      {"time.duration", std::to_string(antipodal_duration(n))},
      {"parameters.safety", "true"},
      {"parameters.max_speed", "2"}};
  if (n == 2) {  // the perfectly symmetric case: no disturbance bound, nothing to break it
    o.push_back({"parameters.k_w", "0"});
    o.push_back({"parameters.gamma", "1"});
  }
  o.insert(o.end(), extra.begin(), extra.end());
  return scene("crowd-antipodal", o);
}

/// What the crowd tests promise of a swap: completed, zero contacts (Box2D's and the
/// controller's), the margin kept, the limit never exceeded, and no deadlock left (everyone within
/// tolerance from time_to_formation to the end).
inline void expect_swap_forms_contact_free(const Model& model) {
  RunEnd end;
  const RunMetrics m = run_metrics(model, &end);
  EXPECT_EQ(end.status, RunStatus::completed) << end.reason;
  EXPECT_EQ(m.contacts, 0);
  EXPECT_EQ(m.controller_contact_samples, 0);
  // Steps where a follower pinned from two sides could not meet every share at the assumed
  // disturbance k_w do occur (they are counted, docs/safety.md); with the real disturbance, here
  // none, the layer still keeps r_i + r_j + margin, less what Box2D's float positions eat.
  EXPECT_GE(m.min_clearance, model.params.safety_margin - 1e-5);
  EXPECT_LE(m.max_input_norm, model.params.max_speed * (1 + 1e-12));
  EXPECT_LE(m.max_formation_error_final, model.params.convergence_tolerance_or_default());
  ASSERT_TRUE(m.time_to_formation.has_value());
  EXPECT_LT(*m.time_to_formation, model.duration);
  EXPECT_EQ(m.nonfinite_values, 0);
}

}  // namespace ptnsb::testing
