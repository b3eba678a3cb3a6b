#include "ptnsb/render/frame_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "ptnsb/model/model.hpp"

namespace ptnsb::render {
namespace {

Vertex vertex(const Vec2& p, Colour colour) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), colour};
}

/// Enough segments that the polygon's edge is within ~0.1 pixel of the true circle.
int segments_for(double radius_pixels) {
  const int n =
      static_cast<int>(std::ceil(std::numbers::pi / std::sqrt(0.2 / std::max(radius_pixels, 1.0))));
  return std::clamp(n, 12, 256);
}

std::uint8_t scaled_alpha(Colour colour, double factor) {
  return static_cast<std::uint8_t>(std::clamp(colour.a * factor, 0.0, 255.0));
}

Vec2 leader_or_follower(const FrameState& state, int index) {
  return index == kLeader ? state.leader : state.positions[static_cast<std::size_t>(index)];
}

/// Follower i's lookahead l_i: 0 for a point robot (and for a scene that lists none).
double lookahead_of(const FrameScene& scene, std::size_t i) {
  return i < scene.lookaheads.size() ? scene.lookaheads[i] : 0.0;
}

/// The centre of follower i's disc: its body's axle point p_i = q_i - l_i (cos theta_i, sin
/// theta_i) for a robot that turns, the state's position itself for a point robot (so that its
/// frames are drawn from exactly the same numbers as before robots turned).
Vec2 disc_centre(const FrameScene& scene, const FrameState& state, std::size_t i) {
  const double l = lookahead_of(scene, i);
  if (!(l > 0) || i >= state.headings.size()) return state.positions[i];
  return state.positions[i] - l * heading_vector(state.headings[i]);
}

}  // namespace

void Mesh::triangle(Vec2 a, Vec2 b, Vec2 c, Colour colour) {
  vertices.push_back(vertex(a, colour));
  vertices.push_back(vertex(b, colour));
  vertices.push_back(vertex(c, colour));
}

void Mesh::quad(Vec2 a, Vec2 b, Vec2 c, Vec2 d, Colour colour) {
  triangle(a, b, c, colour);
  triangle(a, c, d, colour);
}

void Mesh::quad(Vec2 a, Vec2 b, Vec2 c, Vec2 d, Colour cab, Colour ccd) {
  vertices.push_back(vertex(a, cab));
  vertices.push_back(vertex(b, cab));
  vertices.push_back(vertex(c, ccd));
  vertices.push_back(vertex(a, cab));
  vertices.push_back(vertex(c, ccd));
  vertices.push_back(vertex(d, ccd));
}

void Mesh::disc(Vec2 centre, double radius, Colour colour) {
  const int n = segments_for(radius);
  const double half = 0.5 * std::min(feather, radius);
  const double core = radius - half;
  const Colour clear = colour.with_alpha(0);
  Vec2 u_previous(1, 0);
  for (int k = 1; k <= n; ++k) {
    const double angle = 2 * std::numbers::pi * k / n;
    const Vec2 u(std::cos(angle), std::sin(angle));
    triangle(centre, centre + core * u_previous, centre + core * u, colour);
    if (half > 0)
      quad(centre + core * u, centre + core * u_previous, centre + (radius + half) * u_previous,
           centre + (radius + half) * u, colour, clear);
    u_previous = u;
  }
}

void Mesh::ring(Vec2 centre, double inner, double outer, Colour colour) {
  const int n = segments_for(outer);
  const double half = 0.5 * std::min(feather, outer - inner);
  const Colour clear = colour.with_alpha(0);
  for (int k = 0; k < n; ++k) {
    const double a0 = 2 * std::numbers::pi * k / n;
    const double a1 = 2 * std::numbers::pi * (k + 1) / n;
    const Vec2 u0(std::cos(a0), std::sin(a0)), u1(std::cos(a1), std::sin(a1));
    const double i = inner + half, o = outer - half;
    quad(centre + i * u0, centre + o * u0, centre + o * u1, centre + i * u1, colour);
    if (half > 0) {
      quad(centre + o * u1, centre + o * u0, centre + (outer + half) * u0,
           centre + (outer + half) * u1, colour, clear);
      quad(centre + i * u0, centre + i * u1, centre + (inner - half) * u1,
           centre + (inner - half) * u0, colour, clear);
    }
  }
}

