// ptnsb._core: the compiled part of the Python module ptnsb (python/ptnsb/__init__.py wraps it).
#include <string>

#include "bindings.hpp"
#include "ptnsb/base/version.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "ptnsb's compiled core; use the package ptnsb (docs/python.md).";
  namespace python = ptnsb::python;
  python::bind_errors(m);
  python::bind_scene(m);
  python::bind_run(m);
  python::bind_simulation(m);
  python::bind_safety(m);
  python::bind_batch(m);
  m.attr("__version__") = std::string(ptnsb::version());
  m.attr("git_commit") = std::string(ptnsb::git_commit());
}
