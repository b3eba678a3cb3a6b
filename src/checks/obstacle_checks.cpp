#include "checks/obstacle_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

#include "checks/check_support.hpp"
#include "ptnsb/controller/wayfinding.hpp"
#include "ptnsb/geometry/obstacle.hpp"
#include "ptnsb/model/compile.hpp"

namespace ptnsb::detail {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::uint64_t pair_key(int a, int b) {
  return static_cast<std::uint64_t>(a) << 32 | static_cast<std::uint32_t>(b);
}

bool finite(const Vec2& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y());
}

double max_abs(const Box& b) {
  return std::max(b.min.cwiseAbs().maxCoeff(), b.max.cwiseAbs().maxCoeff());
}

// A margin for the bounds that only narrow a search (which cells, which pairs): many orders of
// magnitude above the rounding of numbers of size `scale`, so that nothing the exact test would
// accept is left out.
double search_slack(double scale) {
  return 1e-9 * (1 + scale);
}

// Formation width across the unit direction `e` of the leader's motion: the extent of the bodies
// p_L + delta_i (radius r_i) along e's normal.
// For a formation that changes shape (`offsets_vary`), its shape at time t.
double formation_width(const Model& m, const Vec2& e, bool offsets_vary, double t) {
  const Vec2 across(-e.y(), e.x());
  double lo = kInfinity, hi = -kInfinity;
  for (int i = 0; i < m.follower_count(); ++i) {
    const Follower& f = m.followers[i];
    const double s = (offsets_vary ? m.offset_at(i, t) : f.offset).dot(across);
    lo = std::min(lo, s - f.extent());
    hi = std::max(hi, s + f.extent());
  }
  return hi - lo;
}

// ---------------------------------------------------------------------------------------------
// Targets inside obstacles

// The test of the target p_L + delta_i (body radius r_i) against one obstacle of box `box`: the
// index's box test at r_i + Box2D's skin, then the surface distance against the contact distance.
// A target that is not finite reaches nothing (the index answers no query about it).
bool target_touches(const Obstacle& obstacle, const Box& box, const Vec2& target, double extent) {
  const double radius = extent + kPolygonSkin;
  if (!finite(target) || box.max.x() < target.x() - radius || box.min.x() > target.x() + radius ||
      box.max.y() < target.y() - radius || box.min.y() > target.y() + radius) {
    return false;
  }
  return surface_point(obstacle, target).distance <= obstacle_contact_distance(obstacle, extent);
}

// For a formation that changes shape, the box of each follower's delta_i(t) over the run: a
// schedule's blends stay between its shapes (the smoothstep stays in [0, 1]), formulas are
// sampled as the leader's path is (LeaderPath's times), plus their value at t0. Empty for
// constant offsets.
std::vector<Box> offset_boxes(const Model& m) {
  std::vector<Box> boxes;
  if (!m.offsets_vary()) return boxes;
  for (int i = 0; i < m.follower_count(); ++i) {
    const Vec2& first = m.followers[i].offset;
    Box box{first, first};
    const auto grow = [&](const Vec2& v) {
      if (!finite(v)) return;
      box.min = box.min.cwiseMin(v);
      box.max = box.max.cwiseMax(v);
    };
    if (!m.offset_schedule.empty()) {
      for (const ShapeKey& key : m.offset_schedule.keys) grow(key.shape[i]);
    } else {
      const long steps = m.step_count();
      const long stride = std::max(1L, (steps + kMaxPathSamples - 1) / kMaxPathSamples);
      for (long k = 0; k <= steps; k += stride) grow(m.offset_at(i, m.time_at(k)));
    }
    boxes.push_back(box);
  }
  return boxes;
}

// A follower and an obstacle its target may touch while the leader is in one stretch of its
// path.
struct TargetCandidate {
  int follower = 0;
  int obstacle = 0;
  Box box;  // the obstacle's
};

// The target bodies about the leader (delta_i, radius r_i), indexed. While the leader stays in
// a box C, the target of follower i can touch obstacle o only if delta_i's body meets o's box
// moved by -C: each obstacle near the formation asks this index for the few followers whose
// targets pass it, instead of every follower asking the obstacles at every sample.
class TargetBodies {
 public:
  explicit TargetBodies(const Model& m) {
    std::vector<Obstacle> bodies;
    bodies.reserve(m.followers.size());
    double largest = 0;
    const std::vector<Box> moving = offset_boxes(m);
    for (std::size_t i = 0; i < m.followers.size(); ++i) {
      const Follower& f = m.followers[i];
      // A formation that changes shape: the body about the centre of the box of delta_i(t),
      // grown by half its diagonal, holds every target body of follower i.
      const Vec2 centre = moving.empty() ? f.offset : Vec2((moving[i].min + moving[i].max) / 2);
      const double extent =
          f.extent() + (moving.empty() ? 0.0 : (moving[i].max - moving[i].min).norm() / 2);
      bodies.push_back(Obstacle::circle(centre, extent));
      const Vec2 reach = Vec2::Constant(extent + kPolygonSkin);
      reach_.min = reach_.min.cwiseMin(centre - reach);
      reach_.max = reach_.max.cwiseMax(centre + reach);
      largest = std::max(largest, extent);
    }
    // Within a stretch the leader moves about one target body, so few obstacles meet a body.
    stretch_ = 2 * (largest + kPolygonSkin);
    index_ = ObstacleIndex(bodies, 2 * stretch_);
  }

