#include "ptnsb/scene/procedural.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>

#include "ptnsb/geometry/disc_overlap.hpp"

namespace ptnsb {
namespace {

// std::mt19937_64 is specified bit for bit by the standard; the conversion to [0, 1) is ours, so
// the same seed gives the same scene with any standard library.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  std::uint64_t below(std::uint64_t n) { return engine_() % n; }  // n is tiny next to 2^64

 private:
  std::mt19937_64 engine_;
};

// Separate streams for starts and graph, so changing one pattern does not reshuffle the other.
constexpr std::uint64_t kStartStream = 0x5354415254ULL;      // "START"
constexpr std::uint64_t kGraphStream = 0x4752415048ULL;      // "GRAPH"
constexpr std::uint64_t kRadiusStream = 0x524144495553ULL;   // "RADIUS"
constexpr std::uint64_t kPermutationStream = 0x5045524dULL;  // "PERM"
constexpr std::uint64_t kObstacleStream = 0x4f4253ULL;       // "OBS"

int default_columns(int count) {
  return std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count)))));
}

// Position of item i on a row-major grid of `columns`, centred on the origin.
Vec2 grid_point(int i, int count, int columns, double spacing) {
  const int rows = (count + columns - 1) / columns;
  const int row = i / columns, col = i % columns;
  return Vec2((col - 0.5 * (columns - 1)) * spacing, (row - 0.5 * (rows - 1)) * spacing);
}

std::vector<Vec2> make_offsets(const OffsetPattern& o, int count) {
  std::vector<Vec2> out;
  out.reserve(count);
  const double s = o.spacing;
  switch (o.shape) {
    case OffsetPattern::Shape::grid: {
      const int columns = o.columns > 0 ? o.columns : default_columns(count);
      for (int i = 0; i < count; ++i) out.push_back(grid_point(i, count, columns, s));
      break;
    }
    case OffsetPattern::Shape::circle: {
      // Chord between neighbours 2 r sin(pi/N) = s.
      const double radius = count >= 2 ? s / (2 * std::sin(std::numbers::pi / count)) : s;
      for (int i = 0; i < count; ++i) {
        const double a = 2 * std::numbers::pi * i / count;
        out.push_back(radius * Vec2(std::cos(a), std::sin(a)));
      }
      break;
    }
    case OffsetPattern::Shape::rings: {
      // Ring k has radius k s and holds at most floor(pi / asin(1/(2k))) points, so neighbours on
      // a ring are at least s apart (chord 2 k s sin(pi/n) >= s); rings are s apart radially.
      for (int ring = 1; static_cast<int>(out.size()) < count; ++ring) {
        const int capacity =
            static_cast<int>(std::floor(std::numbers::pi / std::asin(1.0 / (2.0 * ring)) + 1e-9));
        const int here = std::min(capacity, count - static_cast<int>(out.size()));
        for (int j = 0; j < here; ++j) {
          const double a = 2 * std::numbers::pi * j / here;
          out.push_back(ring * s * Vec2(std::cos(a), std::sin(a)));
        }
      }
      break;
    }
    case OffsetPattern::Shape::antipodal:
    case OffsetPattern::Shape::permutation:
    case OffsetPattern::Shape::crossing:
      break;  // derived from the starts (derived_offsets)
  }
  return out;
}

// The followers' radii, and how an error names "twice the largest of them".
struct Radii {
  std::vector<double> values;
  double max = 0;
  bool mixed = false;

  explicit Radii(std::vector<double> radii, bool is_range) : values(std::move(radii)) {
    mixed = is_range;
    for (double r : values) max = std::max(max, r);
    if (!is_range) {
      for (double r : values) mixed = mixed || r != max;
    }
  }
  std::string twice_largest() const {
    return (mixed ? "2 x the largest radius = " : "2 radius = ") + std::to_string(2 * max);
  }
};

