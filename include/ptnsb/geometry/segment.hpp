#pragma once
/// Plane geometry of points and segments that the obstacles and the way planner share.
#include <algorithm>

#include "ptnsb/geometry/vec2.hpp"

namespace ptnsb {

/// The z component of a x b: > 0 when b turns left of a.
inline double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// The point of segment [a, b] closest to p.
inline Vec2 closest_on_segment(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return a + s * ab;
}

/// True if segments [p0, p1] and [q0, q1] cross properly (each one's ends on opposite sides of
/// the other's line).
inline bool segments_cross(const Vec2& p0, const Vec2& p1, const Vec2& q0, const Vec2& q1) {
  const double d1 = cross(p1 - p0, q0 - p0), d2 = cross(p1 - p0, q1 - p0);
  const double d3 = cross(q1 - q0, p0 - q0), d4 = cross(q1 - q0, p1 - q0);
  return ((d1 < 0) != (d2 < 0)) && ((d3 < 0) != (d4 < 0));
}

}  // namespace ptnsb
