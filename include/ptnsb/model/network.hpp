#pragma once
/// What travels over the graph's edges, and how imperfectly (docs/imperfect-information.md): the
/// scene's `network:` section as written (NetworkDef) and as compile() resolves it per link
/// (NetworkModel). Without the section every follower reads its senders' current values at every
/// step, as the paper's observer (5) assumes.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ptnsb/geometry/obstacle.hpp"
#include "ptnsb/model/types.hpp"

namespace ptnsb {

/// A message's delay (s): `min` = `max` for a fixed one, else uniform per message over whole
/// steps in [min, max]. Both are rounded to whole steps of dt.
struct MessageDelay {
  double min = 0, max = 0;
};

/// Whether a message is lost: never, independently with `probability` (Bernoulli), or by the
/// Gilbert-Elliott chain of a good and a bad state (bursty loss), stepped once per message sent.
struct MessageLoss {
  enum class Kind { none, bernoulli, gilbert_elliott };
  Kind kind = Kind::none;
  double probability = 0;                       ///< Bernoulli
  double p_good_to_bad = 0, p_bad_to_good = 1;  ///< the chain's transitions per message
  double loss_good = 0, loss_bad = 1;           ///< the loss probability in each state
  /// The long-run loss rate: `probability`, or the chain's stationary mix of its two states.
  double mean_loss() const;
};

/// `network.edges[k]`: one edge's own delay or loss, in place of the section's.
struct LinkOverride {
  int sender = kLeader;  ///< a follower, or kLeader
  int receiver = 0;
  std::optional<MessageDelay> delay;
  std::optional<MessageLoss> loss;
};

/// The `network:` section as written.
struct NetworkDef {
  MessageDelay delay;
  MessageLoss loss;
  /// Hz a follower broadcasts its estimate at (inf: every step); the leader sends every step.
  double rate = kInfinity;
  /// m: a follower broadcasts only when its estimate has moved by more than this since its last
  /// broadcast (0: whenever the rate allows).
  double trigger = 0;
  /// m: a message is delivered only if sender and receiver are this close when it is sent (inf:
  /// any distance). The graph then switches as the followers move.
  double range = kInfinity;
  /// An obstacle crossing the segment between the two ends when a message is sent cuts it.
  bool line_of_sight = false;
  std::vector<LinkOverride> edges;
  std::uint64_t seed = 1;
};

/// One directed link of the graph as the network carries it, delays in steps.
struct NetworkLink {
  int sender = kLeader;  ///< a follower, or kLeader
  int receiver = 0;
  long min_delay_steps = 0, max_delay_steps = 0;
  MessageLoss loss;
};

/// The compiled section. Links are the graph's follower edges in the order of its neighbour
/// lists (link k is neighbour slot k: Graph::first_slot()), then one per follower with b_i > 0, in
/// follower order (leader_link).
struct NetworkModel {
  bool present = false;  ///< the scene has a `network:` section
  NetworkDef def;
  std::vector<NetworkLink> links;
  std::vector<int> leader_link;  ///< per follower: its leader link's index, or -1
  long broadcast_period_steps = 1;
  long max_delay_steps = 0;  ///< over every link: the history a sender's messages need
  /// True if range or line of sight can cut links, so the graph switches.
  bool switches() const { return def.range < kInfinity || def.line_of_sight; }
};

/// True if a message sent now from `from` to `to` can arrive as far as range and sight go: the
/// two ends are within `network.def.range` and, with `line_of_sight`, no obstacle crosses the
/// segment between them. The run (NetworkStage) and the check's links at t0 both ask this.
bool link_carries(const NetworkModel& network, std::span<const Obstacle> obstacles,
                  const ObstacleIndex& index, const Vec2& from, const Vec2& to);

/// Which followers the leader reaches over the links `up` marks (one flag per link of
/// `network`, NetworkModel::links order): 1 per follower reached (a search from the leader).
std::vector<std::uint8_t> reached_over(const NetworkModel& network, int follower_count,
                                       const std::vector<std::uint8_t>& up);

}  // namespace ptnsb
