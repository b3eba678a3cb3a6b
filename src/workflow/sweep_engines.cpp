#include "workflow/sweep_engines.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <stdexcept>

#include "ptnsb/base/atomic_file.hpp"
#include "ptnsb/base/file_name.hpp"
#include "ptnsb/base/host.hpp"
#include "ptnsb/base/output_directory.hpp"
#include "ptnsb/base/shell_quote.hpp"
#include "ptnsb/scene/sweep.hpp"
#include "workflow/batch_runs.hpp"
#include "workflow/directory_lock.hpp"
#include "workflow/folder_text.hpp"
#include "workflow/process.hpp"
#include "workflow/sweep_directory.hpp"

namespace ptnsb::workflow {
namespace {

using namespace sweep;

// The largest Slurm job array index allowed by default (MaxArraySize = 1001).
constexpr long kMaxArrayTasks = 1000;

using Result = AttemptEnd;

// How the runs of `m` are started: fork_no_exec when m.ptnsb is this program, unless the
// environment sets PTNSB_SWEEP_EXEC (to anything but 0), which exec's every run. For ptnsb the
// exec and the dynamic loader take a few ms per run.
Launch run_launch(const Manifest& m) {
  if (const char* force = std::getenv("PTNSB_SWEEP_EXEC");
      force != nullptr && *force != '\0' && std::string(force) != "0") {
    return Launch::exec;
  }
  std::error_code ec;
  const bool same = fs::equivalent(m.ptnsb, "/proc/self/exe", ec);
  return same && !ec ? Launch::fork_no_exec : Launch::exec;
}

// What waitpid's `status` and the run's summary say of how it ended.
Result judge(int status, const fs::path& partial) {
  Result result;
  if (WIFSIGNALED(status)) {
    const int s = WTERMSIG(status);
    const bool crash = s == SIGSEGV || s == SIGABRT || s == SIGFPE || s == SIGBUS || s == SIGILL;
    result.exit_code = 128 + s;
    result.outcome = crash ? Outcome::failed : Outcome::interrupted;
    result.reason = std::string(crash ? "crashed" : "killed") + " by signal " + std::to_string(s) +
                    " (" + strsignal(s) + ")";
    return result;
  }
  result.exit_code = WEXITSTATUS(status);
  switch (result.exit_code) {
    case 0:
      result.outcome = Outcome::completed;
      break;
    case 129:
    case 130:
    case 143:
      result.outcome = Outcome::interrupted;
      result.reason = "interrupted (exit " + std::to_string(result.exit_code) + ")";
      break;
    default:
      result.outcome = Outcome::failed;
      result.reason = failure_reason(partial, result.exit_code);
  }
  return result;
}

// Runs one run, whose column values are `values` (its row of read_runs()), unless it is done; the
// sweep's stop signal is forwarded to it.
Result execute(const fs::path& dir, const Manifest& m, long index,
               const std::vector<std::string>& values) {
  if (is_done(dir, index)) return {Outcome::duplicate, 0, {}, 0};
  const auto start = std::chrono::steady_clock::now();
  const fs::path partial = make_partial_dir(dir, index);
  std::vector<std::string> argv = run_arguments(m, values, partial);
  argv.insert(argv.begin(), m.ptnsb);
  argv.push_back("--force");  // run.log is already in the directory
  const int status = spawn_and_wait({argv, partial / "run.log", {}, run_launch(m)});
  Result result = judge(status, partial);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.outcome =
      finish_attempt(dir, index, partial, result.outcome, attempt_marker(m, index, values, result));
  return result;
}

// Values travel in runs.tsv (tab-separated lines) and on command lines.
void check_values(const SweepSpec& s) {
  auto check = [&](const std::string& key, const std::string& value) {
    if (value.find_first_of("\t\n\r") != std::string::npos) {
      throw SceneError(s.source, 0, 0, key,
                       "a value may not contain tabs or line breaks: '" + value + "'");
    }
  };
  for (const Override& o : s.fixed) check(o.key, o.value);
  for (const SweepAxis& a : s.axes) {
    check(a.key, a.key);
    for (const std::string& v : a.values) check(a.key, v);
  }
}

void print_plan(const SweepSpec& s, const Manifest& m, const std::string& out) {
  std::printf("sweep '%s' (%s): %ld runs of %s\n", s.name.c_str(), s.source.c_str(), s.run_count(),
              s.scene.c_str());
  for (const SweepAxis& a : s.axes) {
    std::string shown;
    for (std::size_t k = 0; k < a.values.size(); ++k) {
      if (a.values.size() > 8 && k == 3) {
        shown += ", ...";
        k = a.values.size() - 2;
        continue;
      }
      shown += (k ? ", " : "") + a.values[k];
    }
    std::printf("  axis %s: %zu values%s: %s\n", a.key.c_str(), a.values.size(),
                a.log ? " (log)" : "", shown.c_str());
  }
  if (!s.seed_key.empty()) {
    std::printf("  repeat %ld: %s = %ld .. %ld\n", s.repeat, s.seed_key.c_str(), s.first_seed,
                s.first_seed + s.repeat - 1);
  }
  const long shown = std::min(s.run_count(), 5L);
  std::printf("first %ld of %ld runs:\n", shown, s.run_count());
  const std::string dir = out.empty() ? "DIR" : out;
  for (long i = 0; i < shown; ++i) {
    std::vector<std::string> argv = run_arguments(m, s.run_values(i), run_dir(dir, i));
    argv.insert(argv.begin(), "ptnsb");
    std::printf("  %s\n", shell_line(argv).c_str());
  }
}

void report_line(long done, long total, long index, const Result& r) {
  std::printf("[%ld/%ld] run %ld: %s (%.2f s)%s%s\n", done, total, index,
              to_string(r.outcome).c_str(), r.seconds, r.reason.empty() ? "" : ": ",
              r.reason.c_str());
  std::fflush(stdout);
}

int stopped_exit(long pending, const fs::path& dir) {
  const int s = g_stop_signal.load();
  std::fprintf(stderr,
               "ptnsb: sweep interrupted by signal %d; %ld run(s) not done; run the same command "
               "again to resume, or `ptnsb collect %s` for what is done\n",
               s, pending, dir.c_str());
  return 128 + s;
}

int finish(const fs::path& dir, const Manifest& m) {
  const long pending = static_cast<long>(pending_runs(dir, m.runs).size());
  if (g_stop_signal.load() != 0 && pending > 0) return stopped_exit(pending, dir);
  if (pending > 0) {
    std::fprintf(stderr,
                 "ptnsb: %ld of %ld run(s) are not done; run the same command again to resume\n",
                 pending, m.runs);
    return 1;
  }
  std::fprintf(stderr, "ptnsb: all %ld runs done in %s; `ptnsb collect %s` merges them\n", m.runs,
               dir.c_str(), dir.c_str());
  return 0;
}

int run_serial(const fs::path& dir, const Manifest& m, const std::vector<long>& pending) {
  const std::vector<std::vector<std::string>> values = read_runs(dir, m);  // once, not per run
  long count = 0;
  for (long index : pending) {
    if (g_stop_signal.load() != 0) break;
    const Result r = execute(dir, m, index, values[static_cast<std::size_t>(index)]);
    if (r.outcome != Outcome::interrupted) ++count;
    report_line(count, static_cast<long>(pending.size()), index, r);
  }
  return finish(dir, m);
}

// The batch engine: the pending runs as worlds of Batches in this process (batch_runs.hpp), on
// `threads` threads; a progress line per run as the serial engine prints.
int run_batch_engine(const fs::path& dir, const Manifest& m, const std::vector<long>& pending,
                     int threads) {
  const std::vector<std::vector<std::string>> values = read_runs(dir, m);
  long count = 0;
  run_batches(dir, m, values, pending, threads, [&](long index, const Result& r) {
    if (r.outcome == Outcome::duplicate) return;
    if (r.outcome != Outcome::interrupted) ++count;
    report_line(count, static_cast<long>(pending.size()), index, r);
  });
  return finish(dir, m);
}

// Drops the joblog lines of jobs whose runs are not all done (killed or interrupted jobs, or a
// lost run directory), so that `parallel --resume` runs exactly the jobs still to do.
void filter_joblog(const fs::path& dir, long chunk, long runs) {
  const fs::path joblog = dir / "parallel.joblog";
  std::ifstream in(joblog);
  if (!in) return;
  std::string line, kept;
  bool header = true;
  while (std::getline(in, line)) {
    if (header) {
      kept += line + "\n";
      header = false;
      continue;
    }
    const long seq = std::strtol(line.c_str(), nullptr, 10);
    if (seq <= 0) continue;
    bool all = true;
    for (long i = (seq - 1) * chunk; i < std::min(runs, seq * chunk) && all; ++i) {
      all = is_done(dir, i);
    }
    if (all) kept += line + "\n";
  }
  write_file_atomically(joblog, kept);
}

// What parallel sends its jobs when it is stopped: SIGTERM, then a day's wait before SIGKILL. Its
// default (TERM, then KILL within 375 ms) killed a task still cleaning up on a loaded machine, and
// left the interrupted run's partial directory behind; a task stops its run at once on SIGTERM.
constexpr const char* kTaskTermSequence = "TERM,86400000,KILL,25";

int run_parallel(const fs::path& dir, const Manifest& m, const SweepDef& c, long chunk) {
  // The job list never changes (parallel's --resume counts jobs by their line number), so the
  // chunk is fixed per directory: a different --chunk starts a new joblog.
  const std::string chunk_text = std::to_string(chunk) + "\n";
  if (!fs::exists(dir / "jobs.txt") || read_text_or_empty(dir / "parallel.chunk") != chunk_text) {
    std::string jobs;
    for (long i = 0; i < m.runs; ++i) jobs += std::to_string(i) + "\n";
    write_file_atomically(dir / "jobs.txt", jobs);
    std::error_code ec;
    fs::remove(dir / "parallel.joblog", ec);
    write_file_atomically(dir / "parallel.chunk", chunk_text);
  }
  filter_joblog(dir, chunk, m.runs);
  const int jobs =
      c.jobs > 0 ? c.jobs : std::max(1, static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)));
  std::vector<std::string> argv{"parallel",
                                "--will-cite",
                                "--jobs",
                                std::to_string(jobs),
                                "--joblog",
                                (dir / "parallel.joblog").string(),
                                "--resume",
                                "--halt",
                                "never",
                                "--termseq",
                                kTaskTermSequence,
                                "--line-buffer",
                                "-n",
                                std::to_string(chunk),
                                "-a",
                                (dir / "jobs.txt").string(),
                                m.ptnsb,
                                "sweep-task",
                                dir.string()};
  if (c.batch) argv.emplace_back("--batch");  // before the indices parallel appends
  std::fprintf(stderr, "ptnsb: %s\n", shell_line(argv).c_str());
  g_forward_as.store(SIGTERM);  // parallel would let its jobs run to their end on SIGINT
  const int status = spawn_and_wait({argv, {}, {}, Launch::exec});
  // parallel, stopped by a signal, exits before its jobs do: wait until every task of this
  // directory has let go of its shared lock, so that no run outlives the sweep. The tasks have
  // the stop signal already; their runs die with them (PR_SET_PDEATHSIG).
  const int fd = open((dir / ".tasks.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd >= 0) {
    while (flock(fd, LOCK_EX) != 0 && errno == EINTR) {
    }
    close(fd);
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
    std::fprintf(stderr,
                 "ptnsb: GNU parallel is not installed (Debian: apt-get install "
                 "parallel); --engine serial needs nothing\n");
    return 2;
  }
  return finish(dir, m);
}

// An #SBATCH directive's value: one line of the script, which sbatch reads without a shell, so it
// is not quoted but refused when it holds a control character (a line break would end the
// directive, and bash would run the rest of the value as a command).
void check_sbatch_value(const std::string& option, const std::string& value) {
  for (std::size_t k = 0; k < value.size(); ++k) {
    const auto byte = static_cast<unsigned char>(value[k]);
    if (byte < 0x20 || byte == 0x7f) {
      char code[32];
      std::snprintf(code, sizeof code, "the control character 0x%02x", byte);
      const std::string what = byte == '\n'   ? "a line break"
                               : byte == '\r' ? "a carriage return"
                                              : code;
      throw std::invalid_argument(option +
                                  ": expected a value on one line without control characters "
                                  "(it becomes an #SBATCH line of sweep.sbatch), got " +
                                  what + " at character " + std::to_string(k + 1));
    }
  }
}

int run_slurm(const fs::path& dir, const Manifest& m, const SweepDef& c, long chunk) {
  const long tasks = (m.runs + chunk - 1) / chunk;
  if (tasks > kMaxArrayTasks) {
    throw std::invalid_argument("--chunk " + std::to_string(chunk) + " gives " +
                                std::to_string(tasks) + " array tasks, more than Slurm's " +
                                std::to_string(kMaxArrayTasks) +
                                " by default (MaxArraySize); choose a larger --chunk");
  }
  std::vector<long> open;
  for (long t = 0; t < tasks; ++t) {
    for (long i = t * chunk; i < std::min(m.runs, (t + 1) * chunk); ++i) {
      if (!is_done(dir, i)) {
        open.push_back(t);
        break;
      }
    }
  }
  if (open.empty()) return finish(dir, m);
  std::string array = index_ranges(open);
  if (c.max_running > 0) {
    array += '%';
    array += std::to_string(c.max_running);
  }
  ensure_output_directory(dir / "slurm", "sweep");  // Slurm writes the tasks' logs there
  const fs::path abs = fs::absolute(dir);
  // The sweep's name is someone else's text: in the script only as a safe name, which can
  // neither end a line nor mean anything to bash or sbatch.
  const std::string name = safe_file_name(m.name, "sweep");
  std::string script = "#!/bin/bash\n";
  script += "#SBATCH --job-name=ptnsb-" + name + "\n";
  script += "#SBATCH --array=" + array + "\n";
  script += "#SBATCH --output=" + (abs / "slurm" / "%A_%a.out").string() + "\n";
  script += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
  if (!c.partition.empty()) script += "#SBATCH --partition=" + c.partition + "\n";
  if (!c.time.empty()) script += "#SBATCH --time=" + c.time + "\n";
  if (!c.mem.empty()) script += "#SBATCH --mem=" + c.mem + "\n";
  script += "# ptnsb sweep " + name + ": " + std::to_string(m.runs) + " runs, " +
            std::to_string(chunk) + " per array task; task T runs those of T*" +
            std::to_string(chunk) + " .. T*" + std::to_string(chunk) + "+" +
            std::to_string(chunk - 1) + " not done yet (a resubmission skips the done ones)\n";
  std::vector<std::string> task{m.ptnsb, "sweep-task", abs.string()};
  if (c.batch) task.emplace_back("--batch");
  task.insert(task.end(), {"--chunk", std::to_string(chunk), "--task"});
  script += "exec " + shell_line(task) + " \"$SLURM_ARRAY_TASK_ID\"\n";
  const fs::path path = dir / "slurm" / "sweep.sbatch";
  write_file_atomically(path, script);
  std::vector<std::string> argv{"sbatch", "--parsable"};
  if (c.wait) argv.emplace_back("--wait");
  argv.insert(argv.end(), c.sbatch_args.begin(), c.sbatch_args.end());
  argv.push_back(path.string());
  if (c.emit_only) {
    std::printf("%s\n", shell_line(argv).c_str());
    std::fprintf(stderr, "ptnsb: --emit-only: wrote %s (array %s); submit it with the line above\n",
                 path.c_str(), array.c_str());
    return 0;
  }
  std::fprintf(stderr, "ptnsb: submitting %s (array %s)%s\n", path.c_str(), array.c_str(),
               c.wait ? " and waiting for it" : "");
  const fs::path out = dir / "slurm" / "sbatch.out";
  const int status = spawn_and_wait({argv, out, {}, Launch::exec});
  const std::string said = read_text_or_empty(out);
  std::printf("%s", said.c_str());
  if (!WIFEXITED(status) || WEXITSTATUS(status) == 127) {
    std::fprintf(stderr, "ptnsb: sbatch did not run (Debian: apt-get install slurm-client)\n");
    return 2;
  }
  if (!c.wait) {
    if (WEXITSTATUS(status) != 0) return 1;
    std::fprintf(stderr, "ptnsb: submitted; `ptnsb collect %s` when the array is done\n",
                 dir.c_str());
    return 0;
  }
  return finish(dir, m);
}

}  // namespace

