#pragma once
// The directory of a sweep (docs/sweeps.md): the one file that writes, reads and names its parts,
// shared by `ptnsb sweep` (the serial engine), `ptnsb sweep-task` (what GNU parallel and Slurm
// start) and `ptnsb collect`.
//
//   DIR/sweep.json      what the sweep is: scene, columns, fixed --set, options of every run
//   DIR/sweep.yaml      the sweep file as it was given
//   DIR/runs.tsv        one line per run: index, then its value of every column
//   DIR/runs/<index>/   a finished run: ptnsb run's outputs, run.log, and sweep-run.json last
//   DIR/runs/.partial/  runs in progress, <index>.<host>.<pid> (each moved to runs/<index>/ by one
//                       rename when done)
//   DIR/runs.log        one line per finished or interrupted attempt: index, status, host, pid
//   DIR/.lock           held (flock) by the local engine that runs the sweep
//
// A run is done exactly when DIR/runs/<index>/sweep-run.json exists: the run writes into its own
// directory under .partial/, and only a run that ended by itself (completed, or failed with its
// reason) is renamed into place, in one rename(2). A killed or interrupted run is never renamed,
// so it is run again on resume; two attempts of one run cannot both be counted (the second rename
// fails and its directory is discarded).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ptnsb/scene/sweep.hpp"

namespace ptnsb::workflow::sweep {

namespace fs = std::filesystem;

/// DIR/sweep.json.
struct Manifest {
  std::string name, source, scene, ptnsb;
  std::vector<std::string> columns;
  std::vector<bool> log;             ///< per column: logarithmic spacing (for plots)
  std::vector<std::string> fixed;    ///< "key=value" of `set:`
  std::vector<std::string> options;  ///< ptnsb run's flags: --no-video, --no-figures, ...
  long runs = 0;

  nlohmann::json to_json() const;
  static Manifest from_json(const nlohmann::json& j);
};

/// The manifest of the sweep file `spec`, run by the program `ptnsb` (an absolute path).
Manifest make_manifest(const SweepSpec& spec, const std::string& ptnsb);

/// Reads DIR/sweep.json; throws std::invalid_argument if DIR is no sweep directory, and
/// std::runtime_error if the manifest cannot be read.
Manifest read_manifest(const fs::path& dir);
/// Every run's column values, from DIR/runs.tsv.
std::vector<std::vector<std::string>> read_runs(const fs::path& dir, const Manifest& m);

/// Writes the sweep's files into DIR (runs.tsv, sweep.yaml, sweep.json last), or checks that DIR
/// already holds this very sweep (std::invalid_argument if it holds another); then makes
/// runs/.partial/.
void prepare_directory(const fs::path& dir, const SweepSpec& spec, const Manifest& m);

fs::path run_dir(const fs::path& dir, long index);      ///< runs/<index>
fs::path marker_path(const fs::path& dir, long index);  ///< runs/<index>/sweep-run.json
bool is_done(const fs::path& dir, long index);
/// The indices of the runs not done, in order.
std::vector<long> pending_runs(const fs::path& dir, long runs);

/// A fresh, empty runs/.partial/<index>.<host>.<pid> for an attempt of this process.
fs::path make_partial_dir(const fs::path& dir, long index);
/// Removes the partial directories of this host's attempts whose process is gone (a crash, a
/// SIGKILL, a lost terminal); other hosts' (Slurm nodes) are left alone.
void clean_partials(const fs::path& dir);

/// How one attempt of a run ended.
enum class Outcome { completed, failed, interrupted, duplicate };
std::string to_string(Outcome o);

/// How one attempt of a run ended: its sweep-run.json's fields and the report line's.
struct AttemptEnd {
  Outcome outcome = Outcome::failed;
  int exit_code = 0;
  std::string reason;  ///< empty when completed
  double seconds = 0;  ///< wall time of the attempt
};

/// The sweep-run.json of an attempt of run `index`, whose column values are `values` (its row of
/// read_runs()): index, status, exit_code, reason, values, seconds, host.
nlohmann::json attempt_marker(const Manifest& m, long index, const std::vector<std::string>& values,
                              const AttemptEnd& attempt);

/// The reason of a run in `partial` that ended by itself with `exit_code` != 0: its summary's
/// `reason` when it has one, else the last non-empty line of its run.log (what `ptnsb run` said
/// last), else "exit N".
std::string failure_reason(const fs::path& partial, int exit_code);

/// Ends the attempt in `partial`: an interrupted one is discarded (it runs again on resume); any
/// other gets its sweep-run.json `marker` and is renamed to runs/<index> in one rename. Returns
/// Outcome::duplicate when another attempt finished the run first, else `outcome`. Each ending
/// is a line of runs.log.
Outcome finish_attempt(const fs::path& dir, long index, const fs::path& partial, Outcome outcome,
                       const nlohmann::json& marker);

/// Moves every failed (or unreadable) finished run out of runs/, so that it runs again; returns
/// how many.
long forget_failed_runs(const fs::path& dir, long runs);

/// ptnsb run's arguments (without the program) for one run writing into `out`.
std::vector<std::string> run_arguments(const Manifest& m, const std::vector<std::string>& values,
                                       const fs::path& out);

/// Sorted run indices as ranges, "0-3,7,9-12": Slurm's --array and the reports of missing runs.
std::string index_ranges(const std::vector<long>& ids);

}  // namespace ptnsb::workflow::sweep
