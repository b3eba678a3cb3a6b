#pragma once
// The liveness benchmark's scenes (scenes/liveness/, docs/liveness.md) as the tests build them,
// and what every one of them must show, shared by the suite and the long tests.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace ptnsb::testing {

/// A scene of scenes/liveness/ by file name, with overrides.
inline Model liveness_scene(const std::string& name, std::vector<Override> overrides = {}) {
  return load_scene_file(scenes_dir() + "/liveness/" + name + ".yaml", overrides);
}

/// The antipodal swap of N at R = 0.5 and 1 m/s (scenes/liveness/swap-128.yaml resized):
/// neighbours 0.6 m apart on the circle, at least 2 m; `graph` star or chain; radius "0.1" or a
/// range such as "[0.05, 0.15]"; `duration` in seconds.
inline Model liveness_swap(int n, const std::string& graph, const std::string& radius,
                           double duration, std::vector<Override> extra = {}) {
  const double circle = std::max(2.0, 0.3 / std::sin(M_PI / n));
  std::vector<Override> o = {{"generate.followers.count", std::to_string(n)},
                             {"generate.followers.starts.radius", std::to_string(circle)},
                             {"generate.graph.type", graph},
                             {"generate.followers.radius", radius},
                             {"time.duration", std::to_string(duration)}};
  o.insert(o.end(), extra.begin(), extra.end());
  return liveness_scene("swap-128", o);
}

/// What the liveness rule promises of a scene: the run completes with zero contacts of either
/// kind (Box2D's and the controller's), the margin kept, the speed limit exact, every follower
/// formed before the end and staying so, and no deadlock left unresolved. Returns the metrics.
inline RunMetrics expect_every_follower_forms(const Model& model) {
  RunEnd end;
  const RunMetrics m = run_metrics(model, &end);
  EXPECT_EQ(end.status, RunStatus::completed) << end.reason;
  EXPECT_EQ(m.contacts, 0);
  EXPECT_EQ(m.obstacle_contacts, 0);
  EXPECT_EQ(m.controller_contact_samples, 0);
  EXPECT_EQ(m.controller_obstacle_contact_samples, 0);
  EXPECT_GE(m.min_clearance, model.params.safety_margin - 1e-5);
  EXPECT_LE(m.max_input_norm, model.params.max_speed * (1 + 1e-12));
  EXPECT_EQ(m.nonfinite_values, 0);
  EXPECT_EQ(m.followers_away_final, 0);
  EXPECT_EQ(m.unresolved_deadlock_followers, 0);
  EXPECT_TRUE(m.time_to_formation.has_value()) << "not formed by t = " << m.final_time;
  return m;
}

}  // namespace ptnsb::testing
