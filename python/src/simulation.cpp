// ptnsb.Simulation: the closed loop one step at a time for a user's own loop, on the same Box2D
// plant and Stepper as run() (src/sim/simulation.cpp), so that after n steps its state is the one
// trajectory.csv records at step n. Commands from outside (step(commands=U): ExternalCommands; a
// controller f: PythonController, python_controller.hpp) are the nominal law of the Stepper, so
// they run through the same safety stage, speed limit, deadlock rule, Box2D and contact check as
// the paper's law.
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "bindings.hpp"
#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/checks/run_metrics.hpp"
#include "ptnsb/controller/nominal_controller.hpp"
#include "ptnsb/geometry/neighbour_grid.hpp"
#include "ptnsb/model/compile.hpp"
#include "ptnsb/plant/box2d_plant.hpp"
#include "ptnsb/runner/record.hpp"
#include "ptnsb/scene/scene.hpp"
#include "ptnsb/sim/simulation.hpp"
#include "ptnsb/sim/stepper.hpp"
#include "python_controller.hpp"
#include "workflow/run_folder.hpp"

namespace ptnsb::python {
namespace {

class Simulation {
 public:
  Simulation(const Scene& scene, int threads, py::object controller)
      : scene_(scene), threads_(threads), controller_(std::move(controller)) {
    check_threads(threads);
    if (!controller_.is_none() && !PyCallable_Check(controller_.ptr())) {
      throw py::type_error(
          "Simulation: expected controller to be a function f(view) -> (N, 2) "
          "array, or None for the scene's own law, got " +
          py::str(py::type::of(controller_)).cast<std::string>());
    }
    start();
  }
  // The stepper (and the law holding f) go before controller_ and the scene.
  ~Simulation() {
    stepper_.reset();
    python_law_.reset();
  }
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Up to n steps (fewer when the run ends); returns how many were taken.
  long step(long n, py::object commands) {
    refuse_other_threads("step()");
    refuse_while_stepping("step()");
    if (n < 0) throw std::invalid_argument("step: expected n >= 0, got " + std::to_string(n));
    if (done_ && n > 0) {
      throw std::runtime_error("step: the run has ended (" + status() + " at step " +
                               std::to_string(stepper_->state().step) +
                               "): reset() starts it again");
    }
    // Commands given for these steps replace the nominal law until step() returns.
    struct Restore {
      Stepper& stepper;
      std::shared_ptr<NominalController> law;
      ~Restore() { stepper.set_controller(law); }
    };
    // Declared before `restore`, so that it is cleared after the law is put back.
    const Stepping stepping(stepping_);
    stepping_thread_ = std::this_thread::get_id();
    std::optional<Restore> restore;
    if (!commands.is_none()) {
      if (!controller_.is_none()) {
        throw std::invalid_argument(
            "step: this Simulation has a controller, which gives the commands of every step; "
            "give commands= to a Simulation made without one");
      }
      external_->set(to_commands(commands, model(), "step: commands"));
      restore.emplace(Restore{*stepper_, stepper_->controller()});  // the scene's law, as it was
      stepper_->set_controller(external_);
    }
    // C++ steps without the GIL, so that Simulations in other threads step meanwhile; f takes it
    // for its call only (PythonController), and every 256 steps it is taken to run Python's
    // signal handlers (Ctrl-C in a long step(n)). The guard above refuses other threads' calls.
    const auto started = std::chrono::steady_clock::now();
    long taken = 0;
    bool f_raised = false;
    std::optional<py::error_already_set> signal_error;
    {
      py::gil_scoped_release release;
      try {
        while (taken < n && !done_) {
          if (!advance()) break;  // a monitor stopped the run: the state did not move
          ++taken;
          // The last step: the monitors see the final sample at once, so done is true now.
          if (!done_ && stepper_->state().step == model().step_count()) advance();
          if (taken % 256 == 0) {
            py::gil_scoped_acquire gil;
            if (PyErr_CheckSignals() != 0) {
              signal_error.emplace();  // fetched with the GIL; raised once it is back
              break;
            }
          }
        }
      } catch (const ControllerRaised&) {
        f_raised = true;  // the state is that of the step f was called for
      }
    }
    wall_seconds_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (f_raised) rethrow_controller_error(python_law_->take_error());
    if (signal_error) throw *signal_error;
    return taken;
  }

