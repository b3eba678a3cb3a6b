#pragma once
// A Python function f(view) -> (N, 2) as the nominal law of a Stepper (PythonController), and
// the view it is called with (ControllerView): what ptnsb.Simulation(scene, controller=f) and
// ptnsb.run(scene, controller=f) both run, so that f is called at the same point of the same step
// (stage 2 of Stepper::step) by the one loop and by the run folder's.
#include <atomic>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "ptnsb/controller/nominal_controller.hpp"
#include "ptnsb/geometry/neighbour_grid.hpp"

namespace ptnsb::python {

/// ptnsb.Graph: the scene's communication graph of Sec. II-A, read-only. Followers are numbered
/// 0..N-1 as the rows of a ControllerView (follower i is agent i + 1).
struct GraphView {
  std::shared_ptr<const Model> model;
};

/// The scene's own law at one step, computed only if the view asks for it (view.nominal), and
/// only while f is being called: it reads the stepper's state and workspace, which move on after.
struct NominalSource {
  NominalController* law = nullptr;
  const State* state = nullptr;
  ControllerWorkspace* workspace = nullptr;
  bool live = false;      ///< f is being called: the pointers above are valid
  bool computed = false;  ///< commands holds the law's commands of this step
  std::vector<FollowerCommand> commands;
};

/// What f(view) sees at step k: copies of State_k, followers in scene order (row i is follower
/// i + 1 of the agent-indexed arrays), so it stays valid after the step.
class ControllerView {
 public:
  ControllerView(std::shared_ptr<const Model> model, const State& state,
                 std::shared_ptr<NominalSource> nominal);

  double t() const { return t_; }
  long step() const { return step_; }
  /// delta_i(t) of this step, followers in scene order.
  const std::vector<Vec2>& offsets() const { return offsets_; }
  const Model& model() const { return *model_; }
  const std::shared_ptr<const Model>& model_holder() const { return model_; }
  py::array_t<double> positions() const;
  /// What each follower measures of its own position (`sensing:`): positions() without it.
  py::array_t<double> own_positions() const;
  py::array_t<double> velocities() const;
  py::array_t<double> headings() const;
  py::array_t<double> estimates() const;
  py::array_t<double> targets() const;
  py::array_t<double> leader_position() const;
  py::array_t<double> leader_input() const;
  /// What each follower holds of each link (the network's links order: every follower's
  /// neighbours, then the leader links): the value, its age (s), and the link's two ends.
  py::array_t<double> received() const;
  py::array_t<double> received_ages() const;
  py::array_t<long> received_senders() const;
  py::array_t<long> received_receivers() const;
  /// The scene's own law's commands u_i of this step, before the safety stage (computed on the
  /// first call; RuntimeError after f has returned unless it was asked for during the call).
  py::array_t<double> nominal();
  /// The followers within `radius` of follower i (centre distance), i excluded, ascending.
  py::array_t<long> neighbours(int i, double radius);

 private:
  std::shared_ptr<const Model> model_;  // a view kept after reset(seed=...) stays valid
  double t_ = 0;
  long step_ = 0;
  Vec2 leader_position_{0, 0}, leader_input_{0, 0};
  std::vector<Vec2> positions_, own_positions_, estimates_, velocities_, targets_, offsets_;
  std::vector<Vec2> received_;
  std::vector<double> received_ages_;
  std::vector<long> received_senders_, received_receivers_;
  std::vector<double> headings_;
  NeighbourGrid grid_;
  bool grid_built_ = false;
  std::shared_ptr<NominalSource> nominal_;
};

/// An (N, 2) array of real numbers as N finite velocities; `what` names the value in errors.
std::vector<Vec2> to_commands(py::handle value, const Model& model, const std::string& what);

/// Thrown out of PythonController::compute (through the Stepper) when f raised or returned a bad
/// value and the controller propagates errors: the caller takes the error with take_error() and
/// rethrows it with the GIL held.
struct ControllerRaised {};

/// f(view) as a Stepper's nominal law. compute() takes the GIL for the call only, so a stepping
/// loop may run without it. A follower whose row of f's result is, bit for bit, the row of
/// view.nominal gets the scene's law's whole command (its conflict latch, its avoidance and
/// formation parts); any other row is a command from outside, as ExternalCommands describes it.
class PythonController final : public NominalController {
 public:
  /// What compute() does when f raises: `propagate` throws ControllerRaised (Simulation.step
  /// rethrows it, the state left at that step); `stop` keeps the error, gives zero commands and
  /// marks the run to stop (a run folder is then finished, and ptnsb.run rethrows it).
  enum class OnError { propagate, stop };

  /// `f` is a callable (checked by the caller); `model` the model it steps. With OnError::stop,
  /// `stop` is set when f raised KeyboardInterrupt (the run ends interrupted, as for Ctrl-C).
  PythonController(py::object f, std::shared_ptr<const Model> model, OnError on_error,
                   std::atomic<bool>* stop = nullptr);
  ~PythonController() override;

  void compute(const Model& model, const State& state, ControllerWorkspace& workspace,
               std::span<FollowerCommand> out) override;

  /// The error f raised (or its bad result's), if any, and forgets it. With the GIL held.
  std::exception_ptr take_error();
  /// "" or why the run must stop as failed (OnError::stop, f raised something other than
  /// KeyboardInterrupt): "controller f(view) raised at step K: ZeroDivisionError: ...".
  const std::string& failure() const { return failure_; }

 private:
  py::object f_;
  std::shared_ptr<const Model> model_;
  std::shared_ptr<NominalController> law_;  // the scene's own, for view.nominal
  OnError on_error_;
  std::atomic<bool>* stop_;
  std::exception_ptr error_;
  std::string failure_;
};

/// Raises the Python error in `error` (from PythonController::take_error). With the GIL held.
[[noreturn]] void rethrow_controller_error(std::exception_ptr error);

void bind_controller_view(py::module_& m);

}  // namespace ptnsb::python
