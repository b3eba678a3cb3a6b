#include "ptnsb/model/graph.hpp"

#include <algorithm>

namespace ptnsb {

Graph::Graph(int follower_count, const std::vector<Edge>& edges)
    : edges_(edges),
      offsets_(follower_count + 1, 0),
      leader_weight_(follower_count, 0.0),
      in_weight_(follower_count, 0.0) {
  for (const Edge& e : edges) {
    if (e.sender != kLeader) ++offsets_[e.receiver + 1];
  }
  for (int i = 0; i < follower_count; ++i) offsets_[i + 1] += offsets_[i];
  neighbours_.resize(offsets_[follower_count]);
  std::vector<std::int64_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (const Edge& e : edges) {
    in_weight_[e.receiver] += e.weight;
    if (e.sender == kLeader) {
      leader_weight_[e.receiver] += e.weight;
    } else {
      neighbours_[fill[e.receiver]++] = {e.sender, e.weight};
    }
  }
}

std::vector<int> Graph::unreachable_from_leader() const {
  const int n = follower_count();
  // Breadth-first search along edges sender -> receiver, starting from the leader's receivers.
  std::vector<std::vector<int>> out(n);
  std::vector<int> frontier;
  std::vector<char> reached(n, 0);
  for (const Edge& e : edges_) {
    if (e.weight <= 0) continue;
    if (e.sender == kLeader) {
      if (!reached[e.receiver]) frontier.push_back(e.receiver);
      reached[e.receiver] = 1;
    } else {
      out[e.sender].push_back(e.receiver);
    }
  }
  while (!frontier.empty()) {
    const int j = frontier.back();
    frontier.pop_back();
    for (int i : out[j]) {
      if (!reached[i]) {
        reached[i] = 1;
        frontier.push_back(i);
      }
    }
  }
  std::vector<int> unreachable;
  for (int i = 0; i < n; ++i) {
    if (!reached[i]) unreachable.push_back(i);
  }
  return unreachable;
}

}  // namespace ptnsb
