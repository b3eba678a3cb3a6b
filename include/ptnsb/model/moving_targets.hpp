#pragma once
/// Targets that move besides the leader: formation offsets delta_i(t) that change with time (a
/// schedule of shapes, or formulas of t and i), and a leader that replays a recorded path
/// (docs/scenes.md, "Formations that change shape" and "A leader from data").
#include <string>
#include <vector>

#include "ptnsb/geometry/vec2.hpp"

namespace ptnsb {

/// The derivative of a smooth scalar function f at t by the five-point central difference of f
/// itself (never of sampled values): (f(t-2h) - 8 f(t-h) + 8 f(t+h) - f(t+2h)) / (12 h) with
/// h = 2^-10 s. Its truncation error is h^4 |f^(5)| / 30, about 3e-14 |f^(5)|; its round-off
/// about eps (1.5 |f| + 0.75 |t f'|) / h, about 3.4e-13 |f| + 1.7e-13 |t f'| (eps = 2.2e-16, the
/// rounding of f's values and of t +- h). A kink of f (abs, min, if) within 2h of t gives a mean
/// of the two slopes there. muparser has no symbolic derivative; this is how the offsets'
/// formulas are differentiated for (7)'s feed-forward.
template <class Function>
double central_derivative(Function&& f, double t) {
  constexpr double h = 1.0 / 1024;  // a power of two: t +- h and t +- 2h round as t does
  return (f(t - 2 * h) - 8 * f(t - h) + 8 * f(t + h) - f(t + 2 * h)) / (12 * h);
}

/// One shape of a schedule: every follower's offset, in follower order, from `time` on. The
/// change from the shape before takes `over` seconds from `time`, along the quintic smoothstep
/// s(x) = 10 x^3 - 15 x^4 + 6 x^5 (s' and s'' vanish at both ends, so delta_i is C2).
struct ShapeKey {
  double time = 0;
  double over = 0;  ///< seconds of the blend from the shape before (0 for the first shape)
  std::vector<Vec2> shape;
};

/// delta_i(t) from a schedule of shapes: the first shape until the second's time, the blend to
/// each next one over its `over` seconds, the last shape after. compile() checks that the times
/// increase, that blends end before the next one begins, and that every shape has one offset per
/// follower. Pure, so it may be shared by runs in several threads.
struct OffsetSchedule {
  std::vector<ShapeKey> keys;  ///< empty: no schedule
  bool empty() const { return keys.empty(); }
  /// delta_i(t).
  Vec2 offset(int i, double t) const;
  /// delta_i'(t), the exact derivative of the blend.
  Vec2 rate(int i, double t) const;
  /// The largest |delta_i'| of follower i's blends: 15/8 |jump| / over, over every blend.
  double max_rate(int i) const;
};

/// How a recorded path is read between its samples.
enum class PathInterpolation {
  linear,  ///< straight segments: u_L is each segment's slope (piecewise constant)
  cubic,   ///< the natural cubic spline through the samples: u_L continuous
};

/// A leader's recorded path p_L(t): samples (t_k, x_k, y_k), t strictly increasing, all finite.
/// Before the first sample the leader is at the first point, after the last at the last (u_L = 0
/// there). Pure, so it may be shared by runs in several threads.
class RecordedPath {
 public:
  /// Throws std::invalid_argument if there are fewer than 2 samples, the sizes differ, a value is
  /// not finite or the times do not increase (the scene loader refuses those first, with the file,
  /// line and column).
  RecordedPath(std::vector<double> times, std::vector<Vec2> points, PathInterpolation how,
               std::string file = {});

  /// p_L(t).
  Vec2 position(double t) const;
  /// u_L(t) = p_L'(t); on a knot of a linear path, the slope of the segment that starts there.
  Vec2 velocity(double t) const;
  /// sup_t |u_L,x| and sup_t |u_L,y| (componentwise; exact for both interpolations).
  Vec2 max_abs_velocity() const;
  /// sup_t |u_L| (exact for linear; for cubic the largest of the knots and each piece's extremum).
  double max_speed() const;

  const std::vector<double>& times() const { return times_; }
  const std::vector<Vec2>& points() const { return points_; }
  PathInterpolation interpolation() const { return how_; }
  /// The file it was read from, as the scene wrote it ("" when built in code).
  const std::string& file() const { return file_; }

 private:
  std::size_t segment(double t) const;  // k with t_k <= t < t_{k+1}, clamped to the pieces
  std::vector<double> times_;
  std::vector<Vec2> points_;
  std::vector<Vec2> second_;  // the cubic spline's second derivatives at the knots
  PathInterpolation how_;
  std::string file_;
};

}  // namespace ptnsb