  void set_leader_input(py::object input) {
    refuse_other_threads("set_leader_input()");
    refuse_while_stepping("set_leader_input()");
    if (input.is_none()) {
      stepper_->set_leader_input(std::nullopt);
      return;
    }
    const auto values = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(
        py::module_::import("numpy").attr("asarray")(input, "float64"));
    if (!values || values.ndim() != 1 || values.shape(0) != 2 || !std::isfinite(values.at(0)) ||
        !std::isfinite(values.at(1))) {
      throw std::invalid_argument(
          "set_leader_input: expected (u_x, u_y), two finite numbers in m/s, or None for the "
          "scene's formula, got " +
          py::repr(input).cast<std::string>());
    }
    stepper_->set_leader_input(Vec2(values.at(0), values.at(1)));
  }

  // A fresh run of the scene (a procedural one generated again from `seed` when given).
  void reset(std::optional<std::int64_t> seed) {
    refuse_other_threads("reset()");
    refuse_while_stepping("reset()");
    if (seed) {
      if (*seed < 0) {
        throw std::invalid_argument("reset: expected seed >= 0, got " + std::to_string(*seed));
      }
      // The seed replaces an earlier one (of a reset before, or of the scene's own overrides):
      // appended each time, 500 resets made 500 overrides, each applied again at every reset.
      std::vector<Override> overrides = scene_.overrides;
      std::erase_if(overrides, [](const Override& o) { return o.key == "generate.seed"; });
      overrides.push_back({"generate.seed", std::to_string(*seed)});
      Model model = [&] {
        try {
          // A scene from a file or a shipped name is read again; one from text (load_scene_text,
          // Scene.from_dict) is compiled again from the text it keeps.
          if (scene_.source.empty()) {
            return load_scene_text(scene_.text, scene_.model->source, overrides);
          }
          return load_scene(scene_.source, overrides);
        } catch (const SceneError& e) {
          if (e.path() != "generate") throw;
          // The loader made a `generate:` of the seed alone: the scene has none of its own.
          throw std::invalid_argument(
              "reset: seed= applies to procedural scenes (with a "
              "`generate:` section), and '" +
              scene_.model->name + "' has none");
        }
      }();
      scene_ = Scene{std::make_shared<const Model>(std::move(model)), scene_.source,
                     std::move(overrides), scene_.text};
    }
    start();
  }

  // summary.json of the run so far (runner/record.hpp's run_summary, as record_run writes it):
  // the metrics monitor's copy is ended at the current state, as a run's would be there.
  py::object summary() {
    refuse_other_threads("summary()");
    if (!report_) {
      py::gil_scoped_release release;
      report_ = check_scene(model());
    }
    MetricsMonitor metrics = *metrics_;
    RunEnd end = run_end_of(*stepper_, done_ ? status_ : RunStatus::completed, reason_);
    end.wall_seconds = wall_seconds_;
    metrics.on_end(stepper_->snapshot(), end);
    RunProvenance provenance;
    for (const Override& o : scene_.overrides) {
      provenance.overrides.push_back(workflow::override_text(o));
    }
    provenance.command_line = "python: ptnsb.Simulation";
    nlohmann::json summary = run_summary(model(), metrics.metrics(), end, *report_, provenance);
    if (!done_) summary["status"] = "running";  // as Simulation.status says
    return to_python(summary);
  }