void Mesh::line(Vec2 a, Vec2 b, double width, Colour ca, Colour cb) {
  const Vec2 d = b - a;
  const double length = d.norm();
  if (!(length > 1e-9)) return;
  const Vec2 unit_normal = Vec2(-d.y(), d.x()) / length;
  // Thin lines keep their total ink: the solid core shrinks, the fringe is `feather` wide.
  const double core = std::max(0.0, width - feather);
  const double outer = 0.5 * width + 0.5 * feather;
  const Vec2 n = unit_normal * (0.5 * core), m = unit_normal * outer;
  vertices.push_back(vertex(a - n, ca));
  vertices.push_back(vertex(b - n, cb));
  vertices.push_back(vertex(b + n, cb));
  vertices.push_back(vertex(a - n, ca));
  vertices.push_back(vertex(b + n, cb));
  vertices.push_back(vertex(a + n, ca));
  if (feather > 0) {
    const Colour ca0 = ca.with_alpha(0), cb0 = cb.with_alpha(0);
    for (const double side : {1.0, -1.0}) {
      const Vec2 a_in = a + side * n, b_in = b + side * n;
      const Vec2 a_out = a + side * m, b_out = b + side * m;
      vertices.push_back(vertex(a_in, ca));
      vertices.push_back(vertex(b_in, cb));
      vertices.push_back(vertex(b_out, cb0));
      vertices.push_back(vertex(a_in, ca));
      vertices.push_back(vertex(b_out, cb0));
      vertices.push_back(vertex(a_out, ca0));
    }
  }
}

void Mesh::polyline(const std::vector<Vec2>& points, const std::vector<Colour>& colours,
                    double width) {
  const std::size_t n = points.size();
  if (n < 2 || colours.size() != n) return;
  // Unit normal of each segment (a zero-length one takes its predecessor's), then at each point
  // the mean of the two around it.
  std::vector<Vec2> segment(n - 1, Vec2(0, 1));
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const Vec2 d = points[k + 1] - points[k];
    const double length = d.norm();
    segment[k] = length > 1e-9 ? Vec2(-d.y() / length, d.x() / length)
                               : (k > 0 ? segment[k - 1] : Vec2(0, 1));
  }
  std::vector<Vec2> normal(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 a = segment[k == 0 ? 0 : k - 1], b = segment[k + 1 < n ? k : n - 2];
    const Vec2 mean = a + b;
    // A miter of at most twice the width, so that a sharp turn does not spike.
    const double length = mean.norm();
    normal[k] =
        length > 1e-9 ? Vec2(mean / length / std::max(0.5, std::sqrt(0.5 * (1 + a.dot(b))))) : a;
  }
  const double core = std::max(0.0, width - feather);
  const double outer = 0.5 * width + 0.5 * feather;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const Vec2 a = points[k], b = points[k + 1];
    const Vec2 na = normal[k] * (0.5 * core), nb = normal[k + 1] * (0.5 * core);
    const Colour ca = colours[k], cb = colours[k + 1];
    quad(a - na, b - nb, b + nb, a + na, ca, cb);
    if (feather > 0) {
      const Vec2 ma = normal[k] * outer, mb = normal[k + 1] * outer;
      const Colour ca0 = ca.with_alpha(0), cb0 = cb.with_alpha(0);
      for (const double side : {1.0, -1.0}) {
        vertices.push_back(vertex(a + side * na, ca));
        vertices.push_back(vertex(b + side * nb, cb));
        vertices.push_back(vertex(b + side * mb, cb0));
        vertices.push_back(vertex(a + side * na, ca));
        vertices.push_back(vertex(b + side * mb, cb0));
        vertices.push_back(vertex(a + side * ma, ca0));
      }
    }
  }
}

