// ptnsb.Simulation: the closed loop one step at a time for a user's own loop, on the same Box2D
// plant and Stepper as run() (src/sim/simulation.cpp), so that after n steps its state is the one
// trajectory.csv records at step n. Commands from outside (step(commands=U), a controller f) are
// the nominal law of the Stepper (ExternalCommands), so they run through the same safety stage,
// speed limit, deadlock rule, Box2D and contact check as the paper's law.
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <sstream>

#include "bindings.hpp"
#include "ptnsb/checks/run_metrics.hpp"
#include "ptnsb/controller/nominal_controller.hpp"
#include "ptnsb/geometry/neighbour_grid.hpp"
#include "ptnsb/model/compile.hpp"
#include "ptnsb/plant/box2d_plant.hpp"
#include "ptnsb/scene/scene.hpp"
#include "ptnsb/sim/stepper.hpp"

namespace ptnsb::python {
namespace {

// A NumPy array that refuses writes: what a controller's view hands out.
template <class T>
py::array_t<T> read_only(py::array_t<T> array) {
  array.attr("setflags")(py::arg("write") = false);
  return array;
}

py::array_t<double> rows_of(const std::vector<Vec2>& values) {
  std::vector<double> flat;
  flat.reserve(2 * values.size());
  for (const Vec2& v : values) flat.insert(flat.end(), {v.x(), v.y()});
  return to_array(flat, {static_cast<py::ssize_t>(values.size()), 2});
}

// What f(view) sees at step k: copies of State_k, followers in scene order (row i is follower
// i + 1 of the agent-indexed arrays), so it stays valid after the step.
class ControllerView {
 public:
  ControllerView(const Stepper& stepper, std::shared_ptr<const Model> model)
      : model_holder_(std::move(model)), model_(*model_holder_) {
    const State& s = stepper.state();
    t_ = s.time;
    step_ = s.step;
    leader_position_ = s.leader_position;
    positions_ = s.position;
    estimates_ = s.estimate;
    velocities_ = s.velocity;
    headings_ = s.heading;
    targets_.reserve(positions_.size());
    offsets_.reserve(positions_.size());
    for (int i = 0; i < model_.follower_count(); ++i) {
      offsets_.push_back(target_offset(model_, s, i));  // delta_i(t): the shape of this step
      targets_.push_back(s.leader_position + offsets_.back());
    }
  }

  const std::vector<Vec2>& offsets() const { return offsets_; }
  double t() const { return t_; }
  long step() const { return step_; }
  const Model& model() const { return model_; }
  py::array_t<double> positions() const { return read_only(rows_of(positions_)); }
  py::array_t<double> velocities() const { return read_only(rows_of(velocities_)); }
  py::array_t<double> headings() const {
    return read_only(to_array(headings_, {static_cast<py::ssize_t>(headings_.size())}));
  }
  py::array_t<double> estimates() const { return read_only(rows_of(estimates_)); }
  py::array_t<double> targets() const { return read_only(rows_of(targets_)); }
  py::array_t<double> leader_position() const {
    return read_only(to_array({leader_position_.x(), leader_position_.y()}, {2}));
  }

  // The followers within `radius` of follower i (centre distance), i excluded, ascending.
  py::array_t<long> neighbours(int i, double radius) {
    const int n = model_.follower_count();
    if (i < 0 || i >= n) {
      throw py::index_error("neighbours: expected a follower index in [0, " + std::to_string(n) +
                            "), got " + std::to_string(i));
    }
    if (!(radius >= 0) || !std::isfinite(radius)) {
      throw std::invalid_argument("neighbours: expected a finite radius >= 0 (m), got " +
                                  std::to_string(radius));
    }
    std::vector<long> found;
    if (n > 1) {
      if (!grid_built_) {  // one grid per view, its cell the first radius asked for
        grid_.build(positions_, std::max(radius, 1e-9));
        grid_built_ = true;
      }
      grid_.for_each_within(i, radius, [&](int j, double) { found.push_back(j); });
    }
    std::sort(found.begin(), found.end());
    py::array_t<long> out(static_cast<py::ssize_t>(found.size()));
    std::copy(found.begin(), found.end(), out.mutable_data());
    return read_only(out);
  }