// One radius, or a seeded uniform one in [radius, radius_max) each, from a stream of its own so
// that a radius range does not move the starts of the same seed.
Radii make_radii(const FollowerPattern& f, std::uint64_t seed) {
  std::vector<double> radii(f.count, f.radius);
  const bool range = f.radius_max > f.radius;
  if (range) {
    Random random(seed ^ kRadiusStream);
    for (double& r : radii) r = random.uniform(f.radius, f.radius_max);
  }
  return Radii(std::move(radii), range);
}

// What a start layout may need besides its own pattern: the offsets, when they were generated
// first (jittered_grid takes the offset grid's columns, jittered_offsets the offsets themselves).
struct OffsetsSoFar {
  const OffsetPattern* pattern = nullptr;  // null for explicitly listed followers
  const std::vector<Vec2>* offsets = nullptr;
};

std::vector<Vec2> jittered_grid(const StartPattern& st, const Radii& radii, OffsetsSoFar given,
                                Random& random) {
  const int count = static_cast<int>(radii.values.size());
  if (st.spacing - 2 * std::sqrt(2.0) * st.jitter <= 2 * radii.max) {
    throw PatternError("spacing - 2 sqrt(2) jitter = " +
                       std::to_string(st.spacing - 2 * std::sqrt(2.0) * st.jitter) +
                       " must exceed " + radii.twice_largest() +
                       ", or two bodies could start overlapping");
  }
  int columns = st.columns;
  if (columns <= 0) {
    columns = given.pattern != nullptr && given.pattern->shape == OffsetPattern::Shape::grid &&
                      given.pattern->columns > 0
                  ? given.pattern->columns
                  : default_columns(count);
  }
  std::vector<Vec2> out;
  out.reserve(count);
  for (int i = 0; i < count; ++i) {
    const double jx = random.uniform(-st.jitter, st.jitter);
    const double jy = random.uniform(-st.jitter, st.jitter);
    out.push_back(st.center + grid_point(i, count, columns, st.spacing) + Vec2(jx, jy));
  }
  return out;
}

std::vector<Vec2> jittered_offsets(const StartPattern& st, const Radii& radii, OffsetsSoFar given,
                                   Random& random) {
  if (given.offsets == nullptr || given.pattern->derived_from_starts()) {
    throw PatternError(
        "jittered_offsets needs offsets of their own (grid, circle or rings), generated first",
        "starts.shape");
  }
  // Every own-layout shape keeps offsets at least `spacing` apart.
  const double spacing = given.pattern->spacing;
  if (spacing - 2 * std::sqrt(2.0) * st.jitter <= 2 * radii.max) {
    throw PatternError("offset spacing - 2 sqrt(2) jitter = " +
                       std::to_string(spacing - 2 * std::sqrt(2.0) * st.jitter) + " must exceed " +
                       radii.twice_largest() + ", or two bodies could start overlapping");
  }
  std::vector<Vec2> out;
  out.reserve(given.offsets->size());
  for (const Vec2& offset : *given.offsets) {
    const double jx = random.uniform(-st.jitter, st.jitter);
    const double jy = random.uniform(-st.jitter, st.jitter);
    out.push_back(st.center + offset + Vec2(jx, jy));
  }
  return out;
}

