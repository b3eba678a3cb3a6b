#pragma once
/// The discontinuous sign() of (5)-(7) in the three discrete forms of SignMode.
#include <algorithm>

#include "ptnsb/model/parameters.hpp"

namespace ptnsb {

/// Value of sign(x) in the chosen mode (inline: it runs several times per follower and step).
///
/// The term it feeds is `x+ = x_pred - dt * gain * s` where `x_pred` is the error the step would
/// reach without the switching term. SignMode::sign returns sign(x) (the paper). SignMode::implicit
/// returns the s in [-1, 1] that solves s in Sign(x+), i.e. clamp(x_pred / (dt gain), -1, 1): the
/// error lands on 0 instead of chattering around it (Acary and Brogliato, 2010).
/// SignMode::boundary_layer returns clamp(x / width, -1, 1).
inline double switching(SignMode mode, double x, double x_pred, double dt_gain, double width) {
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