int run_sweep(const SweepDef& c) {
  const SweepSpec spec = load_sweep_file(c.file);
  check_values(spec);
  validate_sweep(spec);
  if (c.check_run_options) {
    if (const std::string why = c.check_run_options(spec.run_options); !why.empty()) {
      throw SceneError(spec.source, 0, 0, "options", why + " (options are `ptnsb run`'s)");
    }
  }
  const Manifest m = make_manifest(spec, self_path());
  if (c.batch && c.engine != SweepEngine::parallel && c.engine != SweepEngine::slurm) {
    std::fprintf(stderr,
                 "ptnsb: sweep: --batch runs each job of --engine parallel or slurm as one batch; "
                 "--engine batch runs the whole sweep as batches\n");
    return 2;
  }
  if (c.engine == SweepEngine::batch || c.batch) {
    // At load, before the directory is made: a sweep the batch engine cannot run writes nothing.
    if (const BatchRefusal refusal = batch_refusal(m); !refusal.key.empty()) {
      throw SceneError(spec.source, 0, 0, refusal.key,
                       refusal.why + (c.batch ? " (without --batch)" : ""));
    }
  }
  if (c.dry_run) {
    print_plan(spec, m, c.out);
    return 0;
  }
  if (c.out.empty()) {
    std::fprintf(stderr, "ptnsb: sweep: --out DIR is required (or --dry-run)\n");
    return 2;
  }
  const fs::path dir = c.out;
  const bool local = c.engine != SweepEngine::slurm;
  try {
    // Before the directory is made: a refused value writes nothing.
    check_sbatch_value("--partition", c.partition);
    check_sbatch_value("--time", c.time);
    check_sbatch_value("--mem", c.mem);
    fs::create_directories(dir);
    std::optional<DirectoryLock> lock;  // held while a local engine runs
    if (local) lock.emplace(dir / ".lock", "another `ptnsb sweep`");
    prepare_directory(dir, spec, m);
    if (local) clean_partials(dir);
    if (c.retry_failed) {
      std::fprintf(stderr, "ptnsb: --retry-failed: %ld failed run(s) will run again\n",
                   forget_failed_runs(dir, m.runs));
    }
    const std::vector<long> pending = pending_runs(dir, m.runs);
    const std::string engine =
        std::string(to_name(enum_names(c.engine), c.engine)) + (c.batch ? ", batch tasks" : "");
    std::fprintf(stderr, "ptnsb: sweep '%s': %ld runs, %ld done, %zu to run (engine %s) -> %s\n",
                 m.name.c_str(), m.runs, m.runs - static_cast<long>(pending.size()), pending.size(),
                 engine.c_str(), dir.c_str());
    install_signal_forwarding();
    // Default chunks: Slurm's array at most kMaxArrayTasks long; for GNU parallel about 10 jobs
    // per job slot, at most 20 runs each, since every job starts one more process (sweep-task,
    // ~20 ms of CPU) beside its runs; with --batch about 4 jobs per slot, at most 256 runs each
    // (a batch engine's block), since a job's runs share its process.
    const long slots = c.jobs > 0 ? c.jobs : std::max(1L, sysconf(_SC_NPROCESSORS_ONLN));
    long chunk = c.chunk;
    switch (c.engine) {
      case SweepEngine::serial:
        return run_serial(dir, m, pending);
      case SweepEngine::batch:
        return run_batch_engine(dir, m, pending, c.jobs);
      case SweepEngine::parallel:
        if (chunk <= 0) {
          chunk = c.batch ? std::clamp(m.runs / (4 * slots), 1L, 256L)
                          : std::clamp(m.runs / (10 * slots), 1L, 20L);
        }
        return run_parallel(dir, m, c, chunk);
      case SweepEngine::slurm:
        if (chunk <= 0) chunk = (m.runs + kMaxArrayTasks - 1) / kMaxArrayTasks;
        return run_slurm(dir, m, c, chunk);
    }
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "ptnsb: %s\n", e.what());
    return 2;
  }
}