// Dart throwing on a background grid of cell min_spacing / sqrt(2): a cell holds at most one point,
// and a new point is checked against the 5 x 5 cells around it. O(N) expected.
std::vector<Vec2> random_box(const StartPattern& st, const Radii& radii, Random& random) {
  const int count = static_cast<int>(radii.values.size());
  if (st.min_spacing <= 2 * radii.max) {
    throw PatternError("min_spacing = " + std::to_string(st.min_spacing) + " must exceed " +
                       radii.twice_largest());
  }
  const double cell = st.min_spacing / std::sqrt(2.0);
  const auto nx = static_cast<std::int64_t>(std::ceil(st.size.x() / cell));
  const auto ny = static_cast<std::int64_t>(std::ceil(st.size.y() / cell));
  if (static_cast<double>(nx) * static_cast<double>(ny) > kMaxStartCells) {
    std::ostringstream message;
    message << "the box is too large for its min_spacing: " << static_cast<double>(nx) << " x "
            << static_cast<double>(ny) << " cells of min_spacing / sqrt(2), more than "
            << kMaxStartCells << "; shrink the box or raise min_spacing";
    throw PatternError(message.str());
  }
  std::vector<int> cells(static_cast<std::size_t>(nx * ny), -1);
  std::vector<Vec2> out;
  out.reserve(count);
  const Vec2 corner = st.center - 0.5 * st.size;
  const long max_attempts = 100L * count + 1000;
  long attempts = 0;
  while (static_cast<int>(out.size()) < count) {
    if (++attempts > max_attempts) {
      throw PatternError("placed only " + std::to_string(out.size()) + " of " +
                         std::to_string(count) + " starts in the box at min_spacing " +
                         std::to_string(st.min_spacing) + ": enlarge the box");
    }
    const Vec2 q = corner + Vec2(random.uniform() * st.size.x(), random.uniform() * st.size.y());
    const auto cx = std::min(nx - 1, static_cast<std::int64_t>((q.x() - corner.x()) / cell));
    const auto cy = std::min(ny - 1, static_cast<std::int64_t>((q.y() - corner.y()) / cell));
    bool free = true;
    for (std::int64_t y = std::max<std::int64_t>(0, cy - 2); free && y <= std::min(ny - 1, cy + 2);
         ++y) {
      for (std::int64_t x = std::max<std::int64_t>(0, cx - 2); x <= std::min(nx - 1, cx + 2); ++x) {
        const int j = cells[static_cast<std::size_t>(y * nx + x)];
        if (j >= 0 && (out[j] - q).norm() < st.min_spacing) {
          free = false;
          break;
        }
      }
    }
    if (!free) continue;
    cells[static_cast<std::size_t>(cy * nx + cx)] = static_cast<int>(out.size());
    out.push_back(q);
  }
  return out;
}

// Evenly on the circle; neighbours are the chord 2 rho sin(pi/N) apart, which must exceed the
// radii of every neighbouring pair (the exact check afterwards covers the other pairs).
std::vector<Vec2> circle_starts(const StartPattern& st, const Radii& radii) {
  const int count = static_cast<int>(radii.values.size());
  const double rho = st.circle_radius;
  if (count >= 2) {
    const double chord = 2 * rho * std::sin(std::numbers::pi / count);
    double needed = 0;
    int a = 0;
    for (int i = 0; i < count; ++i) {
      const double r_ij = radii.values[i] + radii.values[(i + 1) % count];
      if (r_ij > needed) {
        needed = r_ij;
        a = i;
      }
    }
    if (!(chord > needed)) {
      std::ostringstream message;
      message << "radius = " << rho << " is too small for " << count
              << " followers: neighbours on the circle are 2 radius sin(pi/N) = " << chord
              << " apart, not more than r_i + r_j = " << needed << " (followers " << a + 1
              << " and " << (a + 1) % count + 1 << "), so they would start overlapping; "
              << "radius must exceed " << needed / (2 * std::sin(std::numbers::pi / count));
      throw PatternError(message.str(), "starts.radius");
    }
  }
  std::vector<Vec2> out;
  out.reserve(count);
  for (int i = 0; i < count; ++i) {
    const double angle = 2 * std::numbers::pi * i / count;
    out.push_back(st.center + rho * Vec2(std::cos(angle), std::sin(angle)));
  }
  return out;
}

// Two squads as grid blocks: A (the first ceil(N/2)) centred `distance` left of the centre, B
// (the rest) `distance` below it. They are at least `spacing` apart along x or along y, at the
// start and after crossing (A moved by 2 distance along x, B along y), when
// distance >= min(wA + wB, hA + hB) + spacing, w and h the blocks' half-width and half-height.
struct Squads {
  int size_a = 0;
  double distance = 0;
  std::vector<Vec2> starts;
};

