#include "ptnsb/controller/switching.hpp"

#include <algorithm>

namespace ptnsb {

double switching(SignMode mode, double x, double x_pred, double dt_gain, double width) {
  switch (mode) {
    case SignMode::sign:
      return static_cast<double>((x > 0) - (x < 0));
    case SignMode::implicit:
      if (dt_gain <= 0) return static_cast<double>((x_pred > 0) - (x_pred < 0));
      return std::clamp(x_pred / dt_gain, -1.0, 1.0);
    case SignMode::boundary_layer:
      return std::clamp(x / width, -1.0, 1.0);
  }
  return 0.0;
}

}  // namespace ptnsb
