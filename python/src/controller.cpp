// ptnsb.ControllerView, ptnsb.Graph and the Python controller as a Stepper's law
// (python_controller.hpp).
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "python_controller.hpp"

namespace ptnsb::python {
namespace {

// A NumPy array that refuses writes: what a controller's view hands out.
template <class T>
py::array_t<T> read_only_array(py::array_t<T> array) {
  array.attr("setflags")(py::arg("write") = false);
  return array;
}

py::array_t<double> vec2_rows(const std::vector<Vec2>& values) {
  std::vector<double> flat;
  flat.reserve(2 * values.size());
  for (const Vec2& v : values) flat.insert(flat.end(), {v.x(), v.y()});
  return to_array(flat, {static_cast<py::ssize_t>(values.size()), 2});
}

py::array_t<double> vec2_array(const Vec2& v) {
  return to_array({v.x(), v.y()}, {2});
}

// Same bits: a row of f's result that is the law's row, not merely equal to it (0.0 and -0.0).
bool same_bits(const Vec2& a, const Vec2& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double)) == 0 &&
         std::memcmp(a.data() + 1, b.data() + 1, sizeof(double)) == 0;
}

// The first line of an exception's message (pybind11 appends the traceback to a Python error's).
std::string first_line(const char* what) {
  std::string text(what);
  if (const std::size_t end = text.find('\n'); end != std::string::npos) text.resize(end);
  return text;
}

void check_follower(const Model& model, int i, const char* what) {
  const int n = model.follower_count();
  if (i < 0 || i >= n) {
    throw py::index_error(std::string(what) + ": expected a follower index in [0, " +
                          std::to_string(n) + "), got " + std::to_string(i));
  }
}

// Follower i's incoming edges from followers: (senders, weights) a_ij, ascending by sender.
py::tuple in_neighbours(const Model& model, int i) {
  check_follower(model, i, "in_neighbours");
  std::vector<std::pair<int, double>> edges;
  for (auto* e = model.graph.neighbours_begin(i); e != model.graph.neighbours_end(i); ++e) {
    edges.emplace_back(e->sender, e->weight);
  }
  std::sort(edges.begin(), edges.end());
  py::array_t<long> senders(static_cast<py::ssize_t>(edges.size()));
  std::vector<double> weights;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    senders.mutable_data()[k] = edges[k].first;
    weights.push_back(edges[k].second);
  }
  return py::make_tuple(
      read_only_array(senders),
      read_only_array(to_array(weights, {static_cast<py::ssize_t>(edges.size())})));
}

// One field of every follower-to-follower edge, in the scene's order (the leader's edges are
// Graph.leader_weights), as a read-only array.
template <class T, class Field>
py::array_t<T> edge_column(const GraphView& g, Field Edge::*field) {
  std::vector<T> values;
  for (const Edge& e : g.model->graph.edges())
    if (e.sender != kLeader) values.push_back(static_cast<T>(e.*field));
  py::array_t<T> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return read_only_array(out);
}

// Dense (N, N) A above this many followers would be more than 800 MB.
constexpr int kMaxDenseGraph = 10000;

