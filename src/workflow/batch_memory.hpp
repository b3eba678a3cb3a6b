#pragma once
// A Batch of worlds (runner/batch.hpp) refused before it starts when its worlds would not fit in
// the memory available, as a run is (run_folder.hpp, Refusal::no_memory): ptnsb.Batch,
// ptnsb.monte_carlo and the sweep engines that step worlds together go through it.
#include <string>

#include "ptnsb/runner/batch.hpp"

namespace ptnsb::workflow {

/// The memory the worlds of `def` need: world_memory_bytes (output_estimate.hpp) of each world's
/// Model on its plant, plus the batch's arrays of their states.
double batch_memory_bytes(const BatchDef& def);

/// Throws RunRefused (Refusal::no_memory), its message starting with `prefix`, when
/// batch_memory_bytes(def) exceeds available_memory_bytes(): the estimate per world, what is
/// available, and how many worlds would fit. Does nothing when the memory available is unknown.
void check_batch_fits(const BatchDef& def, const std::string& prefix);

}  // namespace ptnsb::workflow
