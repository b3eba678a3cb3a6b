// ptnsb.Scene, load_scene, check: the scene loader and the pre-run check.
#include <pybind11/stl.h>

#include <cmath>
#include <utility>

#include "bindings.hpp"
#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/io/check_report.hpp"
#include "ptnsb/io/summary.hpp"
#include "ptnsb/safety/safety_stage.hpp"
#include "ptnsb/scene/scene.hpp"
#include "python_controller.hpp"

namespace ptnsb::python {
namespace {

std::vector<Override> to_overrides(const std::vector<std::pair<std::string, std::string>>& items) {
  std::vector<Override> overrides;
  for (const auto& [key, value] : items) overrides.push_back({key, value});
  return overrides;
}

Scene make_scene(Model model, std::string source = {}, std::vector<Override> overrides = {},
                 std::string text = {}) {
  return Scene{std::make_shared<const Model>(std::move(model)), std::move(source),
               std::move(overrides), std::move(text)};
}

// The source of a Scene.from_dict scene in errors and Scene.source.
constexpr const char* kDictSource = "<dict>";

// A loader error in Python's words: an override is named as the overrides entry it came from
// (`overrides['gama']`), not as `--set gama=6`, and a Scene.from_dict error has no line and column
// (they would be positions in a text the user never wrote).
SceneError in_python_words(const SceneError& e, const std::vector<Override>& overrides) {
  for (const Override& o : overrides) {
    if (e.file() == "--set " + o.key + "=" + o.value) {
      return SceneError("overrides['" + o.key + "']", 0, 0, e.path(), e.message(), e.kind());
    }
  }
  if (e.file() == kDictSource) return SceneError(e.file(), 0, 0, e.path(), e.message(), e.kind());
  return e;
}

// `load` (which loads a scene with `overrides`), its errors in Python's words.
template <class Load>
Scene load_in_python_words(const std::vector<Override>& overrides, Load load) {
  try {
    return load();
  } catch (const SceneError& e) {
    throw in_python_words(e, overrides);
  }
}

// The scene `scene` was loaded as, with `more` overrides after its own.
Scene with_overrides(const Scene& scene, const std::vector<Override>& more) {
  std::vector<Override> all = scene.overrides;
  all.insert(all.end(), more.begin(), more.end());
  return load_in_python_words(more, [&] {
    if (!scene.source.empty()) {
      return make_scene(load_scene(scene.source, all), scene.source, all);
    }
    return make_scene(load_scene_text(scene.text, scene.model->source, all), {}, all, scene.text);
  });
}

// One (x, y) per follower as an (N, 2) array.
template <class Get>
py::array_t<double> per_follower(const Model& model, Get get) {
  std::vector<double> values;
  values.reserve(2 * model.followers.size());
  for (const Follower& f : model.followers) {
    const Vec2 v = get(f);
    values.push_back(v.x());
    values.push_back(v.y());
  }
  return to_array(values, {model.follower_count(), 2});
}

}  // namespace

void bind_errors(py::module_& m) {
  static py::exception<SceneError> scene_error(m, "SceneError", PyExc_ValueError);
  scene_error.doc() =
      "A scene that cannot be loaded or compiled (a ValueError). str() is the loader's message, "
      "'file:line:column: path: message'; the attributes file (the file, \"overrides['KEY']\" "
      "for an override, '<dict>' for Scene.from_dict), line, column (1-based, 0 when unknown), "
      "path (the key path, e.g. 'parameters.R') and message hold its parts.";
  // A key that is unknown, missing, or an index beyond a sequence: both a SceneError and a
  // KeyError, whose str() is the message (KeyError's own would quote it).
  static const py::object scene_key_error = [&] {
    const py::tuple bases = py::make_tuple(scene_error, py::handle(PyExc_KeyError));
    py::object type = py::reinterpret_steal<py::object>(
        PyErr_NewException("ptnsb._core.SceneKeyError", bases.ptr(), nullptr));
    if (!type) throw py::error_already_set();
    type.attr("__str__") = py::module_::import("builtins").attr("Exception").attr("__str__");
    type.attr("__doc__") =
        "A scene key that is unknown (a typo: the message says 'did you mean ...?'), required "
        "and missing, or an index beyond a sequence (followers[9] of 4 followers): a "
        "ptnsb.SceneError that is also a KeyError.";
    return type;
  }();
  m.attr("SceneKeyError") = scene_key_error;
  static py::exception<CheckRefused> check_error(m, "CheckError", PyExc_ValueError);
  check_error.doc() =
      "A scene that ptnsb.run refused after its check (errors, or warnings with strict=True), as "
      "`ptnsb run` refuses it (a ValueError); the attribute findings lists them as in "
      "ptnsb.check(scene)['findings'].";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SceneError& e) {
      // A call makes an instance (py::exception's operator() would raise).
      const py::handle type =
          e.kind() == SceneError::Kind::key ? py::handle(scene_key_error) : py::handle(scene_error);
      py::object error = type(e.what());
      error.attr("file") = e.file();
      error.attr("line") = e.line();
      error.attr("column") = e.column();
      error.attr("path") = e.path();
      error.attr("message") = e.message();
      PyErr_SetObject(type.ptr(), error.ptr());
    } catch (const CheckRefused& e) {
      const py::handle type = check_error;
      py::object error = type(e.message);
      error.attr("findings") = to_python(e.findings);
      PyErr_SetObject(check_error.ptr(), error.ptr());
    }
  });
}