void bind_graph(py::module_& m) {
  py::class_<GraphView>(
      m, "Graph",
      "The scene's directed communication graph (Sec. II-A), read-only: follower i receives "
      "follower j's estimate with weight a_ij > 0, and the leader's position with b_i > 0. "
      "Followers are numbered 0..N-1, as the rows of a ControllerView (agent i + 1). The edges "
      "are the scene's graph.edges without the leader's; leader_weights has those.")
      .def_property_readonly(
          "follower_count", [](const GraphView& g) { return g.model->follower_count(); }, "N")
      .def_property_readonly(
          "senders", [](const GraphView& g) { return edge_column<long>(g, &Edge::sender); },
          "j of every follower-to-follower edge, shape (E,), in the scene's order")
      .def_property_readonly(
          "receivers", [](const GraphView& g) { return edge_column<long>(g, &Edge::receiver); },
          "i of every follower-to-follower edge, shape (E,): i receives j's estimate")
      .def_property_readonly(
          "weights", [](const GraphView& g) { return edge_column<double>(g, &Edge::weight); },
          "a_ij of every follower-to-follower edge, shape (E,)")
      .def_property_readonly(
          "leader_weights",
          [](const GraphView& g) {
            std::vector<double> values;
            for (int i = 0; i < g.model->follower_count(); ++i)
              values.push_back(g.model->graph.leader_weight(i));
            return read_only_array(to_array(values, {g.model->follower_count()}));
          },
          "b_i, shape (N,): the weight of the leader's edge into follower i (0: it does not see "
          "the leader)")
      .def(
          "in_neighbours", [](const GraphView& g, int i) { return in_neighbours(*g.model, i); },
          py::arg("i"),
          "(senders, weights): the followers j whose estimates follower i receives, ascending, "
          "and a_ij")
      .def(
          "adjacency",
          [](const GraphView& g) {
            const int n = g.model->follower_count();
            if (n > kMaxDenseGraph) {
              throw std::invalid_argument(
                  "adjacency: " + std::to_string(n) +
                  " followers would make a dense (N, N) "
                  "array of more than 800 MB; use senders, receivers and weights");
            }
            std::vector<double> a(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0.0);
            for (const Edge& e : g.model->graph.edges()) {
              if (e.sender != kLeader)
                a[static_cast<std::size_t>(e.receiver) * n + e.sender] = e.weight;
            }
            return read_only_array(to_array(a, {n, n}));
          },
          "A = [a_ij], shape (N, N): row i the receiver, column j the sender (dense; refused "
          "above 10000 followers)")
      .def("__repr__", [](const GraphView& g) {
        long edges = 0, leader = 0;
        for (const Edge& e : g.model->graph.edges()) (e.sender == kLeader ? leader : edges) += 1;
        return "<ptnsb.Graph: " + std::to_string(g.model->follower_count()) + " followers, " +
               std::to_string(edges) + " follower edges, " + std::to_string(leader) +
               " leader edges>";
      });
}

}  // namespace

ControllerView::ControllerView(std::shared_ptr<const Model> model, const State& s,
                               std::shared_ptr<NominalSource> nominal)
    : model_(std::move(model)), nominal_(std::move(nominal)) {
  t_ = s.time;
  step_ = s.step;
  leader_position_ = s.leader_position;
  leader_input_ = s.leader_input;
  positions_ = s.position;
  own_positions_ = s.own_position.empty() ? s.position : s.own_position;
  estimates_ = s.estimate;
  velocities_ = s.velocity;
  headings_ = s.heading;
  // The links as the network has them (Model::network.links): each follower's neighbour slots
  // in order, then one per follower the leader reaches. Without a network they carry the
  // senders' current values, age 0, which is what the paper's observer reads.
  const Graph& g = model_->graph;
  for (int i = 0; i < model_->follower_count(); ++i) {
    for (auto* n = g.neighbours_begin(i); n != g.neighbours_end(i); ++n) {
      received_senders_.push_back(n->sender + 1);
      received_receivers_.push_back(i + 1);
    }
  }
  for (int i = 0; i < model_->follower_count(); ++i) {
    if (g.leader_weight(i) <= 0) continue;
    received_senders_.push_back(0);
    received_receivers_.push_back(i + 1);
  }
  for (std::size_t l = 0; l < received_senders_.size(); ++l) {
    const long sender = received_senders_[l];
    if (!s.heard.empty()) {
      received_.push_back(s.heard[l]);
      received_ages_.push_back(static_cast<double>(s.step - s.heard_sent_step[l]) * model_->dt);
    } else {
      received_.push_back(sender == 0 ? s.leader_position
                                      : s.estimate[static_cast<std::size_t>(sender - 1)]);
      received_ages_.push_back(0.0);
    }
  }
  targets_.reserve(positions_.size());
  offsets_.reserve(positions_.size());
  for (int i = 0; i < model_->follower_count(); ++i) {
    offsets_.push_back(target_offset(*model_, s, i));  // delta_i(t): the shape of this step
    targets_.push_back(s.leader_position + offsets_.back());
  }
}

