#pragma once
/// Procedural scenes: formations, starts and graphs generated from a few numbers and a seed, so a
/// swarm of 100,000 followers needs no 100,000-line file (docs/scenes.md, "Procedural scenes").
///
/// Everything here is deterministic: the same pattern and seed give the same followers and edges on
/// every platform (a fixed 64-bit generator and our own conversion to doubles, no std
/// distributions).
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ptnsb/model/graph.hpp"
#include "ptnsb/model/model.hpp"

namespace ptnsb {

/// Followers `generate:` may ask for, and background-grid cells random_box may use (4 bytes each):
/// 1e7 followers need about 20 GB to run; 1e8 cells (400 MB) hold 1e7 starts at a third of the
/// densest random packing. A fuzzing build (FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION, the fuzz
/// preset) lowers both so that every input a fuzzer tries loads in a fraction of a second; see
/// docs/bounds.md.
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
inline constexpr int kMaxGeneratedFollowers = 500;
inline constexpr double kMaxStartCells = 1e6;
#else
inline constexpr int kMaxGeneratedFollowers = 10000000;
inline constexpr double kMaxStartCells = 1e8;
#endif

/// Formation offsets delta_i around the leader: a layout of their own (grid, circle, rings), or
/// targets derived from the starts (antipodal, permutation, crossing), which have no `spacing`.
struct OffsetPattern {
  enum class Shape {
    grid,    ///< `columns` per row, rows centred on the leader, spacing `spacing`
    circle,  ///< one circle around the leader whose chord between neighbours is `spacing`
    rings,   ///< rings of radius s, 2s, 3s, ... each filled with points at least s apart
    /// Each follower's target is the antipode of its start on the start circle, 2 center - p_i
    /// (RVO2's "Circle" benchmark); needs `starts.shape: circle`.
    antipodal,
    /// The targets are a seeded shuffle of the starts: follower i's target is follower pi(i)'s
    /// start. Needs starts that do not depend on the offsets (not jittered_offsets).
    permutation,
    /// Each squad's target is its start block moved by 2 `distance` across the centre (squad A
    /// left to right, squad B bottom to top); needs `starts.shape: squads`.
    crossing,
  };
  Shape shape = Shape::grid;
  double spacing = 1.0;  ///< s: the smallest distance between two offsets (grid, circle, rings)
  int columns = 0;       ///< grid only; 0 means ceil(sqrt(count))