Squads squads(const StartPattern& st, const Radii& radii) {
  const int count = static_cast<int>(radii.values.size());
  const double s = st.spacing;
  if (!(s > 2 * radii.max)) {
    throw PatternError("spacing = " + std::to_string(s) + " must exceed " + radii.twice_largest() +
                           ", or two bodies could start overlapping",
                       "starts.spacing");
  }
  Squads out;
  out.size_a = (count + 1) / 2;
  const int sizes[2] = {out.size_a, count - out.size_a};
  int columns[2];
  double half_width = 0, half_height = 0;
  for (int k = 0; k < 2; ++k) {
    columns[k] = st.columns > 0 ? std::min(st.columns, std::max(1, sizes[k]))
                                : default_columns(std::max(1, sizes[k]));
    const int rows = (sizes[k] + columns[k] - 1) / columns[k];
    if (sizes[k] > 0) {
      half_width += 0.5 * (columns[k] - 1) * s;
      half_height += 0.5 * std::max(0, rows - 1) * s;
    }
  }
  const double smallest = std::min(half_width, half_height) + s;
  out.distance = st.distance > 0 ? st.distance : smallest;
  if (out.distance < smallest) {
    std::ostringstream message;
    message << "distance = " << st.distance << " is too small for squads of " << sizes[0] << " and "
            << sizes[1] << " followers at spacing " << s
            << ": they would come closer than spacing at the start or after crossing; "
            << "distance must be at least " << smallest;
    throw PatternError(message.str(), "starts.distance");
  }
  out.starts.reserve(count);
  const Vec2 centres[2] = {st.center - Vec2(out.distance, 0), st.center - Vec2(0, out.distance)};
  for (int k = 0; k < 2; ++k) {
    for (int i = 0; i < sizes[k]; ++i) {
      out.starts.push_back(centres[k] + grid_point(i, sizes[k], columns[k], s));
    }
  }
  return out;
}

// The exact check behind every layout: no two starts closer than r_i + r_j.
void check_no_overlap(const std::vector<Vec2>& starts, const Radii& radii) {
  if (const auto overlap = first_disc_overlap(starts, radii.values, radii.max)) {
    std::ostringstream message;
    message << "followers " << overlap->j + 1 << " and " << overlap->i + 1
            << " (1-based) would start overlapping: distance " << overlap->distance
            << " <= r_i + r_j = " << overlap->limit;
    throw PatternError(message.str());
  }
}

struct Starts {
  std::vector<Vec2> points;
  Squads squads;  // the squads' layout, for crossing offsets
};

Starts make_starts(const StartPattern& st, const Radii& radii, OffsetsSoFar given, Random& random) {
  Starts out;
  switch (st.shape) {
    case StartPattern::Shape::jittered_grid:
      out.points = jittered_grid(st, radii, given, random);
      break;
    case StartPattern::Shape::jittered_offsets:
      out.points = jittered_offsets(st, radii, given, random);
      break;
    case StartPattern::Shape::random_box:
      out.points = random_box(st, radii, random);
      break;
    case StartPattern::Shape::circle:
      out.points = circle_starts(st, radii);
      break;
    case StartPattern::Shape::squads:
      out.squads = squads(st, radii);
      out.points = out.squads.starts;
      break;
  }
  check_no_overlap(out.points, radii);
  return out;
}

// Fisher-Yates with our own generator (std::shuffle's draws are not fixed by the standard).
std::vector<int> seeded_permutation(int count, std::uint64_t seed) {
  std::vector<int> order(count);
  for (int i = 0; i < count; ++i) order[i] = i;
  Random random(seed ^ kPermutationStream);
  for (int i = count - 1; i > 0; --i) {
    const int j = static_cast<int>(random.below(static_cast<std::uint64_t>(i) + 1));
    std::swap(order[i], order[j]);
  }
  return order;
}

