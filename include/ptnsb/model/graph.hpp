#pragma once
/// The directed communication graph of Sec. II-A: followers 0..N-1 and a leader.
#include <cstdint>
#include <vector>

#include "ptnsb/model/types.hpp"

namespace ptnsb {

/// One directed edge: `receiver` gets `sender`'s estimate (a_ij > 0 with i = receiver, j = sender),
/// or the leader's position when `sender == kLeader` (b_i > 0).
struct Edge {
  int sender = kLeader;
  int receiver = 0;
  double weight = 1.0;
};

/// Incoming adjacency lists in compressed form: the observer (5) of follower i reads
/// neighbours(i) and leader_weight(i), O(edges) per step.
class Graph {
 public:
  Graph() = default;
  /// Builds the graph of `follower_count` followers. Throws ModelError (path `graph.edges[k]`)
  /// for an edge whose sender is not a follower or the leader, whose receiver is not a follower,
  /// that is a self-loop or given twice, or whose weight is not a finite number > 0.
  Graph(int follower_count, const std::vector<Edge>& edges);

  int follower_count() const { return static_cast<int>(leader_weight_.size()); }
  struct Neighbour {
    int sender;
    double weight;
  };
  /// Followers whose estimates follower i receives, with a_ij.
  const Neighbour* neighbours_begin(int i) const { return neighbours_.data() + offsets_[i]; }
  const Neighbour* neighbours_end(int i) const { return neighbours_.data() + offsets_[i + 1]; }
  /// The index of follower i's first neighbour slot: its neighbours are slots first_slot(i) ..
  /// first_slot(i + 1) - 1 of all the followers' lists, in follower order (NetworkModel's links).
  std::int64_t first_slot(int i) const { return offsets_[i]; }
  /// The number of neighbour slots: the follower-to-follower edges.
  std::int64_t slot_count() const { return offsets_.empty() ? 0 : offsets_.back(); }
  /// b_i: weight of the leader edge into follower i (0 if none).
  double leader_weight(int i) const { return leader_weight_[i]; }
  /// d_i + b_i: the row sum of H = L + B for follower i.
  double in_weight(int i) const { return in_weight_[i]; }
  const std::vector<Edge>& edges() const { return edges_; }

  /// Followers with no directed path from the leader (Assumption 1 holds iff this is empty).
  std::vector<int> unreachable_from_leader() const;

 private:
  std::vector<Edge> edges_;
  std::vector<std::int64_t> offsets_;
  std::vector<Neighbour> neighbours_;
  std::vector<double> leader_weight_;
  std::vector<double> in_weight_;
};

}  // namespace ptnsb