int run_sweep_task(const SweepTaskDef& c) {
  const fs::path dir = c.dir;
  const Manifest m = read_manifest(dir);
  std::vector<long> indices = c.indices;
  if (c.task >= 0) {
    for (long i = c.task * c.chunk; i < std::min(m.runs, (c.task + 1) * c.chunk); ++i) {
      indices.push_back(i);
    }
  }
  for (long i : indices) {
    if (i < 0 || i >= m.runs) {
      std::fprintf(stderr, "ptnsb: sweep-task: run %ld is not in 0..%ld\n", i, m.runs - 1);
      return 2;
    }
  }
  install_signal_forwarding();
  // Held (shared) while this task runs: a local sweep waits for it after parallel has stopped.
  const int lock = open((dir / ".tasks.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock >= 0) flock(lock, LOCK_SH);
  const std::vector<std::vector<std::string>> values = read_runs(dir, m);
  long count = 0;
  if (c.batch) {
    // The chunk as the batch engine runs its runs, on one thread: the task is one job slot.
    try {
      run_batches(dir, m, values, indices, 1, [&](long index, const Result& r) {
        if (r.outcome != Outcome::duplicate) {
          report_line(++count, static_cast<long>(indices.size()), index, r);
        }
      });
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "ptnsb: sweep-task --batch: %s\n", e.what());
      return 2;
    }
    return g_stop_signal.load() != 0 ? 128 + g_stop_signal.load() : 0;
  }
  for (long index : indices) {
    if (g_stop_signal.load() != 0) return 128 + g_stop_signal.load();
    const Result r = execute(dir, m, index, values[static_cast<std::size_t>(index)]);
    if (r.outcome == Outcome::duplicate) continue;  // done before, or by another attempt
    report_line(++count, static_cast<long>(indices.size()), index, r);
    if (r.outcome == Outcome::interrupted) {
      return g_stop_signal.load() != 0 ? 128 + g_stop_signal.load() : r.exit_code;
    }
  }
  return 0;
}

}  // namespace ptnsb::workflow