void build_world_layer(const FrameScene& scene, const FrameState& state, const Trails& trails,
                       const std::vector<Vec2>& contact_points, const Camera& camera,
                       const WorldLayerDef& layer, Mesh& mesh) {
  const double trail_seconds = layer.trail_seconds;
  const int n = scene.follower_count();
  const double s = camera.scale;
  // Pixel sizes of the decorations grow gently with the image, so 4K frames stay readable.
  const double unit = std::max(1.0, camera.height / 720.0);
  auto colour_of = [n](int i) { return follower_colour(i, n); };

  // Obstacles first, under everything: filled discs and convex polygons, segments as bars of
  // Box2D's skin width (at least 2 pixels).
  for (const Obstacle& o : scene.obstacles) {
    switch (o.shape) {
      case ObstacleShape::circle:
        mesh.disc(camera.to_pixel(o.center), o.radius * s, kObstacleColour);
        break;
      case ObstacleShape::segment:
        mesh.line(camera.to_pixel(o.points[0]), camera.to_pixel(o.points[1]),
                  std::max(2 * unit, 2 * kPolygonSkin * s), kObstacleColour);
        break;
      case ObstacleShape::polygon: {
        const Vec2 first = camera.to_pixel(o.points[0]);
        for (std::size_t k = 1; k + 1 < o.points.size(); ++k) {
          mesh.triangle(first, camera.to_pixel(o.points[k]), camera.to_pixel(o.points[k + 1]),
                        kObstacleColour);
        }
        for (std::size_t k = 0; k < o.points.size(); ++k) {  // anti-aliased outline
          mesh.line(camera.to_pixel(o.points[k]),
                    camera.to_pixel(o.points[(k + 1) % o.points.size()]), 1.0, kObstacleColour);
        }
        break;
      }
    }
  }

  if (layer.show_rings) {
    for (int i = 0; i < n; ++i) {
      const Vec2 c = camera.to_pixel(state.positions[static_cast<std::size_t>(i)]);
      const double r = scene.activation_radius * s;
      mesh.ring(c, r - 0.75 * unit, r + 0.75 * unit, colour_of(i).with_alpha(90));
    }
  }

  // Trails: one polyline per agent through its points (kept at the simulation's resolution,
  // half a pixel apart) to where it is now, alpha rising from 0 (oldest) to 0.8 (now).
  if (trail_seconds > 0) {
    auto alpha_of = [&](double t) {
      return std::clamp(1.0 - (state.time - t) / trail_seconds, 0.0, 1.0) * 0.8;
    };
    std::vector<Vec2> points;
    std::vector<Colour> colours;
    auto polyline = [&](const std::deque<Trails::Point>& line, const Vec2& now, Colour c) {
      points.clear();
      colours.clear();
      for (const Trails::Point& p : line) {
        points.push_back(camera.to_pixel(p.position));
        colours.push_back(c.with_alpha(scaled_alpha(c, alpha_of(p.time))));
      }
      points.push_back(camera.to_pixel(now));
      colours.push_back(c.with_alpha(scaled_alpha(c, alpha_of(state.time))));
      mesh.polyline(points, colours, 2 * unit);
    };
    for (int i = 0; i < n && static_cast<std::size_t>(i) < trails.followers.size(); ++i) {
      const auto fi = static_cast<std::size_t>(i);
      polyline(trails.followers[fi], disc_centre(scene, state, fi), colour_of(i));
    }
    polyline(trails.leader, state.leader, kLeaderColour);
  }

  // The selected follower's planned way: dashes in its colour from it through each corner ahead
  // to its target, 10 units on and 6 off along the whole line, so that it reads apart from the
  // trails and edges whatever the corners' spacing.
  if (!state.way.empty() && state.way_follower >= 0 && state.way_follower < n) {
    const auto fi = static_cast<std::size_t>(state.way_follower);
    const Colour colour = colour_of(state.way_follower).with_alpha(230);
    const double on = 10 * unit, period = 16 * unit;
    double along = 0;  // pixels of the line drawn before the current piece
    Vec2 from = camera.to_pixel(state.positions[fi]);
    for (const Vec2& corner : state.way) {
      const Vec2 to = camera.to_pixel(corner);
      const double length = (to - from).norm();
      if (length > 0) {
        const Vec2 u = (to - from) / length;
        // the dashes of the period that run over this piece, each clipped to it
        for (double start = std::floor(along / period) * period - along; start < length;
             start += period) {
          const double a = std::max(0.0, start), b = std::min(length, start + on);
          if (b > a) mesh.line(from + a * u, from + b * u, 2 * unit, colour);
        }
      }
      along += length;
      from = to;
    }
  }

  // Directed edges sender -> receiver: a thin line from the sender's rim to the receiver's rim
  // with an arrowhead at the receiver.
  if (layer.show_edges) {
    for (const Edge& edge : scene.edges) {
      if (edge.receiver < 0 || edge.receiver >= n || edge.sender < kLeader || edge.sender >= n)
        continue;
      const Vec2 a = camera.to_pixel(leader_or_follower(state, edge.sender));
      const Vec2 b = camera.to_pixel(leader_or_follower(state, edge.receiver));
      const Vec2 d = b - a;
      const double length = d.norm();
      const double ra = edge.sender == kLeader
                            ? 6 * unit
                            : scene.radii[static_cast<std::size_t>(edge.sender)] * s;
      const double rb = scene.radii[static_cast<std::size_t>(edge.receiver)] * s;
      const double head = 9 * unit;
      if (length <= ra + rb + head) continue;
      const Vec2 u = d / length;
      const Vec2 start = a + ra * u, tip = b - rb * u, base = tip - head * u;
      const Vec2 side(-u.y(), u.x());
      mesh.line(start, base, 1.5 * unit, kEdgeColour);
      mesh.triangle(tip, base + 0.45 * head * side, base - 0.45 * head * side, kEdgeColour);
    }
  }

  // Formation targets p_L + delta_i: a small cross in the follower's colour (the shape of this
  // time when the formation changes shape).
  const std::vector<Vec2>& offsets = state.offsets.empty() ? scene.offsets : state.offsets;
  for (int i = 0; i < n; ++i) {
    const Vec2 c = camera.to_pixel(state.leader + offsets[static_cast<std::size_t>(i)]);
    const double h = 6 * unit;
    const Colour colour = colour_of(i).with_alpha(200);
    mesh.line(c - Vec2(h, h), c + Vec2(h, h), 1.5 * unit, colour);
    mesh.line(c - Vec2(h, -h), c + Vec2(h, -h), 1.5 * unit, colour);
  }

  // Followers: a filled disc of the true radius with a thin darker rim (drawn inside the disc,
  // so the covered area is exactly radius r_i). A robot that turns has its disc about its body
  // p_i, a nose from the centre to the rim along its heading (dark, so that it reads on every
  // follower colour) and a dot at the point the law steers, q_i, white in a dark ring so that it
  // shows on the nose and on the disc alike; each is drawn with its own disc, so that a follower
  // on top hides the nose of one beneath.
  for (int i = 0; i < n; ++i) {
    const auto fi = static_cast<std::size_t>(i);
    const Vec2 body = disc_centre(scene, state, fi);
    const Vec2 c = camera.to_pixel(body);
    const double r = scene.radii[fi] * s;
    const Colour colour = colour_of(i);
    mesh.disc(c, r, colour);
    if (r > 6 * unit) {
      const Colour rim{static_cast<std::uint8_t>(colour.r * 0.6),
                       static_cast<std::uint8_t>(colour.g * 0.6),
                       static_cast<std::uint8_t>(colour.b * 0.6), 255};
      mesh.ring(c, r - 1.5 * unit, r, rim);
    }
    if (lookahead_of(scene, fi) > 0 && fi < state.headings.size()) {
      // To the rim, and at least kMinNosePixels from the centre: on a disc of a few pixels (the
      // paper-unicycle's at the default camera, about 4) a nose inside it would not show.
      const Vec2 rim_point =
          camera.to_pixel(body + scene.radii[fi] * heading_vector(state.headings[fi]));
      const Vec2 nose_end = r >= kMinNosePixels * unit || r <= 0
                                ? rim_point
                                : c + (rim_point - c) * (kMinNosePixels * unit / r);
      mesh.line(c, nose_end, std::clamp(0.2 * r, 1.5 * unit, 3 * unit), kNoseColour);
      // On a disc of a few pixels a white core would hide the nose: the dot is then dark only.
      const Vec2 q = camera.to_pixel(state.positions[fi]);
      const double dot = std::clamp(0.2 * r, 1.25 * unit, 3.5 * unit);
      mesh.disc(q, dot, kNoseColour.with_alpha(230));
      if (dot > 2 * unit) mesh.disc(q, dot - unit, Colour{255, 255, 255, 255});
    }
  }

  // Leader: a dark diamond with a white core, fixed pixel size.
  {
    const Vec2 c = camera.to_pixel(state.leader);
    const double h = 9 * unit;
    mesh.quad(c + Vec2(0, -h), c + Vec2(h, 0), c + Vec2(0, h), c + Vec2(-h, 0), kLeaderColour);
    const double k = 3.5 * unit;
    mesh.quad(c + Vec2(0, -k), c + Vec2(k, 0), c + Vec2(0, k), c + Vec2(-k, 0),
              Colour{255, 255, 255, 255});
  }

  // Contacts so far: red dots with a dark outline.
  for (const Vec2& point : contact_points) {
    const Vec2 c = camera.to_pixel(point);
    mesh.disc(c, 5 * unit, Colour{90, 0, 0, 255});
    mesh.disc(c, 3.8 * unit, kContactColour);
  }
}

}  // namespace ptnsb::render