// Offsets whose targets come from the starts: target - leader_start.
std::vector<Vec2> derived_offsets(const FollowerPattern& f, const Starts& starts, Vec2 leader_start,
                                  std::uint64_t seed) {
  const std::vector<Vec2>& p = starts.points;
  std::vector<Vec2> out(p.size());
  switch (f.offsets.shape) {
    case OffsetPattern::Shape::antipodal:
      for (std::size_t i = 0; i < p.size(); ++i) {
        out[i] = 2.0 * f.starts.center - p[i] - leader_start;
      }
      break;
    case OffsetPattern::Shape::permutation: {
      const std::vector<int> order = seeded_permutation(f.count, seed);
      for (std::size_t i = 0; i < p.size(); ++i) out[i] = p[order[i]] - leader_start;
      break;
    }
    case OffsetPattern::Shape::crossing:
      for (std::size_t i = 0; i < p.size(); ++i) {
        const bool squad_a = static_cast<int>(i) < starts.squads.size_a;
        const Vec2 move =
            squad_a ? Vec2(2 * starts.squads.distance, 0) : Vec2(0, 2 * starts.squads.distance);
        out[i] = p[i] + move - leader_start;
      }
      break;
    case OffsetPattern::Shape::grid:
    case OffsetPattern::Shape::circle:
    case OffsetPattern::Shape::rings:
      break;  // own layouts (make_offsets)
  }
  return out;
}

// Offsets derived from the starts need the starts they are defined on.
void check_offsets_fit_starts(const FollowerPattern& f) {
  using O = OffsetPattern::Shape;
  using S = StartPattern::Shape;
  if (f.offsets.shape == O::antipodal && f.starts.shape != S::circle) {
    throw PatternError(
        "antipodal offsets need starts.shape: circle (the antipode is taken on "
        "the start circle)",
        "offsets.shape");
  }
  if (f.offsets.shape == O::crossing && f.starts.shape != S::squads) {
    throw PatternError("crossing offsets need starts.shape: squads", "offsets.shape");
  }
  if (f.offsets.derived_from_starts() && f.starts.shape == S::jittered_offsets) {
    throw PatternError(
        "offsets derived from the starts cannot be used with jittered_offsets "
        "starts, which are derived from the offsets",
        "offsets.shape");
  }
}

}  // namespace

std::vector<Follower> generate_followers(const FollowerPattern& pattern, std::uint64_t seed,
                                         Vec2 leader_start) {
  if (pattern.count < 1) throw PatternError("count must be >= 1", "count");
  if (!(pattern.radius > 0)) throw PatternError("radius must be > 0", "radius");
  const bool derived = pattern.offsets.derived_from_starts();
  if (!derived && !(pattern.offsets.spacing > 0)) {
    throw PatternError("offset spacing must be > 0", "offsets.spacing");
  }
  check_offsets_fit_starts(pattern);
  const Radii radii = make_radii(pattern, seed);
  Random random(seed ^ kStartStream);
  std::vector<Vec2> offsets;
  if (!derived) offsets = make_offsets(pattern.offsets, pattern.count);
  const Starts starts =
      make_starts(pattern.starts, radii, {&pattern.offsets, derived ? nullptr : &offsets}, random);
  if (derived) offsets = derived_offsets(pattern, starts, leader_start, seed);
  std::vector<Follower> out(pattern.count);
  for (int i = 0; i < pattern.count; ++i) {
    out[i].name = std::to_string(i + 1);
    out[i].start = starts.points[i];
    out[i].offset = offsets[i];
    out[i].radius = radii.values[i];
  }
  return out;
}

std::vector<Vec2> generate_starts(const StartPattern& pattern, const std::vector<double>& radii,
                                  std::uint64_t seed) {
  if (radii.empty()) throw PatternError("no followers to place");
  Random random(seed ^ kStartStream);
  return make_starts(pattern, Radii(radii, false), {}, random).points;
}

