// ptnsb.Scene, load_scene, check: the scene loader and the pre-run check.
#include <pybind11/stl.h>

#include <utility>

#include "bindings.hpp"
#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/io/check_report.hpp"
#include "ptnsb/scene/scene.hpp"

namespace ptnsb::python {
namespace {

std::vector<Override> to_overrides(const std::vector<std::pair<std::string, std::string>>& items) {
  std::vector<Override> overrides;
  for (const auto& [key, value] : items) overrides.push_back({key, value});
  return overrides;
}

Scene make_scene(Model model, std::string source = {}, std::vector<Override> overrides = {}) {
  return Scene{std::make_shared<const Model>(std::move(model)), std::move(source),
               std::move(overrides)};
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
      "'file:line:column: path: message'; the attributes file, line, column (1-based, 0 when "
      "unknown, e.g. for an override), path (the key path, e.g. 'parameters.R') and message hold "
      "its parts.";
  static py::exception<CheckRefused> check_error(m, "CheckError", PyExc_ValueError);
  check_error.doc() =
      "A scene that ptnsb.run refused after its check (errors, or warnings with strict=True), as "
      "`ptnsb run` refuses it (a ValueError); the attribute findings lists them as in "
      "ptnsb.check(scene)['findings'].";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SceneError& e) {
      const py::handle type = scene_error;  // a call makes an instance (operator() would raise)
      py::object error = type(e.what());
      error.attr("file") = e.file();
      error.attr("line") = e.line();
      error.attr("column") = e.column();
      error.attr("path") = e.path();
      error.attr("message") = e.message();
      PyErr_SetObject(scene_error.ptr(), error.ptr());
    } catch (const CheckRefused& e) {
      const py::handle type = check_error;
      py::object error = type(e.message);
      error.attr("findings") = to_python(e.findings);
      PyErr_SetObject(check_error.ptr(), error.ptr());
    }
  });
}

void bind_scene(py::module_& m) {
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
      .def("__repr__", [](const Scene& s) {
        return "<ptnsb.Scene '" + s.model->name +
               "': " + std::to_string(s.model->follower_count()) +
               " followers, dt = " + py::repr(py::float_(s.model->dt)).cast<std::string>() + ", " +
               std::to_string(s.model->step_count()) + " steps>";
      });

  m.def(
      "_load_scene",
      [](const std::string& name_or_path,
         const std::vector<std::pair<std::string, std::string>>& overrides) {
        std::vector<Override> given = to_overrides(overrides);
        Model model = load_scene(name_or_path, given);  // before `given` is moved below
        return make_scene(std::move(model), name_or_path, std::move(given));
      },
      py::arg("name_or_path"), py::arg("overrides"));
  m.def(
      "_load_scene_text",
      [](const std::string& yaml, const std::string& source,
         const std::vector<std::pair<std::string, std::string>>& overrides) {
        return make_scene(load_scene_text(yaml, source, to_overrides(overrides)));
      },
      py::arg("yaml"), py::arg("source"), py::arg("overrides"));
  m.def(
      "builtin_scenes",
      [] {
        std::vector<std::string> names;
        for (const EmbeddedScene& s : embedded_scenes()) names.emplace_back(s.name);
        return names;
      },
      "The names of the scenes built into ptnsb ('paper', 'paper-corrected').");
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
