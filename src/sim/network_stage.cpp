#include "ptnsb/sim/network_stage.hpp"

#include <algorithm>
#include <cmath>

#include "base/thread_pool.hpp"
#include "ptnsb/base/counter_random.hpp"
#include "ptnsb/geometry/obstacle.hpp"

namespace ptnsb {
namespace {

// The link's index as the counter's index word (links are fewer than 2^32: Graph's edges fit
// in memory).
std::uint32_t link_word(std::size_t link) {
  return static_cast<std::uint32_t>(link);
}

}  // namespace

NetworkStage::NetworkStage(const Model& model) : model_(model) {
  if (!active()) return;
  const NetworkModel& net = model.network;
  const int n = model.follower_count();
  const std::size_t links = net.links.size();
  // A message due after the last step never arrives: no need to keep more than the run's length.
  window_ = std::min<std::int64_t>(net.max_delay_steps, model.step_count()) + 1;
  const auto window = static_cast<std::size_t>(window_);
  history_.assign((static_cast<std::size_t>(n) + 1) * window, Vec2::Zero());
  broadcast_.assign(static_cast<std::size_t>(n) + 1, 0);
  last_broadcast_.assign(static_cast<std::size_t>(n), Vec2::Zero());
  arrival_sent_.assign(links * window, -1);
  arrival_count_.assign(links * window, 0);
  bad_state_.assign(links, 0);
  in_range_.assign(links, 1);
  counters_.assign(links, LinkCounters{});
}

bool NetworkStage::link_in_range(const State& state, const NetworkLink& link) const {
  if (!model_.network.switches()) return true;
  const Vec2& to = state.position[link.receiver];
  const Vec2& from = link.sender == kLeader ? state.leader_position : state.position[link.sender];
  return link_carries(model_.network, model_.obstacles, model_.obstacle_index, from, to);
}

void NetworkStage::exchange(State& state, ThreadPool* pool) {
  if (!active() || state.step == step_) return;
  step_ = state.step;
  const NetworkModel& net = model_.network;
  const int n = model_.follower_count();
  const std::int64_t k = state.step;
  const auto at = static_cast<std::size_t>(k % window_);
  // Senders: who broadcasts at step k, and its value kept for the messages' delays.
  const auto window = static_cast<std::size_t>(window_);
  for_each_follower(pool, n + 1, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t j = begin; j < end; ++j) {
      const auto s = static_cast<std::size_t>(j);
      if (j == n) {  // the leader: every step
        history_[s * window + at] = state.leader_position;
        broadcast_[s] = 1;
        continue;
      }
      const Vec2& estimate = state.estimate[s];
      bool sends = k % net.broadcast_period_steps == 0;
      if (sends && net.def.trigger > 0 && k > 0) {
        sends = (estimate - last_broadcast_[s]).norm() > net.def.trigger;
      }
      broadcast_[s] = sends ? 1 : 0;
      if (!sends) continue;
      history_[s * window + at] = estimate;
      last_broadcast_[s] = estimate;
    }
  });
  // Links, by receiver: send, then deliver what arrives.
  for_each_follower(pool, n, [&](std::int64_t begin, std::int64_t end) {
    MessageDraws draws;
    constexpr int kReceiversPerDraw = 256;
    for (auto i = static_cast<int>(begin); i < static_cast<int>(end); i += kReceiversPerDraw) {
      const int stop = std::min(static_cast<int>(end), i + kReceiversPerDraw);
      draw_messages(k, i, stop, draws);
      for (int r = i; r < stop; ++r) carry(state, r, draws);
    }
  });
  if (net.switches()) count_unreachable();
}

void NetworkStage::draw_messages(std::int64_t step, int begin, int end, MessageDraws& draws) const {
  const NetworkModel& net = model_.network;
  const Graph& g = model_.graph;
  draws.links.clear();
  draws.next = 0;
  bool chain = false, varies = false;
  const auto send = [&](std::size_t l) {
    const NetworkLink& link = net.links[l];
    if (broadcast_[static_cast<std::size_t>(sender_slot(model_, link.sender))] == 0) return;
    draws.links.push_back(link_word(l));
    chain = chain || link.loss.kind == MessageLoss::Kind::gilbert_elliott;
    varies = varies || link.max_delay_steps > link.min_delay_steps;
  };
  for (int receiver = begin; receiver < end; ++receiver) {
    for (std::int64_t s = g.first_slot(receiver); s < g.first_slot(receiver + 1); ++s) {
      send(static_cast<std::size_t>(s));
    }
    if (const int l = net.leader_link[receiver]; l >= 0) send(static_cast<std::size_t>(l));
  }
  // Only the streams some message reads (a chain's draw only for Gilbert-Elliott links, a
  // delay's only for links whose delays vary): the others' values are never looked at.
  const std::size_t sent = draws.links.size();
  const auto k = static_cast<std::uint64_t>(step);
  draws.loss.resize(sent);
  counter_first_uniforms(net.def.seed, k, RandomStream::message_loss, draws.links, draws.loss);
  if (chain) {
    draws.chain.resize(sent);
    counter_first_uniforms(net.def.seed, k, RandomStream::loss_state, draws.links, draws.chain);
  }
  if (varies) {
    draws.delay.resize(sent);
    counter_first_uniforms(net.def.seed, k, RandomStream::message_delay, draws.links, draws.delay);
  }
}