namespace {

// Follower j into follower i when their offsets are within `radius` and j's is nearer the
// leader's (offset 0), and the leader into those within `radius` of it, found through cells of
// side `radius`: O(N) for a formation of bounded density. Every edge points away from the
// leader, so the graph has no cycle (H is triangular, each eigenvalue an in-weight >= 1: the
// observer converges as on a tree), yet a follower has several paths, which a network's range
// can cut one by one.
// A bound on the edges of a neighbours graph (about 1.5 GB of them, and the model's lists): a
// radius near the formation's size would make N^2.
constexpr std::size_t kMaxNeighbourEdges = 50000000;

std::vector<Edge> neighbour_edges(double radius, std::span<const Vec2> offsets) {
  if (!(radius > 0) || !std::isfinite(radius)) throw PatternError("radius must be a number > 0");
  std::map<std::pair<long, long>, std::vector<int>> cells;
  const auto cell_of = [&](const Vec2& p) {
    return std::pair<long, long>{static_cast<long>(std::floor(p.x() / radius)),
                                 static_cast<long>(std::floor(p.y() / radius))};
  };
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    cells[cell_of(offsets[i])].push_back(static_cast<int>(i));
  }
  std::vector<Edge> edges;
  bool leader_reaches = false;
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    const auto receiver = static_cast<int>(i);
    if (offsets[i].norm() <= radius) {
      edges.push_back({kLeader, receiver, 1.0});
      leader_reaches = true;
    }
    const auto [cx, cy] = cell_of(offsets[i]);
    for (long dx = -1; dx <= 1; ++dx) {
      for (long dy = -1; dy <= 1; ++dy) {
        const auto it = cells.find({cx + dx, cy + dy});
        if (it == cells.end()) continue;
        if (edges.size() > kMaxNeighbourEdges) {
          throw PatternError("more than " + std::to_string(kMaxNeighbourEdges) +
                             " edges within radius " + std::to_string(radius) +
                             " m: a smaller radius, about the spacing of the offsets, gives a "
                             "handful per follower");
        }
        for (int j : it->second) {
          const double nearer = offsets[i].norm() - offsets[j].norm();
          // Ties by index, so that two followers equally far never receive each other.
          const bool inward = nearer > 0 || (nearer == 0 && j < receiver);
          if (j != receiver && inward && (offsets[i] - offsets[j]).norm() <= radius) {
            edges.push_back({j, receiver, 1.0});
          }
        }
      }
    }
  }
  std::vector<std::uint8_t> heard(offsets.size(), 0);
  for (const Edge& e : edges) heard[static_cast<std::size_t>(e.receiver)] = 1;
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    if (heard[i] == 0) {
      throw PatternError("follower " + std::to_string(i + 1) + " has no offset within radius " +
                         std::to_string(radius) +
                         " m nearer the leader than its own, and so receives nothing: widen the "
                         "radius");
    }
  }
  if (!leader_reaches) {
    throw PatternError("no follower's offset is within radius " + std::to_string(radius) +
                       " m of the leader: the leader would reach none");
  }
  return edges;
}

}  // namespace

std::vector<Edge> generate_edges(const GraphPattern& pattern, int follower_count,
                                 std::uint64_t seed, std::span<const Vec2> offsets) {
  if (pattern.type == GraphPattern::Type::neighbours) {
    if (offsets.size() != static_cast<std::size_t>(follower_count)) {
      throw PatternError("the neighbours graph needs every follower's offset");
    }
    return neighbour_edges(pattern.radius, offsets);
  }
  std::vector<Edge> edges;
  edges.reserve(follower_count);
  Random random(seed ^ kGraphStream);
  for (int i = 0; i < follower_count; ++i) {
    int sender = kLeader;
    switch (pattern.type) {
      case GraphPattern::Type::chain:
        sender = i - 1;
        break;
      case GraphPattern::Type::k_ary_tree:
        if (pattern.k < 1) throw PatternError("k must be >= 1");
        sender = i / pattern.k - 1;  // 1-based: floor((i - 1) / k), 0 is the leader
        break;
      case GraphPattern::Type::random_tree:
        sender = static_cast<int>(random.below(static_cast<std::uint64_t>(i) + 1)) - 1;
        break;
      case GraphPattern::Type::star:
      case GraphPattern::Type::neighbours:
        sender = kLeader;
        break;
    }
    edges.push_back({sender, i, 1.0});
  }
  return edges;
}

