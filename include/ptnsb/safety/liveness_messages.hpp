#pragma once
/// What the liveness rule's followers tell each other (docs/liveness.md, "Over a network"): each
/// follower's priority, held time and intent, and, when the scene has a `network:`, the leases
/// that keep every pair's shares of its allowance at a sum of at most one whatever the network
/// delivers, delays or loses.
#include <cstdint>
#include <span>
#include <vector>

#include "ptnsb/geometry/vec2.hpp"
#include "ptnsb/model/model.hpp"

namespace ptnsb {

/// A follower's priority under the liveness rule (docs/liveness.md), as its neighbours read it
/// from the committed stage state: the steps it has been away from its target since it was last
/// within the convergence tolerance, then the index of the follower it was inherited from and how
/// many hand-overs ago, then its own index. Every follower away gains one step per step, so the
/// order among them does not change until one arrives (as PIBT's priorities): a key of time held,
/// then distance to go, let two followers overtake each other in turn and give way to each other
/// for ever (measured: the swap of 16 at dt = 1e-4). Every follower
/// compares the same committed keys, so the order is the same on both sides of every pair.
struct LivenessPriority {
  long away_steps = 0;  ///< steps since it was last within the convergence tolerance
  int origin = 0;       ///< the follower whose priority this is (itself unless inherited)
  int depth = 0;        ///< hand-overs from the origin (0: its own)
  int self = 0;         ///< the follower holding it

  /// A strict total order: longer away first, then the lower origin, then the fewer hand-overs,
  /// then the lower index.
  bool outranks(const LivenessPriority& other) const {
    if (away_steps != other.away_steps) return away_steps > other.away_steps;
    if (origin != other.origin) return origin < other.origin;
    if (depth != other.depth) return depth < other.depth;
    return self < other.self;
  }
};

/// The liveness rule's share of a pair's allowance for the lower-priority follower (the higher
/// one takes 1 - kLowerShare): small enough that the higher one moves nearly as if the other
/// stood still, not zero, so that with the disturbance bound k_w > 0 the lower one is not made to
/// retreat at every step (docs/liveness.md).
inline constexpr double kLowerShare = 0.25;

/// What a follower broadcasts of its liveness state at the end of each step (its committed stage
/// state): what a neighbour reads to rank it, to know it is held and to see where it heads.
struct LivenessBroadcast {
  LivenessPriority priority;
  double held_time = 0;  ///< s held since it was last at its target
  Vec2 intent{0, 0};     ///< the unit direction it heads in, or zero
};

/// What follower i holds about one neighbour j when the broadcasts travel over a network.
struct PeerRecord {
  int neighbour = 0;
  /// The step j sent the broadcast held, and the broadcast (-1: nothing heard yet).
  long heard_step = -1;
  LivenessBroadcast heard;
  /// j has promised to take at most kLowerShare of the pair's allowance up to this step (a lease
  /// delivered to i; -1: none).
  long lease_until = -1;
  /// i has promised j the same up to this step, delivered or not (-1: none).
  long granted_until = -1;
};

/// The liveness rule's broadcasts over `network:`. Without a network both ends of every pair read
/// each other's committed state of the last step, so both rank the pair alike and the shares are
/// 1 - kLowerShare and kLowerShare, or 1/2 each. Over a network the two may hold different, old
/// or no views of each other, and both could take the larger share. A lease protocol keeps
/// s_i + s_j <= 1 whatever is delivered:
///
///   - a follower that ranks a neighbour above itself (and either is held) grants it a lease with
///     its broadcast: "I take at most kLowerShare against you up to step k + lease_steps()";
///   - a follower takes kLowerShare against a neighbour it has granted a lease to that has not
///     expired (delivered or not), else 1 - kLowerShare against one whose lease to it it holds
///     and has not expired, else 1/2.
///
/// If i holds a live lease from j, j granted it and takes kLowerShare, so s_i + s_j <=
/// (1 - kLowerShare) + kLowerShare = 1; if neither holds one from the other, each takes at most
/// 1/2 (a follower that granted takes less). A lost or late message costs progress, never a
/// contact. Messages are delayed and lost as the network's `delay` and `loss` say (its long-run
/// loss rate for a bursty chain, `edges:` overrides do not apply: these are broadcasts to the
/// neighbours, not the graph's edges), sent at its `rate`, cut by its `range` and
/// `line_of_sight`; a broadcast sent at the end of step s reaches a receiver at step s + 1 + its
/// delay at the earliest. Random values are keyed by (network.seed; step, receiver, sender).
class LivenessMessages {
 public:
  /// The broadcasts of `model` (which must outlive this): active() with the safety layer and the
  /// liveness rule on and a network that can delay, lose, thin out or cut a broadcast. An ideal
  /// network delivers every committed state a step later, which is what the stage reads without
  /// one: both ends then rank every pair alike, and no lease is needed.
  explicit LivenessMessages(const Model& model);