void NetworkStage::carry(State& state, int receiver, MessageDraws& draws) {
  const NetworkModel& net = model_.network;
  const std::int64_t k = state.step;
  const auto window = static_cast<std::size_t>(window_);
  const Graph& g = model_.graph;
  const auto visit = [&](std::size_t l) {
    const NetworkLink& link = net.links[l];
    LinkCounters& count = counters_[l];
    const bool in_range = link_in_range(state, link);
    in_range_[l] = in_range ? 1 : 0;
    if (in_range) ++count.steps_in_range;
    const auto sender = static_cast<std::size_t>(sender_slot(model_, link.sender));
    if (broadcast_[sender] != 0) {
      ++count.sent;
      const std::size_t message = draws.next++;  // draw_messages() saw the same sends
      bool lost = false;
      switch (link.loss.kind) {
        case MessageLoss::Kind::none:
          break;
        case MessageLoss::Kind::bernoulli:
          lost = draws.loss[message] < link.loss.probability;
          break;
        case MessageLoss::Kind::gilbert_elliott: {
          // The chain moves once per message, then the state's loss rate applies.
          const double move =
              bad_state_[l] != 0 ? link.loss.p_bad_to_good : link.loss.p_good_to_bad;
          if (draws.chain[message] < move) bad_state_[l] = bad_state_[l] != 0 ? 0 : 1;
          lost =
              draws.loss[message] < (bad_state_[l] != 0 ? link.loss.loss_bad : link.loss.loss_good);
          break;
        }
      }
      if (!in_range || lost) {
        ++count.dropped;
      } else {
        std::int64_t delay = link.min_delay_steps;
        if (link.max_delay_steps > link.min_delay_steps) {
          const double u = draws.delay[message];
          const std::int64_t span = link.max_delay_steps - link.min_delay_steps + 1;
          delay += std::min(span - 1, static_cast<std::int64_t>(u * static_cast<double>(span)));
        }
        if (k + delay <= model_.step_count()) {  // else still in flight when the run ends
          const std::size_t slot = l * window + static_cast<std::size_t>((k + delay) % window_);
          arrival_sent_[slot] = k;  // sends come in step order: the newest for that arrival
          ++arrival_count_[slot];
        }
      }
    }
    // Deliver: what arrives at step k (a message sent now with no delay included).
    const std::size_t slot = l * window + static_cast<std::size_t>(k % window_);
    if (arrival_count_[slot] > 0) {
      count.delivered += arrival_count_[slot];
      const std::int64_t sent = arrival_sent_[slot];
      if (sent > state.heard_sent_step[l]) {
        state.heard[l] = history_[sender * window + static_cast<std::size_t>(sent % window_)];
        state.heard_sent_step[l] = static_cast<long>(sent);
      }
      arrival_count_[slot] = 0;
      arrival_sent_[slot] = -1;
    }
    const std::int64_t age = k - state.heard_sent_step[l];
    count.max_age_steps = std::max(count.max_age_steps, age);
    count.age_sum_steps += age;
  };
  for (std::int64_t s = g.first_slot(receiver); s < g.first_slot(receiver + 1); ++s) {
    visit(static_cast<std::size_t>(s));
  }
  if (const int l = net.leader_link[receiver]; l >= 0) visit(static_cast<std::size_t>(l));
}

// Whether some follower has no path from the leader over the links in range and in sight now.
void NetworkStage::count_unreachable() {
  const std::vector<std::uint8_t> reached =
      reached_over(model_.network, model_.follower_count(), in_range_);
  if (std::find(reached.begin(), reached.end(), 0) != reached.end()) ++leader_unreachable_steps_;
}

NetworkTotals NetworkStage::totals() const {
  NetworkTotals t;
  for (const LinkCounters& c : counters_) {
    t.sent += c.sent;
    t.delivered += c.delivered;
    t.dropped += c.dropped;
    t.max_age_steps = std::max(t.max_age_steps, c.max_age_steps);
  }
  t.leader_unreachable_steps = leader_unreachable_steps_;
  t.steps = step_ + 1;
  return t;
}

std::size_t NetworkStage::memory_bytes() const {
  return history_.size() * sizeof(Vec2) + broadcast_.size() +
         last_broadcast_.size() * sizeof(Vec2) + arrival_sent_.size() * sizeof(std::int64_t) +
         arrival_count_.size() * sizeof(std::uint32_t) + bad_state_.size() + in_range_.size() +
         counters_.size() * sizeof(LinkCounters);
}

std::size_t NetworkStage::memory_estimate(const Model& model) {
  if (!model.network.present) return 0;
  const auto n = static_cast<std::size_t>(model.follower_count());
  const std::size_t links = model.network.links.size();
  const auto window = static_cast<std::size_t>(
      std::min<std::int64_t>(model.network.max_delay_steps, model.step_count()) + 1);
  const std::size_t stage = (n + 1) * window * sizeof(Vec2) + (n + 1) + n * sizeof(Vec2) +
                            links * window * (sizeof(std::int64_t) + sizeof(std::uint32_t)) +
                            2 * links + links * sizeof(LinkCounters);
  return stage + links * (sizeof(Vec2) + sizeof(long));  // State::heard, heard_sent_step
}

}  // namespace ptnsb