namespace {

// The pillars placed so far, by cell over the pattern's box: a dense array of
// list heads (a pillar's centre always lies in the box) with the lists threaded through `next`,
// so a rejection test is nine array reads. Hashing every cell instead cost 92 % of the start of a
// run among 1e6 pillars. Which pillars a query visits, and so every placement, is the same as
// with any other grid of that side: the test is whether any pillar within reach exists.
class PillarGrid {
 public:
  // `reach`: the distance within which a pillar rejects another. Cells are at least that wide,
  // and wider where the box is large for the count, so that there are at most about 4 cells per
  // pillar; columns and rows are clamped to that too (a clamped cell holds more pillars, but a
  // pair within reach still lies in adjacent cells, so the test is unchanged).
  PillarGrid(const ObstaclePattern& pattern, double reach)
      : origin_(pattern.center - pattern.size / 2) {
    const double max_cells = 4.0 * std::max(pattern.count, 1) + 64;
    const double area = std::max(pattern.size.x() * pattern.size.y(), 0.0);
    cell_ = std::max({reach, std::sqrt(area / max_cells), 1e-9});
    columns_ = cells_along(pattern.size.x(), max_cells);
    rows_ = cells_along(pattern.size.y(), std::max(1.0, max_cells / static_cast<double>(columns_)));
    heads_.assign(static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_), -1);
  }

  void add(const Vec2& p, int index) {
    const std::int64_t c = cell_index(column_of(p), row_of(p));
    if (next_.size() <= static_cast<std::size_t>(index)) next_.resize(index + 1, -1);
    next_[index] = heads_[c];
    heads_[c] = index;
  }

  /// True if fn(j) holds for no pillar j in the 3 x 3 cells around p.
  template <typename Fn>
  bool none_near(const Vec2& p, Fn&& fn) const {
    const std::int64_t cx = column_of(p), cy = row_of(p);
    for (std::int64_t y = std::max<std::int64_t>(cy - 1, 0); y <= std::min(cy + 1, rows_ - 1);
         ++y) {
      for (std::int64_t x = std::max<std::int64_t>(cx - 1, 0); x <= std::min(cx + 1, columns_ - 1);
           ++x) {
        for (int j = heads_[cell_index(x, y)]; j >= 0; j = next_[j]) {
          if (fn(j)) return false;
        }
      }
    }
    return true;
  }

 private:
  std::int64_t cells_along(double extent, double at_most) const {
    return to_cell(std::ceil(extent / cell_), static_cast<std::int64_t>(at_most) - 1) + 1;
  }
  // A cell coordinate clamped to [0, last] while still a double: a box of 1e300 m (finite, as
  // the reader asks) or an overflowing corner gives huge, infinite or NaN quotients, which
  // converted to an integer unclamped would be undefined.
  static std::int64_t to_cell(double v, std::int64_t last) {
    if (!(v >= 0)) return 0;  // also NaN
    if (v >= static_cast<double>(last)) return last;
    return static_cast<std::int64_t>(v);
  }
  std::int64_t column_of(const Vec2& p) const {
    return to_cell(std::floor((p.x() - origin_.x()) / cell_), columns_ - 1);
  }
  std::int64_t row_of(const Vec2& p) const {
    return to_cell(std::floor((p.y() - origin_.y()) / cell_), rows_ - 1);
  }
  std::int64_t cell_index(std::int64_t x, std::int64_t y) const { return y * columns_ + x; }

