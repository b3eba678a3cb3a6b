#pragma once
// The obstacle checks of check_scene() (docs/obstacles.md, "The check"): targets inside
// obstacles and doorways narrower than the formation along the leader's path, and the gaps on
// the way that R closes.
#include "checks/leader_path.hpp"
#include "ptnsb/checks/assumptions.hpp"

namespace ptnsb::detail {

// Targets inside obstacles and narrow doorways: report.blocked_targets, report.narrow_doorways
// and their findings. `path` covers the run.
void check_obstacles(const Model& m, const LeaderPath& path, CheckReport& report);

// Gaps narrower than 2R on the way of the followers and the leader: report.gaps_closed_by_zone,
// report.impassable_gaps and their findings.
void check_gaps(const Model& m, const LeaderPath& path, CheckReport& report);

// Whether `obstacle` reaches into the open segment (from, to): the doorway test's "no nearer
// obstacle crosses the line" (also the brute-force reference of tests/obstacle_check_grid_test).
bool crosses(const Obstacle& obstacle, const Vec2& from, const Vec2& to);

}  // namespace ptnsb::detail
