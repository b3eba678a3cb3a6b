#pragma once
/// Per-step monitors, as Drake's: they read each snapshot and may ask the run to stop.
#include <string>
#include <vector>

#include "ptnsb/base/enum_names.hpp"
#include "ptnsb/sim/network_stage.hpp"
#include "ptnsb/sim/snapshot.hpp"

namespace ptnsb {

/// How a run ended.
enum class RunStatus { completed, failed, interrupted };
inline constexpr EnumName<RunStatus> kRunStatusNames[] = {{RunStatus::completed, "completed"},
                                                          {RunStatus::failed, "failed"},
                                                          {RunStatus::interrupted, "interrupted"}};
inline std::string_view to_string(RunStatus status) {
  return to_name<RunStatus>(kRunStatusNames, status);
}

struct RunEnd {
  RunStatus status = RunStatus::completed;
  std::string reason;  ///< empty when completed
  long steps = 0;      ///< steps taken
  double wall_seconds = 0;
  /// Steps where some |u_i + w_i| dt exceeded the plant's largest faithful move per step
  /// (Plant::max_translation_per_step(): Box2D's b2_maxTranslation, which it clips silently).
  long clipped_steps = 0;
  double max_step_displacement = 0;  ///< largest |u_i + w_i| dt (of the body: its axle point)
  /// Steps where a robot that turns was asked to turn by more than the plant's largest faithful
  /// turn (Box2D's b2_maxRotation, a quarter turn), and the largest turn asked (rad).
  long clipped_turn_steps = 0;
  double max_step_turn = 0;
  int threads = 1;  ///< threads the controller's loop ran on
  /// With a network (Model::network.present): its totals and each link's counters, in the order
  /// of NetworkModel::links; zero and empty without one.
  NetworkTotals network;
  std::vector<LinkCounters> links;
};

/// Sees every step's snapshot. Recorders (CSV, summary, frames) are monitors that never stop the
/// run; checks may stop it by returning a reason.
class Monitor {
 public:
  virtual ~Monitor() = default;
  /// Called once per step, before the plant moves. A non-empty return value stops the run as failed
  /// with that reason.
  virtual std::string on_step(const Snapshot& snapshot) = 0;
  /// Called once at the end with the final snapshot (state at the last time reached).
  virtual void on_end(const Snapshot& /*final_snapshot*/, const RunEnd& /*end*/) {}
};

}  // namespace ptnsb