  Vec2 origin_;
  double cell_ = 1;
  std::int64_t columns_ = 1, rows_ = 1;
  std::vector<int> heads_;
  std::vector<int> next_;
};

}  // namespace

std::vector<Obstacle> generate_obstacles(const ObstaclePattern& pattern,
                                         const std::vector<Follower>& followers,
                                         std::uint64_t seed) {
  Random random(seed ^ kObstacleStream);
  std::vector<Obstacle> out;
  out.reserve(static_cast<std::size_t>(pattern.count));
  // Follower starts hashed by cell (they may lie outside the box), placed pillars in a PillarGrid,
  // for the rejection test.
  using Cells = std::unordered_map<std::int64_t, std::vector<int>>;
  // Cell coordinates clamped to +-2^30 as doubles (a point of a 1e300 m box would overflow the
  // conversion, and the key below its int64); clamping keeps neighbours in adjacent cells, so the
  // rejection test, which checks distances, is unchanged.
  auto cell_of = [](const Vec2& p, double side) {
    auto coordinate = [side](double v) {
      const double c = std::floor(v / side);
      constexpr double kLimit = 1 << 30;
      return static_cast<std::int64_t>(c >= kLimit ? kLimit : (c >= -kLimit ? c : -kLimit));
    };
    return std::pair<std::int64_t, std::int64_t>(coordinate(p.x()), coordinate(p.y()));
  };
  auto key = [](std::int64_t cx, std::int64_t cy) { return cx * 0x100000000LL + cy; };
  double r_max = 0;
  for (const Follower& f : followers) r_max = std::max(r_max, f.radius);
  const double start_cell = std::max(pattern.radius + pattern.clearance + r_max, 1e-9);
  Cells start_cells;
  for (int i = 0; i < static_cast<int>(followers.size()); ++i) {
    const auto [cx, cy] = cell_of(followers[i].start, start_cell);
    start_cells[key(cx, cy)].push_back(i);
  }
  std::vector<Vec2> centres;
  const double pillar_reach = 2 * pattern.radius + pattern.min_gap;
  PillarGrid placed_pillars(pattern, pillar_reach);
  // True if fn(j) holds for no j listed in the 3 x 3 cells around p.
  auto none_near = [&](const Cells& grid, const Vec2& p, double side, auto&& fn) {
    const auto [cx, cy] = cell_of(p, side);
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        const auto it = grid.find(key(cx + dx, cy + dy));
        if (it == grid.end()) continue;
        for (int j : it->second) {
          if (fn(j)) return false;
        }
      }
    }
    return true;
  };
  constexpr int kTries = 10000;
  for (int k = 0; k < pattern.count; ++k) {
    bool placed = false;
    for (int attempt = 0; attempt < kTries && !placed; ++attempt) {
      const Vec2 c = pattern.center + Vec2(random.uniform(-0.5, 0.5) * pattern.size.x(),
                                           random.uniform(-0.5, 0.5) * pattern.size.y());
      const bool free = placed_pillars.none_near(c, [&](int j) {
        return (centres[j] - c).norm() < pillar_reach;
      }) && none_near(start_cells, c, start_cell, [&](int j) {
                          return (followers[j].start - c).norm() <
                                 pattern.radius + pattern.clearance + followers[j].radius;
                        });
      if (!free) continue;
      placed_pillars.add(c, static_cast<int>(centres.size()));
      centres.push_back(c);
      out.push_back(Obstacle::circle(c, pattern.radius));
      placed = true;
    }
    if (!placed) {
      throw PatternError("no room for pillar " + std::to_string(k + 1) + " of " +
                             std::to_string(pattern.count) + " after " + std::to_string(kTries) +
                             " tries: enlarge the box or lower count, min_gap or clearance",
                         "count");
    }
  }
  return out;
}

}  // namespace ptnsb
