#pragma once
// Child processes of the workflow: every run of a sweep, GNU parallel, sbatch and gnuplot are
// started here, each in its own process group, with the stop signals the parent receives
// forwarded to it once.
#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

namespace ptnsb::workflow {

/// Set by the signal handler: the signal that asked the workflow to stop (0: none).
extern std::atomic<int> g_stop_signal;
/// The signal forwarded to the child instead of the one received (0: the same). GNU parallel lets
/// its jobs finish on SIGINT but stops them on SIGTERM, so the parallel engine forwards SIGTERM.
extern std::atomic<int> g_forward_as;
/// Installs the SIGINT/SIGTERM/SIGHUP handler: it records the signal and forwards it, once, to the
/// child being waited for (which runs in its own process group).
void install_signal_forwarding();

/// This program's own `main`, for Launch::fork_no_exec: registered once by the program.
using ProgramMain = int (*)(int argc, char** argv);
void set_program_main(ProgramMain main);

/// How a child process runs its command line: both fork; `exec` then runs argv[0];
/// `fork_no_exec` (only for a command line of this very program) calls the registered ProgramMain
/// in the forked child instead. That child is the same as an exec'd one (own process group, default
/// signal handlers, the log as stdout/stderr, ends with exit()), but it skips exec and the dynamic
/// loader.
enum class Launch { exec, fork_no_exec };

/// What to start and where.
struct SpawnDef {
  std::vector<std::string> argv;
  std::filesystem::path log;  ///< stdout and stderr go here (empty: inherited)
  std::filesystem::path cwd;  ///< the child's working directory (empty: the parent's)
  Launch launch = Launch::exec;
};

/// Starts the child in its own process group, waits for it while forwarding stop signals to it,
/// and returns waitpid's status. Throws std::runtime_error when fork fails. A child that cannot
/// enter `cwd` or open `log` exits 126; one whose program is missing exits 127.
int spawn_and_wait(const SpawnDef& def);

/// The absolute path of this program (/proc/self/exe); throws std::runtime_error if unknown.
std::string self_path();

}  // namespace ptnsb::workflow
