#pragma once
/// Procedural scenes: formations, starts and graphs generated from a few numbers and a seed, so a
/// swarm of 100,000 followers needs no 100,000-line file (docs/scenes.md, "Procedural scenes").
///
/// Everything here is deterministic: the same pattern and seed give the same followers and edges on
/// every platform (a fixed 64-bit generator and our own conversion to doubles, no std
/// distributions).
#include <cstdint>
#include <stdexcept>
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

/// Formation offsets delta_i around the leader.
struct OffsetPattern {
  enum class Shape {
    grid,    ///< `columns` per row, rows centred on the leader, spacing `spacing`
    circle,  ///< one circle around the leader whose chord between neighbours is `spacing`
    rings,   ///< rings of radius s, 2s, 3s, ... each filled with points at least s apart
  };
  Shape shape = Shape::grid;
  double spacing = 1.0;  ///< s: the smallest distance between two offsets
  int columns = 0;       ///< grid only; 0 means ceil(sqrt(count))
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
  };
  Shape shape = Shape::jittered_grid;
  Vec2 center{0, 0};
  double spacing = 1.0;      ///< jittered_grid
  double jitter = 0.0;       ///< jittered_grid, jittered_offsets
  int columns = 0;           ///< jittered_grid; 0 means the offset grid's columns
  Vec2 size{10, 10};         ///< random_box: width and height
  double min_spacing = 0.3;  ///< random_box
};

/// Followers 1..count, named "1".."count", all of radius `radius`, zero initial estimates.
struct FollowerPattern {
  int count = 1;
  double radius = 0.1;
  OffsetPattern offsets;
  StartPattern starts;
};

/// A directed spanning tree rooted at the leader (Assumption 1 holds by construction).
struct GraphPattern {
  enum class Type {
    chain,        ///< L -> 1 -> 2 -> ... -> N
    k_ary_tree,   ///< follower i (1-based) receives from follower floor((i - 1) / k) (0 = leader)
    random_tree,  ///< follower i receives from a uniformly random one of L, 1, ..., i - 1
  };
  Type type = Type::chain;
  int k = 2;  ///< k_ary_tree only
};

/// A pattern that cannot be realised (e.g. the box cannot hold the followers at that spacing).
class PatternError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The followers of `pattern`. Throws PatternError when the pattern cannot be realised or would let
/// two bodies start overlapping (spacing - 2 sqrt(2) jitter <= 2 radius, min_spacing <= 2 radius).
std::vector<Follower> generate_followers(const FollowerPattern& pattern, std::uint64_t seed);

/// The edges of `pattern` over `follower_count` followers.
std::vector<Edge> generate_edges(const GraphPattern& pattern, int follower_count,
                                 std::uint64_t seed);

}  // namespace ptnsb
