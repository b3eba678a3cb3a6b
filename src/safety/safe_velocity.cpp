#include "ptnsb/safety/safe_velocity.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace ptnsb {

HalfPlane pair_constraint(const PairConstraintDef& def) {
  const Vec2 apart = def.position - def.other_position;
  // hypot, not norm(): no underflow to d = 0 for tiny but distinct separations. Both followers
  // compute bitwise the same d (p_j - p_i is exactly -(p_i - p_j)), so their shares mirror.
  const double d = std::hypot(apart.x(), apart.y());
  const double min_distance = def.radius + def.other_radius + def.margin;
  Vec2 normal = apart / d;
  if (!(d > 0)) normal = def.index <= def.other_index ? Vec2(1, 0) : Vec2(-1, 0);
  // kappa > 1 would void the guarantee and kappa < 0 would pull the pair together: clamp.
  const double kappa = def.kappa;
  const double barrier = d > min_distance ? (kappa > 0 ? std::min(kappa, 1.0) : 0.0) : 1.0;
  // The even split as it always was (bit for bit); any other share s_i, with s_j = 1 - s_i on the
  // other side, keeps the sum of the two allowances, which is all the proof uses.
  if (def.share == 0.5) {
    return {normal, -barrier * (d - min_distance) / (2 * def.dt) + def.disturbance};
  }
  const double share = std::clamp(def.share, 0.0, 1.0);
  return {normal, -share * barrier * (d - min_distance) / def.dt + def.disturbance};
}

HalfPlane obstacle_constraint(const ObstacleConstraintDef& def) {
  const double min_distance = def.contact_distance + def.margin;
  const double kappa = def.kappa;
  const double barrier =
      def.distance > min_distance ? (kappa > 0 ? std::min(kappa, 1.0) : 0.0) : 1.0;
  return {def.normal, -barrier * (def.distance - min_distance) / def.dt + def.disturbance};
}

Vec2 rotate_right(const Vec2& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x() + s * v.y(), -s * v.x() + c * v.y()};
}

namespace {

// The solver
// ==========
// min |u - nominal|^2 over the half-planes n_k.u >= b_k and the disk |u| <= R is a strictly convex
// program in two variables, solved exactly by the incremental method (Seidel's, as in RVO2's
// linear programs):
//
// * Projection (feasible case). Keep the optimum u over the constraints seen so far (initially
//   the nominal, pulled onto the disk). When constraint i is violated at u, the new optimum lies
//   on its line: were it strictly inside half-plane i, it would be a local, hence the global,
//   optimum of the earlier constraints alone, i.e. u, which violates i. On the line
//   u(s) = b_i n_i + s t_i (t_i = n_i rotated +90 degrees), every earlier half-plane and the disk
//   cut an interval of s, and the optimum is the projection of the nominal clamped into it: O(i)
//   work. An empty interval means no velocity meets constraints 0..i: infeasible. Total O(k^2)
//   worst, O(k) when only a few constraints move the optimum. Without a speed limit the disk is
//   R = 1e150 (scaled data, below): it cuts off only answers over 1e150 times the data's size,
//   and keeps every interval finite.
//
// * Least violation (infeasible case). Minimise max(0, max_k (b_k - n_k.u)) over the disk by the
//   same incremental idea one dimension up: keep the optimum u and its value `worst`; when
//   constraint i exceeds `worst` at u, the new optimum has i as a largest violation, so it
//   maximises n_i.u over the half-planes (n_j - n_i).u >= b_j - b_i (j's violation <= i's) for
//   j < i and the disk: a 2-D linear program solved by the same line-by-line increments. O(k^3)
//   worst; it only runs when the program is infeasible. The minimisers can form a segment or a
//   polygon, so the answer is made unique (and independent of the constraints' order) by a final
//   projection of the nominal onto {u : b_k - n_k.u <= worst}, widened by 8 ulps of its terms so
//   that a single-point set survives round-off (if it still fails, the least-violating point is
//   kept as it is).
//   Without a speed limit the least violation need not be anywhere near the data (near-parallel
//   constraints put it at ~1/angle), so we do not guess a bound: we solve in the disk R = 64
//   (scaled data) and accept the answer only when it lies well inside (|u| <= R/2). The objective
//   is convex, so a minimiser in the open disk is a global one, and the closest minimiser to the
//   nominal inside the disk is the closest overall. Otherwise R grows by 1e4 and we solve again,
//   up to R = 1e150: exact, at the price of a few repeats in such ill-conditioned cases.
//
// * Numbers. The data are first scaled by a power of two (exact) so that the largest of |nominal|
//   and |b_k| lies in [1, 2): nothing overflows, and the result scales back bitwise. A constraint
//   counts as violated only beyond the round-off of evaluating it (1e-13 of its terms' sizes), so
//   points already on a line are not moved along it by noise; an interval found empty by less than
//   that round-off is accepted at its midpoint after checking it. Every comparison is exact or
//   relative; nothing depends on anything but the input.

constexpr double kResidualTolerance = 1e-13;  ///< relative round-off allowed in n.u - b
constexpr double kActiveTolerance = 1e-9;     ///< relative: when a constraint counts as binding
/// Relative widening of the least-violating set: a few times the round-off of n.u - b.
constexpr double kRelaxation = 8 * std::numeric_limits<double>::epsilon();
constexpr double kFirstBound = 64;  ///< first disk radius when there is no limit (scaled data)
constexpr double kBoundGrowth = 1e4;
constexpr double kLargestBound = 1e150;       ///< the largest radius: radius^2 must not overflow
constexpr std::size_t kStackHalfPlanes = 48;  ///< 3 per constraint: k <= 16 on the stack

/// Scratch storage for `n` half-planes: on the stack when small, on the heap otherwise.
class HalfPlaneBuffer {
 public:
  explicit HalfPlaneBuffer(std::size_t n) {
    if (n > stack_.size()) heap_.resize(n);
  }
  HalfPlane* data() { return heap_.empty() ? stack_.data() : heap_.data(); }

