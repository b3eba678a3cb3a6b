#include "ptnsb/model/network.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "ptnsb/base/number_format.hpp"
#include "ptnsb/model/compile.hpp"
#include "ptnsb/model/model_error.hpp"

namespace ptnsb {

double MessageLoss::mean_loss() const {
  switch (kind) {
    case Kind::none:
      return 0;
    case Kind::bernoulli:
      return probability;
    case Kind::gilbert_elliott:
      break;
  }
  // The chain's stationary share of the bad state: p_gb / (p_gb + p_bg).
  const double to_bad = p_good_to_bad, to_good = p_bad_to_good;
  const double bad = to_bad + to_good > 0 ? to_bad / (to_bad + to_good) : 0;
  return (1 - bad) * loss_good + bad * loss_bad;
}

namespace {

void check_probability(double value, const std::string& path) {
  if (!(value >= 0 && value <= 1)) {
    throw ModelError(path, "expected a probability in [0, 1]", format_number(value));
  }
}

void check_loss(const MessageLoss& loss, const std::string& path) {
  switch (loss.kind) {
    case MessageLoss::Kind::none:
      return;
    case MessageLoss::Kind::bernoulli:
      check_probability(loss.probability, path);
      return;
    case MessageLoss::Kind::gilbert_elliott:
      break;
  }
  const std::string p = path + ".gilbert_elliott";
  check_probability(loss.p_good_to_bad, p + ".p_good_to_bad");
  check_probability(loss.p_bad_to_good, p + ".p_bad_to_good");
  check_probability(loss.loss_good, p + ".loss_good");
  check_probability(loss.loss_bad, p + ".loss_bad");
}

// A time in seconds as whole steps of dt (rounded to the nearest).
long delay_steps(double seconds, double dt, const std::string& path) {
  if (!(seconds >= 0) || !std::isfinite(seconds)) {
    throw ModelError(path, "expected a delay in seconds >= 0", format_number(seconds));
  }
  const double steps = std::round(seconds / dt);
  if (steps > 1e7) {
    throw ModelError(path,
                     "expected a delay of at most 1e7 steps (" + format_number(1e7 * dt) +
                         " s at dt = " + format_number(dt) + " s)",
                     format_number(seconds));
  }
  return static_cast<long>(steps);
}

void resolve_delay(const MessageDelay& delay, double dt, const std::string& path,
                   NetworkLink& link) {
  const bool range = delay.min != delay.max;
  link.min_delay_steps = delay_steps(delay.min, dt, range ? path + ".uniform[0]" : path);
  link.max_delay_steps = delay_steps(delay.max, dt, range ? path + ".uniform[1]" : path);
  if (link.min_delay_steps > link.max_delay_steps) {
    throw ModelError(path + ".uniform", "expected [a, b] with a <= b",
                     "[" + format_number(delay.min) + ", " + format_number(delay.max) + "]");
  }
}

std::string end_name(const Model& m, int index) {
  return index == kLeader ? "L" : m.followers[index].name;
}

}  // namespace

NetworkModel compile_network(const NetworkDef& def, const Model& m) {
  NetworkModel net;
  net.present = true;
  net.def = def;
  const std::string path = "network";
  check_loss(def.loss, path + ".loss");
  if (!(def.rate > 0) || std::isnan(def.rate)) {
    throw ModelError(path + ".rate", "expected a rate in Hz > 0 (absent: every step)",
                     format_number(def.rate));
  }
  if (!(def.trigger >= 0) || !std::isfinite(def.trigger)) {
    throw ModelError(path + ".trigger", "expected a distance in m >= 0",
                     format_number(def.trigger));
  }
  if (!(def.range > 0) || std::isnan(def.range)) {
    throw ModelError(path + ".range", "expected a distance in m > 0 (absent: any distance)",
                     format_number(def.range));
  }
  // A rate slower than one message per step: every round(1 / (rate dt)) steps.
  if (std::isfinite(def.rate)) {
    const double period = std::round(1.0 / (def.rate * m.dt));
    net.broadcast_period_steps = period < 1 ? 1 : static_cast<long>(std::min(period, 1e12));
  }
  NetworkLink base;
  resolve_delay(def.delay, m.dt, path + ".delay", base);
  base.loss = def.loss;
  const Graph& g = m.graph;
  const int n = m.follower_count();
  net.links.reserve(static_cast<std::size_t>(g.slot_count()) + static_cast<std::size_t>(n));
  std::map<std::pair<int, int>, int> index;  // (sender, receiver) -> link
  for (int i = 0; i < n; ++i) {
    for (auto* s = g.neighbours_begin(i); s != g.neighbours_end(i); ++s) {
      index[{s->sender, i}] = static_cast<int>(net.links.size());
      NetworkLink link = base;
      link.sender = s->sender;
      link.receiver = i;
      net.links.push_back(link);
    }
  }
  net.leader_link.assign(static_cast<std::size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    if (g.leader_weight(i) <= 0) continue;
    net.leader_link[i] = static_cast<int>(net.links.size());
    index[{kLeader, i}] = static_cast<int>(net.links.size());
    NetworkLink link = base;
    link.receiver = i;
    net.links.push_back(link);
  }
  std::map<int, std::size_t> overridden;  // link -> the first override of it
  for (std::size_t k = 0; k < def.edges.size(); ++k) {
    const LinkOverride& o = def.edges[k];
    const std::string p = path + ".edges[" + std::to_string(k) + "]";
    const auto it = index.find({o.sender, o.receiver});
    if (it == index.end()) {
      throw ModelError(p, "expected an edge of the graph (from -> to), got " +
                              end_name(m, o.sender) + " -> " + end_name(m, o.receiver) +
                              ", which the graph does not have");
    }
    if (const auto [first, added] = overridden.try_emplace(it->second, k); !added) {
      throw ModelError(p, "expected each edge once, got " + end_name(m, o.sender) + " -> " +
                              end_name(m, o.receiver) + " again (also network.edges[" +
                              std::to_string(first->second) + "])");
    }
    NetworkLink& link = net.links[static_cast<std::size_t>(it->second)];
    if (o.delay) resolve_delay(*o.delay, m.dt, p + ".delay", link);
    if (o.loss) {
      check_loss(*o.loss, p + ".loss");
      link.loss = *o.loss;
    }
  }
  for (const NetworkLink& link : net.links) {
    net.max_delay_steps = std::max(net.max_delay_steps, link.max_delay_steps);
  }
  return net;
}

bool link_carries(const NetworkModel& network, std::span<const Obstacle> obstacles,
                  const ObstacleIndex& index, const Vec2& from, const Vec2& to) {
  if ((to - from).norm() > network.def.range) return false;
  return !network.def.line_of_sight || !segment_blocked(obstacles, index, from, to);
}

std::vector<std::uint8_t> reached_over(const NetworkModel& network, int follower_count,
                                       const std::vector<std::uint8_t>& up) {
  const auto n = static_cast<std::size_t>(follower_count);
  std::vector<std::vector<int>> receivers(n + 1);  // per sender, the leader last
  for (std::size_t l = 0; l < network.links.size(); ++l) {
    if (up[l] == 0) continue;
    const int sender = network.links[l].sender;
    receivers[sender == kLeader ? n : static_cast<std::size_t>(sender)].push_back(
        network.links[l].receiver);
  }
  std::vector<std::uint8_t> reached(n, 0);
  std::vector<std::size_t> frontier{n};
  while (!frontier.empty()) {
    const std::size_t j = frontier.back();
    frontier.pop_back();
    for (int i : receivers[j]) {
      if (reached[static_cast<std::size_t>(i)] != 0) continue;
      reached[static_cast<std::size_t>(i)] = 1;
      frontier.push_back(static_cast<std::size_t>(i));
    }
  }
  return reached;
}

}  // namespace ptnsb