py::array_t<double> ControllerView::positions() const {
  return read_only_array(vec2_rows(positions_));
}
py::array_t<double> ControllerView::own_positions() const {
  return read_only_array(vec2_rows(own_positions_));
}
py::array_t<double> ControllerView::velocities() const {
  return read_only_array(vec2_rows(velocities_));
}
py::array_t<double> ControllerView::headings() const {
  return read_only_array(to_array(headings_, {static_cast<py::ssize_t>(headings_.size())}));
}
py::array_t<double> ControllerView::estimates() const {
  return read_only_array(vec2_rows(estimates_));
}
py::array_t<double> ControllerView::targets() const {
  return read_only_array(vec2_rows(targets_));
}
py::array_t<double> ControllerView::leader_position() const {
  return read_only_array(vec2_array(leader_position_));
}
py::array_t<double> ControllerView::leader_input() const {
  return read_only_array(vec2_array(leader_input_));
}
py::array_t<double> ControllerView::received() const {
  return read_only_array(vec2_rows(received_));
}
py::array_t<double> ControllerView::received_ages() const {
  return read_only_array(
      to_array(received_ages_, {static_cast<py::ssize_t>(received_ages_.size())}));
}
py::array_t<long> ControllerView::received_senders() const {
  py::array_t<long> out(static_cast<py::ssize_t>(received_senders_.size()));
  std::copy(received_senders_.begin(), received_senders_.end(), out.mutable_data());
  return read_only_array(out);
}
py::array_t<long> ControllerView::received_receivers() const {
  py::array_t<long> out(static_cast<py::ssize_t>(received_receivers_.size()));
  std::copy(received_receivers_.begin(), received_receivers_.end(), out.mutable_data());
  return read_only_array(out);
}

py::array_t<double> ControllerView::nominal() {
  NominalSource* source = nominal_.get();
  if (source == nullptr || (!source->computed && !source->live)) {
    throw std::runtime_error(
        "view.nominal: the scene's law is computed from the stepper's state while f(view) is "
        "being called; read it during the call (a view kept after it has no law to ask)");
  }
  if (!source->computed) {
    py::gil_scoped_release release;  // the law is C++ (threads of its own, none of Python)
    source->commands.resize(positions_.size());
    source->law->compute(*model_, *source->state, *source->workspace, source->commands);
    source->computed = true;
  }
  std::vector<Vec2> inputs;
  inputs.reserve(source->commands.size());
  for (const FollowerCommand& c : source->commands) inputs.push_back(c.input);
  return read_only_array(vec2_rows(inputs));
}

py::array_t<long> ControllerView::neighbours(int i, double radius) {
  const int n = model_->follower_count();
  check_follower(*model_, i, "neighbours");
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
  return read_only_array(out);
}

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

PythonController::PythonController(py::object f, std::shared_ptr<const Model> model,
                                   OnError on_error, std::atomic<bool>* stop)
    : f_(std::move(f)),
      model_(std::move(model)),
      law_(make_controller(*model_)),
      on_error_(on_error),
      stop_(stop) {}

PythonController::~PythonController() {
  // The last reference may go where the GIL is not held (a stepper freed by a loop without it).
  py::gil_scoped_acquire gil;
  f_ = py::object();
  error_ = nullptr;
}

void PythonController::compute(const Model& model, const State& state,
                               ControllerWorkspace& workspace, std::span<FollowerCommand> out) {
  std::vector<Vec2> commands;
  std::shared_ptr<NominalSource> source;
  {
    py::gil_scoped_acquire gil;
    if (failure_.empty() && !error_) {
      source = std::make_shared<NominalSource>();
      source->law = law_.get();
      source->state = &state;
      source->workspace = &workspace;
      source->live = true;
      try {
        py::object view = py::cast(ControllerView(model_, state, source));
        py::object result = f_(view);  // an exception propagates with its traceback
        commands = to_commands(result, model, "controller: f(view) returned");
      } catch (py::error_already_set& e) {
        if (on_error_ == OnError::stop && e.matches(PyExc_KeyboardInterrupt) && stop_) {
          stop_->store(true);
        } else {
          failure_ = "controller f(view) raised at step " + std::to_string(state.step) + ": " +
                     first_line(e.what());
        }
        error_ = std::current_exception();
      } catch (const std::exception& e) {
        failure_ = "controller f(view) at step " + std::to_string(state.step) + ": " +
                   first_line(e.what());
        error_ = std::current_exception();
      }
      source->live = false;
    }
  }
  if (error_ || !failure_.empty()) {
    if (on_error_ == OnError::propagate) throw ControllerRaised{};
    // Zero commands: the run stops at this step (a monitor or the stop flag), before any is
    // applied; the step's row records them as the final snapshot of a failed input does.
    describe_followers(model, state, workspace, out);
    return;
  }
  describe_followers(model, state, workspace, out);
  const bool have_law = source && source->computed;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (have_law && same_bits(commands[i], source->commands[i].input)) {
      out[i] = source->commands[i];  // the law's own command, latch and parts included
      continue;
    }
    out[i].input = commands[i];
    out[i].formation = commands[i];
  }
}