 private:
  std::shared_ptr<const Model> model_holder_;  // a view kept after reset(seed=...) stays valid
  const Model& model_;
  double t_ = 0;
  long step_ = 0;
  Vec2 leader_position_{0, 0};
  std::vector<Vec2> positions_, estimates_, velocities_, targets_, offsets_;
  std::vector<double> headings_;
  NeighbourGrid grid_;
  bool grid_built_ = false;
};

// An (N, 2) array of real numbers as N finite velocities; `what` names the value in errors.
std::vector<Vec2> to_commands(py::handle value, const Model& model, const std::string& what) {
  const int n = model.follower_count();
  const std::string expected = "an array of shape (" + std::to_string(n) +
                               ", 2), one nominal velocity (u_x, u_y) in m/s per follower";
  if (value.is_none()) throw py::type_error(what + ": expected " + expected + ", got None");
  py::array array = py::module_::import("numpy").attr("asarray")(value);
  const char kind = array.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw py::type_error(what + ": expected " + expected + " of floats, got dtype " +
                         py::str(array.dtype()).cast<std::string>());
  }
  if (array.ndim() != 2 || array.shape(0) != n || array.shape(1) != 2) {
    std::ostringstream shape;
    shape << "(";
    for (py::ssize_t d = 0; d < array.ndim(); ++d) shape << (d ? ", " : "") << array.shape(d);
    shape << (array.ndim() == 1 ? ",)" : ")");
    throw std::invalid_argument(what + ": expected " + expected + ", got shape " + shape.str());
  }
  const auto doubles =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
  const double* data = doubles.data();
  std::vector<Vec2> out(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    out[i] = Vec2(data[2 * i], data[2 * i + 1]);
    if (!out[i].allFinite()) {
      throw std::invalid_argument(what + ": expected finite velocities, got (" +
                                  py::repr(py::float_(out[i].x())).cast<std::string>() + ", " +
                                  py::repr(py::float_(out[i].y())).cast<std::string>() +
                                  ") in row " + std::to_string(i) + " (follower '" +
                                  model.followers[i].name + "')");
    }
  }
  return out;
}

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