  bool active() const { return active_; }
  /// A lease granted at step k lasts up to step k + lease_steps(): the longest delay, one
  /// broadcast period and one step, so that one renewed every broadcast reaches its holder
  /// before the last one expires when no message is lost.
  long lease_steps() const { return lease_steps_; }

  /// Whether follower `sender`'s broadcast of step `sent` reaches `receiver` exactly at step
  /// `now` (a pure function of the seed and the counter): it was a broadcast step, the message
  /// is not lost, its delay brings it now, and the two are within range and sight at `now`.
  bool arrives(int sender, int receiver, long sent, long now, const Vec2& sender_position,
               const Vec2& receiver_position) const;

  /// Follower `receiver`'s record of `sender` after what arrives at step `now` (called once per
  /// step for each neighbour within the stage's reach; reads only broadcasts sent before now).
  void receive(int receiver, int sender, long now, const Vec2& sender_position,
               const Vec2& receiver_position, PeerRecord& record) const;

  /// What follower i holds of the neighbour of `record` at step `now`, brought to the time of its
  /// own committed state (that of step now - 1): a follower away gains one step of priority per
  /// step, so a key sent at step s is counted now - 1 - s steps further, and compares with i's
  /// own as keys of one time do (a late key would otherwise rank below every current one). One
  /// that arrived meanwhile is overrated until its next broadcast is delivered: that costs
  /// progress, never a contact (the leases decide the shares). Only for a record that has heard.
  static LivenessBroadcast heard_now(const PeerRecord& record, long now);

  /// The share of the pair's allowance follower i takes against the neighbour `record` is of
  /// at step `now`: kLowerShare under a live lease it granted, 1 - kLowerShare under a live
  /// lease it holds, 1/2 otherwise.
  static double share(const PeerRecord& record, long now);

  /// Follower i grants the neighbour of `record` a lease with its broadcast of step `now` (a
  /// broadcast step): up to now + lease_steps(), added to `granted`, the list publish() sends.
  void grant(PeerRecord& record, long now, std::vector<int>& granted) const;

  /// True when `now` is a step follower broadcasts at (the network's rate).
  bool broadcasts(long now) const { return now % period_ == 0; }

  /// Stores follower i's broadcast of step `now` and the neighbours it grants a lease to (its
  /// own slot only: followers may publish in any order, on any thread).
  void publish(int i, long now, const LivenessBroadcast& broadcast, std::span<const int> granted);

  /// Bytes of the history of broadcasts for `model` (0 when inactive): its part of the run's
  /// memory estimate.
  static std::size_t memory_estimate(const Model& model);

 private:
  const Model& model_;
  bool active_ = false;
  long min_delay_ = 0, max_delay_ = 0, period_ = 1, lease_steps_ = 1, window_ = 1;
  double loss_ = 0;
  // Per history slot (step % window_) and follower: the broadcast and the neighbours granted.
  std::vector<LivenessBroadcast> history_;
  std::vector<std::vector<int>> granted_;
};

}  // namespace ptnsb
