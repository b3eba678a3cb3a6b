// ptnsb.Batch: many worlds of one scene in one process (ptnsb/runner/batch.hpp), each world with
// its own overrides and seed; step() runs without the GIL over the batch's thread pool, and the
// arrays are read-only NumPy views of the batch's own buffers, not copies.
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "ptnsb/io/summary.hpp"
#include "ptnsb/model/state.hpp"
#include "ptnsb/runner/batch.hpp"
#include "ptnsb/scene/scene.hpp"
#include "ptnsb/scene/worlds.hpp"
#include "ptnsb/sim/stepper.hpp"
#include "workflow/batch_memory.hpp"
#include "workflow/run_folder.hpp"

namespace ptnsb::python {
namespace {

using OverrideItems = std::vector<std::pair<std::string, std::string>>;

constexpr long kStepsBetweenSignals = 256;

class PythonBatch {
 public:
  PythonBatch(const Scene& scene, int worlds, std::optional<std::vector<OverrideItems>> overrides,
              std::optional<std::vector<std::int64_t>> seeds, int threads, const std::string& plant)
      : scene_(scene) {
    check_threads(threads);
    if (plant != "box2d" && plant != "integrator") {
      throw std::invalid_argument("Batch: expected plant 'box2d' or 'integrator', got '" + plant +
                                  "'");
    }
    worlds_.source = scene.source.empty() ? scene.model->source : scene.source;
    worlds_.text = scene.text;
    worlds_.overrides = scene.overrides;
    worlds_.worlds = worlds;
    if (overrides) {
      for (const OverrideItems& items : *overrides) {
        std::vector<Override>& own = worlds_.world_overrides.emplace_back();
        for (const auto& [key, value] : items) own.push_back({key, value});
      }
    }
    if (seeds) worlds_.seeds = to_seeds(*seeds, "Batch: seeds");
    BatchDef def;
    def.models = compile();
    def.threads = threads;
    def.plant = plant == "box2d" ? BatchPlant::box2d : BatchPlant::integrator;
    memory_bytes_ = workflow::batch_memory_bytes(def);
    try {
      workflow::check_batch_fits(def, "Batch: ");
    } catch (const workflow::RunRefused& e) {
      PyErr_SetString(PyExc_MemoryError, e.what());
      throw py::error_already_set();
    }
    batch_ = std::make_unique<Batch>(std::move(def));
  }

  long step(long n, py::object commands) {
    const Busy busy(busy_, "step()");
    if (n < 0) throw std::invalid_argument("Batch.step: expected n >= 0, got " + std::to_string(n));
    std::vector<Vec2> velocities;
    if (!commands.is_none()) velocities = to_velocities(commands);
    // Without the GIL, so that other Python threads run meanwhile; every 256 steps it is taken to
    // run Python's signal handlers (Ctrl-C in a long step(n)), as Simulation.step does. The
    // worlds' steps are the same in chunks as in one call.
    long taken = 0;
    std::optional<py::error_already_set> signal_error;
    {
      py::gil_scoped_release release;
      for (long given = 0; given < n;) {
        const long chunk = std::min(n - given, kStepsBetweenSignals);
        const long chunk_taken = batch_->step(chunk, velocities);
        taken += chunk_taken;
        given += chunk;
        if (chunk_taken == 0) break;  // every world is done
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) {
          signal_error.emplace();  // fetched with the GIL; raised once it is back
          break;
        }
      }
    }
    if (signal_error) throw *signal_error;
    return taken;
  }

  // Every world at t0 again; `seed` an int s gives world w the seed s + w, a list one per world.
  void reset(py::object seed) {
    const Busy busy(busy_, "reset()");
    if (seed.is_none()) {
      batch_->reset();
      return;
    }
    std::vector<std::int64_t> seeds;
    if (py::isinstance<py::int_>(seed)) {
      const auto first = seed.cast<std::int64_t>();
      for (int w = 0; w < worlds_.worlds; ++w) seeds.push_back(first + w);
    } else {
      seeds = seed.cast<std::vector<std::int64_t>>();
    }
    const std::vector<std::uint64_t> before = worlds_.seeds;
    worlds_.seeds = to_seeds(seeds, "reset: seed");
    try {
      batch_->reset(compile());
    } catch (...) {
      worlds_.seeds = before;
      throw;
    }
  }

