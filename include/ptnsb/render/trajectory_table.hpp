#pragma once
/// Reading the run's trajectory.csv back for the figures.
#include <filesystem>
#include <vector>

#include "ptnsb/model/types.hpp"

namespace ptnsb::render {

/// One row of trajectory.csv:
/// t,agent,x,y,u_x,u_y,phat_x,phat_y,formation_error,nearest_distance,conflict[,heading,body_x,
/// body_y]
struct TrajectoryRow {
  Vec2 position{0, 0};  ///< x, y: the point the law controls (q_i for a robot that turns)
  Vec2 input{0, 0};
  Vec2 estimate{0, 0};
  double formation_error = 0;
  double nearest_distance = 0;
  bool conflict = false;
  /// With the robot columns (robots that turn, docs/robots.md): theta_i and the body's axle
  /// point p_i; without them 0 and `position`.
  double heading = 0;
  Vec2 body{0, 0};
};

/// The whole file: agent 0 is the leader, 1..N the followers; every recorded step has one row
/// per agent, consecutive, agents in order.
struct TrajectoryTable {
  std::vector<double> times;        ///< one per recorded step
  int agent_count = 0;              ///< N + 1
  std::vector<TrajectoryRow> rows;  ///< times.size() * agent_count, step-major
  bool robot_columns = false;       ///< the file had heading, body_x, body_y
  const TrajectoryRow& at(std::size_t step, int agent) const {
    return rows[step * static_cast<std::size_t>(agent_count) + static_cast<std::size_t>(agent)];
  }
  int follower_count() const { return agent_count - 1; }
};

/// The file as csv::TrajectoryReader (ptnsb/base/csv_reader.hpp) reads it, the viewer's reader too.
/// Throws RenderError ("figures: trajectory.csv line 12: ...") on a file that is not valid there:
/// missing, a wrong header, a malformed or non-finite number, a blank line, agents out of order,
/// an incomplete step.
TrajectoryTable read_trajectory_csv(const std::filesystem::path& file);

}  // namespace ptnsb::render
