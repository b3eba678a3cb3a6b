#pragma once
// The check of `sensing:` (docs/imperfect-information.md): the windows before the prescribed
// times where a late own position makes (7)'s loop unstable, and noise without a bound.
#include "ptnsb/checks/assumptions.hpp"

namespace ptnsb::detail {

/// Fills report.sensing and adds its findings; nothing without a `sensing:` section.
void check_sensing(const Model& model, CheckReport& report);

/// The safety layer's inflation for late or noisy neighbours (`sensing.delay`,
/// `position_noise`): fills report.sensing's inflation fields and adds findings when it does not
/// fit within R or a gap on the way, when it is off, and for noise without a bound. After the gap
/// check (it reads report.impassable_gaps and gaps_closed_by_zone).
void check_sensing_inflation(const Model& model, CheckReport& report);

/// `actuation.lag` with the safety layer on: a warning when the share of a command that reaches
/// the velocity in one step, (1 - a) S, cannot counter k_w plus the actuation noise.
void check_actuation_lag(const Model& model, CheckReport& report);

}  // namespace ptnsb::detail
