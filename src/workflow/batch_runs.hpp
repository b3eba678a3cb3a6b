#pragma once
// The batch engine of a sweep (docs/sweeps.md, "The batch engine"): runs of a prepared sweep
// directory as the worlds of Batches (ptnsb/runner/batch.hpp) in this one process, instead of a
// forked `ptnsb run` per run. `ptnsb sweep --engine batch` runs the pending runs with it, and
// `ptnsb sweep-task --batch` (GNU parallel's and Slurm's tasks with `--batch`) its chunk: one
// code path. Each run's folder is what `ptnsb run` writes for it, through the same functions
// (check_gate, prepare_run_folder, record_world, finish_run_folder), and is moved into place as
// the other engines move theirs (finish_attempt), so that resume, --retry-failed and collect see
// no difference.
#include <functional>
#include <string>
#include <vector>

#include "workflow/sweep_directory.hpp"

namespace ptnsb::workflow::sweep {

/// Why a sweep cannot run as batches: the sweep file's key and what is wrong; an empty key when it
/// can.
struct BatchRefusal {
  std::string key;  ///< "keep.trajectory", "options", ...
  std::string why;
};

/// What of `m`'s run flags a Batch cannot honour: a trajectory, figures or video (keep:; its
/// worlds record none and draw nothing), --every (the trajectory's), --threads other than 1 (a
/// world steps on one thread; the worlds are spread over the engine's threads instead).
BatchRefusal batch_refusal(const Manifest& m);

/// Runs `indices` of the prepared sweep directory `dir` (runs whose column values are `values`,
/// read_runs()) as Batch worlds on `threads` threads (0: all hardware threads), in blocks of
/// worlds that fit in half the memory available, with the worlds of one follower count in one
/// Batch. A run done already (by another attempt) is skipped and reported as duplicate. Each run
/// is written as soon as its world has ended, into its partial directory, and renamed into place.
/// A stop (g_stop_signal) is honoured between two steps: the worlds that have ended are written,
/// the ones still stepping are discarded and logged interrupted, and no further run starts.
/// `report` is called once per run that ended (or was skipped or interrupted), in that order.
/// Throws std::invalid_argument for a manifest batch_refusal() refuses.
void run_batches(const fs::path& dir, const Manifest& m,
                 const std::vector<std::vector<std::string>>& values,
                 const std::vector<long>& indices, int threads,
                 const std::function<void(long index, const AttemptEnd& attempt)>& report);

}  // namespace ptnsb::workflow::sweep
