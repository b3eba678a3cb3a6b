#include "ptnsb/model/moving_targets.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace ptnsb {
namespace {

// The quintic smoothstep and its derivative on [0, 1]: s(0) = 0, s(1) = 1, s' and s'' zero at
// both ends.
double smoothstep(double x) {
  return x * x * x * (10 + x * (-15 + 6 * x));
}
double smoothstep_rate(double x) {
  return 30 * x * x * (1 - x) * (1 - x);
}

// The key whose shape holds (or is being blended to) at t: the last with time <= t, else 0.
std::size_t key_at(const std::vector<ShapeKey>& keys, double t) {
  std::size_t k = 0;
  while (k + 1 < keys.size() && keys[k + 1].time <= t) ++k;
  return k;
}

}  // namespace

Vec2 OffsetSchedule::offset(int i, double t) const {
  const std::size_t k = key_at(keys, t);
  const ShapeKey& key = keys[k];
  const auto at = static_cast<std::size_t>(i);
  if (k == 0 || !(t < key.time + key.over)) return key.shape[at];
  const Vec2& from = keys[k - 1].shape[at];
  return from + smoothstep((t - key.time) / key.over) * (key.shape[at] - from);
}

Vec2 OffsetSchedule::rate(int i, double t) const {
  const std::size_t k = key_at(keys, t);
  const ShapeKey& key = keys[k];
  const auto at = static_cast<std::size_t>(i);
  if (k == 0 || !(t < key.time + key.over) || t < key.time) return Vec2::Zero();
  const Vec2& from = keys[k - 1].shape[at];
  return smoothstep_rate((t - key.time) / key.over) / key.over * (key.shape[at] - from);
}

double OffsetSchedule::max_rate(int i) const {
  double largest = 0;
  const auto at = static_cast<std::size_t>(i);
  for (std::size_t k = 1; k < keys.size(); ++k) {
    largest = std::max(
        largest, 15.0 / 8.0 * (keys[k].shape[at] - keys[k - 1].shape[at]).norm() / keys[k].over);
  }
  return largest;
}

RecordedPath::RecordedPath(std::vector<double> times, std::vector<Vec2> points,
                           PathInterpolation how, std::string file)
    : times_(std::move(times)), points_(std::move(points)), how_(how), file_(std::move(file)) {
  if (times_.size() != points_.size() || times_.size() < 2) {
    throw std::invalid_argument(
        "RecordedPath: expected at least 2 samples, as many times as points");
  }
  for (std::size_t k = 0; k < times_.size(); ++k) {
    if (!std::isfinite(times_[k]) || !points_[k].allFinite()) {
      throw std::invalid_argument("RecordedPath: sample " + std::to_string(k) + " is not finite");
    }
    if (k > 0 && !(times_[k] > times_[k - 1])) {
      throw std::invalid_argument("RecordedPath: the times do not increase at sample " +
                                  std::to_string(k));
    }
  }
  second_.assign(times_.size(), Vec2::Zero());
  if (how_ != PathInterpolation::cubic || times_.size() < 3) return;
  // The natural spline's moments M_k (M_0 = M_n = 0): the tridiagonal system
  //   h_{k-1} M_{k-1} + 2 (h_{k-1} + h_k) M_k + h_k M_{k+1} = 6 (slope_k - slope_{k-1}),
  // solved by the Thomas algorithm (diagonally dominant: no pivoting needed).
  const std::size_t n = times_.size() - 1;
  std::vector<double> diagonal(n + 1, 1.0), upper(n + 1, 0.0);
  std::vector<Vec2> rhs(n + 1, Vec2::Zero());
  for (std::size_t k = 1; k < n; ++k) {
    const double before = times_[k] - times_[k - 1], after = times_[k + 1] - times_[k];
    const Vec2 slope_change =
        (points_[k + 1] - points_[k]) / after - (points_[k] - points_[k - 1]) / before;
    const double factor = before / diagonal[k - 1];
    diagonal[k] = 2 * (before + after) - factor * upper[k - 1];
    upper[k] = after;
    rhs[k] = 6 * slope_change - factor * rhs[k - 1];
  }
  for (std::size_t k = n - 1; k >= 1; --k) {
    second_[k] = (rhs[k] - upper[k] * second_[k + 1]) / diagonal[k];
  }
}

