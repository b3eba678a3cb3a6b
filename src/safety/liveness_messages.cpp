#include "ptnsb/safety/liveness_messages.hpp"

#include <algorithm>
#include <cmath>

#include "ptnsb/base/counter_random.hpp"
#include "ptnsb/model/network.hpp"

namespace ptnsb {

namespace {

// How the network carries the broadcasts of `model`, and whether it changes anything for them.
struct BroadcastTiming {
  bool active = false;
  long min_delay = 0, max_delay = 0, period = 1, window = 1;
  double loss = 0;
};

BroadcastTiming timing_of(const Model& model) {
  BroadcastTiming t;
  const Parameters& p = model.params;
  if (!(model.network.present && p.safety && p.liveness)) return t;
  const NetworkDef& def = model.network.def;
  t.min_delay = std::lround(def.delay.min / model.dt);
  t.max_delay = std::max(t.min_delay, std::lround(def.delay.max / model.dt));
  t.period = std::max(1L, model.network.broadcast_period_steps);
  t.loss = def.loss.mean_loss();
  t.active = t.max_delay > 0 || t.loss > 0 || t.period > 1 || model.network.switches();
  // Broadcasts of steps now - 1 - max_delay to now - 1 are read at step now, and step now's is
  // written meanwhile.
  t.window = std::min(t.max_delay, model.step_count()) + 2;
  return t;
}

}  // namespace

LivenessMessages::LivenessMessages(const Model& model) : model_(model) {
  const BroadcastTiming t = timing_of(model);
  active_ = t.active;
  if (!active_) return;
  min_delay_ = t.min_delay;
  max_delay_ = t.max_delay;
  period_ = t.period;
  loss_ = t.loss;
  lease_steps_ = max_delay_ + period_ + 1;
  window_ = t.window;
  const auto slots = static_cast<std::size_t>(window_) * model.followers.size();
  history_.assign(slots, LivenessBroadcast{});
  granted_.assign(slots, {});
}

bool LivenessMessages::arrives(int sender, int receiver, long sent, long now,
                               const Vec2& sender_position, const Vec2& receiver_position) const {
  if (sent < 0 || !broadcasts(sent)) return false;
  const std::uint64_t seed = model_.network.def.seed;
  const auto step = static_cast<std::uint64_t>(sent);
  const auto to = static_cast<std::uint32_t>(receiver);
  const auto from = static_cast<std::uint32_t>(sender) + 1;
  long delay = min_delay_;
  if (max_delay_ > min_delay_) {
    const double u = counter_uniform(seed, step, to, RandomStream::liveness_delay, from)[0];
    const long span = max_delay_ - min_delay_ + 1;
    delay += std::min(span - 1, static_cast<long>(u * static_cast<double>(span)));
  }
  if (sent + 1 + delay != now) return false;
  if (loss_ > 0 && counter_uniform(seed, step, to, RandomStream::liveness_loss, from)[0] < loss_)
    return false;
  return !model_.network.switches() ||
         link_carries(model_.network, model_.obstacles, model_.obstacle_index, sender_position,
                      receiver_position);
}

void LivenessMessages::receive(int receiver, int sender, long now, const Vec2& sender_position,
                               const Vec2& receiver_position, PeerRecord& record) const {
  record.neighbour = sender;
  for (long sent = std::max(0L, now - 1 - max_delay_); sent <= now - 1 - min_delay_; ++sent) {
    if (!arrives(sender, receiver, sent, now, sender_position, receiver_position)) continue;
    const std::size_t slot = static_cast<std::size_t>(sent % window_) * model_.followers.size() +
                             static_cast<std::size_t>(sender);
    if (sent > record.heard_step) {
      record.heard_step = sent;
      record.heard = history_[slot];
    }
    const std::vector<int>& granted = granted_[slot];
    if (std::find(granted.begin(), granted.end(), receiver) != granted.end()) {
      record.lease_until = std::max(record.lease_until, sent + lease_steps_);
    }
  }
}

LivenessBroadcast LivenessMessages::heard_now(const PeerRecord& record, long now) {
  LivenessBroadcast b = record.heard;
  const long late = now - 1 - record.heard_step;
  if (b.priority.away_steps > 0 && late > 0) b.priority.away_steps += late;
  return b;
}

void LivenessMessages::grant(PeerRecord& record, long now, std::vector<int>& granted) const {
  record.granted_until = now + lease_steps_;
  granted.push_back(record.neighbour);
}

double LivenessMessages::share(const PeerRecord& record, long now) {
  // The promise made comes first: a follower that granted a live lease keeps it even if it also
  // holds one (then both take kLowerShare).
  if (record.granted_until >= now) return kLowerShare;
  if (record.lease_until >= now) return 1.0 - kLowerShare;
  return 0.5;
}

void LivenessMessages::publish(int i, long now, const LivenessBroadcast& broadcast,
                               std::span<const int> granted) {
  const std::size_t slot = static_cast<std::size_t>(now % window_) * model_.followers.size() +
                           static_cast<std::size_t>(i);
  history_[slot] = broadcast;
  granted_[slot].assign(granted.begin(), granted.end());
}

std::size_t LivenessMessages::memory_estimate(const Model& model) {
  const BroadcastTiming t = timing_of(model);
  if (!t.active) return 0;
  // A broadcast and an empty list of grants per slot; each follower's records of its neighbours
  // are counted with the stage's state.
  return static_cast<std::size_t>(t.window) * model.followers.size() *
         (sizeof(LivenessBroadcast) + sizeof(std::vector<int>));
}

}  // namespace ptnsb
