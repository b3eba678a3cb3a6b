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
  /// l_i of a robot that turns (docs/robots.md), 0 for a point robot: the disc of radius r_i is
  /// then drawn l_i behind the controlled point, with a nose along its heading.
  std::vector<double> lookaheads;
  /// The info panel and the legend stacked down the left side, beside the scene, instead of in
  /// the top corners over it (render/text_overlay.hpp, place_panels()).
  bool panels_in_column = false;
  /// RenderOptions::way_follower: the legend names the follower whose planned way is drawn.
  int way_follower = -1;
  int follower_count() const { return static_cast<int>(radii.size()); }
};

/// One simulated instant as the renderer sees it.
struct FrameState {
  double time = 0;
  /// The point the law controls: p_i for a point robot, q_i = p_i + l_i (cos theta_i, sin
  /// theta_i) for one that turns (State::position).
  std::vector<Vec2> positions;
  std::vector<double> headings;  ///< theta_i (rad), read only where FrameScene::lookaheads > 0
  Vec2 leader{0, 0};             ///< p_L
  /// delta_i(t) when the formation changes shape (State::offset); empty: FrameScene::offsets.
  std::vector<Vec2> offsets;
  double max_formation_error = 0;  ///< max_i |positions_i - p_L - delta_i|
  long contact_count = 0;          ///< contacts begun so far
  /// RenderOptions::way_follower's planned way: the corners still ahead of it (ways.csv's rows of
  /// this time), nearest first; empty when it heads straight for its target (or none is drawn).
  int way_follower = -1;
  std::vector<Vec2> way;
};

/// One point of an agent's trail: the recorder keeps one whenever the agent has moved half a
/// pixel since its last, on every simulation step (not only at frame times).
struct TrailPoint {
  int agent = 0;  ///< follower index, or kLeader (-1) for the leader
  double time = 0;
  Vec2 position{0, 0};  ///< the disc's centre: p_i, also for a robot that turns (its body)
};

/// A frame request travelling from the simulation thread to the worker.
struct FrameRequest {
  long first_index = 0;  ///< PNG frame number
  int repeat = 0;        ///< PNG frames first_index .. first_index + repeat - 1 show this image
  int video_repeat = 0;  ///< video frames that show this image (the video has its own rate)
  FrameState state;
  std::vector<Vec2> new_contact_points;      ///< contacts begun since the previous request
  std::vector<TrailPoint> new_trail_points;  ///< trail points since the previous request
};

}  // namespace ptnsb::render
