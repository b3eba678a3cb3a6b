#pragma once
/// summary.json: the run's verdict in numbers, with field names scripts rely on (docs/outputs.md).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/checks/run_metrics.hpp"
#include "ptnsb/geometry/obstacle.hpp"

namespace ptnsb {

/// Scenes up to this size list every follower's radius and time to target in the summary
/// ("radii", "time_to_target"); followers.csv lists them for any size.
inline constexpr int kMaxFollowersWithRadii = 1000;
/// Scenes with up to this many obstacles list them in the summary ("obstacle_geometry": type,
/// center and radius, or points), so that Fig. 2 can draw them from the run directory alone.
inline constexpr std::size_t kMaxObstaclesListed = 2000;

/// summary.json's `schema_version`. Bumped when a field is renamed or removed, or its meaning or
/// type changes, so that a script can refuse a summary it does not understand; adding a field
/// does not bump it (readers ignore fields they do not know).
inline constexpr int kSummarySchemaVersion = 2;

/// How the run was asked for, for summary.json (empty for a run made through the library alone).
struct RunProvenance {
  std::vector<std::string> overrides;  ///< --set/--dt/--duration as given ("gamma=6", "dt=5e-4")
  std::string command_line;            ///< argv, shell-quoted
};

/// The summary as JSON. Fields that a run did not reach (e.g. the error at t0 + 3T of a run
/// stopped earlier) are null. Keys are snake_case, each said once (docs/outputs.md).
nlohmann::json make_summary(const Model& model, const RunMetrics& metrics, const RunEnd& end,
                            const std::vector<Finding>& findings,
                            const RunProvenance& provenance = {});

/// The model's `network:` section as summary.json's `network` has it (docs/outputs.md); null
/// without one.
nlohmann::json network_json(const Model& model);

/// The check report (check_report_json) as summary.json's `check`: without the keys the summary
/// already has at its top level (scene, source, findings, parameters), so nothing is said twice.
nlohmann::json summary_check_json(const Model& model, const CheckReport& report);

/// One obstacle as summary.json and viewer.html write it: {"type", "center", "radius"} for a
/// circle, {"type", "points"} otherwise (metres).
nlohmann::json obstacle_json(const Obstacle& obstacle);

/// summary.json's `obstacle_geometry` read back (none when the key is absent), for the figures and
/// the viewer of a run folder without scene.yaml. The file may come from someone else: the list
/// must be an array of at most kMaxObstaclesListed objects as obstacle_json() writes them, each
/// checked as a scene's obstacle is (check_obstacle: finite numbers, a radius > 0, a polygon of at
/// least 3 points, convex, counter-clockwise). Throws std::invalid_argument naming the element:
/// "obstacle_geometry[0].points: expected at least 3 points, got 0".
std::vector<Obstacle> read_summary_obstacles(const nlohmann::json& summary);

/// summary.json's `radii` read back (empty when the key is absent): an array of at most
/// kMaxFollowersWithRadii numbers, each finite and > 0. Throws std::invalid_argument ("radii[2]:
/// expected a finite number > 0, got -1").
std::vector<double> read_summary_radii(const nlohmann::json& summary);

/// Writes `summary` to `path` atomically (pretty-printed).
void write_summary(const std::filesystem::path& path, const nlohmann::json& summary);

}  // namespace ptnsb
