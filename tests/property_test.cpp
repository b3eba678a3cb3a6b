// Properties of the controller on random models and states in the valid domain (RapidCheck):
// finite commands, an idempotent null-space projector, invariance under renaming the followers,
// and invariance under the thread count.
//
// RapidCheck picks the sizes, gains, times and a seed; the seed drives the bulk of the data
// (positions, offsets, estimates, the graph) through std::mt19937_64, so a counterexample is
// printed as a handful of numbers and shrinks towards few followers and small values.
// RC_PARAMS=seed=N reproduces a run.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include "base/thread_pool.hpp"
#include "ptnsb/controller/behaviours.hpp"
#include "ptnsb/controller/controller.hpp"

namespace ptnsb {
namespace {

/// A model and a state of the controller, as a run would hand them to compute_commands.
struct Case {
  Model model;
  State state;
};

/// What RapidCheck chooses; the rest follows from `seed`.
struct Choice {
  int followers = 1;
  std::uint64_t seed = 0;
  double spacing = 2;      ///< start grid pitch in units of the largest r_i + r_j
  double zone = 2;         ///< R in units of the largest r_i + r_j (> 1: R > r_ij)
  double time = 0;         ///< (t - t0) / T
  int sign_mode = 0;       ///< SignMode
  int latched = 0;         ///< 0: no latch set, 1: random latches, 2: all latched
  double extra_edges = 0;  ///< extra edges per follower beyond the spanning tree
};

Choice choose(int min_followers, int max_followers) {
  Choice c;
  c.followers = *rc::gen::inRange(min_followers, max_followers + 1);
  c.seed = *rc::gen::arbitrary<std::uint64_t>();
  c.spacing = 1.05 + *rc::gen::inRange(0, 300) / 100.0;
  c.zone = 1.05 + *rc::gen::inRange(0, 200) / 100.0;
  // Before, at and after each prescribed time t0 + T, t0 + 2T, t0 + 3T.
  c.time =
      *rc::gen::oneOf(rc::gen::map(rc::gen::inRange(0, 4500), [](int k) { return k / 1000.0; }),
                      rc::gen::element(0.0, 1.0, 2.0, 3.0, 1 - 1e-9, 2 + 1e-9, 3 - 1e-12));
  c.sign_mode = *rc::gen::inRange(0, 3);
  c.latched = *rc::gen::inRange(0, 3);
  c.extra_edges = *rc::gen::inRange(0, 3) / 2.0;
  RC_LOG() << "followers " << c.followers << ", seed " << c.seed << ", start pitch " << c.spacing
           << " and R " << c.zone << " x max r_ij, t = t0 + " << c.time << " T, sign mode "
           << c.sign_mode << ", latches " << c.latched << ", extra edges " << c.extra_edges
           << " per follower\n";
  return c;
}

/// The case for `c`: followers on a jittered grid (shuffled, so that index order is not spatial)
/// that never overlap, a random spanning tree from the leader plus extra edges in random order,
/// random estimates and gains in the ranges the scene loader and the check accept.
Case build(const Choice& c) {
  std::mt19937_64 random(c.seed);
  auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(random() >> 11) * 0x1.0p-53);
  };
  Case out;
  Model& m = out.model;
  Parameters& p = m.params;
  const int n = c.followers;
  const double r_max = uniform(0.05, 0.2);
  p.t0 = uniform(-5, 5);
  p.T = uniform(0.5, 2);
  p.h = uniform(1.1, 4);
  p.alpha = uniform(0, 50);
  p.c = uniform(0, 5);
  p.gamma = uniform(0, 10);
  p.c_io = uniform(0, 5);
  p.k_io = uniform(1.1, 5);
  p.k_w = uniform(0, 3);
  p.c_if = uniform(0, 5);
  p.k_if = uniform(1.1, 5);
  p.R = c.zone * 2 * r_max;
  p.boundary_layer = uniform(1e-3, 0.1);
  p.sign_mode = static_cast<SignMode>(c.sign_mode);
  m.dt = uniform(1e-4, 1e-2);