std::size_t RecordedPath::segment(double t) const {
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const auto k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, it - times_.begin() - 1));
  return std::min(k, times_.size() - 2);
}

Vec2 RecordedPath::position(double t) const {
  if (!(t > times_.front())) return points_.front();
  if (!(t < times_.back())) return points_.back();
  const std::size_t k = segment(t);
  const double h = times_[k + 1] - times_[k];
  if (t == times_[k]) return points_[k];  // exactly the sample
  const double b = (t - times_[k]) / h, a = 1 - b;
  Vec2 p = a * points_[k] + b * points_[k + 1];
  if (how_ == PathInterpolation::cubic) {
    p += ((a * a * a - a) * second_[k] + (b * b * b - b) * second_[k + 1]) * (h * h / 6);
  }
  return p;
}

Vec2 RecordedPath::velocity(double t) const {
  if (!(t >= times_.front()) || !(t < times_.back())) return Vec2::Zero();
  const std::size_t k = segment(t);
  const double h = times_[k + 1] - times_[k];
  Vec2 u = (points_[k + 1] - points_[k]) / h;
  if (how_ == PathInterpolation::cubic) {
    const double b = (t - times_[k]) / h, a = 1 - b;
    u += (-(3 * a * a - 1) * second_[k] + (3 * b * b - 1) * second_[k + 1]) * (h / 6);
  }
  return u;
}

Vec2 RecordedPath::max_abs_velocity() const {
  Vec2 largest = Vec2::Zero();
  for (std::size_t k = 0; k + 1 < times_.size(); ++k) {
    const double h = times_[k + 1] - times_[k];
    const Vec2 start = velocity(times_[k]);
    // The end of the piece, from its own formula (velocity() there is the next piece's).
    Vec2 end = (points_[k + 1] - points_[k]) / h;
    if (how_ == PathInterpolation::cubic) end += (second_[k] + 2 * second_[k + 1]) * (h / 6);
    largest = largest.cwiseMax(start.cwiseAbs()).cwiseMax(end.cwiseAbs());
    if (how_ != PathInterpolation::cubic) continue;
    // u_c is quadratic on the piece; its extremum is where u_c' = a M_k + b M_{k+1} = 0.
    for (int c = 0; c < 2; ++c) {
      const double m0 = second_[k][c], m1 = second_[k + 1][c];
      if (m0 == m1) continue;
      const double b = m0 / (m0 - m1);
      if (b > 0 && b < 1) {
        largest[c] = std::max(largest[c], std::abs(velocity(times_[k] + b * h)[c]));
      }
    }
  }
  return largest;
}

double RecordedPath::max_speed() const {
  double largest = 0;
  constexpr int kPointsPerPiece = 32;
  for (std::size_t k = 0; k + 1 < times_.size(); ++k) {
    const double h = times_[k + 1] - times_[k];
    const int points = how_ == PathInterpolation::cubic ? kPointsPerPiece : 1;
    for (int j = 0; j < points; ++j) {
      largest = std::max(largest, velocity(times_[k] + h * j / points).norm());
    }
  }
  if (how_ == PathInterpolation::cubic) {
    // The end of the last piece.
    const std::size_t k = times_.size() - 2;
    const double h = times_[k + 1] - times_[k];
    const Vec2 end =
        (points_[k + 1] - points_[k]) / h + (second_[k] + 2 * second_[k + 1]) * (h / 6);
    largest = std::max(largest, end.norm());
  }
  return largest;
}

}  // namespace ptnsb
