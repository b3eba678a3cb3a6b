#pragma once
/// Turns one frame's data into coloured triangles in pixel coordinates (pure CPU, no OpenGL).
#include <deque>
#include <vector>

#include "ptnsb/render/camera.hpp"
#include "ptnsb/render/frame.hpp"
#include "ptnsb/render/palette.hpp"

namespace ptnsb::render {

/// A vertex in pixel coordinates (see Camera) with a straight-alpha colour.
struct Vertex {
  float x = 0, y = 0;
  Colour colour;
};

/// Triangles (three vertices each) drawn in order, blended "over" the previous ones.
struct Mesh {
  std::vector<Vertex> vertices;
  void clear() { vertices.clear(); }
  void triangle(Vec2 a, Vec2 b, Vec2 c, Colour colour);
  void quad(Vec2 a, Vec2 b, Vec2 c, Vec2 d, Colour colour);  ///< a b c d in order around
  void disc(Vec2 centre, double radius, Colour colour);
  void ring(Vec2 centre, double inner, double outer, Colour colour);
  /// A segment of `width` pixels with colours `ca` at a and `cb` at b.
  void line(Vec2 a, Vec2 b, double width, Colour ca, Colour cb);
  void line(Vec2 a, Vec2 b, double width, Colour colour) { line(a, b, width, colour, colour); }
};

/// Past positions kept for the trails.
struct TrailSample {
  double time = 0;
  std::vector<Vec2> positions;
  Vec2 leader{0, 0};
};

/// Appends the world layer of a frame to `mesh`, in drawing order: activation rings, trails,
/// edges, formation targets, follower discs (true radius r_i), the leader marker and a red dot at
/// every contact point so far. `trail` holds samples oldest first.
void build_world_layer(const FrameScene& scene, const FrameState& state,
                       const std::deque<TrailSample>& trail, double trail_seconds,
                       const std::vector<Vec2>& contact_points, const Camera& camera,
                       bool show_rings, bool show_edges, Mesh& mesh);

}  // namespace ptnsb::render