  py::list verdicts() const {
    const Busy busy(busy_, "verdicts()");
    py::list out;
    for (int w = 0; w < batch_->worlds(); ++w) {
      const WorldVerdict verdict = batch_->verdict(w);
      // summary.json's fields (io/summary.hpp's make_summary) without the scene's check, which
      // is the same in every world: ptnsb.check(scene) has it.
      nlohmann::json summary = make_summary(batch_->model(w), verdict.metrics, verdict.end, {});
      if (!verdict.done) summary["status"] = "running";
      summary["world"] = w;
      summary["done"] = verdict.done;
      out.append(to_python(summary));
    }
    return out;
  }

  const Batch& batch() const { return *batch_; }
  const Scene& scene() const { return scene_; }
  double memory_estimate() const { return memory_bytes_; }

  // What a controller over the batch reads beside the views: each world's time and step length,
  // each follower's delta_i(t) and r_i (r_i + l_i), and where it is seen and sees itself, as
  // Simulation's view has them (positions and own_positions there).
  py::tuple controller_state() const {
    const int worlds = batch_->worlds(), followers = batch_->followers();
    std::vector<double> t, dt, offsets, radii, seen, own;
    for (int w = 0; w < worlds; ++w) {
      const Model& model = batch_->model(w);
      const Stepper& stepper = batch_->stepper(w);
      const State& state = stepper.state();
      t.push_back(model.time_at(state.step));
      dt.push_back(model.dt);
      for (int i = 0; i < followers; ++i) {
        const auto at = static_cast<std::size_t>(i);
        const Vec2& offset = target_offset(model, state, i);
        offsets.insert(offsets.end(), {offset.x(), offset.y()});
        radii.push_back(model.followers[at].extent());
        const Vec2& seen_at = stepper.seen_positions()[at];  // as (6) sees it
        seen.insert(seen.end(), {seen_at.x(), seen_at.y()});
        const Vec2& measured = own_position(state, i);  // as (7) reads it
        own.insert(own.end(), {measured.x(), measured.y()});
      }
    }
    return py::make_tuple(
        to_array(t, {worlds}), to_array(dt, {worlds}), to_array(offsets, {worlds, followers, 2}),
        to_array(radii, {worlds, followers}), to_array(seen, {worlds, followers, 2}),
        to_array(own, {worlds, followers, 2}));
  }
  // Seeds of the worlds, None when they are the scene's own.
  py::object seeds() const {
    if (worlds_.seeds.empty()) return py::none();
    return py::cast(worlds_.seeds);
  }

 private:
  // Refuses a call while step() runs in another thread (it releases the GIL).
  struct Busy {
    std::atomic<bool>& flag;
    Busy(std::atomic<bool>& f, const char* call) : flag(f) {
      if (flag.exchange(true)) {
        throw std::runtime_error(std::string("Batch.") + call +
                                 " called while Batch.step() runs in another thread; give each "
                                 "thread a Batch of its own");
      }
    }
    ~Busy() { flag = false; }
    Busy(const Busy&) = delete;
    Busy& operator=(const Busy&) = delete;
  };

  static std::vector<std::uint64_t> to_seeds(const std::vector<std::int64_t>& seeds,
                                             const std::string& what) {
    std::vector<std::uint64_t> out;
    for (std::size_t w = 0; w < seeds.size(); ++w) {
      if (seeds[w] < 0) {
        throw std::invalid_argument(what + "[" + std::to_string(w) +
                                    "]: expected a seed >= 0, got " + std::to_string(seeds[w]));
      }
      out.push_back(static_cast<std::uint64_t>(seeds[w]));
    }
    return out;
  }