  // Up to n steps (fewer when the run ends); returns how many were taken.
  long step(long n, py::object commands) {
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
    long taken = 0;
    while (taken < n && !done_) {
      if (!advance()) break;  // a monitor stopped the run: the state did not move
      ++taken;
      // The last step: the monitors see the final sample at once, so done is true now.
      if (!done_ && stepper_->state().step == model().step_count()) advance();
      // Ctrl-C in a long step(n).
      if (taken % 256 == 0 && PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
    return taken;
  }

  void set_leader_input(py::object input) {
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

  const Scene& scene() const { return scene_; }
  const Model& model() const { return *scene_.model; }
  const State& state() const { return stepper_->state(); }
  const Stepper& stepper() const { return *stepper_; }
  const Plant& plant() const { return *plant_; }
  bool done() const { return done_; }
  bool has_controller() const { return !controller_.is_none(); }
  std::string status() const {
    return done_ ? std::string(to_string(status_)) : std::string("running");
  }
  const std::string& reason() const { return reason_; }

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

  // The scene at t0: a new plant, stepper and metrics.
  void start() {
    validate(model());  // before any body is made of it, as run_simulation does
    stepper_.reset();
    plant_ = std::make_unique<Box2DPlant>(model());
    external_ = std::make_shared<ExternalCommands>(model().follower_count());
    stepper_ = std::make_unique<Stepper>(model(), *plant_, threads_,
                                         controller_.is_none() ? nullptr : external_);
    metrics_ = std::make_unique<MetricsMonitor>();
    done_ = false;
    status_ = RunStatus::completed;
    reason_.clear();
  }

  // One Stepper::step, the controller f called first; returns whether the state moved.
  bool advance() {
    if (!controller_.is_none()) {
      py::object view = py::cast(ControllerView(*stepper_, scene_.model));
      py::object commands = controller_(view);  // an exception propagates with its traceback
      external_->set(to_commands(commands, model(), "controller: f(view) returned"));
    }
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
  std::unique_ptr<Box2DPlant> plant_;
  std::shared_ptr<ExternalCommands> external_;
  std::unique_ptr<Stepper> stepper_;
  std::unique_ptr<MetricsMonitor> metrics_;  // stops at the first non-finite value, as a run does
  bool done_ = false;
  bool stepping_ = false;  // inside step(): see refuse_while_stepping()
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

// ptnsb.ControllerView: what a Python controller sees at one step.
void bind_controller_view(py::module_& m) {
  py::class_<ControllerView>(
      m, "ControllerView",
      "What a controller f(view) sees at one step, before it is taken: copies of the state "
      "(read-only NumPy arrays, float64). Rows are followers in scene order, as the (N, 2) "
      "array f returns (row i is agent i + 1 of Simulation.positions).")
      .def_property_readonly("t", &ControllerView::t, "the time of this step (s)")
      .def_property_readonly("step", &ControllerView::step, "the step index k")
      .def_property_readonly(
          "dt", [](const ControllerView& v) { return v.model().dt; },
          "the step the command is held for (s)")
      .def_property_readonly("positions", &ControllerView::positions,
                             "shape (N, 2), from Box2D (m): p_i, or for a robot that turns the "
                             "point it is steered by, q_i = p_i + l (cos theta_i, sin theta_i), "
                             "whose velocity the controller returns (docs/robots.md)")
      .def_property_readonly("headings", &ControllerView::headings,
                             "theta_i, shape (N,): the headings of robots that turn (rad; 0 for "
                             "point robots)")
      .def_property_readonly("velocities", &ControllerView::velocities,
                             "shape (N, 2): the velocities the plant held over the previous step, "
                             "u_i + w_i (m/s); zeros at the first step")
      .def_property_readonly("estimates", &ControllerView::estimates,
                             "phat_i, shape (N, 2): each follower's observer (5) estimate of the "
                             "leader's position (it keeps running under any controller)")
      .def_property_readonly("targets", &ControllerView::targets,
                             "p_L + delta_i, shape (N, 2): where the formation wants each "
                             "follower now (the true leader position; estimates + offsets is "
                             "the limited-information one)")
      .def_property_readonly(
          "offsets", [](const ControllerView& v) { return read_only(rows_of(v.offsets())); },
          "delta_i(t), shape (N, 2): the formation's shape now (it changes with t under offset "
          "formulas or an offsets schedule)")
      .def_property_readonly(
          "radii",
          [](const ControllerView& v) {
            std::vector<double> radii;
            for (const Follower& f : v.model().followers) radii.push_back(f.radius);
            return read_only(to_array(radii, {v.model().follower_count()}));
          },
          "r_i, shape (N,)")
      .def_property_readonly(
          "extents",
          [](const ControllerView& v) {
            std::vector<double> extents;
            for (const Follower& f : v.model().followers) extents.push_back(f.extent());
            return read_only(to_array(extents, {v.model().follower_count()}));
          },
          "r_i + l_i, shape (N,): the radius about positions[i] that holds the whole body (r_i "
          "for point robots); the safety layer keeps these discs apart")
      .def_property_readonly("leader_position", &ControllerView::leader_position, "p_L, shape (2,)")
      .def("neighbours", &ControllerView::neighbours, py::arg("i"), py::arg("radius"),
           "The indices of the followers whose centres are within `radius` of follower i's, i "
           "excluded, ascending (an int array; a neighbour grid, so cheap for any N).")
      .def("__repr__", [](const ControllerView& v) {
        return "<ptnsb.ControllerView step " + std::to_string(v.step()) +
               ", t = " + py::repr(py::float_(v.t())).cast<std::string>() + ">";
      });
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
