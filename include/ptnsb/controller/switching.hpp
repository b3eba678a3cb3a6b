#pragma once
/// The discontinuous sign() of (5)-(7) in the three discrete forms of SignMode.
#include "ptnsb/model/parameters.hpp"

namespace ptnsb {

/// Value of sign(x) in the chosen mode.
///
/// The term it feeds is `x+ = x_pred - dt * gain * s` where `x_pred` is the error the step would reach
/// without the switching term. SignMode::sign returns sign(x) (the paper). SignMode::implicit
/// returns the s in [-1, 1] that solves s in Sign(x+), i.e. clamp(x_pred / (dt gain), -1, 1): the
/// error lands on 0 instead of chattering around it (Acary and Brogliato, 2010).
/// SignMode::boundary_layer returns clamp(x / width, -1, 1).
double switching(SignMode mode, double x, double x_pred, double dt_gain, double width);

}  // namespace ptnsb
