#include "ptnsb/scene/procedural.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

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
constexpr std::uint64_t kStartStream = 0x5354415254ULL;  // "START"
constexpr std::uint64_t kGraphStream = 0x4752415048ULL;  // "GRAPH"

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
  }
  return out;
}

std::vector<Vec2> jittered_grid(const FollowerPattern& f, Random& random) {
  const StartPattern& st = f.starts;
  if (st.spacing - 2 * std::sqrt(2.0) * st.jitter <= 2 * f.radius) {
    throw PatternError("spacing - 2 sqrt(2) jitter = " +
                       std::to_string(st.spacing - 2 * std::sqrt(2.0) * st.jitter) +
                       " must exceed 2 radius = " + std::to_string(2 * f.radius) +
                       ", or two bodies could start overlapping");
  }
  int columns = st.columns;
  if (columns <= 0) {
    columns = f.offsets.shape == OffsetPattern::Shape::grid && f.offsets.columns > 0
                  ? f.offsets.columns
                  : default_columns(f.count);
  }
  std::vector<Vec2> out;
  out.reserve(f.count);
  for (int i = 0; i < f.count; ++i) {
    const double jx = random.uniform(-st.jitter, st.jitter);
    const double jy = random.uniform(-st.jitter, st.jitter);
    out.push_back(st.center + grid_point(i, f.count, columns, st.spacing) + Vec2(jx, jy));
  }
  return out;
}

std::vector<Vec2> jittered_offsets(const FollowerPattern& f, const std::vector<Vec2>& offsets,
                                   Random& random) {
  const StartPattern& st = f.starts;
  // Every shape keeps offsets at least `spacing` apart.
  if (f.offsets.spacing - 2 * std::sqrt(2.0) * st.jitter <= 2 * f.radius) {
    throw PatternError("offset spacing - 2 sqrt(2) jitter = " +
                       std::to_string(f.offsets.spacing - 2 * std::sqrt(2.0) * st.jitter) +
                       " must exceed 2 radius = " + std::to_string(2 * f.radius) +
                       ", or two bodies could start overlapping");
  }
  std::vector<Vec2> out;
  out.reserve(f.count);
  for (int i = 0; i < f.count; ++i) {
    const double jx = random.uniform(-st.jitter, st.jitter);
    const double jy = random.uniform(-st.jitter, st.jitter);
    out.push_back(st.center + offsets[i] + Vec2(jx, jy));
  }
  return out;
}

// Dart throwing on a background grid of cell min_spacing / sqrt(2): a cell holds at most one point,
// and a new point is checked against the 5 x 5 cells around it. O(N) expected.
std::vector<Vec2> random_box(const FollowerPattern& f, Random& random) {
  const StartPattern& st = f.starts;
  if (st.min_spacing <= 2 * f.radius) {
    throw PatternError("min_spacing = " + std::to_string(st.min_spacing) +
                       " must exceed 2 radius = " + std::to_string(2 * f.radius));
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
  out.reserve(f.count);
  const Vec2 corner = st.center - 0.5 * st.size;
  const long max_attempts = 100L * f.count + 1000;
  long attempts = 0;
  while (static_cast<int>(out.size()) < f.count) {
    if (++attempts > max_attempts) {
      throw PatternError("placed only " + std::to_string(out.size()) + " of " +
                         std::to_string(f.count) + " starts in the box at min_spacing " +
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

}  // namespace

std::vector<Follower> generate_followers(const FollowerPattern& pattern, std::uint64_t seed) {
  if (pattern.count < 1) throw PatternError("count must be >= 1");
  if (!(pattern.radius > 0)) throw PatternError("radius must be > 0");
  if (!(pattern.offsets.spacing > 0)) throw PatternError("offset spacing must be > 0");
  Random random(seed ^ kStartStream);
  const std::vector<Vec2> offsets = make_offsets(pattern.offsets, pattern.count);
  std::vector<Vec2> starts;
  switch (pattern.starts.shape) {
    case StartPattern::Shape::jittered_grid:
      starts = jittered_grid(pattern, random);
      break;
    case StartPattern::Shape::jittered_offsets:
      starts = jittered_offsets(pattern, offsets, random);
      break;
    case StartPattern::Shape::random_box:
      starts = random_box(pattern, random);
      break;
  }
  std::vector<Follower> out(pattern.count);
  for (int i = 0; i < pattern.count; ++i) {
    out[i].name = std::to_string(i + 1);
    out[i].start = starts[i];
    out[i].offset = offsets[i];
    out[i].radius = pattern.radius;
  }
  return out;
}

std::vector<Edge> generate_edges(const GraphPattern& pattern, int follower_count,
                                 std::uint64_t seed) {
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
    }
    edges.push_back({sender, i, 1.0});
  }
  return edges;
}

}  // namespace ptnsb
