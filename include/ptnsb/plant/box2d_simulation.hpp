#pragma once
/// A whole run on Box2D: what `ptnsb run` does, without the recorders.
#include "ptnsb/sim/simulation.hpp"

namespace ptnsb {

/// run_simulation() on a Box2DPlant of `model` (its own zero-gravity world, contact listener on).
RunEnd run_simulation(const Model& model, std::span<Monitor* const> monitors,
                      const RunOptions& options = {});

}  // namespace ptnsb
