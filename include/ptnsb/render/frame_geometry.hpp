#pragma once
/// Turns one frame's data into coloured triangles in pixel coordinates (pure CPU, no OpenGL).
#include <deque>
#include <vector>

#include "ptnsb/render/camera.hpp"
#include "ptnsb/render/frame.hpp"
#include "ptnsb/render/palette.hpp"

namespace ptnsb::render {

/// The shortest nose (heading marker) of a robot that turns, from its disc's centre, in pixels
/// at 720 rows (scaled with the image height): a disc smaller than that gets a nose that sticks
/// out of it, so that its heading shows at any zoom.
inline constexpr double kMinNosePixels = 8;

/// A vertex in pixel coordinates (see Camera) with a straight-alpha colour.
struct Vertex {
  float x = 0, y = 0;
  Colour colour;
};

/// Triangles (three vertices each) drawn in order, blended "over" the previous ones.
///
/// Anti-aliasing without multisampling (which costs llvmpipe ~5x per frame): discs, rings and
/// lines get a fringe `feather` pixels wide, centred on their true edge, whose alpha falls
/// linearly to 0. The shape's edge (alpha 1/2) stays where the geometry says; pixels more than
/// feather/2 inside are exactly the shape's colour.
struct Mesh {
  std::vector<Vertex> vertices;
  double feather = 1.0;  ///< pixels; 0 = hard edges
  void clear() { vertices.clear(); }
  void triangle(Vec2 a, Vec2 b, Vec2 c, Colour colour);
  void quad(Vec2 a, Vec2 b, Vec2 c, Vec2 d, Colour colour);  ///< a b c d in order around
  /// A quad whose edge a-b has colour `cab` and edge c-d colour `ccd` (a b c d in order).
  void quad(Vec2 a, Vec2 b, Vec2 c, Vec2 d, Colour cab, Colour ccd);
  void disc(Vec2 centre, double radius, Colour colour);
  void ring(Vec2 centre, double inner, double outer, Colour colour);
  /// A segment of `width` pixels with colours `ca` at a and `cb` at b.
  void line(Vec2 a, Vec2 b, double width, Colour ca, Colour cb);
  void line(Vec2 a, Vec2 b, double width, Colour colour) { line(a, b, width, colour, colour); }
  /// A polyline of `width` pixels through `points`, point k in `colours[k]`: consecutive pieces
  /// share their ends (the normal at a point is the mean of its two segments'), so a line of many
  /// short segments, a trail, has no gaps at its joints.
  void polyline(const std::vector<Vec2>& points, const std::vector<Colour>& colours, double width);
};

/// Past positions kept for the trails: one polyline per agent, oldest first, with a point
/// wherever the agent had moved half a pixel (FrameRecorder feeds them every step).
struct Trails {
  struct Point {
    double time = 0;
    Vec2 position{0, 0};
  };
  std::vector<std::deque<Point>> followers;  ///< by follower index
  std::deque<Point> leader;
};

/// Appends the world layer of a frame to `mesh`, in drawing order: activation rings, trails,
/// edges, formation targets, follower discs (true radius r_i), the leader marker and a red dot at
/// every contact point so far. Each trail runs from its oldest point to the agent's disc now.
/// Rings, edges and targets are about the point the law controls (FrameState::positions); a robot
/// that turns (FrameScene::lookaheads > 0) has its disc about its body p_i instead, with a nose
/// along its heading and a dot at its controlled point q_i.
/// What the world layer draws besides the agents (RenderOptions' settings of the same names).
struct WorldLayerDef {
  double trail_seconds = 2;  ///< trails fade out over this long; 0: no trails
  bool show_rings = true;    ///< the activation ring of radius R about each follower
  bool show_edges = true;    ///< the graph's edges, sender -> receiver
};

void build_world_layer(const FrameScene& scene, const FrameState& state, const Trails& trails,
                       const std::vector<Vec2>& contact_points, const Camera& camera,
                       const WorldLayerDef& layer, Mesh& mesh);

}  // namespace ptnsb::render
