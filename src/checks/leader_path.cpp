#include "checks/leader_path.hpp"

#include <algorithm>
#include <cmath>

#include "ptnsb/checks/assumptions.hpp"

namespace ptnsb::detail {

LeaderPath::LeaderPath(const Model& m, long last_step) : dt_(m.dt), recorded_(m.leader_path.get()) {
  const long last = std::max(0L, last_step);
  stride_ = std::max(1L, (last + kMaxPathSamples - 1) / kMaxPathSamples);
  samples_.reserve(static_cast<std::size_t>(last / stride_ + 1));
  Vec2 leader = m.leader_start;
  for (long k = 0; k <= last; k += stride_) {
    const double t = m.time_at(k);
    if (m.leader_path) {
      // A recorded path: the leader is on it at every step (the Stepper puts it there).
      samples_.push_back({k, t, m.leader_path->position(t), m.leader_path->velocity(t)});
      continue;
    }
    const Vec2 u((*m.leader_input.x)(t), (*m.leader_input.y)(t));
    samples_.push_back({k, t, leader, u});
    leader += span(samples_.size() - 1, last) * u;
  }
}

double LeaderPath::span(std::size_t j, long end) const {
  return static_cast<double>(std::min(stride_, std::max(1L, end - samples_[j].step))) * dt_;
}

Vec2 LeaderPath::at_step(long end) const {
  if (end <= 0 || samples_.empty()) return samples_.empty() ? Vec2(0, 0) : samples_[0].position;
  return after(static_cast<std::size_t>((end - 1) / stride_), end);
}

bool any_speed_limit(const Model& m) {
  for (const Follower& f : m.followers) {
    const bool wheels = f.robot.model == RobotModel::diff_drive;
    if (std::isfinite(wheels ? std::min(m.params.max_speed, f.robot.max_wheel_speed)
                             : m.params.max_speed)) {
      return true;
    }
  }
  return false;
}

long prescribed_time_step(const Model& m) {
  const double steps = std::round((m.params.prescribed_time(3) - m.params.t0) / m.dt);
  // Beyond 1e15 steps the path would not fit in memory at any stride anyway.
  return steps > 0 && steps < 1e15 ? static_cast<long>(steps) : 0;
}

long leader_path_end(const Model& m) {
  const long steps = m.step_count();
  return any_speed_limit(m) ? std::max(steps, prescribed_time_step(m)) : steps;
}

}  // namespace ptnsb::detail