  // The worlds' Models; a world's bad override is named as Python gave it, overrides[K]['key'].
  std::vector<std::shared_ptr<const Model>> compile() const {
    try {
      return compile_worlds(worlds_);
    } catch (const SceneError& e) {
      for (std::size_t w = 0; w < worlds_.world_overrides.size(); ++w) {
        for (const Override& o : worlds_.world_overrides[w]) {
          if (e.file() == "world " + std::to_string(w) + ": --set " + o.key + "=" + o.value) {
            throw SceneError("overrides[" + std::to_string(w) + "]['" + o.key + "']", 0, 0,
                             e.path(), e.message(), e.kind());
          }
        }
      }
      throw;
    }
  }

  // commands as (W, N, 2) finite float64s.
  std::vector<Vec2> to_velocities(const py::object& commands) const {
    const auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(
        py::module_::import("numpy").attr("asarray")(commands, "float64"));
    const int w = batch_->worlds(), n = batch_->followers();
    if (!array || array.ndim() != 3 || array.shape(0) != w || array.shape(1) != n ||
        array.shape(2) != 2) {
      std::string shape = "?";
      if (array) {
        shape.clear();
        for (py::ssize_t k = 0; k < array.ndim(); ++k) {
          shape += (k == 0 ? "" : ", ") + std::to_string(array.shape(k));
        }
      }
      throw std::invalid_argument(
          "Batch.step: expected commands of shape (worlds, followers, 2) "
          "= (" +
          std::to_string(w) + ", " + std::to_string(n) + ", 2), m/s, got shape (" + shape + ")");
    }
    std::vector<Vec2> out(static_cast<std::size_t>(w) * static_cast<std::size_t>(n));
    const double* data = array.data();
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = Vec2(data[2 * k], data[2 * k + 1]);
    return out;  // Batch::step refuses a non-finite one, naming its world and follower
  }

  Scene scene_;
  WorldsDef worlds_;
  std::unique_ptr<Batch> batch_;
  double memory_bytes_ = 0;  // workflow::batch_memory_bytes, what the refusal compared
  mutable std::atomic<bool> busy_{false};
};

// A read-only NumPy view of `values` (shape `shape`), kept alive by `owner`, the Python Batch.
template <class T>
py::array view(std::span<const T> values, std::vector<py::ssize_t> shape, py::handle owner,
               py::dtype dtype) {
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t stride = static_cast<py::ssize_t>(sizeof(T));
  for (std::size_t k = shape.size(); k-- > 0;) {
    strides[k] = stride;
    stride *= shape[k];
  }
  py::array array(std::move(dtype), std::move(shape), std::move(strides), values.data(), owner);
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return array;
}

}  // namespace

