// ptnsb.safe_commands: the safety layer as a function, the same code the safety stage runs
// (ptnsb/safety/safe_commands.hpp), for a controller of one's own in or out of ptnsb's loop.
#include <cmath>
#include <string>

#include "bindings.hpp"
#include "ptnsb/safety/safe_commands.hpp"

namespace ptnsb::python {
namespace {

// An (N, 2) array of real numbers as N points; `what` names the argument in errors.
std::vector<Vec2> to_rows(py::handle value, py::ssize_t n, const std::string& what) {
  py::array array = py::module_::import("numpy").attr("asarray")(value);
  const char kind = array.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw py::type_error("safe_commands: expected " + what +
                         " to be an array of floats, got "
                         "dtype " +
                         py::str(array.dtype()).cast<std::string>());
  }
  if (array.ndim() != 2 || array.shape(1) != 2 || (n >= 0 && array.shape(0) != n)) {
    std::string shape = "(";
    for (py::ssize_t d = 0; d < array.ndim(); ++d) {
      shape += (d ? ", " : "") + std::to_string(array.shape(d));
    }
    shape += array.ndim() == 1 ? ",)" : ")";
    throw std::invalid_argument("safe_commands: expected " + what + " of shape (" +
                                (n >= 0 ? std::to_string(n) : std::string("N")) + ", 2), got " +
                                shape);
  }
  const auto doubles =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
  std::vector<Vec2> out(static_cast<std::size_t>(array.shape(0)));
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = Vec2(doubles.data()[2 * i], doubles.data()[2 * i + 1]);
  }
  return out;
}

}  // namespace

void bind_safety(py::module_& m) {
  m.def(
      "safe_commands",
      [](py::object positions, py::object radii, py::object nominal, double dt, double margin,
         double max_speed, double k_w, double kappa) {
        const std::vector<Vec2> p = to_rows(positions, -1, "positions");
        const auto n = static_cast<py::ssize_t>(p.size());
        const std::vector<Vec2> u = to_rows(nominal, n, "nominal");
        py::array r = py::module_::import("numpy").attr("asarray")(radii, "float64");
        if (r.ndim() == 0) r = py::module_::import("numpy").attr("full")(n, r);
        if (r.ndim() != 1 || r.shape(0) != n) {
          throw std::invalid_argument("safe_commands: expected radii of shape (" +
                                      std::to_string(n) + ",) or one number, got " +
                                      std::to_string(r.ndim()) + " dimensions");
        }
        const auto rd = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(r);
        const std::vector<double> radius(rd.data(), rd.data() + n);
        const std::vector<SafeVelocity> safe = safe_commands(
            p, radius, u,
            {.dt = dt, .margin = margin, .max_speed = max_speed, .k_w = k_w, .kappa = kappa});
        std::vector<double> flat;
        flat.reserve(2 * safe.size());
        for (const SafeVelocity& s : safe)
          flat.insert(flat.end(), {s.velocity.x(), s.velocity.y()});
        return to_array(flat, {n, 2});
      },
      py::arg("positions"), py::arg("radii"), py::arg("nominal"), py::arg("dt"),
      py::arg("margin") = 0.01, py::arg("max_speed") = INFINITY, py::arg("k_w") = 2.0,
      py::arg("kappa") = 1.0,
      "The safety layer of docs/safety.md as a function: for every follower the velocity "
      "closest to its nominal one, within |u| <= max_speed, that keeps its centre at least "
      "r_i + r_j + margin from every other follower's after one step of dt whatever a "
      "disturbance |w| <= k_w adds, if the others are filtered too. positions, nominal: (N, 2) "
      "arrays (m, m/s); radii: (N,) or one number (m); max_speed inf means Box2D's limit "
      "2 m / dt - k_w; kappa: the share of a gap a pair may close per step, in (0, 1]. "
      "The parameters of the same names of a scene (margin = safety_margin, kappa = "
      "safety_gain) give, for the same positions and nominal commands, the stage's output bit "
      "for bit (without obstacles and the deadlock rule, which need the scene). Returns a new "
      "(N, 2) array.");
}

}  // namespace ptnsb::python
