#pragma once
// The directory of a sweep (docs/sweeps.md) and how one of its runs is executed, shared by
// `ptnsb sweep` (the serial engine), `ptnsb sweep-task` (what GNU parallel and Slurm start) and
// `ptnsb collect`.
//
//   DIR/sweep.json      what the sweep is: scene, columns, fixed --set, options of every run
//   DIR/runs.tsv        one line per run: index, then its value of every column
//   DIR/runs/<index>/   a finished run: ptnsb run's outputs, run.log, and sweep-run.json last
//   DIR/runs/.partial/  runs in progress (each moved to runs/<index>/ by one rename when done)
//   DIR/runs.log        one line per finished or interrupted attempt: index, status, host, pid
//
// A run is done exactly when DIR/runs/<index>/sweep-run.json exists: the run writes into its own
// directory under .partial/, and only a run that ended by itself (completed, or failed with its
// reason) is renamed into place, in one rename(2). A killed or interrupted run is never renamed,
// so it is run again on resume; two attempts of one run cannot both be counted (the second rename
// fails and its directory is discarded).
#include <atomic>
#include <csignal>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ptnsb::app::sweep {

namespace fs = std::filesystem;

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

Manifest read_manifest(const fs::path& dir);
/// Every run's column values, from DIR/runs.tsv.
std::vector<std::vector<std::string>> read_runs(const fs::path& dir, const Manifest& m);

fs::path run_dir(const fs::path& dir, long index);
fs::path marker_path(const fs::path& dir, long index);  ///< runs/<index>/sweep-run.json
bool is_done(const fs::path& dir, long index);

/// ptnsb run's arguments (without the program) for one run writing into `out`.
std::vector<std::string> run_arguments(const Manifest& m, const std::vector<std::string>& values,
                                       const fs::path& out);
/// A command line for people: arguments quoted for a POSIX shell where needed.
std::string shell_line(const std::vector<std::string>& argv);

/// Sorted run indices as ranges, "0-3,7,9-12": Slurm's --array and the reports of missing runs.
std::string index_ranges(const std::vector<long>& ids);

enum class Outcome { completed, failed, interrupted, duplicate };
struct Result {
  Outcome outcome = Outcome::failed;
  int exit_code = 0;
  std::string reason;
  double seconds = 0;
};

/// Set by the signal handler: the signal that asked the sweep to stop (0: none).
extern std::atomic<int> g_stop_signal;
/// The signal forwarded to the child instead of the one received (0: the same). GNU parallel lets
/// its jobs finish on SIGINT but stops them on SIGTERM, so the parallel engine forwards SIGTERM.
extern std::atomic<int> g_forward_as;
/// Installs the SIGINT/SIGTERM/SIGHUP handler: it records the signal and forwards it, once, to the
/// child being waited for (which runs in its own process group).
void install_signal_forwarding();
/// How a child process runs its command line: `exec` runs argv[0]; `in_process` (only for a
/// command line of this very program) calls command_line_main() in the forked child instead. That
/// child is the same as an exec'd one (own process group, default signal handlers, the log as
/// stdout/stderr, ends with exit()), but it skips exec and the dynamic loader: for ptnsb, linked
/// with OSMesa and through it LLVM, they take about 20 ms, as long as a paper run's own steps.
enum class Launch { exec, in_process };
/// Starts `argv` in its own process group with its stdout/stderr sent to `log` (empty: inherited),
/// waits for it while forwarding stop signals to it, and returns waitpid's status.
int spawn_and_wait(const std::vector<std::string>& argv, const fs::path& log,
                   Launch launch = Launch::exec);
/// How the runs of `m` are started: in_process when m.ptnsb is this program, unless the
/// environment sets PTNSB_SWEEP_EXEC (to anything but 0), which exec's every run.
Launch run_launch(const Manifest& m);

/// Runs one run, whose column values are `values` (its row of read_runs()), unless it is done; the
/// sweep's stop signal is forwarded to it.
Result execute(const fs::path& dir, const Manifest& m, long index,
               const std::vector<std::string>& values);

std::string to_string(Outcome o);

}  // namespace ptnsb::app::sweep
