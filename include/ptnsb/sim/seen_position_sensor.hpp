#pragma once
/// The positions every follower is seen at by (6), the safety layer, the liveness rule and a
/// controller of one's own (`sensing.delay`, `sensing.position_noise`,
/// docs/imperfect-information.md): the true position d steps ago, the start before t0 + d dt,
/// plus the displacement drawn for (step, follower). A stage of the Stepper: it sees every state
/// the plant gives and keeps the last d + 1 positions of every follower.
#include <cstddef>
#include <vector>

#include "ptnsb/model/state.hpp"

namespace ptnsb {

class SeenPositionSensor {
 public:
  /// `model` must outlive the sensor.
  explicit SeenPositionSensor(const Model& model);
  /// False when the model's sensing sees the true positions (no delay, no random position
  /// noise): measure() is not called.
  bool active() const { return active_; }
  /// Delay in steps.
  long delay() const { return delay_; }
  /// Records `state`'s positions (of step state.step, from the plant) and writes into `seen` the
  /// positions seen at that step.
  void measure(const State& state, std::vector<Vec2>& seen);

 private:
  const Model& model_;
  bool active_ = false;
  long delay_ = 0;
  std::size_t slots_ = 1;    // d + 1 positions per follower
  std::vector<Vec2> ring_;   // step k's positions at slot k % slots_, followers contiguous
  std::vector<Vec2> start_;  // the positions of step 0: what is seen before t0 + d dt
};

}  // namespace ptnsb
