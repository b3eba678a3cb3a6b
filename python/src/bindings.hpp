#pragma once
// Shared pieces of the ptnsb._core bindings (python/src/): the scene handle, the conversions and
// the functions that register each part of the module.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "ptnsb/model/contact_event.hpp"
#include "ptnsb/model/model.hpp"
#include "ptnsb/model/state.hpp"
#include "ptnsb/scene/scene.hpp"

namespace ptnsb::python {

namespace py = pybind11;

/// ptnsb.Scene: an immutable compiled model. Runs and simulations keep the model alive through
/// the shared pointer, however long the Python object lives.
struct Scene {
  std::shared_ptr<const Model> model;
  /// The file or built-in name it was loaded from, and the overrides applied, for a run folder's
  /// scene.yaml and summary.json; `source` is empty for a scene loaded from text.
  std::string source;
  std::vector<Override> overrides;
  /// The YAML text of a scene loaded from text (Scene.from_dict, load_scene_text), before the
  /// overrides, for Scene.with_overrides; empty when `source` names it.
  std::string text;
};

/// nlohmann::json -> Python (dict, list, str, int, float, bool, None), keys in the JSON's order.
py::object to_python(const nlohmann::json& value);

/// A new float64 array of `shape` holding a copy of `values` (row-major, length the shape's
/// product).
py::array_t<double> to_array(const std::vector<double>& values, std::vector<py::ssize_t> shape);

/// The agents of trajectory.csv: "leader", then the followers' names in scene order.
std::vector<std::string> agent_names(const Model& model);

/// Box2D contacts as a list of dicts keyed by contacts.csv's columns (csv::kContactsHeader):
/// step, t, the two 1-based follower numbers, their names, the point's x and y.
py::list contact_dicts(const Model& model, std::span<const ContactEvent> contacts);

/// The largest --threads the program accepts (the hardware threads); throws ValueError (as
/// std::invalid_argument) beyond it or below 0.
void check_threads(int threads);

void bind_errors(py::module_& m);
void bind_scene(py::module_& m);
void bind_run(py::module_& m);
void bind_simulation(py::module_& m);
void bind_safety(py::module_& m);
void bind_batch(py::module_& m);

}  // namespace ptnsb::python

namespace ptnsb::python {

/// A scene the check refused (errors, or warnings under strict): ptnsb.CheckError, a ValueError
/// with the findings.
struct CheckRefused {
  std::string message;
  nlohmann::json findings;
};

}  // namespace ptnsb::python
