#pragma once
/// The plane the followers live in (n = 2 in the paper): points, vectors and 2x2 matrices.
#include <Eigen/Core>
#include <limits>

namespace ptnsb {

/// A point or vector in the plane.
using Vec2 = Eigen::Vector2d;
/// A 2x2 matrix, e.g. the null-space projector I_2 - J^+ J of (8).
using Mat2 = Eigen::Matrix2d;

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace ptnsb
