#pragma once
/// summary.json: the run's verdict in numbers, with field names scripts rely on (docs/outputs.md).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/checks/run_metrics.hpp"

namespace ptnsb {

/// Scenes up to this size list every follower's radius in the summary ("radii").
inline constexpr int kMaxFollowersWithRadii = 1000;
/// Scenes with up to this many obstacles list them in the summary ("obstacle_geometry": type,
/// center and radius, or points), so that Fig. 2 can draw them from the run directory alone.
inline constexpr std::size_t kMaxObstaclesListed = 2000;

/// The summary as JSON. Fields that a run did not reach (e.g. the error at t0 + 3T of a run
/// stopped earlier) are null.
nlohmann::json make_summary(const Model& model, const RunMetrics& metrics, const RunEnd& end,
                            const std::vector<Finding>& findings);

/// Writes `summary` to `path` atomically (pretty-printed).
void write_summary(const std::filesystem::path& path, const nlohmann::json& summary);

}  // namespace ptnsb