  // The side of the box the leader stays in over one stretch of samples.
  double stretch() const { return stretch_; }

  // The (follower, obstacle) pairs whose target may touch the obstacle while the leader is in
  // `leader`, by follower and then obstacle.
  void candidates(const ObstacleIndex& obstacles, const Box& leader,
                  std::vector<TargetCandidate>& out) const {
    out.clear();
    const Vec2 slack = Vec2::Constant(search_slack(max_abs(leader) + max_abs(reach_)));
    const Vec2 skin = Vec2::Constant(kPolygonSkin);
    obstacles.for_each_in_box(
        {leader.min + reach_.min - slack, leader.max + reach_.max + slack},
        [&](int o, const Box& box) {
          const Box moved{box.min - leader.max - skin - slack, box.max - leader.min + skin + slack};
          index_.for_each_in_box(moved, [&](int i, const Box&) { out.push_back({i, o, box}); });
        });
    std::sort(out.begin(), out.end(), [](const TargetCandidate& l, const TargetCandidate& r) {
      return std::tie(l.follower, l.obstacle) < std::tie(r.follower, r.obstacle);
    });
  }

 private:
  ObstacleIndex index_;
  Box reach_{Vec2::Constant(kInfinity), Vec2::Constant(-kInfinity)};  // the bodies' boxes, skins
  double stretch_ = 1;
};

// The end of the stretch of samples from `first` (finite positions within a box of side
// `side`, up to step `last`), and the box of the leader's positions over it.
std::size_t stretch_end(const std::vector<LeaderSample>& samples, std::size_t first, long last,
                        double side, Box& box) {
  box = {samples[first].position, samples[first].position};
  std::size_t j = first + 1;
  for (; j < samples.size() && samples[j].step <= last && finite(samples[j].position); ++j) {
    const Box grown{box.min.cwiseMin(samples[j].position), box.max.cwiseMax(samples[j].position)};
    if ((grown.max - grown.min).maxCoeff() > side) break;
    box = grown;
  }
  return j;
}

// At sample j, the followers among `candidates` whose target touches an obstacle: each is
// listed at its first such sample (with the lowest-numbered obstacle it touches then), and every
// such sample adds its span to its duration.
void add_blocked_at(const Model& m, const LeaderPath& path, std::size_t j,
                    const std::vector<TargetCandidate>& candidates, std::vector<int>& listed,
                    bool offsets_vary, CheckReport& report) {
  const LeaderSample& sample = path.samples()[j];
  const double span = path.span(j, m.step_count());
  for (std::size_t c = 0; c < candidates.size();) {
    const int i = candidates[c].follower;
    const Follower& f = m.followers[i];
    const Vec2 target = sample.position + (offsets_vary ? m.offset_at(i, sample.time) : f.offset);
    int hit = -1;
    for (; c < candidates.size() && candidates[c].follower == i; ++c) {
      const TargetCandidate& k = candidates[c];
      if (hit < 0 && target_touches(m.obstacles[k.obstacle], k.box, target, f.extent())) {
        hit = k.obstacle;
      }
    }
    if (hit < 0) continue;
    if (listed[i] < 0) {
      listed[i] = static_cast<int>(report.blocked_targets.size());
      report.blocked_targets.push_back({i, hit, sample.time, 0});
    }
    report.blocked_targets[listed[i]].duration += span;
  }
}