namespace {

// Scene.sensing: the scene's sensing: section as a dict, None without one.
py::object sensing_dict(const Scene& s) {
  const Model& model = *s.model;
  const Sensing& sensing = model.sensing;
  if (!sensing.given) return py::none();
  const LocalisationNoise& noise = sensing.localisation_noise;
  py::dict out;
  out["localisation_delay"] = sensing.localisation_delay;
  out["delay_steps"] = localisation_delay_steps(sensing, model.dt);
  py::dict noise_dict;
  noise_dict["kind"] = !noise.active()                                  ? "none"
                       : noise.kind == LocalisationNoise::Kind::uniform ? "uniform"
                                                                        : "gaussian";
  noise_dict["bound"] = noise.active() && std::isfinite(noise.bound)
                            ? py::object(py::float_(noise.bound))
                            : py::none();
  noise_dict["sigma"] = noise.sigma;
  out["localisation_noise"] = noise_dict;
  out["seed"] = sensing.seed;
  const double cap = kappa_cap(sensing, localisation_delay_steps(sensing, model.dt));
  out["gain_cap"] = std::isfinite(cap) ? py::object(py::float_(cap)) : py::none();
  // The neighbours' and obstacles' measurements, and the safety layer's inflation E for them.
  const PositionNoise& seen = sensing.position_noise;
  out["delay"] = sensing.delay;
  out["neighbour_delay_steps"] = sensing_delay_steps(sensing, model.dt);
  py::dict seen_dict;
  seen_dict["kind"] = !seen.active()                                 ? "none"
                      : seen.kind == PositionNoise::Kind::uniform    ? "uniform"
                      : seen.kind == PositionNoise::Kind::worst_case ? "worst_case"
                                                                     : "gaussian";
  seen_dict["bound"] =
      seen.active() && std::isfinite(seen.bound) ? py::object(py::float_(seen.bound)) : py::none();
  seen_dict["sigma"] = seen.sigma;
  out["position_noise"] = seen_dict;
  out["inflate"] = sensing.inflate;
  out["inflation"] = sensing_inflation(model);
  return out;
}

// Scene.actuation: the scene's actuation: section as a dict, None without one.
py::object actuation_dict(const Scene& s) {
  const Model& model = *s.model;
  const Actuation& a = model.actuation;
  if (!a.given) return py::none();
  py::dict out;
  out["noise"] = a.noise;
  out["lag"] = a.lag;
  out["lag_factor"] = lag_factor(a, model.dt);
  out["seed"] = a.seed;
  return out;
}

// ptnsb.Scene and its properties.
void bind_scene_class(py::module_& m) {
  py::class_<Scene>(m, "Scene",
                    "A compiled scene (ptnsb's immutable Model): what ptnsb.check, ptnsb.run and "
                    "ptnsb.Simulation take. Made by ptnsb.load_scene. Every property returns a new "
                    "object (arrays are copies).")
      .def_property_readonly(
          "name", [](const Scene& s) { return s.model->name; }, "the scene's name")
      .def_property_readonly(
          "source", [](const Scene& s) { return s.model->source; },
          "the file it came from, '<built-in NAME>' for a built-in scene")
      .def_property_readonly(
          "dt", [](const Scene& s) { return s.model->dt; }, "the step (s)")
      .def_property_readonly(
          "duration", [](const Scene& s) { return s.model->duration; },
          "simulated time after t0 (s)")
      .def_property_readonly(
          "t0", [](const Scene& s) { return s.model->params.t0; }, "the initial time (s)")
      .def_property_readonly(
          "follower_count", [](const Scene& s) { return s.model->follower_count(); },
          "N, the number of followers")
      .def_property_readonly(
          "agent_count", [](const Scene& s) { return s.model->follower_count() + 1; },
          "N + 1: the leader (agent 0) and the followers")
      .def_property_readonly(
          "step_count", [](const Scene& s) { return s.model->step_count(); },
          "steps of a full run, round(duration / dt); a run records step_count + 1 samples")
      .def_property_readonly(
          "follower_names",
          [](const Scene& s) {
            py::list names;
            for (const Follower& f : s.model->followers) names.append(f.name);
            return py::tuple(names);
          },
          "the followers' names, in scene order (agents 1..N)")
      .def_property_readonly(
          "agent_names", [](const Scene& s) { return py::tuple(py::cast(agent_names(*s.model))); },
          "'leader', then the followers' names: the rows of positions arrays")
      .def_property_readonly(
          "parameters", [](const Scene& s) { return to_python(parameters_json(s.model->params)); },
          "every parameter of (3)-(8), as summary.json's 'parameters'")
      .def_property_readonly(
          "network",
          [](const Scene& s) -> py::object {
            if (!s.model->network.present) return py::none();
            return to_python(network_json(*s.model));
          },
          "the scene's network: section (docs/imperfect-information.md) as summary.json's "
          "'network' has it: delay (min, max in s), loss (model, its numbers, mean), rate (Hz; "
          "None: every step), trigger, range (m; None: any), line_of_sight, seed, edges, links, "
          "broadcast_period_steps, max_delay_steps; None without the section")
      .def_property_readonly(
          "sensing", &sensing_dict,
          "the scene's sensing: section (docs/imperfect-information.md) as a dict: "
          "localisation_delay (s) and delay_steps, localisation_noise (kind none, uniform or "
          "gaussian; bound and sigma in m), seed, and gain_cap (the cap on (7)'s per-step gain, "
          "auto resolved; None without one); for the neighbours and obstacles delay (s) and "
          "neighbour_delay_steps, position_noise (kind none, uniform, gaussian or worst_case), "
          "inflate and inflation (E, m: the safety layer keeps pairs 2 E and obstacles E "
          "farther); None when the scene has no sensing: section")
      .def_property_readonly("actuation", &actuation_dict,
                             "the scene's actuation: section (docs/imperfect-information.md) as "
                             "a dict: noise (m/s), lag (s), lag_factor (a = exp(-dt / lag)) and "
                             "seed; None when the scene has no actuation: section")
      .def_property_readonly(
          "radii",
          [](const Scene& s) {
            std::vector<double> radii;
            for (const Follower& f : s.model->followers) radii.push_back(f.radius);
            return to_array(radii, {s.model->follower_count()});
          },
          "r_i of every follower, shape (N,)")
      .def_property_readonly(
          "starts",
          [](const Scene& s) {
            return per_follower(*s.model, [](const Follower& f) { return f.start; });
          },
          "p_i(t0), shape (N, 2)")
      .def_property_readonly(
          "offsets",
          [](const Scene& s) {
            return per_follower(*s.model, [](const Follower& f) { return f.offset; });
          },
          "delta_i, shape (N, 2)")
      .def_property_readonly(
          "leader_start",
          [](const Scene& s) {
            const Vec2& p = s.model->leader_start;
            return to_array({p.x(), p.y()}, {2});
          },
          "p_L(t0), shape (2,)")
      .def_property_readonly(
          "graph", [](const Scene& s) { return GraphView{s.model}; },
          "the communication graph (ptnsb.Graph): a_ij between followers (numbered 0..N-1, "
          "agents 1..N) and the leader's b_i, as a ControllerView's graph")
      .def(
          "leader_input",
          [](const Scene& s, py::array_t<double, py::array::forcecast> t) {
            // u_L(t) of (2) from the scene's formulas; t may be a number or an array of times.
            const Model& scene_model = *s.model;
            std::vector<double> values;
            values.reserve(2 * static_cast<std::size_t>(t.size()));
            const double* times = t.data();
            for (py::ssize_t k = 0; k < t.size(); ++k) {
              values.push_back((*scene_model.leader_input.x)(times[k]));
              values.push_back((*scene_model.leader_input.y)(times[k]));
            }
            std::vector<py::ssize_t> shape(t.shape(), t.shape() + t.ndim());
            shape.push_back(2);
            return to_array(values, shape);
          },
          py::arg("t"),
          "u_L(t), the leader's input of the scene's leader.input formulas (m/s): shape (2,) for "
          "a time t (s), (..., 2) for an array of times")
      .def("__repr__", [](const Scene& s) {
        return "<ptnsb.Scene '" + s.model->name +
               "': " + std::to_string(s.model->follower_count()) +
               " followers, dt = " + py::repr(py::float_(s.model->dt)).cast<std::string>() + ", " +
               std::to_string(s.model->step_count()) + " steps>";
      });
}

// The loaders ptnsb.load_scene, Scene.from_dict and Scene.with_overrides call.
void bind_scene_loaders(py::module_& m) {
  m.def(
      "_load_scene",
      [](const std::string& name_or_path,
         const std::vector<std::pair<std::string, std::string>>& overrides) {
        std::vector<Override> given = to_overrides(overrides);
        return load_in_python_words(given, [&] {
          return make_scene(load_scene(name_or_path, given), name_or_path, given);
        });
      },
      py::arg("name_or_path"), py::arg("overrides"));
  m.def(
      "_load_scene_text",
      [](const std::string& yaml, const std::string& source,
         const std::vector<std::pair<std::string, std::string>>& overrides) {
        std::vector<Override> given = to_overrides(overrides);
        return load_in_python_words(given, [&] {
          return make_scene(load_scene_text(yaml, source, given), {}, given, yaml);
        });
      },
      py::arg("yaml"), py::arg("source"), py::arg("overrides"));
  m.def(
      "_scene_from_dict_text",
      [](const std::string& json,
         const std::vector<std::pair<std::string, std::string>>& overrides) {
        std::vector<Override> given = to_overrides(overrides);
        return load_in_python_words(given, [&] {
          return make_scene(load_scene_text(json, kDictSource, given), {}, given, json);
        });
      },
      py::arg("json"), py::arg("overrides"));
  m.def(
      "_with_overrides",
      [](const Scene& scene, const std::vector<std::pair<std::string, std::string>>& overrides) {
        return with_overrides(scene, to_overrides(overrides));
      },
      py::arg("scene"), py::arg("overrides"));
}

}  // namespace

void bind_scene(py::module_& m) {
  bind_scene_class(m);
  bind_scene_loaders(m);
  m.def(
      "shipped_scenes",
      [] {
        std::vector<std::string> names;
        for (const EmbeddedScene& s : embedded_scenes()) names.emplace_back(s.name);
        return names;
      },
      "The names of the shipped scenes (scenes/*.yaml, compiled into ptnsb), sorted: what "
      "ptnsb.load_scene takes by name and `ptnsb scene --list` describes.");
  m.attr("builtin_scenes") = m.attr("shipped_scenes");
  m.def(
      "check",
      [](const Scene& scene) {
        const CheckReport report = check_scene(*scene.model);
        return to_python(check_report_json(*scene.model, report));
      },
      py::arg("scene"),
      "The check of a scene against the paper's assumptions: the same JSON as `ptnsb check "
      "--json` prints, as a dict ('verdict', 'findings', 'lemma1', ...; docs/checks.md).");
}

}  // namespace ptnsb::python
