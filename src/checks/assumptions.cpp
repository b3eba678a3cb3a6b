#include "ptnsb/checks/assumptions.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "ptnsb/controller/scale.hpp"
#include "ptnsb/geometry/disc_overlap.hpp"
#include "ptnsb/geometry/neighbour_grid.hpp"
#include "ptnsb/model/compile.hpp"
#include "ptnsb/safety/safety_stage.hpp"
#include "ptnsb/safety/wheel_limit.hpp"

namespace ptnsb {

namespace {

std::string fmt(double x) {
  if (std::isnan(x)) return "NaN";
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

std::string names(const Model& m, const std::vector<int>& indices, std::size_t limit = 10) {
  std::string out;
  for (std::size_t k = 0; k < indices.size() && k < limit; ++k) {
    out += (k ? ", '" : "'") + m.followers[indices[k]].name + "'";
  }
  if (indices.size() > limit) out += " and " + std::to_string(indices.size() - limit) + " more";
  return out;
}

}  // namespace

Lemma1 compute_lemma1(const Model& model, int max_followers) {
  Lemma1 out;
  const int n = model.follower_count();
  if (n > max_followers) {
    out.why_not = "N = " + std::to_string(n) + " > " + std::to_string(max_followers) +
                  ": the dense eigenvalue computation is skipped";
    return out;
  }
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (const Edge& e : model.graph.edges()) {
    H(e.receiver, e.receiver) += e.weight;
    if (e.sender != kLeader) H(e.receiver, e.sender) -= e.weight;
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(H.transpose());
  if (!lu.isInvertible()) {
    out.why_not = "H = L + B is singular (some follower is not reachable from the leader)";
    return out;
  }
  out.p = lu.solve(Eigen::VectorXd::Ones(n));
  const Eigen::MatrixXd P = out.p.asDiagonal();
  const Eigen::MatrixXd Q = P * H + H.transpose() * P;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> q_eigen(Q, Eigen::EigenvaluesOnly);
  out.q_eigenvalues = q_eigen.eigenvalues();
  out.lambda_max_P = out.p.maxCoeff();
  out.lambda_min_Q = q_eigen.eigenvalues().minCoeff();
  out.lambda_max_Q = q_eigen.eigenvalues().maxCoeff();
  out.Q_positive_definite = out.lambda_min_Q > 0 && out.p.minCoeff() > 0;
  out.alpha_bound_paper = out.lambda_max_P / out.lambda_max_Q;
  out.alpha_bound_usual = out.Q_positive_definite ? out.lambda_max_P / out.lambda_min_Q : kInfinity;
  out.computed = true;
  return out;
}

SampledBounds sample_bounds(const Model& model, long max_samples) {
  SampledBounds b;
  const long steps = model.step_count();
  const int n = model.follower_count();
  // Rounded up: steps + 1 sample times in strides of `stride` give at most max_samples samples.
  const long budget = std::max(1L, max_samples);
  const long stride = std::max(1L, (steps + budget) / budget);
  b.stride = stride;
  long k = 0;
  double t = 0;
  // Records the first non-finite value with the formula that gave it.
  auto track = [&](double value, double& sup, const char* key, const Expression& formula,
                   int follower) {
    if (!std::isfinite(value) && b.finite) {
      b.finite = false;
      b.first_nonfinite = NonFiniteSample{
          key, formula.text(), follower >= 0 ? model.followers[follower].name : "", k, t, value};
    }
    if (std::isfinite(value)) sup = std::max(sup, std::abs(value));
  };
  // Followers with their own disturbance, or a scene-wide one that depends on i, are sampled per
  // follower; the budget is shared so a swarm does not take minutes.
  const bool per_follower = model.disturbance_per_follower();
  const long follower_stride =
      per_follower ? std::max(1L, static_cast<long>(n) * ((steps + 1) / stride) / max_samples) : 1;
  std::string key;
  for (k = 0; k <= steps; k += stride) {
    t = model.time_at(k);
    ++b.samples;
    const double ux = (*model.leader_input.x)(t), uy = (*model.leader_input.y)(t);
    track(ux, b.leader_input_x, "leader.input[0]", *model.leader_input.x, -1);
    track(uy, b.leader_input_y, "leader.input[1]", *model.leader_input.y, -1);
    if (std::isfinite(ux) && std::isfinite(uy))
      b.leader_speed = std::max(b.leader_speed, std::hypot(ux, uy));
    const int count = per_follower ? n : 1;
    for (long i = (k / stride) % follower_stride; i < count; i += follower_stride) {
      const Follower& f = model.followers[i];
      const bool own = static_cast<bool>(f.disturbance.x);
      const VectorExpression& w = model.disturbance_of(static_cast<int>(i));
      const double number = static_cast<double>(i + 1);
      const double wx = (*w.x)(t, number), wy = (*w.y)(t, number);
      double unused = 0;
      for (int c = 0; c < 2 && b.finite; ++c) {
        key = (own ? "followers[" + std::to_string(i) + "].disturbance"
                   : std::string("disturbance")) +
              "[" + std::to_string(c) + "]";
        track(c == 0 ? wx : wy, unused, key.c_str(), c == 0 ? *w.x : *w.y,
              per_follower ? static_cast<int>(i) : -1);
      }
      if (std::isfinite(wx) && std::isfinite(wy))
        b.disturbance = std::max(b.disturbance, std::hypot(wx, wy));
    }
  }
  return b;
}

std::vector<Finding> check_model(const Model& m, long max_samples) {
  return check_scene(m, max_samples).findings;
}

namespace {

// Formation width across the unit direction `e` of the leader's motion: the extent of the bodies
// p_L + delta_i (radius r_i) along e's normal.
double formation_width(const Model& m, const Vec2& e) {
  const Vec2 across(-e.y(), e.x());
  double lo = kInfinity, hi = -kInfinity;
  for (const Follower& f : m.followers) {
    const double s = f.offset.dot(across);
    lo = std::min(lo, s - f.extent());
    hi = std::max(hi, s + f.extent());
  }
  return hi - lo;
}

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

// Targets inside obstacles and doorways narrower than the formation, along the leader's path
// sampled over the whole run (docs/obstacles.md).
// One finding per item for the first few of `items`, then one "and N more WHAT" finding.
template <class Item, class Describe, class Add>
void add_listed(const std::vector<Item>& items, Severity severity, const std::string& code,
                Describe&& describe, const std::string& what, Add&& add) {
  constexpr std::size_t kListed = 5;
  for (std::size_t k = 0; k < std::min(kListed, items.size()); ++k) {
    add(severity, code, describe(items[k]));
  }
  if (items.size() > kListed) {
    add(severity, code,
        "and " + std::to_string(items.size() - kListed) + " more " + what +
            " (ptnsb check --json lists them all)");
  }
}

template <class Add>
void check_obstacles(const Model& m, CheckReport& report, Add&& add) {
  if (!m.has_obstacles()) return;
  const long steps = m.step_count();
  const long stride = std::max(1L, (steps + kMaxPathSamples - 1) / kMaxPathSamples);
  const int n = m.follower_count();
  std::vector<int> blocked_index(n, -1);
  std::map<std::pair<int, int>, double> gaps;  // obstacle pairs seen near the leader
  std::set<std::pair<int, int>> reported;
  double reach = 0;  // the widest the formation can be: any doorway narrower is within it
  for (const Follower& f : m.followers) reach = std::max(reach, 2 * (f.offset.norm() + f.extent()));
  Vec2 leader = m.leader_start;
  for (long k = 0; k <= steps; k += stride) {
    const double t = m.time_at(k);
    const double span = static_cast<double>(std::min(stride, std::max(1L, steps - k))) * m.dt;
    const Vec2 u((*m.leader_input.x)(t), (*m.leader_input.y)(t));
    for (int i = 0; i < n; ++i) {
      const Follower& f = m.followers[i];
      const Vec2 target = leader + f.offset;
      int hit = -1;
      m.obstacle_index.for_each_near(target, f.extent() + kPolygonSkin, [&](int o) {
        if (hit < 0 || o < hit) {
          const Obstacle& ob = m.obstacles[o];
          if (surface_point(ob, target).distance <= obstacle_contact_distance(ob, f.extent())) {
            hit = o;
          }
        }
      });
      if (hit < 0) continue;
      if (blocked_index[i] < 0) {
        blocked_index[i] = static_cast<int>(report.blocked_targets.size());
        report.blocked_targets.push_back({i, hit, t, 0});
      }
      report.blocked_targets[blocked_index[i]].duration += span;
    }
    // Doorways: two obstacles whose distances from the leader add up to about their gap, with no
    // third one across the line between them; of those, the pair nearest the leader (least sum)
    // is the doorway it passes at this sample. In a field of pillars most pairs on either side
    // of the path have others between them, or nearer ones inside them.
    const double speed = u.norm();
    if (speed > 0 && std::isfinite(speed)) {
      std::vector<std::pair<int, SurfacePoint>> near;
      m.obstacle_index.for_each_near(leader, reach, [&](int o) {
        const SurfacePoint sp = surface_point(m.obstacles[o], leader);
        if (sp.distance <= reach) near.push_back({o, sp});
      });
      const double width = formation_width(m, u / speed);
      const double step_length = speed * span;
      struct Pair {
        double sum, gap;
        std::pair<int, int> key;
        std::size_t x, y;
      };
      std::vector<Pair> passing;
      for (std::size_t x = 0; x < near.size(); ++x) {
        for (std::size_t y = x + 1; y < near.size(); ++y) {
          const std::pair<int, int> key = std::minmax(near[x].first, near[y].first);
          auto found = gaps.find(key);
          if (found == gaps.end()) {
            found = gaps.emplace(key, obstacle_gap(m.obstacles[key.first], m.obstacles[key.second]))
                        .first;
          }
          const double gap = found->second;
          const double sum = near[x].second.distance + near[y].second.distance;
          if (gap > 0 && sum <= gap + step_length) passing.push_back({sum, gap, key, x, y});
        }
      }
      std::sort(passing.begin(), passing.end(), [](const Pair& l, const Pair& r) {
        return l.sum < r.sum || (l.sum == r.sum && l.key < r.key);
      });
      std::pair<int, int> door{-1, -1};
      double door_gap = 0;
      for (const Pair& c : passing) {
        const SurfacePoint& sx = near[c.x].second;
        const SurfacePoint& sy = near[c.y].second;
        // The line across the doorway, from the closest point of one to that of the other. It
        // lies within max(d_x, d_y) of the leader, so only nearer obstacles can cross it.
        const Vec2 from = leader - sx.distance * sx.normal;
        const Vec2 to = leader - sy.distance * sy.normal;
        const double within = std::max(sx.distance, sy.distance);
        bool crossed = false;
        for (std::size_t z = 0; z < near.size() && !crossed; ++z) {
          crossed = z != c.x && z != c.y && near[z].second.distance < within &&
                    crosses(m.obstacles[near[z].first], from, to);
        }
        if (!crossed) {
          door = c.key;
          door_gap = c.gap;
          break;
        }
      }
      if (door.first >= 0 && door_gap < width && !reported.count(door)) {
        reported.insert(door);
        report.narrow_doorways.push_back({door.first, door.second, door_gap, width, t, leader});
      }
    }
    leader += span * u;
  }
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

// True when the run's liveness rule lets (6)'s zone yield: the safety layer on (not only a speed
// limit) and `liveness` not switched off (docs/liveness.md).
bool zone_yields(const Parameters& p) {
  return p.safety && p.liveness;
}

// What the run will do about a gap or a pair of targets that R closes (docs/liveness.md): the
// safety layer's liveness rule lets the zone yield while a follower is held; with the layer off,
// or the rule, nothing does.
std::string what_the_run_does(const Model& m) {
  if (zone_yields(m.params)) {
    return "with the safety layer on, the liveness rule lets the zone yield toward r_ij + "
           "safety_margin while a follower is held there";
  }
  return std::string(m.params.safety ? "with liveness: false" : "with the safety layer off") +
         " nothing lets the zone yield: a follower held there stays, and the formation does not "
         "form";
}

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

// Gaps between two obstacles narrower than 2R on the way of the followers: the middle of the gap
// within R of a follower's straight path from its start to its target at t0 + 3T, or of the
// leader's path. Probes walk every path at a spacing of at least R (more when the paths are long,
// to stay within kMaxGapProbes), each querying the obstacle index: O(probes x obstacles near a
// probe), with each pair's gap computed once.
template <class Add>
void check_gaps(const Model& m, CheckReport& report, Add&& add) {
  if (!m.has_obstacles() || m.follower_count() == 0) return;
  const Parameters& p = m.params;
  const double zone_width = 2 * p.R;
  double r_max = 0;
  for (const Follower& f : m.followers) r_max = std::max(r_max, f.extent());
  // The leader's path, as check_obstacles samples it, and its position at t0 + 3T (or the end).
  const long steps = m.step_count();
  const long stride = std::max(1L, (steps + kMaxPathSamples - 1) / kMaxPathSamples);
  const double target_time = std::min(p.prescribed_time(3), m.time_at(steps));
  std::vector<Vec2> leader_path{m.leader_start};
  Vec2 leader_at_target_time = m.leader_start;
  for (long k = 0; k < steps; k += stride) {
    const double t = m.time_at(k);
    const double span = static_cast<double>(std::min(stride, steps - k)) * m.dt;
    const Vec2 u((*m.leader_input.x)(t), (*m.leader_input.y)(t));
    if (!u.allFinite()) break;  // formula_not_finite says so
    leader_path.push_back(leader_path.back() + span * u);
    if (t + span <= target_time + 0.5 * m.dt) leader_at_target_time = leader_path.back();
  }
  // Paths 0..N-1: the followers' straight paths; path N: the leader's, piece by piece.
  const int n = m.follower_count();
  auto follower_path = [&](int i) {
    const Follower& f = m.followers[i];
    return std::pair<Vec2, Vec2>{f.controlled_start(), leader_at_target_time + f.offset};
  };
  double total_length = 0;
  for (int i = 0; i < n; ++i) {
    const auto [from, to] = follower_path(i);
    total_length += (to - from).norm();
  }
  for (std::size_t k = 1; k < leader_path.size(); ++k) {
    total_length += (leader_path[k] - leader_path[k - 1]).norm();
  }
  const double pieces = static_cast<double>(n + leader_path.size());
  const double spacing =
      std::max(p.R, total_length / std::max(1.0, static_cast<double>(kMaxGapProbes) - pieces));
  const double query = zone_width + 0.5 * spacing;

  struct Candidate {
    int record = -1;  // index in `gaps`, -1: not a gap narrower than 2R
  };
  std::unordered_map<std::uint64_t, Candidate> seen;  // obstacle pairs met near a probe
  struct Record {
    ObstacleGap gap;
    int last_path = -1;
  };
  std::vector<Record> gaps;
  std::vector<int> local;
  auto walk = [&](const Vec2& from, const Vec2& to, int path) {
    const double length = (to - from).norm();
    const double probe_steps = std::ceil(length / spacing);
    // A path that is not finite (a leader input of 1e300 overflows it, found by the run fuzzer)
    // has no gap to report: converting NaN or infinity to a count would be undefined.
    if (!(probe_steps >= 0 && probe_steps <= static_cast<double>(kMaxGapProbes))) return;
    const auto probes = static_cast<long>(probe_steps);
    for (long k = 0; k <= probes; ++k) {
      const Vec2 at =
          probes > 0 ? from + (static_cast<double>(k) / static_cast<double>(probes)) * (to - from)
                     : from;
      local.clear();
      m.obstacle_index.for_each_surface_near(m.obstacles, at, query,
                                             [&](int o, ObstacleShape, const SurfacePoint& sp) {
                                               if (sp.distance <= query) local.push_back(o);
                                             });
      std::sort(local.begin(), local.end());
      for (std::size_t x = 0; x < local.size(); ++x) {
        for (std::size_t y = x + 1; y < local.size(); ++y) {
          const std::uint64_t key =
              static_cast<std::uint64_t>(local[x]) << 32 | static_cast<std::uint32_t>(local[y]);
          auto [found, inserted] = seen.try_emplace(key);
          if (inserted) {
            const Obstacle& a = m.obstacles[local[x]];
            const Obstacle& b = m.obstacles[local[y]];
            const double gap = obstacle_gap(a, b);
            if (gap > 0 && gap < zone_width) {
              found->second.record = static_cast<int>(gaps.size());
              ObstacleGap g;
              g.a = local[x];
              g.b = local[y];
              g.gap = gap;
              g.body_width = obstacle_contact_distance(a, r_max) +
                             obstacle_contact_distance(b, r_max) + p.safety_margin;
              g.where = gap_middle(a, b);
              gaps.push_back({g, -1});
            }
          }
          if (found->second.record < 0) continue;
          Record& r = gaps[found->second.record];
          if (r.last_path == path || distance_to_segment(r.gap.where, from, to) > p.R) continue;
          r.last_path = path;
          if (path < n) {
            if (r.gap.followers_passing++ == 0) r.gap.first_follower = path;
          } else {
            r.gap.on_leader_path = true;
          }
        }
      }
    }
  };
  for (int i = 0; i < n; ++i) {
    const auto [from, to] = follower_path(i);
    walk(from, to, i);
  }
  for (std::size_t k = 1; k < leader_path.size(); ++k) walk(leader_path[k - 1], leader_path[k], n);
  for (const Record& r : gaps) {
    if (r.last_path < 0) continue;  // met near a probe, but not within R of a path
    (r.gap.gap <= r.gap.body_width ? report.impassable_gaps : report.gaps_closed_by_zone)
        .push_back(r.gap);
  }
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
  const bool yields = zone_yields(p);
  add_listed(
      report.gaps_closed_by_zone, yields ? Severity::note : Severity::warning, "gap_closed_by_R",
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

namespace {

// A callable add(severity, code, message) that appends one finding to `report`.
auto finding_adder(CheckReport& report) {
  return [&report](Severity s, std::string code, std::string message) {
    report.findings.push_back({s, std::move(code), std::move(message)});
  };
}

// Assumption 1: a directed spanning tree rooted at the leader.
void check_assumption1(const Model& m, CheckReport& report) {
  const auto add = finding_adder(report);
  report.unreachable = m.graph.unreachable_from_leader();
  const std::vector<int>& unreachable = report.unreachable;
  if (!unreachable.empty()) {
    add(Severity::warning, "assumption1_unreachable",
        "Assumption 1 fails: the leader cannot reach follower" +
            std::string(unreachable.size() > 1 ? "s " : " ") + names(m, unreachable) +
            " by a directed path; their estimates never converge");
  }
}

// Lemma 1 and the observer gain. Lemma 1 makes Q positive definite whenever H is invertible
// (Assumption 1 holds, which is when it is computed), so no finding guards it: the report still
// carries lambda_min(Q).
void check_lemma1(const Model& m, CheckReport& report) {
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  report.lemma1 = compute_lemma1(m);
  const Lemma1& lemma = report.lemma1;
  if (lemma.computed) {
    if (p.alpha < lemma.alpha_bound_paper) {
      add(Severity::warning, "alpha_below_paper_bound",
          "alpha = " + fmt(p.alpha) + " is below the paper's bound lambda_max(P)/lambda_max(Q) = " +
              fmt(lemma.alpha_bound_paper));
    }
    if (p.alpha < lemma.alpha_bound_usual) {
      add(Severity::warning, "alpha_below_usual_bound",
          "alpha = " + fmt(p.alpha) + " is below lambda_max(P)/lambda_min(Q) = " +
              fmt(lemma.alpha_bound_usual) + " (the usual form of the bound in Lemma 1)");
    }
  }
}

// Assumption 2 and the sign gains, from the formulas sampled at the run's sample times.
void check_sampled_inputs(const Model& m, long max_samples, CheckReport& report) {
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  report.bounds = sample_bounds(m, max_samples);
  const SampledBounds& bounds = report.bounds;
  if (!bounds.finite) {
    const NonFiniteSample& bad = *bounds.first_nonfinite;
    add(Severity::error, "formula_not_finite",
        bad.key + " '" + bad.formula + "' gives " + fmt(bad.value) + " at t = " + fmt(bad.time) +
            " (step " + std::to_string(bad.step) +
            (bad.follower.empty() ? std::string() : ", follower '" + bad.follower + "'") +
            "): expected a finite value at every sample time");
  }
  const double sup_component = std::max(bounds.leader_input_x, bounds.leader_input_y);
  if (p.gamma < sup_component) {
    add(Severity::warning, "gamma_below_leader_input",
        "gamma = " + fmt(p.gamma) + " is below sup_t |u_L,k(t)| = " + fmt(sup_component) +
            " (sampled): the observer (5) needs gamma >= every component of the leader input");
  }
  if (p.k_w < bounds.disturbance) {
    add(Severity::warning, "k_w_below_disturbance",
        "k_w = " + fmt(p.k_w) + " is below sup_t |w_i(t)| = " + fmt(bounds.disturbance) +
            " (sampled): (6) and (7) need k_w >= sigma_1");
  }
}

// Gains of (3)-(8).
void check_gains(const Model& m, CheckReport& report) {
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  if (!(p.h > 1)) add(Severity::warning, "h_not_above_1", "h = " + fmt(p.h) + ": (3) needs h > 1");
  if (!(p.k_io > 1)) {
    add(Severity::warning, "k_io_not_above_1", "k_io = " + fmt(p.k_io) + ": (6) needs k_io > 1");
  }
  if (!(p.k_if > 1)) {
    add(Severity::warning, "k_if_not_above_1", "k_if = " + fmt(p.k_if) + ": (7) needs k_if > 1");
  }
  for (auto [name, value] : {std::pair{"c", p.c}, {"c_io", p.c_io}, {"c_if", p.c_if}}) {
    if (!(value > 0)) {
      add(Severity::warning, std::string(name) + "_not_positive",
          std::string(name) + " = " + fmt(value) + ": the paper needs it > 0");
    }
  }
  if (!(p.alpha > 0)) add(Severity::warning, "alpha_not_positive", "alpha must be > 0");
}

// R against the bodies: every r_i + r_j must be below it (r_i + l_i for robots that turn: the
// disc about q_i the law keeps apart).
void check_radius_against_bodies(const Model& m, CheckReport& report) {
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  double max_rij = 0;
  {
    std::vector<double> radii;
    for (const Follower& f : m.followers) radii.push_back(f.extent());
    std::sort(radii.rbegin(), radii.rend());
    if (radii.size() >= 2) max_rij = radii[0] + radii[1];
  }
  report.max_rij = max_rij;
  if (m.follower_count() >= 2 && !(p.R > max_rij)) {
    add(Severity::error, "R_not_above_rij",
        "R = " + fmt(p.R) + " must exceed every r_i + r_j (largest " + fmt(max_rij) + ")" +
            (m.has_turning_robots() ? "; for a robot that turns r_i is r_i + l_i, the disc about "
                                      "the point it is steered by (docs/robots.md)"
                                    : ""));
  }
}

// R against the formation: the closest two offsets must be farther apart than R.
void check_radius_against_offsets(const Model& m, CheckReport& report) {
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  if (m.follower_count() < 2) return;
  std::vector<Vec2> offsets;
  for (const Follower& f : m.followers) offsets.push_back(f.offset);
  NeighbourGrid grid;
  grid.build(offsets, p.R);
  double min_offset = kInfinity;
  int a = 0, b = 0;
  for (int i = 0; i < m.follower_count(); ++i) {
    const auto nearest = grid.nearest(i);
    if (nearest.distance < min_offset) {
      min_offset = nearest.distance;
      a = i;
      b = nearest.index;
    }
  }
  report.min_offset_distance = min_offset;
  report.offset_pair[0] = a;
  report.offset_pair[1] = b;
  // Every pair within R, each once: O(N x offsets within R of one), with the grid's cells of R.
  long within = 0;
  for (int i = 0; i < m.follower_count(); ++i) {
    grid.for_each_within(i, p.R, [&](int j, double) { within += j > i ? 1 : 0; });
  }
  report.offset_pairs_within_zone = within;
  if (!(p.R < min_offset)) {
    add(Severity::warning, "R_not_below_offsets",
        "R = " + fmt(p.R) + " is not below min |delta_i - delta_j| = " + fmt(min_offset) +
            " (followers '" + m.followers[a].name + "' and '" + m.followers[b].name + "'; " +
            std::to_string(within) + " pair(s) of targets within R in all): the formation itself " +
            "keeps them in each other's avoidance zone, so they can reach their targets only "
            "when " +
            "(6)'s zone yields (docs/liveness.md); " + what_the_run_does(m));
  }
}

// Followers that start inside each other's zone: (6) is active from the first step.
void check_starts_in_zone(const Model& m, CheckReport& report) {
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  if (m.follower_count() < 2) return;
  NeighbourGrid grid;
  std::vector<Vec2> starts;
  for (const Follower& f : m.followers) starts.push_back(f.controlled_start());
  grid.build(starts, p.R);
  std::vector<int> in_zone;
  for (int i = 0; i < m.follower_count(); ++i) {
    if (grid.nearest(i).distance <= p.R) in_zone.push_back(i);
  }
  report.start_in_zone = in_zone;
  if (!in_zone.empty()) {
    add(Severity::note, "starts_in_zone",
        std::to_string(in_zone.size()) + " follower(s) start within R of another (" +
            names(m, in_zone) + "): collision avoidance is active from t0");
  }
}

// The ranges Box2D's floats can hold (below).
constexpr double kMaxCoordinate = 1e6;
constexpr double kMaxSpeed = 1e6, kMinDt = 1e-9, kMaxDt = 1e6;

// Box2D stores positions as float: beyond 1e6 m its resolution (1/16 m) is coarser than any
// body, and beyond FLT_MAX the conversion is undefined behaviour.
void check_coordinates(const Model& m, CheckReport& report) {
  const auto add = finding_adder(report);
  auto too_far = [&](const Vec2& v) { return v.cwiseAbs().maxCoeff() > kMaxCoordinate; };
  for (int i = 0; i < m.follower_count(); ++i) {
    const Follower& f = m.followers[i];
    for (auto [key, v] : {std::pair{"start", f.start},
                          {"offset", f.offset},
                          {"initial_estimate", f.initial_estimate}}) {
      if (!too_far(v)) continue;
      add(Severity::error, "coordinate_too_large",
          "followers[" + std::to_string(i) + "]." + key + " = (" + fmt(v.x()) + ", " + fmt(v.y()) +
              ") of follower '" + f.name + "': expected |x|, |y| <= " + fmt(kMaxCoordinate) +
              " m (Box2D stores positions as float)");
    }
  }
  if (too_far(m.leader_start)) {
    add(Severity::error, "coordinate_too_large",
        "leader.start = (" + fmt(m.leader_start.x()) + ", " + fmt(m.leader_start.y()) +
            "): expected |x|, |y| <= " + fmt(kMaxCoordinate) +
            " m (Box2D stores positions as float)");
  }
}

// Box2D keeps radii and velocities as float as well, and the controller's gains reach 1/dt, so
// its commands grow like (distance + run length x speed) / dt. Radii within the coordinates'
// bound, speeds within that bound per second and dt in [1e-9, 1e6] s keep every command many
// orders of magnitude inside float's range; beyond them a command can overflow to infinity,
// which Box2D's step turns into NaN positions.
void check_command_range(const Model& m, CheckReport& report) {
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  const SampledBounds& bounds = report.bounds;
  for (int i = 0; i < m.follower_count(); ++i) {
    const Follower& f = m.followers[i];
    if (f.radius <= kMaxCoordinate) continue;
    add(Severity::error, "radius_too_large",
        "followers[" + std::to_string(i) + "].radius = " + fmt(f.radius) + " of follower '" +
            f.name + "': expected at most " + fmt(kMaxCoordinate) +
            " m (Box2D stores radii as float)");
  }
  for (auto [what, value] :
       {std::pair{"sampled sup |u_L,x| (leader.input[0])", bounds.leader_input_x},
        {"sampled sup |u_L,y| (leader.input[1])", bounds.leader_input_y},
        {"sampled sup |w_i| (disturbance)", bounds.disturbance},
        {"parameters.gamma", p.gamma},
        {"parameters.k_w", p.k_w}}) {
    if (value <= kMaxSpeed) continue;
    add(Severity::error, "speed_too_large",
        std::string(what) + " = " + fmt(value) + " m/s: expected at most " + fmt(kMaxSpeed) +
            " m/s (Box2D keeps velocities as float, and the commands grow with the speeds)");
  }
  if (!(m.dt >= kMinDt && m.dt <= kMaxDt)) {
    add(Severity::error, "dt_out_of_range",
        "dt = " + fmt(m.dt) + " s: expected " + fmt(kMinDt) + " to " + fmt(kMaxDt) +
            " s (the gains reach 1/dt, and Box2D steps by dt as a float)");
  }
}

// Box2D moves a body at most kMaxTranslationPerStep (b2_maxTranslation) per step. The first
// step's speed is about the leader's plus k_w plus the disturbance plus the formation gain times
// the largest start error.
void check_first_step_translation(const Model& m, CheckReport& report) {
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  const SampledBounds& bounds = report.bounds;
  double max_start_error = 0;
  for (const Follower& f : m.followers) {
    max_start_error =
        std::max(max_start_error, (f.initial_estimate + f.offset - f.controlled_start()).norm());
  }
  const double g0 = PrescribedGain{p.c_if, p.k_if, 2}.sampled(p, p.t0, m.dt);
  // Under a speed limit the command is saturated before the disturbance is added.
  const double speed =
      std::min(bounds.leader_speed + p.k_w * std::sqrt(2.0) + g0 * max_start_error, p.max_speed) +
      bounds.disturbance;
  report.first_step_speed = speed;
  report.first_step_move = speed * m.dt;
  report.max_translation = kMaxTranslationPerStep;
  if (speed * m.dt > kMaxTranslationPerStep) {
    add(Severity::warning, "dt_exceeds_box2d_translation",
        "dt = " + fmt(m.dt) + " times the estimated first-step speed " + fmt(speed) +
            " m/s exceeds Box2D's limit of " + fmt(kMaxTranslationPerStep) +
            " m per step: Box2D would clip the motion; reduce dt");
  }
}

// Under a speed limit, prescribed time is feasible only if every target is reachable: follower
// i must cover |p_L(t0 + 3T) + delta_i - p_i(t0)| by t0 + 3T, and then keep up with the leader.
// A diff_drive robot's wheels bound its forward speed by max_wheel_speed as well: straight ahead
// both wheels turn at v (docs/robots.md).
void check_speed_limit(const Model& m, CheckReport& report) {
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  const SampledBounds& bounds = report.bounds;
  const auto own_limit = [&](const Follower& f) {
    const bool wheels = f.robot.model == RobotModel::diff_drive;
    return wheels ? std::min(p.max_speed, f.robot.max_wheel_speed) : p.max_speed;
  };
  bool limited = false;
  for (const Follower& f : m.followers) limited = limited || std::isfinite(own_limit(f));
  if (!limited) return;
  const double tau = p.prescribed_time(3);
  const long steps = std::lround((tau - p.t0) / m.dt);
  const long stride = std::max(1L, steps / 100000);  // a bounded leader path, as sample_bounds
  Vec2 leader = m.leader_start;
  for (long k = 0; k < steps; k += stride) {
    const double t = m.time_at(k);
    const double span = static_cast<double>(std::min(stride, steps - k)) * m.dt;
    leader += span * Vec2((*m.leader_input.x)(t), (*m.leader_input.y)(t));
  }
  std::vector<int> unreachable_in_time, wheel_limited;
  double worst = 0, worst_wheels = 0;
  for (int i = 0; i < m.follower_count(); ++i) {
    const Follower& f = m.followers[i];
    const double path = (leader + f.offset - f.controlled_start()).norm();
    const double needed = path / (tau - p.t0);
    if (path > p.max_speed * (tau - p.t0)) {
      unreachable_in_time.push_back(i);
      worst = std::max(worst, needed);
    } else if (path > own_limit(f) * (tau - p.t0)) {
      wheel_limited.push_back(i);
      worst_wheels = std::max(worst_wheels, needed);
    }
  }
  report.speed_limited_followers = unreachable_in_time;
  report.speed_limited_followers.insert(report.speed_limited_followers.end(), wheel_limited.begin(),
                                        wheel_limited.end());
  if (!unreachable_in_time.empty()) {
    add(Severity::warning, "speed_limit_misses_prescribed_time",
        std::to_string(unreachable_in_time.size()) + " follower(s) (" +
            names(m, unreachable_in_time) +
            ") cannot reach their target p_L(t0+3T) + delta_i by t0 + 3T = " + fmt(tau) +
            " at max_speed = " + fmt(p.max_speed) + " m/s: it needs up to " + fmt(worst) +
            " m/s on a straight path; prescribed time cannot hold");
  }
  if (!wheel_limited.empty()) {
    add(Severity::warning, "wheel_limit_misses_prescribed_time",
        std::to_string(wheel_limited.size()) + " diff_drive follower(s) (" +
            names(m, wheel_limited) +
            ") cannot reach their target p_L(t0+3T) + delta_i by t0 + 3T = " + fmt(tau) +
            " with wheels of max_wheel_speed = " +
            fmt(m.followers[wheel_limited.front()].robot.max_wheel_speed) +
            " m/s (the most a robot drives straight ahead): it needs up to " + fmt(worst_wheels) +
            " m/s on a straight path; prescribed time cannot hold");
  }
  if (!std::isfinite(p.max_speed)) return;
  if (bounds.leader_speed > p.max_speed) {
    add(Severity::warning, "leader_faster_than_speed_limit",
        "sup |u_L| = " + fmt(bounds.leader_speed) + " m/s exceeds max_speed = " + fmt(p.max_speed) +
            " m/s: the formation cannot keep up with the leader");
  }
}

// A robot that turns is steered through a point l ahead of its axle, at omega = (the law's
// velocity across the heading) / l: a small l with a fast law turns the body more than Box2D
// integrates in one step (b2_maxRotation, a quarter turn), and Box2D clips the turn silently.
// The rate is the follower's own bound: its speed bound (max_speed, else the first step's
// estimated speed) over l, and for diff_drive at most 2 max_wheel_speed / b (the rhombus's
// corner across the heading). With the safety layer on, a clipped turn voids the layer's bound
// on the arc (docs/robots.md): an error then.
void check_robots(const Model& m, CheckReport& report) {
  if (!m.has_turning_robots()) return;
  const auto add = finding_adder(report);
  const Parameters& p = m.params;
  std::vector<int> too_short;
  double worst_turn = 0, worst_rate = 0;
  for (int i = 0; i < m.follower_count(); ++i) {
    const Robot& robot = m.followers[i].robot;
    if (!robot.turns()) continue;
    const double speed = std::isfinite(p.max_speed) ? p.max_speed : report.first_step_speed;
    double rate = speed / robot.lookahead;
    if (const WheelLimit wheels(robot); wheels.limited()) {
      rate = std::min(rate, wheels.max_turn_rate());
    }
    const double turn = rate * m.dt;
    if (turn > kMaxRotationPerStep) {
      too_short.push_back(i);
      if (turn > worst_turn) {
        worst_turn = turn;
        worst_rate = rate;
      }
    }
  }
  if (!too_short.empty()) {
    add(p.safety ? Severity::error : Severity::warning, "lookahead_too_small_for_dt",
        std::to_string(too_short.size()) + " turning follower(s) (" + names(m, too_short) +
            ") can be asked to turn at up to " + fmt(worst_rate) + " rad/s, " + fmt(worst_turn) +
            " rad in one step of dt = " + fmt(m.dt) +
            " s: Box2D turns a body at most a quarter turn (1.571 rad) per step and clips the "
            "rest" +
            (p.safety ? ", which voids the safety layer's bound on the arc" : "") +
            "; use a longer lookahead, a smaller dt or a lower max_speed (omega = u / l)");
  }
  // The discs about the controlled points, r_i + l_i, that the layer keeps apart: overlapping at
  // t0 (the bodies themselves do not, compile() checks that), the layer first pushes them apart.
  std::vector<Vec2> controlled;
  std::vector<double> extents;
  for (const Follower& f : m.followers) {
    controlled.push_back(f.controlled_start());
    extents.push_back(f.extent() + 0.5 * p.safety_margin);
  }
  if (const auto overlap =
          first_disc_overlap(controlled, extents, m.max_radius() + p.safety_margin)) {
    add(Severity::warning, "controlled_discs_overlap_at_start",
        "followers '" + m.followers[overlap->j].name + "' and '" + m.followers[overlap->i].name +
            "' start with the discs about their controlled points (radius r_i + l_i) " +
            fmt(overlap->distance) +
            " m apart, within r_i + l_i + r_j + l_j + safety_margin = " + fmt(overlap->limit) +
            " m: the safety layer pushes them apart from the first step (a heading away from "
            "each other, or a shorter lookahead, avoids it; docs/robots.md)");
  }
  // The disturbance bound with the arc term against the speed bound: a layer that must push
  // faster than any command can go holds no pair at its distance.
  if (p.safety) {
    const SafetyFilterDef def = safety_filter_def(m);
    const double speed_bound = command_speed_bound(m);
    if (def.k_w >= speed_bound) {
      add(Severity::warning, "arc_bound_exceeds_speed",
          "the safety layer's disturbance bound k_w + the arc of turning robots, " + fmt(def.k_w) +
              " m/s, is not below the speed bound S = " + fmt(speed_bound) +
              " m/s: pairs near their distance cannot be kept there (infeasible steps); use a "
              "longer lookahead, a smaller dt or a smaller k_w (docs/robots.md)");
    }
  }
}

}  // namespace

CheckReport check_scene(const Model& m, long max_samples) {
  validate(m);  // a Model built by hand gets a ModelError, not a dereferenced null formula
  CheckReport report;
  // In this order: the findings are listed as they are added.
  check_assumption1(m, report);
  check_lemma1(m, report);
  check_sampled_inputs(m, max_samples, report);
  check_gains(m, report);
  check_radius_against_bodies(m, report);
  check_radius_against_offsets(m, report);
  check_starts_in_zone(m, report);
  check_coordinates(m, report);
  check_command_range(m, report);
  check_first_step_translation(m, report);
  check_speed_limit(m, report);
  check_robots(m, report);
  check_obstacles(m, report, finding_adder(report));
  check_gaps(m, report, finding_adder(report));
  return report;
}

}  // namespace ptnsb