// Targets inside obstacles at the samples of the run, stretch by stretch of the leader's path:
// O(samples + obstacles near the formation per stretch + the pairs that come close).
void find_blocked_targets(const Model& m, const LeaderPath& path, CheckReport& report) {
  const long steps = m.step_count();
  const std::vector<LeaderSample>& samples = path.samples();
  const TargetBodies bodies(m);
  std::vector<int> listed(m.followers.size(), -1);
  std::vector<TargetCandidate> candidates;
  const bool offsets_vary = m.offsets_vary();
  std::size_t j = 0;
  while (j < samples.size() && samples[j].step <= steps) {
    if (!finite(samples[j].position)) {  // a target at infinity reaches nothing
      ++j;
      continue;
    }
    Box leader;
    const std::size_t end = stretch_end(samples, j, steps, bodies.stretch(), leader);
    bodies.candidates(m.obstacle_index, leader, candidates);
    for (; j < end; ++j) {
      if (!candidates.empty()) add_blocked_at(m, path, j, candidates, listed, offsets_vary, report);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Doorways

// A doorway the leader passes, or none (key.first < 0).
struct Door {
  std::pair<int, int> key{-1, -1};
  double gap = 0;
};

// The doorway the leader passes at a sample (docs/obstacles.md, "Doorways"): of the pairs of
// obstacles within `reach` whose distances from the leader add up to at most their gap plus the
// step, the nearest (least sum) whose line across no nearer obstacle crosses.
//
// The pairs are searched in rings of doubling radius rho: a pair of sum <= rho has both members
// within rho - (the most negative distance, inside an obstacle) of the leader, and so has every
// obstacle that can cross its line, so the nearest pair found within the ring is the nearest of
// all; its nearer member is within rho / 2, so a ring with no obstacle there is skipped. The search
// stops once rho exceeds the formation's width plus the step: a doorway found beyond is at least as
// wide as the formation and not reported. Within a ring, a pair the leader passes between is nearly
// opposite: with a, b the unit vectors from the leader to their closest points at distances d_a,
// d_b > 0, (d_a + d_b)^2 - |a d_a - b d_b|^2 = 2 d_a d_b (1 + a.b) and d_a + d_b - |a d_a - b d_b|
// <= step give 1 + a.b <= step (1/d_a + 1/d_b), so each obstacle is paired only with those in a
// narrow window of directions opposite it.
class DoorwayFinder {
 public:
  DoorwayFinder(const Model& m, double reach) : m_(m), reach_(reach) {
    first_ring_ = obstacle_cell_size(m);
    if (!(first_ring_ > 0 && std::isfinite(first_ring_))) first_ring_ = 1;
  }

  // `width()` is the formation's width across the leader's motion, asked only when needed.
  template <class Width>
  Door find(const Vec2& leader, double step_length, Width&& width) {
    const double slack = search_slack(leader.cwiseAbs().maxCoeff() + reach_);
    auto half_of = [&](double rho) { return std::min(reach_, 0.5 * rho * (1 + 1e-9) + slack); };
    // Any query finds the obstacles the leader is inside: the most negative distance, <= 0.
    gather(leader, half_of(first_ring_));
    double inside = 0;
    for (const Near& o : near_) inside = std::min(inside, o.surface.distance);
    double stop = kInfinity;
    for (double rho = first_ring_;;) {
      const double radius = (rho - inside) * (1 + 1e-9) + slack;
      const bool everything = !(radius < reach_);
      // A pair of sum <= rho has its nearer member within rho / 2: none there, none in the ring.
      if (rho != first_ring_ && !everything) gather(leader, half_of(rho));
      if (everything || !near_.empty()) {
        gather(leader, everything ? reach_ : radius);
        const Door door =
            nearest_uncrossed(leader, step_length, everything ? kInfinity : rho, slack);
        if (door.key.first >= 0 || everything) return door;
      }
      if (stop == kInfinity) stop = (width() + step_length) * (1 + 1e-9) + slack;
      if (rho >= stop) return {};
      rho = std::min(2 * rho, stop);
    }
  }

 private:
  struct Near {
    int obstacle;
    SurfacePoint surface;
  };
  struct Pair {
    double sum, gap;
    std::pair<int, int> key;
    std::size_t x, y;
  };

  // The obstacles within `radius` of the leader, as the index lists them.
  void gather(const Vec2& leader, double radius) {
    near_.clear();
    m_.obstacle_index.for_each_surface_near(m_.obstacles, leader, radius,
                                            [&](int o, ObstacleShape, const SurfacePoint& sp) {
                                              if (sp.distance <= radius) near_.push_back({o, sp});
                                            });
  }

  double gap(int a, int b) {
    const auto [found, fresh] = gaps_.try_emplace(pair_key(a, b), 0.0);
    if (fresh) found->second = obstacle_gap(m_.obstacles[a], m_.obstacles[b]);
    return found->second;
  }

  // Whether near_[x] comes before near_[y] in the order that lists each pair once, from its
  // nearer member.
  bool nearer(std::size_t x, std::size_t y) const {
    const double dx = near_[x].surface.distance, dy = near_[y].surface.distance;
    return dx < dy || (dx == dy && x < y);
  }

  // Calls fn(x, y) for every pair of near_ of sum <= bound that can be one the leader passes
  // between (and some that cannot), from its nearer member x, which is then within bound / 2:
  // an obstacle the leader is inside or on with every other, one outside with those outside
  // in the window of directions opposite it. Among few, the window is tested pair by pair;
  // among many, the others are sorted by direction and each window is a range.
  template <class Fn>
  void for_each_opposite_pair(double step, double bound, Fn&& fn) {
    const double half_bound = 0.5 * bound * (1 + 1e-9) + step;
    nearer_half_.clear();
    for (std::size_t x = 0; x < near_.size(); ++x) {
      if (near_[x].surface.distance <= half_bound) nearer_half_.push_back(x);
    }
    constexpr std::size_t kPairByPair = 4096;  // pairs tested one by one, at most
    if (nearer_half_.size() * near_.size() <= kPairByPair) {
      for (const std::size_t x : nearer_half_) {
        for (std::size_t y = 0; y < near_.size(); ++y) {
          if (y != x && nearer(x, y) && maybe_passing(x, y, step)) fn(x, y);
        }
      }
      return;
    }
    for_each_opposite_pair_by_direction(step, fn);
  }

  template <class Fn>
  void for_each_opposite_pair_by_direction(double step, Fn&& fn) {
    angle_.resize(near_.size());
    by_angle_.clear();
    for (std::size_t y = 0; y < near_.size(); ++y) {
      const Vec2& n = near_[y].surface.normal;
      angle_[y] = std::atan2(-n.y(), -n.x());
      if (near_[y].surface.distance > 0) by_angle_.push_back(y);
    }
    std::sort(by_angle_.begin(), by_angle_.end(), [&](std::size_t l, std::size_t r) {
      return angle_[l] < angle_[r] || (angle_[l] == angle_[r] && l < r);
    });
    auto visit = [&](std::size_t x, double lo, double hi) {
      auto it = std::lower_bound(by_angle_.begin(), by_angle_.end(), lo,
                                 [&](std::size_t k, double a) { return angle_[k] < a; });
      for (; it != by_angle_.end() && angle_[*it] <= hi; ++it) {
        if (nearer(x, *it) && maybe_passing(x, *it, step)) fn(x, *it);
      }
    };
    for (const std::size_t x : nearer_half_) {
      const double d = near_[x].surface.distance;
      if (d <= 0) {  // inside or on: paired with every other
        for (std::size_t y = 0; y < near_.size(); ++y) {
          if (y != x && nearer(x, y)) fn(x, y);
        }
        continue;
      }
      // 1 + a.b <= 2 step / d_x for b no nearer: b within acos(1 - c) of -a.
      const double c = 2 * step / d * (1 + 1e-9) + 1e-12;
      const double half = c >= 2 ? kPi : std::acos(1 - c) * (1 + 1e-6) + 1e-9;
      double centre = angle_[x] + kPi;
      if (centre > kPi) centre -= 2 * kPi;
      if (half >= kPi) {
        visit(x, -kInfinity, kInfinity);
        continue;
      }
      visit(x, std::max(-kPi, centre - half), std::min(kPi, centre + half));
      if (centre - half < -kPi) visit(x, centre - half + 2 * kPi, kPi);
      if (centre + half > kPi) visit(x, -kPi, centre + half - 2 * kPi);
    }
  }

  // The test above for a pair (true when the leader is inside or on one), with room for
  // rounding.
  bool maybe_passing(std::size_t x, std::size_t y, double step) const {
    const SurfacePoint& a = near_[x].surface;
    const SurfacePoint& b = near_[y].surface;
    if (!(a.distance > 0 && b.distance > 0)) return true;
    const double product = a.distance * b.distance;
    return (1 + a.normal.dot(b.normal)) * product <=
           step * (a.distance + b.distance) + 1e-12 * product;
  }

  // The pair of least sum <= bound that the leader passes between and whose line across no
  // other obstacle of near_ nearer than both crosses.
  Door nearest_uncrossed(const Vec2& leader, double step_length, double bound, double slack) {
    passing_.clear();
    for_each_opposite_pair(step_length + slack, bound, [&](std::size_t x, std::size_t y) {
      const std::pair<int, int> key = std::minmax(near_[x].obstacle, near_[y].obstacle);
      const double sum = near_[x].surface.distance + near_[y].surface.distance;
      if (!(sum <= bound)) return;
      const double g = gap(key.first, key.second);
      if (g > 0 && sum <= g + step_length) passing_.push_back({sum, g, key, x, y});
    });
    std::sort(passing_.begin(), passing_.end(), [](const Pair& l, const Pair& r) {
      return l.sum < r.sum || (l.sum == r.sum && l.key < r.key);
    });
    for (const Pair& c : passing_) {
      const SurfacePoint& sx = near_[c.x].surface;
      const SurfacePoint& sy = near_[c.y].surface;
      // The line across the doorway, from the closest point of one to that of the other. It
      // lies within max(d_x, d_y) of the leader, so only nearer obstacles can cross it.
      const Vec2 from = leader - sx.distance * sx.normal;
      const Vec2 to = leader - sy.distance * sy.normal;
      const double within = std::max(sx.distance, sy.distance);
      const Vec2 margin = Vec2::Constant(1e-6 + slack);  // crosses() tests within 1e-9
      const Box line{from.cwiseMin(to) - margin, from.cwiseMax(to) + margin};
      bool crossed = false;
      for (std::size_t z = 0; z < near_.size() && !crossed; ++z) {
        if (z == c.x || z == c.y || !(near_[z].surface.distance < within)) continue;
        const Obstacle& obstacle = m_.obstacles[near_[z].obstacle];
        const Box box = bounding_box(obstacle);
        crossed = box.max.x() >= line.min.x() && box.min.x() <= line.max.x() &&
                  box.max.y() >= line.min.y() && box.min.y() <= line.max.y() &&
                  crosses(obstacle, from, to);
      }
      if (!crossed) return {c.key, c.gap};
    }
    return {};
  }

  const Model& m_;
  double reach_;
  double first_ring_ = 1;
  std::unordered_map<std::uint64_t, double> gaps_;  // each pair's gap, computed once
  std::vector<Near> near_;
  std::vector<std::size_t> nearer_half_;  // those of near_ within half the sum searched
  std::vector<double> angle_;             // of the direction from the leader to each one
  std::vector<std::size_t> by_angle_;
  std::vector<Pair> passing_;
};

// Doorways narrower than the formation, each reported at the first sample the leader passes it.
void find_narrow_doorways(const Model& m, const LeaderPath& path, CheckReport& report) {
  const long steps = m.step_count();
  double reach = 0;  // the widest the formation can be: any doorway narrower is within it
  const std::vector<Box> moving = offset_boxes(m);
  for (std::size_t i = 0; i < m.followers.size(); ++i) {
    const Follower& f = m.followers[i];
    // A formation that changes shape reaches as far as the box of its offsets does.
    const double offset = moving.empty()
                              ? f.offset.norm()
                              : moving[i].min.cwiseAbs().cwiseMax(moving[i].max.cwiseAbs()).norm();
    reach = std::max(reach, 2 * (offset + f.extent()));
  }
  const bool offsets_vary = !moving.empty();
  DoorwayFinder finder(m, reach);
  std::set<std::pair<int, int>> reported;
  Vec2 width_direction(kInfinity, kInfinity);  // the formation's width, across the last direction
  double width_across = 0;
  const std::vector<LeaderSample>& samples = path.samples();
  for (std::size_t j = 0; j < samples.size() && samples[j].step <= steps; ++j) {
    const LeaderSample& s = samples[j];
    const double speed = s.input.norm();
    if (!(speed > 0 && std::isfinite(speed)) || !finite(s.position)) continue;
    auto width = [&] {
      const Vec2 e = s.input / speed;
      if (e != width_direction || offsets_vary) {
        width_direction = e;
        width_across = formation_width(m, e, offsets_vary, s.time);
      }
      return width_across;
    };
    const Door door = finder.find(s.position, speed * path.span(j, steps), width);
    if (door.key.first >= 0 && !reported.count(door.key) && door.gap < width()) {
      reported.insert(door.key);
      report.narrow_doorways.push_back(
          {door.key.first, door.key.second, door.gap, width(), s.time, s.position});
    }
  }
}

void add_obstacle_findings(const Model& m, CheckReport& report) {
  const auto add = finding_adder(report);
  // One finding each for the first few; the report's lists hold them all.
  add_listed(
      report.blocked_targets, Severity::warning, "target_inside_obstacle",
      [&](const BlockedTarget& b) {
        return "the target p_L + delta_i of follower '" + m.followers[b.follower].name +
               "' lies inside or touching obstacles[" + std::to_string(b.obstacle) +
               "] from t = " + fmt(b.first_time) + " for " + fmt(b.duration) +
               " s (sampled): the formation cannot hold there";
      },
      "follower(s) whose target lies inside or touching an obstacle at some time", add);
  add_listed(
      report.unreachable_targets, Severity::warning, "target_unreachable",
      [&](const UnreachableTarget& u) {
        return "the target p_L + delta_i of follower '" + m.followers[u.follower].name +
               "' at t = " + fmt(u.time) + ", (" + fmt(u.target.x()) + ", " + fmt(u.target.y()) +
               "), has no way to it from the follower's start among the obstacles: it cannot "
               "arrive";
      },
      "follower(s) whose target at the end has no way to it", add);
  add_listed(
      report.narrow_doorways, Severity::note, "doorway_narrower_than_formation",
      [&](const NarrowDoorway& d) {
        return "the leader passes between obstacles[" + std::to_string(d.a) + "] and obstacles[" +
               std::to_string(d.b) + "] at t = " + fmt(d.time) + " (" + fmt(d.where.x()) + ", " +
               fmt(d.where.y()) + "): their gap " + fmt(d.gap) +
               " m is narrower than the formation's width " + fmt(d.width) +
               " m across the direction of motion";
      },
      "doorway(s) narrower than the formation on the leader's path", add);
}

// ---------------------------------------------------------------------------------------------
// Gaps that R closes

// The middle of the gap between two disjoint convex obstacles: alternating projections onto
// the two converge to a closest pair of points.
Vec2 gap_middle(const Obstacle& a, const Obstacle& b) {
  const Box box_a = bounding_box(a), box_b = bounding_box(b);
  Vec2 on_b = 0.5 * (box_b.min + box_b.max);
  Vec2 on_a = 0.5 * (box_a.min + box_a.max);
  for (int k = 0; k < 64; ++k) {
    const SurfacePoint sa = surface_point(a, on_b);
    on_a = on_b - sa.distance * sa.normal;
    const SurfacePoint sb = surface_point(b, on_a);
    on_b = on_a - sb.distance * sb.normal;
  }
  return 0.5 * (on_a + on_b);
}

double distance_to_segment(const Vec2& p, const Vec2& from, const Vec2& to) {
  const Vec2 d = to - from;
  const double length2 = d.squaredNorm();
  const double s = length2 > 0 ? std::clamp((p - from).dot(d) / length2, 0.0, 1.0) : 0.0;
  return (p - (from + s * d)).norm();
}

// The leader's path as a polyline over the run (up to a sample whose input is not finite:
// formula_not_finite says so), and its position at t0 + 3T (or at the end).
struct LeaderPolyline {
  std::vector<Vec2> points;
  Vec2 at_target_time{0, 0};
};

LeaderPolyline leader_polyline(const Model& m, const LeaderPath& path) {
  const long steps = m.step_count();
  const double target_time = std::min(m.params.prescribed_time(3), m.time_at(steps));
  LeaderPolyline out{{m.leader_start}, m.leader_start};
  const std::vector<LeaderSample>& samples = path.samples();
  for (std::size_t j = 0; j < samples.size() && samples[j].step < steps; ++j) {
    const double span = path.span(j, steps);
    if (!samples[j].input.allFinite()) break;
    out.points.push_back(out.points.back() + span * samples[j].input);
    if (samples[j].time + span <= target_time + 0.5 * m.dt) out.at_target_time = out.points.back();
  }
  return out;
}

// Walks the paths with probes, asking the obstacle index at each for the pairs of obstacles
// near it: each pair's gap is computed once, and a gap narrower than 2R whose middle lies within
// R of a path is recorded with the paths that pass it.
class GapWalker {
 public:
  GapWalker(const Model& m, double spacing) : m_(m), spacing_(spacing) {
    zone_width_ = 2 * m.params.R;
    query_ = zone_width_ + 0.5 * spacing;
    for (const Follower& f : m.followers) r_max_ = std::max(r_max_, f.extent());
  }

  double r_max() const { return r_max_; }

  // Path `path` (a follower's number, or N for a piece of the leader's) from `from` to `to`.
  void walk(const Vec2& from, const Vec2& to, int path) {
    const double length = (to - from).norm();
    const double probe_steps = std::ceil(length / spacing_);
    // A path that is not finite (a leader input of 1e300 overflows it, found by the run fuzzer)
    // has no gap to report: converting NaN or infinity to a count would be undefined.
    if (!(probe_steps >= 0 && probe_steps <= static_cast<double>(kMaxGapProbes))) return;
    const auto probes = static_cast<long>(probe_steps);
    for (long k = 0; k <= probes; ++k) {
      const Vec2 at =
          probes > 0 ? from + (static_cast<double>(k) / static_cast<double>(probes)) * (to - from)
                     : from;
      local_.clear();
      m_.obstacle_index.for_each_surface_near(m_.obstacles, at, query_,
                                              [&](int o, ObstacleShape, const SurfacePoint& sp) {
                                                if (sp.distance <= query_) local_.push_back(o);
                                              });
      std::sort(local_.begin(), local_.end());
      for (std::size_t x = 0; x < local_.size(); ++x) {
        for (std::size_t y = x + 1; y < local_.size(); ++y) {
          const int record = record_of(local_[x], local_[y]);
          if (record >= 0) pass(gaps_[record], from, to, path);
        }
      }
    }
  }

  // The gaps some path passes: impassable ones (gap <= body_width) and those R closes.
  void sort_into(std::vector<ObstacleGap>& closed, std::vector<ObstacleGap>& impassable) const {
    for (const Record& r : gaps_) {
      if (r.last_path < 0) continue;  // met near a probe, but not within R of a path
      (r.gap.gap <= r.gap.body_width ? impassable : closed).push_back(r.gap);
    }
  }

 private:
  struct Record {
    ObstacleGap gap;
    int last_path = -1;
  };

  // The record of the gap between obstacles a < b, -1 if it is not one narrower than 2R.
  int record_of(int a, int b) {
    auto [found, inserted] = seen_.try_emplace(pair_key(a, b), -1);
    if (!inserted) return found->second;
    const Obstacle& oa = m_.obstacles[a];
    const Obstacle& ob = m_.obstacles[b];
    const double gap = obstacle_gap(oa, ob);
    if (gap > 0 && gap < zone_width_) {
      found->second = static_cast<int>(gaps_.size());
      ObstacleGap g;
      g.a = a;
      g.b = b;
      g.gap = gap;
      g.body_width = obstacle_contact_distance(oa, r_max_) + obstacle_contact_distance(ob, r_max_) +
                     m_.params.safety_margin;
      g.where = gap_middle(oa, ob);
      gaps_.push_back({g, -1});
    }
    return found->second;
  }

  // Counts path `path` (from `from` to `to`) as passing the gap if its middle is within R.
  void pass(Record& r, const Vec2& from, const Vec2& to, int path) {
    if (r.last_path == path || distance_to_segment(r.gap.where, from, to) > m_.params.R) return;
    r.last_path = path;
    if (path < m_.follower_count()) {
      if (r.gap.followers_passing++ == 0) r.gap.first_follower = path;
    } else {
      r.gap.on_leader_path = true;
    }
  }

  const Model& m_;
  double spacing_, zone_width_ = 0, query_ = 0, r_max_ = 0;
  std::unordered_map<std::uint64_t, int> seen_;  // obstacle pairs met near a probe: record or -1
  std::vector<Record> gaps_;
  std::vector<int> local_;
};

// The followers' straight paths, from the start to the target at t0 + 3T.
std::pair<Vec2, Vec2> follower_path(const Model& m, const LeaderPolyline& leader, int i) {
  const Follower& f = m.followers[i];
  return {f.controlled_start(), leader.at_target_time + f.offset};
}

// The probes' spacing: R, or more when the paths are long, to stay within kMaxGapProbes.
double probe_spacing(const Model& m, const LeaderPolyline& leader) {
  double total_length = 0;
  for (int i = 0; i < m.follower_count(); ++i) {
    const auto [from, to] = follower_path(m, leader, i);
    total_length += (to - from).norm();
  }
  for (std::size_t k = 1; k < leader.points.size(); ++k) {
    total_length += (leader.points[k] - leader.points[k - 1]).norm();
  }
  const double pieces =
      static_cast<double>(static_cast<std::size_t>(m.follower_count()) + leader.points.size());
  return std::max(m.params.R,
                  total_length / std::max(1.0, static_cast<double>(kMaxGapProbes) - pieces));
}

void add_gap_findings(const Model& m, double r_max, CheckReport& report) {
  const auto add = finding_adder(report);
  const int n = m.follower_count();
  // By the first follower whose path passes them (the leader's path last), then by obstacle.
  for (std::vector<ObstacleGap>* list : {&report.gaps_closed_by_zone, &report.impassable_gaps}) {
    std::sort(list->begin(), list->end(), [&](const ObstacleGap& l, const ObstacleGap& r) {
      const int lf = l.first_follower >= 0 ? l.first_follower : n;
      const int rf = r.first_follower >= 0 ? r.first_follower : n;
      return std::tie(lf, l.a, l.b) < std::tie(rf, r.a, r.b);
    });
  }
  auto where = [&](const ObstacleGap& g) {
    std::string on;
    if (g.first_follower >= 0) {
      on = "on the straight path of follower '" + m.followers[g.first_follower].name + "'";
      if (g.followers_passing > 1)
        on += " and " + std::to_string(g.followers_passing - 1) + " more";
      if (g.on_leader_path) on += " and on the leader's path";
    } else {
      on = "on the leader's path";
    }
    return "obstacles[" + std::to_string(g.a) + "] and obstacles[" + std::to_string(g.b) +
           "] leave a gap of " + fmt(g.gap) + " m at (" + fmt(g.where.x()) + ", " +
           fmt(g.where.y()) + "), " + on;
  };
  const double zone_width = 2 * m.params.R;
  add_listed(
      report.gaps_closed_by_zone, zone_yields(m.params) ? Severity::note : Severity::warning,
      "gap_closed_by_R",
      [&](const ObstacleGap& g) {
        return where(g) + ": wide enough for the bodies (" + fmt(g.body_width) +
               " m with the safety margin) but narrower than 2R = " + fmt(zone_width) +
               " m, so R closes it: followers pass it only when (6)'s zone yields "
               "(docs/liveness.md); " +
               what_the_run_does(m);
      },
      "gap(s) on the way that R closes", add);
  add_listed(
      report.impassable_gaps, Severity::note, "gap_impassable",
      [&](const ObstacleGap& g) {
        return where(g) + ": narrower than a body of radius " + fmt(r_max) +
               " with the safety margin (" + fmt(g.body_width) +
               " m): impassable, followers must go round";
      },
      "impassable gap(s) on the way", add);
}

}  // namespace

// Whether `obstacle` reaches into the open segment (from, to): a solid one with its inside, a
// segment obstacle by crossing it. One that only touches an end (a funnel's wall meeting a
// block's corner) does not. Its signed distance is convex along a line (it is convex), so a
// ternary search finds its least value.
bool crosses(const Obstacle& obstacle, const Vec2& from, const Vec2& to) {
  constexpr double kEnd = 1e-3;  // of the segment's length, kept off each end
  double lo = kEnd, hi = 1 - kEnd;
  auto distance = [&](double s) {
    return surface_point(obstacle, from + s * (to - from)).distance;
  };
  for (int k = 0; k < 60; ++k) {
    const double a = lo + (hi - lo) / 3, b = hi - (hi - lo) / 3;
    if (distance(a) < distance(b)) {
      hi = b;
    } else {
      lo = a;
    }
  }
  const double least = std::min({distance(kEnd), distance(1 - kEnd), distance(0.5 * (lo + hi))});
  return obstacle.shape == ObstacleShape::segment ? least <= 1e-9 : least < -1e-9;
}

// Grid points the check's way searches expand at most, over all followers: a search across a
// large pillar field expands thousands, and one per follower of pillars-1k took 30 s of the
// check (0.5 s before the searches). Their visibility tests' work (way_blocked()'s index queries
// and obstacles measured) is shared the same way: a small piece in a large region makes one test
// cost up to 1e5 queries, which the grid points alone do not bound (a fuzzed scene's check ran
// for minutes; at 5e7 units a 500-follower pillars-1k took 11 s under the fuzzers' sanitizers,
// 0.45 s in release, against 0.18 s now). Followers beyond either budget are not searched, and the
// check says so.
constexpr std::size_t kCheckWaySearchBudget = 400'000;
constexpr std::size_t kCheckWayVisibilityBudget = 10'000'000;

// Targets at the end of the run cut off from their followers' starts: one way search each (the
// way-finding layer's planner, plan_way()), which returns at once where the segment is clear. A
// target within the clearance of an obstacle is the blocked targets' finding, not this one; a
// search that exceeds its budget says nothing.
void find_unreachable_targets(const Model& m, const LeaderPath& path, CheckReport& report) {
  if (path.samples().empty()) return;
  const long end = leader_path_end(m);
  const double time = m.time_at(end);
  const Vec2 leader = path.at_step(end);
  const Box box = obstacles_bounding_box(m.obstacles);
  std::size_t points_left = kCheckWaySearchBudget, work_left = kCheckWayVisibilityBudget;
  int unsearched = 0;
  for (int i = 0; i < m.follower_count(); ++i) {
    if (points_left == 0 || work_left == 0) {
      ++unsearched;
      continue;
    }
    const Vec2 target = leader + m.offset_at(i, time);
    WayPlannerDef def = way_planner_def(m, i);
    def.budget = std::min(def.budget, points_left);
    def.visibility_budget = std::min(def.visibility_budget, work_left);
    const WaySearch way =
        plan_way(m.obstacles, m.obstacle_index, box, def, m.followers[i].start, target);
    points_left -= std::min(points_left, way.expanded);
    work_left -= std::min(work_left, way.visibility_work);
    if (way.result == WaySearch::Result::unreachable) {
      report.unreachable_targets.push_back({i, time, target});
    }
  }
  if (unsearched > 0) {
    finding_adder(report)(
        Severity::note, "target_search_budget",
        "the search for targets with no way to them stopped after " +
            std::to_string(m.follower_count() - unsearched) + " of " +
            std::to_string(m.follower_count()) + " followers (its budget of " +
            std::to_string(kCheckWaySearchBudget) + " grid points and " +
            std::to_string(kCheckWayVisibilityBudget) +
            " units of visibility work): the other followers' targets are not checked");
  }
}

void check_obstacles(const Model& m, const LeaderPath& path, CheckReport& report) {
  if (!m.has_obstacles()) return;
  find_blocked_targets(m, path, report);
  find_narrow_doorways(m, path, report);
  find_unreachable_targets(m, path, report);
  add_obstacle_findings(m, report);
}

// Gaps between two obstacles narrower than 2R on the way of the followers: the middle of the gap
// within R of a follower's straight path from its start to its target at t0 + 3T, or of the
// leader's path. Probes walk every path at a spacing of at least R, each querying the obstacle
// index: O(probes x obstacles near a probe), with each pair's gap computed once.
void check_gaps(const Model& m, const LeaderPath& path, CheckReport& report) {
  if (!m.has_obstacles() || m.follower_count() == 0) return;
  const LeaderPolyline leader = leader_polyline(m, path);
  GapWalker walker(m, probe_spacing(m, leader));
  // Paths 0..N-1: the followers' straight paths; path N: the leader's, piece by piece.
  const int n = m.follower_count();
  for (int i = 0; i < n; ++i) {
    const auto [from, to] = follower_path(m, leader, i);
    walker.walk(from, to, i);
  }
  for (std::size_t k = 1; k < leader.points.size(); ++k) {
    walker.walk(leader.points[k - 1], leader.points[k], n);
  }
  walker.sort_into(report.gaps_closed_by_zone, report.impassable_gaps);
  add_gap_findings(m, walker.r_max(), report);
}

}  // namespace ptnsb::detail
