#pragma once
/// The network of a run (the scene's `network:`, docs/imperfect-information.md): what each
/// follower's links deliver, step by step, into State::heard, which the observer (5) reads.
///
/// Each step, before the law: every sender decides whether it broadcasts (its rate and trigger; the
/// leader every step) and its value is kept in its history; every link then draws, for a message
/// sent, whether it is cut (out of range, out of sight) or lost, and its delay, and queues it for
/// the step it arrives at; last, every link delivers what arrives this step: the newest message,
/// unless it holds a newer one already. Every random value is a pure function of (seed, step,
/// link, stream) (base/counter_random.hpp) and each link's state is its own, so the result does
/// not depend on thread count or order. Memory: each sender keeps max_delay + 1 past values, each
/// link max_delay + 1 arrival slots (at most the run's steps + 1: a message due after the last
/// step is never delivered).
#include <cstdint>
#include <span>
#include <vector>

#include "ptnsb/model/model.hpp"
#include "ptnsb/model/state.hpp"

namespace ptnsb {

class ThreadPool;

/// One link's counts over a run so far (links.csv, docs/outputs.md).
struct LinkCounters {
  std::int64_t sent = 0;       ///< messages its sender broadcast while the link existed
  std::int64_t delivered = 0;  ///< messages that arrived (a late one older than what is held too)
  std::int64_t dropped = 0;    ///< messages lost, or cut by range or line of sight
  std::int64_t max_age_steps = 0;   ///< the largest age of the value held, in steps
  std::int64_t age_sum_steps = 0;   ///< the sum over steps of the age held (mean = sum / steps)
  std::int64_t steps_in_range = 0;  ///< steps with the two ends in range and in sight
};

/// The run's totals over every link.
struct NetworkTotals {
  std::int64_t sent = 0, delivered = 0, dropped = 0;
  std::int64_t max_age_steps = 0;
  /// Steps at which some follower had no path from the leader over links in range and in sight.
  std::int64_t leader_unreachable_steps = 0;
  std::int64_t steps = 0;  ///< steps exchanged
};

class NetworkStage {
 public:
  /// The stage of `model` (which must outlive it); inactive without a network.
  explicit NetworkStage(const Model& model);
  bool active() const { return model_.network.present; }
  /// Step state.step's messages: sends, cuts and losses, then delivers into state.heard and
  /// state.heard_sent_step what arrives at this step. Once per step: a second call at the same
  /// step changes nothing.
  void exchange(State& state, ThreadPool* pool);
  std::span<const LinkCounters> links() const { return counters_; }
  NetworkTotals totals() const;
  /// Bytes the stage holds for its histories, queues and counters.
  std::size_t memory_bytes() const;
  /// What memory_bytes() will be for `model`, and State::heard with it, before anything is
  /// allocated: the run's memory estimate (workflow/output_estimate.hpp).
  static std::size_t memory_estimate(const Model& model);

 private:
  void send(const State& state, std::int64_t begin, std::int64_t end);
  // The random draws of the messages sent at one step over the links of a run of receivers, in
  // the order carry() visits them: each stream's made for all at once (counter_first_uniforms()).
  struct MessageDraws {
    std::vector<std::uint32_t> links;
    std::vector<double> loss, chain, delay;  // streams message_loss, loss_state, message_delay
    std::size_t next = 0;                    // the next message's draws
  };
  void draw_messages(std::int64_t step, int begin, int end, MessageDraws& draws) const;
  void carry(State& state, int receiver, MessageDraws& draws);
  bool link_in_range(const State& state, const NetworkLink& link) const;
  void count_unreachable();

  const Model& model_;
  std::int64_t window_ = 1;  // min(max_delay_steps, step_count) + 1
  long step_ = -1;           // the last step exchanged
  // Sender j (a follower; the leader at index N): its value of step s at j * window_ + s % window_,
  // and whether it broadcast at step s.
  std::vector<Vec2> history_;
  std::vector<std::uint8_t> broadcast_;
  std::vector<Vec2> last_broadcast_;  // per follower, for the trigger
  // Link l: at l * window_ + a % window_ the newest send step arriving at step a (-1: none) and
  // how many arrive then.
  std::vector<std::int64_t> arrival_sent_;
  std::vector<std::uint32_t> arrival_count_;
  std::vector<std::uint8_t> bad_state_;  // per link: the Gilbert-Elliott chain is in its bad state
  std::vector<std::uint8_t> in_range_;   // per link, this step
  std::vector<LinkCounters> counters_;
  std::int64_t leader_unreachable_steps_ = 0;
};

/// The index of `sender` in NetworkStage's per-sender lists: the follower, or N for the leader.
inline int sender_slot(const Model& model, int sender) {
  return sender == kLeader ? model.follower_count() : sender;
}

}  // namespace ptnsb