  /// True for the shapes whose targets come from the starts (antipodal, permutation, crossing).
  bool derived_from_starts() const {
    return shape == Shape::antipodal || shape == Shape::permutation || shape == Shape::crossing;
  }
};

/// Starting positions p_i(t0).
struct StartPattern {
  enum class Shape {
    /// The offset grid's layout (same columns, same follower order) with spacing `spacing`, each
    /// point moved by a uniform random amount in [-jitter, jitter] per axis. With a grid formation
    /// the swarm expands into the formation without followers crossing each other.
    jittered_grid,
    /// Each follower's own offset (around `center`), moved by a uniform random amount in
    /// [-jitter, jitter] per axis: the formation, disordered. Every follower needs to move at most
    /// sqrt(2) jitter whatever the swarm's size.
    jittered_offsets,
    /// Uniformly random in the box `size` around `center`, rejecting points closer than
    /// `min_spacing` to an earlier one.
    random_box,
    /// Evenly on the circle of radius `circle_radius` around `center`, follower i at angle
    /// 2 pi (i - 1) / N.
    circle,
    /// Two grid blocks at spacing `spacing` (`columns` per row): squad A, the first ceil(N/2)
    /// followers, centred `distance` left of `center`, and squad B, the rest, `distance` below it.
    squads,
  };
  Shape shape = Shape::jittered_grid;
  Vec2 center{0, 0};
  double spacing = 1.0;      ///< jittered_grid, squads
  double jitter = 0.0;       ///< jittered_grid, jittered_offsets
  int columns = 0;           ///< jittered_grid (0: the offset grid's), squads (0: ceil(sqrt(size)))
  Vec2 size{10, 10};         ///< random_box: width and height
  double min_spacing = 0.3;  ///< random_box
  double circle_radius = 1;  ///< circle (the YAML key `radius`)
  double distance = 0;       ///< squads: centre to each squad's centre; 0: the smallest legal one
};

/// Followers 1..count, named "1".."count", zero initial estimates, of radius `radius`, or, when
/// radius_max > radius, each of a seeded uniform radius in [radius, radius_max).
struct FollowerPattern {
  int count = 1;
  double radius = 0.1;  ///< r_i of every follower, or the lower end of the range
  OffsetPattern offsets;
  StartPattern starts;
  double radius_max = 0.0;  ///< the upper end of the radius range; <= radius means one radius
};

/// A directed spanning tree rooted at the leader (Assumption 1 holds by construction).
struct GraphPattern {
  enum class Type {
    chain,        ///< L -> 1 -> 2 -> ... -> N
    k_ary_tree,   ///< follower i (1-based) receives from follower floor((i - 1) / k) (0 = leader)
    random_tree,  ///< follower i receives from a uniformly random one of L, 1, ..., i - 1
    star,         ///< every follower receives from the leader (depth 1)
    /// follower j into follower i when their offsets are within `radius` and j's is nearer the
    /// leader, and the leader into every follower whose offset is within `radius` of it: no
    /// cycle, but many paths, which a network's range then cuts as the followers move
    neighbours,
  };
  Type type = Type::chain;
  int k = 2;          ///< k_ary_tree only
  double radius = 0;  ///< neighbours only (m)
};

/// A pattern that cannot be realised (e.g. the box cannot hold the followers at that spacing).
/// `key()` is the offending key below the pattern ("starts.radius", "offsets.shape", "radius"),
/// or "starts" when the start pattern as a whole is at fault.
/// `generate.obstacles`: static obstacles placed at random (docs/obstacles.md).
struct ObstaclePattern {
  enum class Shape {
    /// `count` circles of radius `radius`, uniformly random in the box `size` around `center`,
    /// each at least `min_gap` (surface to surface) from the others and `clearance` from every
    /// follower's start body; a pillar that does not fit after many tries is an error.
    pillars,
  };
  Shape shape = Shape::pillars;
  int count = 1;
  double radius = 0.2;
  Vec2 center{0, 0};
  Vec2 size{10, 10};
  double min_gap = 0.5;
  double clearance = 0.2;
};

class PatternError : public std::invalid_argument {
 public:
  explicit PatternError(const std::string& message, std::string key = "starts")
      : std::invalid_argument(message), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

/// The followers of `pattern` around a leader starting at `leader_start` (the derived offsets,
/// antipodal, permutation and crossing, are targets minus leader_start). Throws PatternError when
/// the pattern cannot be realised or would let two bodies start overlapping (spacing - 2 sqrt(2)
/// jitter <= 2 radius, min_spacing <= 2 radius, a circle too small, squads too close, or any two
/// generated starts closer than r_i + r_j).
std::vector<Follower> generate_followers(const FollowerPattern& pattern, std::uint64_t seed,
                                         Vec2 leader_start = Vec2(0, 0));

/// Starts of `pattern` for followers of the given radii (explicitly listed followers, the scene's
/// `generate.starts`), from the same random stream as generate_followers. Refuses
/// jittered_offsets (it needs generated offsets) and any layout in which two bodies could overlap.
std::vector<Vec2> generate_starts(const StartPattern& pattern, const std::vector<double>& radii,
                                  std::uint64_t seed);

/// The pillars of `pattern`, clear of `followers`' start bodies, seeded like the starts.
std::vector<Obstacle> generate_obstacles(const ObstaclePattern& pattern,
                                         const std::vector<Follower>& followers,
                                         std::uint64_t seed);

/// The edges of `pattern` over `follower_count` followers; `offsets` (one per follower) for the
/// neighbours pattern, which throws PatternError if the leader reaches none of them.
std::vector<Edge> generate_edges(const GraphPattern& pattern, int follower_count,
                                 std::uint64_t seed, std::span<const Vec2> offsets = {});

}  // namespace ptnsb
