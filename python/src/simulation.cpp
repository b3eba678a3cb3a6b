// ptnsb.Simulation: the closed loop one step at a time for a user's own loop, on the same Box2D
// plant and Stepper as run() (src/sim/simulation.cpp), so that after n steps its state is the one
// trajectory.csv records at step n.
#include <pybind11/stl.h>

#include <memory>

#include "bindings.hpp"
#include "ptnsb/checks/run_metrics.hpp"
#include "ptnsb/model/compile.hpp"
#include "ptnsb/plant/box2d_plant.hpp"
#include "ptnsb/sim/stepper.hpp"

namespace ptnsb::python {
namespace {

class Simulation {
 public:
  Simulation(const Scene& scene, int threads) : model_(scene.model) {
    check_threads(threads);
    validate(*model_);  // before any body is made of it, as run_simulation does
    plant_ = std::make_unique<Box2DPlant>(*model_);
    stepper_ = std::make_unique<Stepper>(*model_, *plant_, threads);
  }

  // Up to n steps (fewer when the run ends); returns how many were taken.
  long step(long n) {
    if (n < 0) throw std::invalid_argument("step: expected n >= 0, got " + std::to_string(n));
    Monitor* monitors[] = {&metrics_};
    long taken = 0;
    while (taken < n && !done_) {
      const long before = stepper_->state().step;
      const Stepper::Outcome outcome = stepper_->step(monitors);
      if (outcome.stop) {
        done_ = true;
        status_ = outcome.status;
        reason_ = outcome.reason;
      }
      if (stepper_->state().step == before) break;  // the last step moves nothing
      ++taken;
      // Ctrl-C in a long step(n).
      if (taken % 256 == 0 && PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
    return taken;
  }

  const Model& model() const { return *model_; }
  const State& state() const { return stepper_->state(); }
  const Stepper& stepper() const { return *stepper_; }
  const Plant& plant() const { return *plant_; }
  bool done() const { return done_; }
  std::string status() const {
    return done_ ? std::string(to_string(status_)) : std::string("running");
  }
  const std::string& reason() const { return reason_; }

 private:
  std::shared_ptr<const Model> model_;
  std::unique_ptr<Box2DPlant> plant_;
  std::unique_ptr<Stepper> stepper_;
  MetricsMonitor metrics_;  // stops at the first non-finite value, as a run does
  bool done_ = false;
  RunStatus status_ = RunStatus::completed;
  std::string reason_;
};

// (agents, 2): row 0 the leader's `leader`, rows 1..N the followers' `follower(i)`.
template <class Follower>
py::array_t<double> per_agent(const Simulation& sim, const Vec2& leader, Follower follower) {
  const int n = sim.model().follower_count();
  std::vector<double> values;
  values.reserve(2 * static_cast<std::size_t>(n + 1));
  values.insert(values.end(), {leader.x(), leader.y()});
  for (int i = 0; i < n; ++i) {
    const Vec2 v = follower(i);
    values.insert(values.end(), {v.x(), v.y()});
  }
  return to_array(values, {n + 1, 2});
}

}  // namespace

void bind_simulation(py::module_& m) {
  py::class_<Simulation>(
      m, "Simulation",
      "The closed loop of a scene on Box2D, one step at a time, for your own loop:\n\n"
      "    sim = ptnsb.Simulation(scene)\n"
      "    while not sim.done:\n"
      "        sim.step()\n"
      "        print(sim.t, sim.positions[1])\n\n"
      "It runs the same plant and Stepper as ptnsb.run and `ptnsb run`: after n steps, t and "
      "positions are those of the rows of trajectory.csv at step n, bit for bit. Arrays are "
      "indexed by agent as trajectory.csv: row 0 is the leader, rows 1..N the followers in scene "
      "order. Every array property returns a new copy of the current values: it does not change "
      "when the simulation steps on, and writing to it does not change the simulation.")
      .def(py::init([](const Scene& scene, int threads) {
             return std::make_unique<Simulation>(scene, threads);
           }),
           py::arg("scene"), py::arg("threads") = 1,
           "scene: a ptnsb.Scene; threads: the controller's loop over followers (0: all "
           "hardware threads); results are identical for any value.")
      .def("step", &Simulation::step, py::arg("n") = 1,
           "Takes up to n steps (fewer if the run ends: a monitor stopped it, or the last step "
           "was reached) and returns how many moved the state. After the last step "
           "(scene.step_count) done is True and further calls take none.")
      .def_property_readonly(
          "t", [](const Simulation& s) { return s.state().time; },
          "the current time t0 + step * dt")
      .def_property_readonly(
          "step_index", [](const Simulation& s) { return s.state().step; },
          "steps taken since t0 (the trajectory.csv row block of the current state)")
      .def_property_readonly(
          "done", &Simulation::done,
          "True once the run has ended: the last step reached, or a non-finite value stopped it")
      .def_property_readonly(
          "status", &Simulation::status,
          "'running', then 'completed' or 'failed' (reason says why), as summary.json's status")
      .def_property_readonly("reason", &Simulation::reason, "why the run failed ('' otherwise)")
      .def_property_readonly(
          "positions",
          [](const Simulation& s) {
            return per_agent(s, s.state().leader_position,
                             [&](int i) { return s.state().position[i]; });
          },
          "copy, shape (agents, 2): the leader's position, then the followers' (read back from "
          "Box2D)")
      .def_property_readonly(
          "estimates",
          [](const Simulation& s) {
            return per_agent(s, s.state().leader_position,
                             [&](int i) { return s.state().estimate[i]; });
          },
          "copy, shape (agents, 2): the followers' observer estimates phat_i of the leader's "
          "position (row 0: the leader's own position, as trajectory.csv's phat)")
      .def_property_readonly(
          "commands",
          [](const Simulation& s) {
            return per_agent(s, s.stepper().leader_input(),
                             [&](int i) { return s.stepper().commands()[i].input; });
          },
          "copy, shape (agents, 2): the last commands computed, u_L and u_i; after step() they "
          "are the ones applied during that step (trajectory.csv's u at step step_index - 1), "
          "zeros before the first step; once done, those of the final sample")
      .def_property_readonly(
          "contact_count",
          [](const Simulation& s) { return static_cast<long>(s.plant().contacts().size()); },
          "Box2D touching contacts begun so far")
      .def_property_readonly(
          "contacts",
          [](const Simulation& s) { return contact_dicts(s.model(), s.plant().contacts()); },
          "every Box2D contact begun so far, a list of dicts keyed by the columns of "
          "contacts.csv (step, t, the 1-based follower numbers, names, x, y)")
      .def_property_readonly(
          "threads", [](const Simulation& s) { return s.stepper().threads(); },
          "threads the controller's loop runs on")
      .def("__repr__", [](const Simulation& s) {
        return "<ptnsb.Simulation '" + s.model().name + "': step " +
               std::to_string(s.state().step) + "/" + std::to_string(s.model().step_count()) +
               ", " + s.status() + ">";
      });
}

}  // namespace ptnsb::python
