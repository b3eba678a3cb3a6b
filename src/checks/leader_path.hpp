#pragma once
// The leader's path p_L(t), sampled once for every check that follows it: the targets and the
// doorways along it, the gaps on it, and the leader's position at t0 + 3T for the speed limit.
#include <cstddef>
#include <vector>

#include "ptnsb/model/model.hpp"

namespace ptnsb::detail {

struct LeaderSample {
  long step = 0;
  double time = 0;      // t0 + step dt
  Vec2 position{0, 0};  // p_L(time): the start plus the moves of the samples before
  Vec2 input{0, 0};     // u_L(time)
};

// p_L integrated with the left-point rule at the steps 0, s, 2s, ... <= last_step, where
// s = ceil(last_step / kMaxPathSamples): each sample moves the leader by u_L times its span.
class LeaderPath {
 public:
  LeaderPath(const Model& m, long last_step);

  long stride() const { return stride_; }
  const std::vector<LeaderSample>& samples() const { return samples_; }

  // The time from sample j to the next one on a path that ends at step `end`:
  // min(stride, end - step) dt, and one step at the end itself.
  double span(std::size_t j, long end) const;
  // Where sample j's move takes the leader on a path that ends at step `end`.
  Vec2 after(std::size_t j, long end) const {
    if (recorded_ != nullptr) return recorded_->position(samples_[j].time + span(j, end));
    return samples_[j].position + span(j, end) * samples_[j].input;
  }
  // p_L at step `end` (0 <= end <= last_step): the start moved by every sample before `end`.
  Vec2 at_step(long end) const;

 private:
  double dt_ = 0;
  long stride_ = 1;
  const RecordedPath* recorded_ = nullptr;  // the model's recorded path (leader.path), if any
  std::vector<LeaderSample> samples_;
};

// The last step the checks follow the leader to: the run's, or t0 + 3T's when the speed
// limit's check needs the leader there and the run ends before.
long leader_path_end(const Model& m);

// Whether some follower's speed is bounded (max_speed, or a diff_drive's wheels): the speed
// limit's check then runs.
bool any_speed_limit(const Model& m);

// The step of t0 + 3T (0 when it is not a finite number of steps from t0).
long prescribed_time_step(const Model& m);

}  // namespace ptnsb::detail
