#pragma once
// The check of `sensing:` (docs/imperfect-information.md): the windows before the prescribed
// times where a late own position makes (7)'s loop unstable, and noise without a bound.
#include "ptnsb/checks/assumptions.hpp"

namespace ptnsb::detail {

/// Fills report.sensing and adds its findings; nothing without a `sensing:` section.
void check_sensing(const Model& model, CheckReport& report);

}  // namespace ptnsb::detail