 private:
  std::array<HalfPlane, kStackHalfPlanes> stack_;
  std::vector<HalfPlane> heap_;
};

/// |v| without overflow or underflow in the squares (unscaled data may be huge or tiny); the
/// plain square root when the square is a normal number, since hypot is several times slower.
double length(const Vec2& v) {
  const double square = v.squaredNorm();
  return std::isnormal(square) ? std::sqrt(square) : std::hypot(v.x(), v.y());
}

/// u, shortened by an ulp or so when round-off put |u| above `limit` (|u| as length() computes
/// it, which is Eigen's norm() wherever the square neither under- nor overflows).
Vec2 keep_within(Vec2 u, double limit) {
  if (length(u) > limit) u *= limit / length(u);
  for (int tries = 0; tries < 8 && length(u) > limit; ++tries) u *= std::nextafter(1.0, 0.0);
  return u;
}

/// The size of the terms of h.normal.u - h.offset, which bounds its round-off.
double term_size(const HalfPlane& h, const Vec2& u) {
  return std::abs(h.offset) + std::abs(h.normal.x() * u.x()) + std::abs(h.normal.y() * u.y());
}

bool violates(const HalfPlane& h, const Vec2& u) {
  return h.normal.dot(u) - h.offset < -kResidualTolerance * term_size(h, u);
}

Vec2 clip_to_disk(const Vec2& u, double radius) {
  const double norm = u.norm();
  return norm > radius ? Vec2(u * (radius / norm)) : u;
}

/// What a one-dimensional sub-problem optimises along a line: the point closest to `target` or,
/// when `linear`, the largest direction.u, ties broken by closeness to `target`.
struct Objective {
  Vec2 target;
  Vec2 direction;
  bool linear;
};

/// Optimises `objective` on the line of `line` (unit normal) over the points that satisfy
/// priors[0, count) and lie in the disk of `radius`. Writes `result` and returns
/// true, or returns false when no such point exists beyond round-off.
bool optimise_on_line(const HalfPlane* priors, std::size_t count, const HalfPlane& line,
                      double radius, const Objective& objective, Vec2& result) {
  const Vec2 foot = line.offset * line.normal;  // the line's point nearest the origin
  const Vec2 along(-line.normal.y(), line.normal.x());
  // Points foot + s along, with |foot + s along|^2 = offset^2 + s^2.
  const double room = radius * radius - line.offset * line.offset;
  double lo = 0, hi = 0;
  if (room >= 0) {
    hi = std::sqrt(room);
    lo = -hi;
  } else if (std::abs(line.offset) > radius * (1 + kResidualTolerance)) {
    return false;  // the line misses the disk (within round-off it is tangent: s = 0)
  }
  for (std::size_t j = 0; j < count; ++j) {
    const HalfPlane& h = priors[j];
    const double rate = h.normal.dot(along);            // d(n_j.u)/ds
    const double need = h.offset - h.normal.dot(foot);  // constraint j: rate s >= need
    if (rate > 0) {
      lo = std::max(lo, need / rate);
    } else if (rate < 0) {
      hi = std::min(hi, need / rate);
    } else if (need > kResidualTolerance * term_size(h, foot)) {
      return false;  // parallel, and the whole line is outside it
    }
  }
  const bool empty = lo > hi;
  double s = 0;
  if (empty) {
    s = 0.5 * (lo + hi);  // empty by round-off only if the check below passes
  } else if (objective.linear && objective.direction.dot(along) != 0) {
    s = objective.direction.dot(along) > 0 ? hi : lo;
  } else {
    s = std::clamp(along.dot(objective.target - foot), lo, hi);
  }
  if (!std::isfinite(s)) return false;
  const Vec2 point = foot + s * along;
  if (empty) {
    if (point.norm() > radius * (1 + kResidualTolerance)) return false;
    for (std::size_t j = 0; j < count; ++j) {
      if (violates(priors[j], point)) return false;
    }
  }
  result = point;
  return true;
}

/// The projection phase: `result` becomes the point of the disk closest to `target` that meets
/// constraints[0, n), where n, the return value, is `count` when all are met and otherwise the
/// index of the first constraint that cannot be added.
std::size_t project(const HalfPlane* constraints, std::size_t count, double radius,
                    const Vec2& target, Vec2& result) {
  result = clip_to_disk(target, radius);
  const Objective closest{target, Vec2::Zero(), false};
  for (std::size_t i = 0; i < count; ++i) {
    if (!violates(constraints[i], result)) continue;
    if (!optimise_on_line(constraints, i, constraints[i], radius, closest, result)) return i;
  }
  return count;
}

/// max direction.u over the half-planes and the finite disk (direction a unit vector); false
/// only through round-off.
bool maximise_along(const HalfPlane* constraints, std::size_t count, double radius,
                    const Vec2& direction, const Vec2& tie_target, Vec2& result) {
  result = radius * direction;
  const Objective furthest{tie_target, direction, true};
  for (std::size_t j = 0; j < count; ++j) {
    if (!violates(constraints[j], result)) continue;
    if (!optimise_on_line(constraints, j, constraints[j], radius, furthest, result)) return false;
  }
  return true;
}

double largest_violation(const HalfPlane* constraints, std::size_t count, const Vec2& u) {
  double worst = 0;
  for (std::size_t k = 0; k < count; ++k) {
    worst = std::max(worst, constraints[k].offset - constraints[k].normal.dot(u));
  }
  return worst;
}

/// The least-violation phase over the finite disk, then the projection of `nominal` onto the
/// least-violating set. `scratch` holds 2 * count half-planes.
Vec2 least_violating(const HalfPlane* constraints, std::size_t count, double radius,
                     const Vec2& nominal, HalfPlane* scratch) {
  Vec2 u = clip_to_disk(nominal, radius);
  double worst = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const HalfPlane& ci = constraints[i];
    const double excess = ci.offset - ci.normal.dot(u);
    if (excess <= worst + kResidualTolerance * term_size(ci, u)) continue;
    std::size_t m = 0;
    for (std::size_t j = 0; j < i; ++j) {
      const Vec2 difference = constraints[j].normal - ci.normal;
      const double difference_length = difference.norm();
      // Equal normals: j exceeds i everywhere or nowhere, and i is now the worst, so nowhere.
      if (difference_length == 0) continue;
      scratch[m++] = {difference / difference_length,
                      (constraints[j].offset - ci.offset) / difference_length};
    }
    Vec2 candidate;
    if (maximise_along(scratch, m, radius, ci.normal, nominal, candidate)) u = candidate;
    worst = std::max(worst, ci.offset - ci.normal.dot(u));
  }
  // Make the answer unique: the closest point to the nominal among the least violating ones.
  worst = largest_violation(constraints, count, u);
  HalfPlane* relaxed = scratch + count;
  const double size = std::abs(u.x()) + std::abs(u.y());
  for (std::size_t k = 0; k < count; ++k) {
    const double slack = kRelaxation * (worst + std::abs(constraints[k].offset) + size);
    relaxed[k] = {constraints[k].normal, constraints[k].offset - worst - slack};
  }
  Vec2 closest;
  if (project(relaxed, count, radius, nominal, closest) == count) return closest;
  return u;
}

}  // namespace

