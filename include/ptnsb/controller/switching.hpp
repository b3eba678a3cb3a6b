#pragma once
/// The discontinuous sign() of (5)-(7) in the three discrete forms of SignMode.
#include <algorithm>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "ptnsb/model/parameters.hpp"

namespace ptnsb {

/// std::clamp(v, -1, 1), bit for bit (NaN stays NaN), without branches where the processor has
/// SSE2: under noisy measurements v falls either side of +-1 at random, and the compiler turns
/// std::clamp into branches that then mispredict about once per axis and step. maxsd(a, b) is
/// a > b ? a : b and minsd(a, b) is a < b ? a : b, so these are the two comparisons of
/// std::clamp, in its order, as instructions the optimiser cannot turn back into jumps.
inline double unit_clamp(double v) {
#if defined(__SSE2__)
  const __m128d at_least = _mm_max_sd(_mm_set_sd(-1.0), _mm_set_sd(v));
  return _mm_cvtsd_f64(_mm_min_sd(_mm_set_sd(1.0), at_least));
#else
  return std::clamp(v, -1.0, 1.0);
#endif
}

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
      return unit_clamp(x_pred / dt_gain);
    case SignMode::boundary_layer:
      return unit_clamp(x / width);
  }
  return 0.0;
}

}  // namespace ptnsb