  const Scene& scene() const { return scene_; }
  const Model& model() const { return *scene_.model; }
  const State& state() const {
    refuse_other_threads("a property");
    return stepper_->state();
  }
  const Stepper& stepper() const {
    refuse_other_threads("a property");
    return *stepper_;
  }
  const Plant& plant() const {
    refuse_other_threads("a property");
    return *plant_;
  }
  // done_, status_ and reason_ are written by the stepping thread without the GIL.
  bool done() const {
    refuse_other_threads("a property");
    return done_;
  }
  bool has_controller() const { return !controller_.is_none(); }
  std::string status() const {
    refuse_other_threads("a property");
    return done_ ? std::string(to_string(status_)) : std::string("running");
  }
  const std::string& reason() const {
    refuse_other_threads("a property");
    return reason_;
  }

 private:
  // Marks the Simulation as inside step() for the guard's lifetime.
  struct Stepping {
    bool& flag;
    explicit Stepping(bool& f) : flag(f) { flag = true; }
    ~Stepping() { flag = false; }
    Stepping(const Stepping&) = delete;
    Stepping& operator=(const Stepping&) = delete;
  };

  // step() runs Python code between its steps: the controller f, and signal handlers (at
  // PyErr_CheckSignals, or at any bytecode of f). A call from there that changes or frees the
  // stepper would pull it from under the loop: reset() freed the Stepper that step()'s guard then
  // wrote to, and a nested step() or reset() made the outer step() miscount its steps.
  void refuse_while_stepping(const char* call) const {
    if (!stepping_) return;
    throw std::runtime_error(std::string("Simulation.") + call +
                             " called while Simulation.step() is running (from a controller or "
                             "a signal handler); call it after step() returns, or raise an "
                             "exception there to stop step()");
  }

  // step() runs without the GIL, so another Python thread may call in meanwhile: it would read
  // or change the state the stepping thread is writing. Calls from the stepping thread itself (f,
  // a signal handler) are refused_while_stepping's or allowed (reading).
  void refuse_other_threads(const char* call) const {
    if (!stepping_ || stepping_thread_ == std::this_thread::get_id()) return;
    throw std::runtime_error(std::string("Simulation.") + call +
                             " called from another thread while Simulation.step() runs in one; "
                             "give each thread a Simulation of its own");
  }

  // The scene at t0: a new plant, stepper and metrics.
  void start() {
    validate(model());  // before any body is made of it, as run_simulation does
    stepper_.reset();
    plant_ = std::make_unique<Box2DPlant>(model());
    external_ = std::make_shared<ExternalCommands>(model().follower_count());
    python_law_.reset();
    if (!controller_.is_none()) {
      python_law_ = std::make_shared<PythonController>(controller_, scene_.model,
                                                       PythonController::OnError::propagate);
    }
    stepper_ = std::make_unique<Stepper>(model(), *plant_, threads_, python_law_);
    wall_seconds_ = 0;
    metrics_ = std::make_unique<MetricsMonitor>();
    done_ = false;
    status_ = RunStatus::completed;
    reason_.clear();
  }

  // One Stepper::step, the controller f called first; returns whether the state moved.
  // Without the GIL: f is called from the stepper's stage 2 (PythonController), with it.
  bool advance() {
    Monitor* monitors[] = {metrics_.get()};
    const long before = stepper_->state().step;
    const Stepper::Outcome outcome = stepper_->step(monitors);
    if (outcome.stop) {
      done_ = true;
      status_ = outcome.status;
      reason_ = outcome.reason;
    }
    return stepper_->state().step != before;
  }

