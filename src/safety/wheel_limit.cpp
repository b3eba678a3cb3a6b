#include "ptnsb/safety/wheel_limit.hpp"

#include <algorithm>
#include <cmath>

namespace ptnsb {

WheelLimit::WheelLimit(const Robot& robot, const Vec2& heading)
    : limited_(robot.wheel_limited()), max_wheel_speed_(robot.max_wheel_speed) {
  if (!limited_) return;
  along_ = heading;
  across_ = Vec2(-heading.y(), heading.x()) * (robot.wheel_base / (2 * robot.lookahead));
  const double l = robot.lookahead, b = robot.wheel_base, v_w = robot.max_wheel_speed;
  across_corner_ = 2 * l * v_w / b;
  farthest_corner_ = v_w * std::max(1.0, 2 * l / b);
  max_turn_rate_ = 2 * v_w / b;
}

double WheelLimit::wheel_speed(const Vec2& u) const {
  if (!limited_) return 0;
  return std::abs(along_.dot(u)) + std::abs(across_.dot(u));
}

double WheelLimit::usage(const Vec2& u) const {
  return limited_ ? wheel_speed(u) / max_wheel_speed_ : 0.0;
}

std::array<HalfPlane, 4> WheelLimit::sides() const {
  // s_a along.u + s_c across.u <= V_w for each pair of signs, as unit normals:
  // -(s_a along + s_c across).u / |.| >= -V_w / |.|. Scale-free: no 1 / V_w that a vast limit
  // would underflow.
  std::array<HalfPlane, 4> out;
  int k = 0;
  for (const double s_a : {1.0, -1.0}) {
    for (const double s_c : {1.0, -1.0}) {
      const Vec2 outward = s_a * along_ + s_c * across_;
      const double length = outward.norm();
      out[k++] = {-outward / length, -max_wheel_speed_ / length};
    }
  }
  return out;
}

Vec2 WheelLimit::scale_into(const Vec2& u) const {
  const double r = usage(u);
  return r > 1 ? Vec2(u / r) : u;
}

Vec2 WheelLimit::saturate_with_priority(const Vec2& avoidance, const Vec2& total) const {
  if (!(usage(total) > 1)) return total;
  if (usage(avoidance) >= 1) return scale_into(avoidance);
  // usage() is convex and piecewise linear: below 1 at s = 0, above at s = 1, so it crosses 1
  // once. Bisection to round-off, kept on the inside.
  const Vec2 formation = total - avoidance;
  double inside = 0, outside = 1;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (inside + outside);
    (usage(avoidance + mid * formation) <= 1 ? inside : outside) = mid;
  }
  return avoidance + inside * formation;
}

}  // namespace ptnsb