  // Starts: a grid of pitch s > 2 r_max, each point moved by less than (s - 2 r_max) / (2 sqrt 2)
  // per axis, so no two bodies overlap; offsets: a grid of pitch > R.
  const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const double pitch = c.spacing * 2 * r_max;
  const double jitter = (pitch - 2 * r_max) / (2 * std::sqrt(2.0)) * uniform(0.05, 0.95);
  const double offset_pitch = p.R * uniform(1.05, 2);
  std::vector<int> slot(n), offset_slot(n);
  std::iota(slot.begin(), slot.end(), 0);
  std::iota(offset_slot.begin(), offset_slot.end(), 0);
  std::shuffle(slot.begin(), slot.end(), random);
  std::shuffle(offset_slot.begin(), offset_slot.end(), random);
  const Vec2 corner(uniform(-50, 50), uniform(-50, 50));
  for (int i = 0; i < n; ++i) {
    Follower f;
    f.name = std::to_string(i + 1);
    f.radius = uniform(0.5 * r_max, r_max);
    f.start = corner + pitch * Vec2(slot[i] % columns, slot[i] / columns) +
              Vec2(uniform(-jitter, jitter), uniform(-jitter, jitter));
    f.offset = offset_pitch * Vec2(offset_slot[i] % columns - columns / 2.0,
                                   offset_slot[i] / columns - columns / 2.0);
    m.followers.push_back(f);
  }
  // A spanning tree in a random order (each follower hears the leader or an earlier one), then
  // extra edges; weights in [0.1, 3]; the edge list shuffled.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), random);
  std::vector<Edge> edges;
  std::set<std::pair<int, int>> seen;
  for (int k = 0; k < n; ++k) {
    const auto pick = static_cast<int>(random() % (k + 1));  // k: the leader
    const int sender = pick == k ? kLeader : order[pick];
    edges.push_back({sender, order[k], uniform(0.1, 3)});
    seen.insert({sender, order[k]});
  }
  const auto extra = static_cast<long>(c.extra_edges * n);
  for (long e = 0; e < extra && n > 1; ++e) {
    const int receiver = static_cast<int>(random() % n);
    const int sender = static_cast<int>(random() % (n + 1)) - 1;
    if (sender == receiver || !seen.insert({sender, receiver}).second) continue;
    edges.push_back({sender, receiver, uniform(0.1, 3)});
  }
  std::shuffle(edges.begin(), edges.end(), random);
  m.graph = Graph(n, edges);

  State& s = out.state;
  s = State::initial(m);
  s.time = p.t0 + c.time * p.T;
  s.step = static_cast<long>(std::floor(c.time * p.T / m.dt));
  s.leader_position = corner + Vec2(uniform(-5, 5), uniform(-5, 5));
  for (int i = 0; i < n; ++i) {
    s.estimate[i] = s.leader_position + Vec2(uniform(-3, 3), uniform(-3, 3));
    s.conflict_latch[i] = c.latched == 2 || (c.latched == 1 && random() % 2 == 0);
  }
  return out;
}

std::vector<FollowerCommand> commands_of(const Case& c, std::shared_ptr<ThreadPool> pool = {}) {
  ControllerWorkspace workspace;
  workspace.pool = std::move(pool);
  std::vector<FollowerCommand> out(c.state.position.size());
  compute_commands(c.model, c.state, workspace, out);
  return out;
}

bool finite(const Vec2& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y());
}

/// Whether every follower's nearest other follower is unique (no two at the same distance).
bool nearest_is_unique(const std::vector<Vec2>& points) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    double best = kInfinity, second = kInfinity;
    for (std::size_t j = 0; j < points.size(); ++j) {
      if (j == i) continue;
      const double d = (points[j] - points[i]).squaredNorm();
      if (d < best) {
        second = best;
        best = d;
      } else if (d < second) {
        second = d;
      }
    }
    if (points.size() > 2 && !(best < second)) return false;
  }
  return true;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool same_bits(const Vec2& a, const Vec2& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y());
}

RC_GTEST_PROP(ControllerProperties, CommandsAreFinite, ()) {
  Case c = build(choose(1, 200));
  // Also at and inside contact: two followers touching within a rounding error, or coincident.
  const int touch = *rc::gen::inRange(0, 5);
  if (touch > 0 && c.model.follower_count() >= 2) {
    const double r_01 = c.model.followers[0].radius + c.model.followers[1].radius;
    const double gap[] = {0, 0, 1e-15, 1e-9, 1e-3};
    c.state.position[1] = c.state.position[0] + Vec2(0.6, 0.8) * r_01 * (1 + gap[touch]);
    if (touch == 1) c.state.position[1] = c.state.position[0];
  }
  const std::vector<FollowerCommand> commands = commands_of(c);
  bool conflict = false, contact = false;
  for (std::size_t i = 0; i < commands.size(); ++i) {
    RC_ASSERT(finite(commands[i].input));
    RC_ASSERT(finite(commands[i].next_estimate));
    conflict = conflict || commands[i].conflict;
    contact = contact || commands[i].contact;
  }
  RC_CLASSIFY(conflict, "some follower in another's zone");
  RC_CLASSIFY(contact, "some follower in contact");
}