std::exception_ptr PythonController::take_error() {
  std::exception_ptr error = std::move(error_);
  error_ = nullptr;
  failure_.clear();
  return error;
}

void rethrow_controller_error(std::exception_ptr error) {
  std::rethrow_exception(error);
}

void bind_controller_view(py::module_& m) {
  bind_graph(m);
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
                             "whose velocity the controller returns (docs/robots.md); with the "
                             "scene's sensing.delay or position_noise, where each follower is "
                             "seen: d steps ago plus the step's displacement "
                             "(docs/imperfect-information.md)")
      .def_property_readonly("own_positions", &ControllerView::own_positions,
                             "shape (N, 2): each follower's measurement of its own position, as "
                             "the paper's formation behaviour (7) reads it: with the scene's "
                             "sensing.localisation_delay and localisation_noise, the true "
                             "position of d steps ago (the start before t0 + d dt) plus the "
                             "step's noise; the true position without them "
                             "(docs/imperfect-information.md)")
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
          "offsets",
          [](const ControllerView& v) { return read_only_array(vec2_rows(v.offsets())); },
          "delta_i(t), shape (N, 2): the formation's shape now (it changes with t under offset "
          "formulas or an offsets schedule)")
      .def_property_readonly(
          "radii",
          [](const ControllerView& v) {
            std::vector<double> radii;
            for (const Follower& f : v.model().followers) radii.push_back(f.radius);
            return read_only_array(to_array(radii, {v.model().follower_count()}));
          },
          "r_i, shape (N,)")
      .def_property_readonly(
          "extents",
          [](const ControllerView& v) {
            std::vector<double> extents;
            for (const Follower& f : v.model().followers) extents.push_back(f.extent());
            return read_only_array(to_array(extents, {v.model().follower_count()}));
          },
          "r_i + l_i, shape (N,): the radius about positions[i] that holds the whole body (r_i "
          "for point robots); the safety layer keeps these discs apart")
      .def_property_readonly("leader_position", &ControllerView::leader_position, "p_L, shape (2,)")
      .def_property_readonly("leader_input", &ControllerView::leader_input,
                             "u_L(t), shape (2,): the leader's input over this step (m/s), the "
                             "scene's formula or Simulation.set_leader_input's value")
      .def_property_readonly(
          "received", &ControllerView::received,
          "shape (L, 2): what each link holds, as the observer reads it: one row per link, every "
          "follower's incoming follower links in order, then the leader links; with the scene's "
          "network: the value last delivered (a sender's estimate, or the leader's position), "
          "without one the sender's current value (docs/imperfect-information.md)")
      .def_property_readonly("received_ages", &ControllerView::received_ages,
                             "shape (L,): how old each link's value is (s; 0 without a network)")
      .def_property_readonly("received_senders", &ControllerView::received_senders,
                             "shape (L,): each link's sender as an agent number (0 the leader, "
                             "i + 1 follower i)")
      .def_property_readonly("received_receivers", &ControllerView::received_receivers,
                             "shape (L,): each link's receiver as an agent number (i + 1)")
      .def_property_readonly(
          "graph", [](const ControllerView& v) { return GraphView{v.model_holder()}; },
          "the communication graph (ptnsb.Graph): a_ij, b_i, followers numbered as the rows")
      .def_property_readonly(
          "nominal", &ControllerView::nominal,
          "shape (N, 2): the scene's own law's commands u_i at this step (parameters.controller: "
          "the paper's (5)-(8) by default), before the safety stage; computed on first read, "
          "during f's call only. A row f returns unchanged gets the law's whole command (its "
          "conflict latch too), so `return view.nominal` runs the scene's law exactly")
      .def("neighbours", &ControllerView::neighbours, py::arg("i"), py::arg("radius"),
           "The indices of the followers whose centres are within `radius` of follower i's, i "
           "excluded, ascending (an int array; a neighbour grid, so cheap for any N).")
      .def("__repr__", [](const ControllerView& v) {
        return "<ptnsb.ControllerView step " + std::to_string(v.step()) +
               ", t = " + py::repr(py::float_(v.t())).cast<std::string>() + ">";
      });
}

}  // namespace ptnsb::python