void bind_batch(py::module_& m) {
  py::class_<PythonBatch> batch(
      m, "Batch",
      "Many worlds of one scene in one process, stepped together without the GIL (docs/python.md, "
      "\"Many worlds\"):\n\n"
      "    batch = ptnsb.Batch(scene, worlds=64, seeds=range(64), threads=2)\n"
      "    while not batch.done.all():\n"
      "        batch.step(100)\n"
      "    errors = [v['formation_error_final'] for v in batch.verdicts()]\n\n"
      "Each world is its own plant and Stepper over its own Model (the scene with the world's "
      "overrides and seed), so each world's run is the scene's run alone (ptnsb.Simulation, "
      "`ptnsb run --set ...`) bit for bit, whatever the threads and the other worlds.\n\n"
      "The arrays (positions, velocities, estimates, formation_errors, leader_positions, done) "
      "are read-only NumPy views of the batch's own buffers, not copies: step() and reset() "
      "write the new values into them in place. Take a copy (np.array(batch.positions)) to keep "
      "the values of a step. Unlike Simulation's, positions has the followers only (the leader's "
      "are leader_positions).");
  batch
      .def(py::init<const Scene&, int, std::optional<std::vector<OverrideItems>>,
                    std::optional<std::vector<std::int64_t>>, int, const std::string&>(),
           py::arg("scene"), py::arg("worlds"), py::arg("overrides") = py::none(),
           py::arg("seeds") = py::none(), py::arg("threads") = 1, py::arg("plant") = "box2d")
      .def("step", &PythonBatch::step, py::arg("n") = 1, py::arg("commands") = py::none())
      .def("reset", &PythonBatch::reset, py::arg("seed") = py::none())
      .def("verdicts", &PythonBatch::verdicts)
      .def_property_readonly("worlds", [](const PythonBatch& b) { return b.batch().worlds(); })
      .def_property_readonly("followers",
                             [](const PythonBatch& b) { return b.batch().followers(); })
      .def_property_readonly("threads", [](const PythonBatch& b) { return b.batch().threads(); })
      .def_property_readonly("seeds", &PythonBatch::seeds)
      .def_property_readonly(
          "memory_estimate", &PythonBatch::memory_estimate,
          "bytes: the memory the worlds were estimated to need before they were made (per world, "
          "the run's estimate with no outputs plus its own plant; docs/bounds.md); a batch whose "
          "estimate exceeds the memory available raises MemoryError instead")
      .def_property_readonly("_scene_now", &PythonBatch::scene)
      .def_property_readonly(
          "step_index",
          [](const PythonBatch& b) {
            std::vector<double> steps;
            for (int w = 0; w < b.batch().worlds(); ++w) {
              steps.push_back(static_cast<double>(b.batch().stepper(w).state().step));
            }
            return to_array(steps, {b.batch().worlds()});
          },
          "copy, shape (W,): the steps each world has taken since t0")
      .def("_controller_state", &PythonBatch::controller_state)
      .def_property_readonly(
          "positions",
          [](py::object self) {
            const Batch& b = self.cast<const PythonBatch&>().batch();
            return view(b.positions(), {b.worlds(), b.followers(), 2}, self,
                        py::dtype::of<double>());
          },
          "view, shape (W, N, 2): every follower's position p_i (read back from the plant)")
      .def_property_readonly(
          "velocities",
          [](py::object self) {
            const Batch& b = self.cast<const PythonBatch&>().batch();
            return view(b.velocities(), {b.worlds(), b.followers(), 2}, self,
                        py::dtype::of<double>());
          },
          "view, shape (W, N, 2): the velocities the plant held over the last step, u_i + w_i")
      .def_property_readonly(
          "estimates",
          [](py::object self) {
            const Batch& b = self.cast<const PythonBatch&>().batch();
            return view(b.estimates(), {b.worlds(), b.followers(), 2}, self,
                        py::dtype::of<double>());
          },
          "view, shape (W, N, 2): the observer estimates phat_i of the leader's position")
      .def_property_readonly(
          "formation_errors",
          [](py::object self) {
            const Batch& b = self.cast<const PythonBatch&>().batch();
            return view(b.formation_errors(), {b.worlds(), b.followers()}, self,
                        py::dtype::of<double>());
          },
          "view, shape (W, N): |p_i - p_L - delta_i| of every follower")
      .def_property_readonly(
          "leader_positions",
          [](py::object self) {
            const Batch& b = self.cast<const PythonBatch&>().batch();
            return view(b.leader_positions(), {b.worlds(), 2}, self, py::dtype::of<double>());
          },
          "view, shape (W, 2): every world's leader position p_L")
      .def_property_readonly(
          "done",
          [](py::object self) {
            const Batch& b = self.cast<const PythonBatch&>().batch();
            return view(b.done(), {b.worlds()}, self, py::dtype("bool"));
          },
          "view, shape (W,), bool: the worlds whose run has ended (its last step, or a "
          "non-finite value stopped it); step() no longer moves them")
      .def("__repr__", [](const PythonBatch& b) {
        int done = 0;
        for (const std::uint8_t d : b.batch().done()) done += d;
        return "<ptnsb.Batch '" + b.scene().model->name +
               "': " + std::to_string(b.batch().worlds()) + " worlds, " + std::to_string(done) +
               " done>";
      });
}

}  // namespace ptnsb::python
