#pragma once
/// The data a frame is drawn from, copied out of the simulation's snapshots.
#include <string>
#include <vector>

#include "ptnsb/geometry/obstacle.hpp"
#include "ptnsb/model/graph.hpp"
#include "ptnsb/model/types.hpp"

namespace ptnsb::render {

/// What does not change during a run: copied once from the Model when recording starts.
struct FrameScene {
  std::string title;
  std::vector<std::string> names;   ///< follower names, scene order
  std::vector<double> radii;        ///< r_i
  std::vector<Vec2> offsets;        ///< delta_i
  std::vector<Edge> edges;          ///< directed edges, sender kLeader = the leader
  double activation_radius = 0.5;   ///< R
  double t0 = 0, T = 1;             ///< prescribed-time marks are t0 + T, t0 + 2T, t0 + 3T
  double duration = 0;              ///< simulated time after t0 (timeline length)
  std::vector<Obstacle> obstacles;  ///< static obstacles, drawn first in kObstacleColour
  int follower_count() const { return static_cast<int>(radii.size()); }
};

/// One simulated instant as the renderer sees it.
struct FrameState {
  double time = 0;
  std::vector<Vec2> positions;     ///< p_i
  Vec2 leader{0, 0};               ///< p_L
  double max_formation_error = 0;  ///< max_i |p_i - p_L - delta_i|
  long contact_count = 0;          ///< contacts begun so far
};

/// A frame request travelling from the simulation thread to the worker.
struct FrameRequest {
  long first_index = 0;  ///< output frame number
  int repeat = 1;        ///< same image for frames first_index .. first_index + repeat - 1
  FrameState state;
  std::vector<Vec2> new_contact_points;  ///< contacts begun since the previous request
};

}  // namespace ptnsb::render