RC_GTEST_PROP(ControllerProperties, NullSpaceProjectorIsIdempotentAndAnnihilatesTheJacobian, ()) {
  Parameters p;
  p.R = 0.1 + *rc::gen::inRange(0, 1000) / 500.0;
  const double r_ij = p.R * *rc::gen::inRange(1, 1000) / 1001.0;
  // Anywhere from contact to the zone's edge, and the contact push inside it.
  const double d = *rc::gen::inRange(0, 1001) / 1000.0 * p.R * 1.2;
  const double angle = *rc::gen::inRange(0, 6284) / 1000.0;
  const Vec2 direction(std::cos(angle), std::sin(angle));
  p.sign_mode = static_cast<SignMode>(*rc::gen::inRange(0, 3));
  const double dt = 1e-3;
  const double gain = *rc::gen::inRange(0, 1000) / dt / 1000.0;
  const AvoidanceVelocity a = avoidance_velocity(
      p, {.distance = d, .direction = direction, .contact_distance = r_ij, .gain = gain, .dt = dt});
  const Mat2& P = a.projector;
  RC_ASSERT((P * P - P).cwiseAbs().maxCoeff() <= 1e-12);
  RC_ASSERT((P - P.transpose()).cwiseAbs().maxCoeff() <= 1e-15);  // an orthogonal projector
  if (a.conflict) RC_ASSERT((P * direction).norm() <= 1e-12);     // J_io^T is along n
}

/// `c` with follower i renamed perm[i]: followers, their state and the graph permuted alike.
Case permuted(const Case& c, const std::vector<int>& perm) {
  Case out = c;
  const int n = c.model.follower_count();
  for (int i = 0; i < n; ++i) {
    out.model.followers[perm[i]] = c.model.followers[i];
    out.state.position[perm[i]] = c.state.position[i];
    out.state.estimate[perm[i]] = c.state.estimate[i];
    out.state.conflict_latch[perm[i]] = c.state.conflict_latch[i];
  }
  std::vector<Edge> edges = c.model.graph.edges();  // same order: each receiver's sum, too
  for (Edge& e : edges) {
    if (e.sender != kLeader) e.sender = perm[e.sender];
    e.receiver = perm[e.receiver];
  }
  out.model.graph = Graph(n, edges);
  return out;
}

// Bitwise, not to a tolerance: every follower's command is computed by the same operations in
// the same order on the same operands under any naming. The observer sums a follower's in-edges in
// edge-list order, which the renaming keeps (the list is relabelled, not reordered); the nearest
// neighbour is the same body because it is unique (cases with a tie, which the grid breaks by the
// lowest index, are discarded), and its distance is computed from the same two points.
RC_GTEST_PROP(ControllerProperties, RenamingTheFollowersPermutesTheCommands, ()) {
  const Case c = build(choose(2, 200));
  RC_PRE(nearest_is_unique(c.state.position));
  const int n = c.model.follower_count();
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  std::mt19937_64 random(*rc::gen::arbitrary<std::uint64_t>());
  std::shuffle(perm.begin(), perm.end(), random);
  const std::vector<FollowerCommand> before = commands_of(c);
  const std::vector<FollowerCommand> after = commands_of(permuted(c, perm));
  for (int i = 0; i < n; ++i) {
    const FollowerCommand& a = before[i];
    const FollowerCommand& b = after[perm[i]];
    RC_ASSERT(same_bits(a.input, b.input));
    RC_ASSERT(same_bits(a.next_estimate, b.next_estimate));
    RC_ASSERT(same_bits(a.nearest_distance, b.nearest_distance));
    RC_ASSERT((a.nearest < 0 ? -1 : perm[a.nearest]) == b.nearest);
    RC_ASSERT(a.conflict == b.conflict);
    RC_ASSERT(a.contact == b.contact);
  }
}

// 1, 2 and 3 threads, with enough followers that both pools hand blocks to their workers
// (parallel_for runs inline below 512 followers per thread). The pools are made directly, not
// through ThreadPool::useful_threads, so 3 threads run even on a 2-core machine.
RC_GTEST_PROP(ControllerProperties, TheThreadCountChangesNoBit, ()) {
  const Case c = build(choose(1600, 2400));
  const std::vector<FollowerCommand> one = commands_of(c);
  for (int threads : {2, 3}) {
    auto pool = std::make_shared<ThreadPool>(threads);
    const std::vector<FollowerCommand> many = commands_of(c, pool);
    RC_ASSERT(pool->dispatches() == 1u);
    for (std::size_t i = 0; i < one.size(); ++i) {
      RC_ASSERT(same_bits(one[i].input, many[i].input));
      RC_ASSERT(same_bits(one[i].next_estimate, many[i].next_estimate));
      RC_ASSERT(same_bits(one[i].nearest_distance, many[i].nearest_distance));
      RC_ASSERT(one[i].nearest == many[i].nearest);
      RC_ASSERT(one[i].conflict == many[i].conflict);
    }
  }
}

}  // namespace
}  // namespace ptnsb