  Scene scene_;
  int threads_ = 1;
  py::object controller_;
  std::shared_ptr<PythonController> python_law_;  // f as the stepper's law; null without f
  std::unique_ptr<Box2DPlant> plant_;
  std::shared_ptr<ExternalCommands> external_;
  std::unique_ptr<Stepper> stepper_;
  std::unique_ptr<MetricsMonitor> metrics_;  // stops at the first non-finite value, as a run does
  bool done_ = false;
  bool stepping_ = false;              // inside step(): see refuse_while_stepping()
  std::thread::id stepping_thread_;    // the thread of the step() running, when stepping_
  double wall_seconds_ = 0;            // in step() since t0
  std::optional<CheckReport> report_;  // the scene's check, made by the first summary()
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

// Simulation's construction and stepping, and what it says of the run.
void bind_simulation_control(py::class_<Simulation>& simulation) {
  simulation
      .def(py::init([](const Scene& scene, int threads, py::object controller) {
             return std::make_unique<Simulation>(scene, threads, std::move(controller));
           }),
           py::arg("scene"), py::arg("threads") = 1, py::arg("controller") = py::none(),
           "scene: a ptnsb.Scene; threads: the controller's loop over followers (0: all "
           "hardware threads); results are identical for any value. controller: None (the "
           "scene's law, the paper's), or f(view) -> (N, 2) array of nominal velocities (m/s), "
           "called once before every step with a ptnsb.ControllerView, and once more for the "
           "final sample (its commands are recorded, not applied); an exception raised in f "
           "propagates out of step() with its traceback, the state left at that step.")
      .def("step", &Simulation::step, py::arg("n") = 1, py::arg("commands") = py::none(),
           "Takes up to n steps (fewer if the run ends: a monitor stopped it, or the last step "
           "was reached) and returns how many moved the state. done is True as soon as the last "
           "step (scene.step_count) is taken; step() after that raises RuntimeError (reset() "
           "starts again). commands: an (N, 2) array (one row (u_x, u_y) per follower, in scene "
           "order, m/s) used as the nominal commands of these n steps instead of the paper's "
           "law, then filtered as the law's would be; not with a controller.")
      .def("set_leader_input", &Simulation::set_leader_input, py::arg("u"),
           "u_L from the next step on: (u_x, u_y) in m/s instead of the scene's leader.input "
           "formula, held until set again; None returns to the formula. (The observer (5) "
           "assumes gamma >= |u_L| component-wise.)")
      .def("reset", &Simulation::reset, py::arg("seed") = py::none(),
           "Starts the run again at t0 (a new Box2D world, no contacts, the leader's formula). "
           "seed: for a procedural scene (a `generate:` section), generates it again with "
           "generate.seed = seed (scene then is the new one); None keeps the current scene.")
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
      .def("summary", &Simulation::summary,
           "The run's verdicts so far as a dict with summary.json's fields (docs/outputs.md): "
           "time_to_formation, min_distance, contacts, formation_error_at_prescribed_time, ..., "
           "made by the code that writes summary.json, as if the run ended at the current step "
           "(status 'running' until done; then what ptnsb.run's summary.json says, but for "
           "wall_seconds, peak_rss_bytes and command_line, 'python: ptnsb.Simulation').")
      .def_property_readonly(
          "_scene_now", [](const Simulation& s) { return s.scene(); },
          "the ptnsb.Scene being simulated (a new one after reset(seed=...))");
}

// Simulation's arrays of the current state, by agent.
void bind_simulation_state(py::class_<Simulation>& simulation) {
  simulation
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
          "copy, shape (agents, 2): the last commands computed, u_L and u_i (after the safety "
          "stage); after step() they are the ones applied during that step (trajectory.csv's u "
          "at step step_index - 1), zeros before the first step; once done, those of the final "
          "sample")
      .def_property_readonly(
          "velocities",
          [](const Simulation& s) {
            return per_agent(s, s.stepper().leader_input(),
                             [&](int i) { return s.stepper().velocities()[i]; });
          },
          "copy, shape (agents, 2): the velocities the plant held over the last step, u_L and "
          "u_i + w_i");
}

// Simulation's robots (headings, axle points, (v, omega)), contacts and threads.
void bind_simulation_robots_and_contacts(py::class_<Simulation>& simulation) {
  simulation
      .def_property_readonly(
          "headings",
          [](const Simulation& s) {
            const std::vector<double>& h = s.state().heading;
            return to_array(h, {static_cast<py::ssize_t>(h.size())});
          },
          "copy, shape (N,): theta_i, the followers' headings read back from Box2D (rad); 0 for "
          "point robots (docs/robots.md)")
      .def_property_readonly(
          "body_positions",
          [](const Simulation& s) {
            return per_agent(s, s.state().leader_position,
                             [&](int i) { return body_position(s.model(), s.state(), i); });
          },
          "copy, shape (agents, 2): the leader's position, then each follower's axle point p_i "
          "(positions has the controlled point q_i = p_i + l (cos theta_i, sin theta_i) for a "
          "robot that turns; the same as positions for point robots)")
      .def_property_readonly(
          "unicycle_commands",
          [](const Simulation& s) {
            const State& st = s.state();
            std::vector<double> flat;
            for (std::size_t i = 0; i < st.linear_speed.size(); ++i) {
              flat.insert(flat.end(), {st.linear_speed[i], st.angular_velocity[i]});
            }
            return to_array(flat, {static_cast<py::ssize_t>(st.linear_speed.size()), 2});
          },
          "copy, shape (N, 2): (v_i, omega_i) the plant applied over the last step to each robot "
          "that turns, forward speed (m/s) and turn rate (rad/s), from the command u_i by "
          "v = e.u, omega = e_perp.u / l (the disturbance is added to the body's velocity); "
          "zeros for point robots and before the first step")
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
      .def_property_readonly(
          "links",
          [](const Simulation& s) -> py::object {
            const NetworkStage& network = s.stepper().network_stage();
            if (!network.active()) return py::none();
            const Model& m = s.model();
            const double dt = m.dt;
            const double steps = static_cast<double>(network.totals().steps);
            std::vector<double> sender, receiver, sent, delivered, dropped, mean_age, max_age,
                in_range;
            const auto counters = network.links();
            for (std::size_t l = 0; l < counters.size(); ++l) {
              const NetworkLink& link = m.network.links[l];
              const LinkCounters& c = counters[l];
              sender.push_back(link.sender == kLeader ? 0.0 : link.sender + 1.0);
              receiver.push_back(link.receiver + 1.0);
              sent.push_back(static_cast<double>(c.sent));
              delivered.push_back(static_cast<double>(c.delivered));
              dropped.push_back(static_cast<double>(c.dropped));
              mean_age.push_back(steps > 0 ? static_cast<double>(c.age_sum_steps) / steps * dt
                                           : 0.0);
              max_age.push_back(static_cast<double>(c.max_age_steps) * dt);
              in_range.push_back(static_cast<double>(c.steps_in_range) * dt);
            }
            const auto column = [](const std::vector<double>& v) {
              return to_array(v, {static_cast<py::ssize_t>(v.size())});
            };
            py::dict out;
            out["sender"] = column(sender);
            out["receiver"] = column(receiver);
            out["sent"] = column(sent);
            out["delivered"] = column(delivered);
            out["dropped"] = column(dropped);
            out["mean_age"] = column(mean_age);
            out["max_age"] = column(max_age);
            out["time_in_range"] = column(in_range);
            return out;
          },
          "the network's counters so far (a scene with `network:`; None without): a dict of "
          "arrays, one entry per link as links.csv has them (docs/outputs.md), sender and "
          "receiver as agent numbers (0 the leader, i + 1 follower i), ages and time in range "
          "in seconds")
      .def("__repr__", [](const Simulation& s) {
        return "<ptnsb.Simulation '" + s.model().name + "': step " +
               std::to_string(s.state().step) + "/" + std::to_string(s.model().step_count()) +
               ", " + s.status() + ">";
      });
}

}  // namespace

void bind_simulation(py::module_& m) {
  bind_controller_view(m);
  py::class_<Simulation> simulation(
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
      "when the simulation steps on, and writing to it does not change the simulation.\n\n"
      "Your own controller (docs/python.md): Simulation(scene, controller=f) calls f(view) -> "
      "(N, 2) array before every step, and step(commands=U) takes U as the nominal commands of "
      "its steps. Either replaces the paper's law only: the safety stage (with `safety: true`), "
      "the speed limit (`max_speed`), the deadlock rule, Box2D and its contact check run on them "
      "exactly as on the paper's commands.");
  bind_simulation_control(simulation);
  bind_simulation_state(simulation);
  bind_simulation_robots_and_contacts(simulation);
}

}  // namespace ptnsb::python
