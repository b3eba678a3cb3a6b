#include "ptnsb/model/graph.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "ptnsb/base/number_format.hpp"
#include "ptnsb/model/model_error.hpp"

namespace ptnsb {

Graph::Graph(int follower_count, const std::vector<Edge>& edges)
    : edges_(edges),
      offsets_(follower_count + 1, 0),
      leader_weight_(follower_count, 0.0),
      in_weight_(follower_count, 0.0) {
  std::set<std::pair<int, int>> seen;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const Edge& e = edges[k];
    const std::string path = "graph.edges[" + std::to_string(k) + "]";
    if (e.sender < kLeader || e.sender >= follower_count) {
      throw ModelError(path + ".from", "expected the leader or a follower",
                       std::to_string(e.sender));
    }
    if (e.receiver == kLeader) {
      throw ModelError(path + ".to", "the leader receives nothing: expected a follower");
    }
    if (e.receiver < 0 || e.receiver >= follower_count) {
      throw ModelError(path + ".to", "expected a follower", std::to_string(e.receiver));
    }
    if (e.sender == e.receiver) {
      throw ModelError(path, "self-loop: a follower cannot receive itself");
    }
    if (!(e.weight > 0) || !std::isfinite(e.weight)) {
      throw ModelError(path + ".weight", "expected a number > 0", format_number(e.weight));
    }
    if (!seen.insert({e.sender, e.receiver}).second) throw ModelError(path, "edge given twice");
  }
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
