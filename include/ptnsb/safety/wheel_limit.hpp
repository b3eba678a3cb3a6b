#pragma once
/// A differential-drive robot's wheel limit in the space of the law's velocities u of its
/// controlled point (docs/robots.md). With v = e.u and omega = e_perp.u / l (e the heading), the
/// rims turn at v +- omega b / 2, and |v| + |omega| b / 2 <= V_w is the rhombus
///   |e.u| / V_w + |e_perp.u| b / (2 l V_w) <= 1,
/// rotated with the heading: half-diagonals V_w along e and 2 l V_w / b across it. It takes the
/// place of the speed disk in the safety layer's 2-variable program (as four half-planes).
#include <array>

#include "ptnsb/model/model.hpp"
#include "ptnsb/safety/safe_velocity.hpp"

namespace ptnsb {

class WheelLimit {
 public:
  /// The limit of `robot` heading along the unit vector `heading`; not limited() unless the robot
  /// is diff_drive with a finite max_wheel_speed. The corners do not depend on the heading.
  explicit WheelLimit(const Robot& robot, const Vec2& heading = Vec2(1, 0));

  bool limited() const { return limited_; }
  /// The rhombus's corner across the heading, 2 l V_w / b (m/s): the fastest a turn on the spot
  /// moves the controlled point (infinite when not limited()).
  double across_corner() const { return across_corner_; }
  /// The farther corner, V_w max(1, 2 l / b) (m/s): the fastest the controlled point moves at all.
  double farthest_corner() const { return farthest_corner_; }
  /// omega at the corner across, 2 V_w / b (rad/s): the fastest turn (infinite when not limited()).
  double max_turn_rate() const { return max_turn_rate_; }
  /// (|v| + |omega| b / 2) / V_w for the velocity u of the controlled point: <= 1 within the
  /// limit (0 when not limited()).
  double usage(const Vec2& u) const;
  /// The rim speed |v| + |omega| b / 2 that u asks of the faster wheel (m/s).
  double wheel_speed(const Vec2& u) const;
  /// The rhombus's four sides as half-planes n.u >= offset (unit normals).
  std::array<HalfPlane, 4> sides() const;
  /// u scaled towards 0 into the rhombus when it is outside (u itself otherwise).
  Vec2 scale_into(const Vec2& u) const;
  /// The speed limit's rule within the rhombus: avoidance keeps its priority, as
  /// saturate_with_priority() in the disk: if the avoidance part alone is outside, it scaled into
  /// the rhombus; else avoidance + s (total - avoidance) for the largest s in [0, 1] inside.
  Vec2 saturate_with_priority(const Vec2& avoidance, const Vec2& total) const;

 private:
  bool limited_ = false;
  Vec2 along_{1, 0}, across_{0, 1};  // e and e_perp b / (2 l): wheel_speed = |along.u| + |across.u|
  double max_wheel_speed_ = kInfinity;
  double across_corner_ = kInfinity, farthest_corner_ = kInfinity, max_turn_rate_ = kInfinity;
};

}  // namespace ptnsb
