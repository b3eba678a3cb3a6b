#pragma once
// Running a sweep (docs/sweeps.md): the serial engine (each run a forked child), the batch engine
// (the runs as worlds of Batches in this process, batch_runs.hpp), GNU parallel and a Slurm job
// array, and `sweep-task`, the unit of work the last two start (each run a forked child, or with
// --batch its runs as the batch engine runs them). The directory they fill is
// sweep_directory.hpp's.
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "ptnsb/base/enum_names.hpp"

namespace ptnsb::workflow {

enum class SweepEngine { serial, parallel, slurm, batch };
inline constexpr EnumName<SweepEngine> kSweepEngineNames[] = {{SweepEngine::serial, "serial"},
                                                              {SweepEngine::parallel, "parallel"},
                                                              {SweepEngine::slurm, "slurm"},
                                                              {SweepEngine::batch, "batch"}};
inline std::span<const EnumName<SweepEngine>> enum_names(SweepEngine) {
  return kSweepEngineNames;
}

/// `ptnsb sweep SWEEP --out DIR`: a sweep file's runs into DIR/runs/<index>/.
struct SweepDef {
  std::string file, out;
  SweepEngine engine = SweepEngine::serial;
  bool dry_run = false;       ///< print the run count and the first runs' command lines
  bool retry_failed = false;  ///< run the failed runs again (done runs are always skipped)
  /// parallel: simultaneous jobs (0: the online CPUs); batch: threads the worlds are stepped on
  /// (0: all hardware threads)
  int jobs = 0;
  long chunk = 0;  ///< runs per GNU parallel job or Slurm array task (0: 1, or runs/1000 for Slurm)
  /// parallel, slurm: each job or array task runs its chunk as one batch (sweep-task --batch)
  bool batch = false;
  std::string partition, time, mem;      ///< slurm: #SBATCH --partition, --time, --mem
  int max_running = 0;                   ///< slurm: the array's %K (0: no limit)
  bool emit_only = false;                ///< slurm: write the script, do not submit it
  bool wait = false;                     ///< slurm: sbatch --wait, then report
  std::vector<std::string> sbatch_args;  ///< slurm: more sbatch options
  /// "" if the sweep file's `options:` are options of `ptnsb run`, else why not: the program's
  /// own parser, so that a bad option fails the load, not every run (unset: not checked).
  std::function<std::string(const std::vector<std::string>&)> check_run_options;
};
/// Exit status as `ptnsb run`'s: 0 all done, 1 runs left, 2 bad input, 128+s interrupted.
int run_sweep(const SweepDef& def);

/// `ptnsb sweep-task DIR INDEX...` (or `--chunk C --task T`): runs the given runs of a prepared
/// sweep directory that are not done yet.
struct SweepTaskDef {
  std::string dir;
  std::vector<long> indices;
  long task = -1, chunk = 1;
  /// Run them as the batch engine does (batch_runs.hpp), as worlds of Batches on one thread,
  /// instead of one forked `ptnsb run` each.
  bool batch = false;
};
int run_sweep_task(const SweepTaskDef& def);

}  // namespace ptnsb::workflow