int count_binding(std::span<const HalfPlane> constraints, const Vec2& u) {
  int count = 0;
  for (const HalfPlane& h : constraints) {
    if (!(length(h.normal) > 0)) continue;
    if (h.normal.dot(u) - h.offset <= kActiveTolerance * term_size(h, u)) ++count;
  }
  return count;
}

SafeVelocity solve_safe_velocity(std::span<const HalfPlane> constraints, const Vec2& nominal,
                                 double max_speed) {
  const double speed_limit = max_speed > 0 ? max_speed : 0;  // NaN too: stand still
  // The result for velocity u, reported against the constraints as given.
  const auto report = [&](const Vec2& u, bool met) {
    SafeVelocity out{u, u != nominal, true, 0, 0};
    double worst = 0;
    for (const HalfPlane& h : constraints) {
      worst = std::max(worst, h.offset - h.normal.dot(u));
      if (!(length(h.normal) > 0) && h.offset > 0) met = false;  // unmeetable
    }
    out.feasible = met;
    out.violation = met ? 0 : worst;
    if (met) {
      out.active = count_binding(constraints, u);
      return out;
    }
    // Infeasible: the half-planes at the largest violation.
    for (const HalfPlane& h : constraints) {
      if (!(length(h.normal) > 0)) continue;
      const double tolerance = kActiveTolerance * term_size(h, u);
      if (h.offset - h.normal.dot(u) >= out.violation - tolerance) ++out.active;
    }
    return out;
  };
  const auto stand_still = [&] {
    bool met = true;
    for (const HalfPlane& h : constraints) met = met && !violates(h, Vec2::Zero());
    return report(Vec2::Zero(), met);
  };

  // The data's scale, and whether the nominal already meets every constraint.
  double scale = std::max(std::abs(nominal.x()), std::abs(nominal.y()));
  bool finite = std::isfinite(scale);
  bool nominal_meets_all = true;
  for (const HalfPlane& h : constraints) {
    const double normal_length = length(h.normal);
    finite = finite && std::isfinite(normal_length) && std::isfinite(h.offset);
    if (normal_length > 0) scale = std::max(scale, std::abs(h.offset) / normal_length);
    nominal_meets_all = nominal_meets_all && !violates(h, nominal);
  }
  if (!finite) return {Vec2::Zero(), Vec2::Zero() != nominal, false, kInfinity, 0};
  // An offset over a tiny normal can overflow the scale: no representable answer, stand still.
  if (!std::isfinite(scale)) return stand_still();

  // Everything is solved on the data scaled by a power of two (exact), the largest of |nominal|
  // and |b_k|/|n_k| in [1, 2); the exponent is bounded so that the factor itself stays finite.
  // Lengths are compared on the scaled side too, so the result scales with the data bitwise.
  const int exponent = std::clamp(std::ilogb(scale), -1000, 1000);
  const double factor = std::ldexp(1.0, -exponent);
  // No limit, or one beyond 1e150 times the data's scale: the disk of kLargestBound.
  const bool limited = speed_limit * factor < kLargestBound;
  const double radius = limited ? speed_limit * factor : kLargestBound;
  const Vec2 target = nominal * factor;
  // The common case: an admissible nominal is returned as it is.
  if (nominal_meets_all && length(target) <= speed_limit * factor) return report(nominal, true);
  if (radius < 1 / kLargestBound) return stand_still();  // max_speed 0 (or negligible)

  // Scaled copies (unit normals, zero normals dropped) and scratch for the infeasible case.
  HalfPlaneBuffer buffer(3 * constraints.size());
  HalfPlane* scaled = buffer.data();
  std::size_t count = 0;
  for (const HalfPlane& h : constraints) {
    const double normal_length = length(h.normal);
    if (normal_length > 0) {
      scaled[count++] = {h.normal / normal_length, h.offset / normal_length * factor};
    }
  }
  Vec2 u;
  const bool met = project(scaled, count, radius, target, u) == count;
  if (!met) {
    HalfPlane* scratch = scaled + count;
    if (limited) {
      u = least_violating(scaled, count, radius, target, scratch);
    } else {
      for (double bound = kFirstBound;; bound = std::min(bound * kBoundGrowth, kLargestBound)) {
        u = least_violating(scaled, count, bound, target, scratch);
        if (u.norm() <= bound / 2 || bound == kLargestBound) break;
      }
    }
  }
  if (limited) u = keep_within(u, radius);
  const Vec2 velocity(std::ldexp(u.x(), exponent), std::ldexp(u.y(), exponent));
  // Only an answer beyond the range of doubles (near-parallel data) can overflow here.
  if (!std::isfinite(velocity.x()) || !std::isfinite(velocity.y())) return stand_still();
  return report(velocity, met);
}

Vec2 project_to_cone(std::span<const Vec2> normals, const Vec2& v) {
  HalfPlaneBuffer buffer(normals.size());
  HalfPlane* cone = buffer.data();
  std::size_t count = 0;
  for (const Vec2& n : normals) {
    if (length(n) > 0) cone[count++] = {n, 0.0};
  }
  return solve_safe_velocity(std::span<const HalfPlane>(cone, count), v).velocity;
}

}  // namespace ptnsb
