// `ptnsb sweep`: a sweep file's runs, serially, through GNU parallel or as a Slurm job array; and
// `ptnsb sweep-task`, one engine's unit of work (docs/sweeps.md).
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "commands.hpp"
#include "ptnsb/base/atomic_file.hpp"
#include "ptnsb/scene/sweep.hpp"
#include "sweep_runner.hpp"

namespace ptnsb::app {
namespace {

using namespace sweep;

// The largest Slurm job array index allowed by default (MaxArraySize = 1001).
constexpr long kMaxArrayTasks = 1000;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string self_path() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the ptnsb program (/proc/self/exe)");
  return self.string();
}

Manifest make_manifest(const SweepSpec& s) {
  Manifest m;
  m.name = s.name;
  std::error_code ec;
  m.source = fs::absolute(s.source, ec).lexically_normal().string();
  m.scene = s.scene;
  m.ptnsb = self_path();
  m.columns = s.columns();
  for (const SweepAxis& a : s.axes) m.log.push_back(a.log);
  if (!s.seed_key.empty()) m.log.push_back(false);
  for (const Override& o : s.fixed) m.fixed.push_back(o.key + "=" + o.value);
  m.options = {s.keep_video ? "--video" : "--no-video",
               s.keep_figures ? "--figures" : "--no-figures"};
  if (!s.keep_trajectory) m.options.emplace_back("--no-trajectory");
  m.options.insert(m.options.end(), s.run_options.begin(), s.run_options.end());
  m.runs = s.run_count();
  return m;
}

std::string runs_table(const SweepSpec& s) {
  std::string out = "index";
  for (const std::string& c : s.columns()) out += "\t" + c;
  out += "\n";
  for (long i = 0; i < s.run_count(); ++i) {
    out += std::to_string(i);
    for (const std::string& v : s.run_values(i)) out += "\t" + v;
    out += "\n";
  }
  return out;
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
    std::vector<std::string> argv =
        run_arguments(m, s.run_values(i), fs::path(dir) / "runs" / std::to_string(i));
    argv.insert(argv.begin(), "ptnsb");
    std::printf("  %s\n", shell_line(argv).c_str());
  }
}

// Holds DIR/.lock (flock) while a local engine runs, so that two sweeps never share a directory.
class DirectoryLock {
 public:
  explicit DirectoryLock(const fs::path& dir) {
    fd_ = open((dir / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0 || flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      throw std::invalid_argument("another `ptnsb sweep` is running in " + dir.string() +
                                  " (it holds " + (dir / ".lock").string() + ")");
    }
  }
  ~DirectoryLock() {
    if (fd_ >= 0) close(fd_);
  }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

std::string hostname() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

// Removes the partial directories of this host's attempts whose process is gone (a crash, a
// SIGKILL, a lost terminal); other hosts' (Slurm nodes) are left alone.
void clean_partials(const fs::path& dir) {
  std::error_code ec;
  const std::string host = hostname();
  for (const auto& entry : fs::directory_iterator(dir / "runs" / ".partial", ec)) {
    const std::string name = entry.path().filename().string();
    const std::size_t first = name.find('.'), last = name.rfind('.');
    if (first == std::string::npos || last == first) continue;
    if (name.substr(first + 1, last - first - 1) != host) continue;
    const long pid = std::strtol(name.c_str() + last + 1, nullptr, 10);
    if (pid > 0 && (kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH)) continue;
    fs::remove_all(entry.path(), ec);
  }
}

// Writes the sweep's files into DIR, or checks that DIR already holds this very sweep.
void prepare_directory(const fs::path& dir, const SweepSpec& s, Manifest& m) {
  const std::string table = runs_table(s);
  if (fs::exists(dir / "sweep.json")) {
    const Manifest old = read_manifest(dir);
    const bool same = old.scene == m.scene && old.columns == m.columns && old.fixed == m.fixed &&
                      old.options == m.options && old.runs == m.runs &&
                      read_text(dir / "runs.tsv") == table;
    if (!same) {
      throw std::invalid_argument(dir.string() + " holds another sweep (its sweep.json or " +
                                  "runs.tsv differs from " + s.source + "); choose another --out");
    }
    if (old.ptnsb != m.ptnsb || old.source != m.source) {
      write_file_atomically(dir / "sweep.json", m.to_json().dump(2) + "\n");
    }
    return;
  }
  fs::create_directories(dir / "runs" / ".partial");
  write_file_atomically(dir / "runs.tsv", table);
  write_file_atomically(dir / "sweep.yaml", read_text(s.source));
  write_file_atomically(dir / "sweep.json", m.to_json().dump(2) + "\n");  // last: DIR is a sweep
}

std::vector<long> pending_runs(const fs::path& dir, long runs) {
  std::vector<long> out;
  for (long i = 0; i < runs; ++i) {
    if (!is_done(dir, i)) out.push_back(i);
  }
  return out;
}

void retry_failed(const fs::path& dir, long runs) {
  long retried = 0;
  for (long i = 0; i < runs; ++i) {
    if (!is_done(dir, i)) continue;
    try {
      const nlohmann::json marker = nlohmann::json::parse(read_text(marker_path(dir, i)));
      if (marker.value("status", "") != "failed") continue;
    } catch (const std::exception&) {
      // unreadable (e.g. after a power loss): retried like a failed run
    }
    // Out of runs/ in one rename (the run is no longer done), then removed.
    const fs::path away = dir / "runs" / ".partial" / ("retry-" + std::to_string(i));
    std::error_code ec;
    fs::remove_all(away, ec);
    fs::rename(run_dir(dir, i), away);
    fs::remove_all(away, ec);
    ++retried;
  }
  std::fprintf(stderr, "ptnsb: --retry-failed: %ld failed run(s) will run again\n", retried);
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

int run_parallel(const fs::path& dir, const Manifest& m, const SweepCommand& c, long chunk) {
  // The job list never changes (parallel's --resume counts jobs by their line number), so the
  // chunk is fixed per directory: a different --chunk starts a new joblog.
  const std::string chunk_text = std::to_string(chunk) + "\n";
  if (!fs::exists(dir / "jobs.txt") || read_text(dir / "parallel.chunk") != chunk_text) {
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
  std::vector<std::string> argv{"parallel",  "--will-cite",
                                "--jobs",    std::to_string(jobs),
                                "--joblog",  (dir / "parallel.joblog").string(),
                                "--resume",  "--halt",
                                "never",     "--line-buffer",
                                "-n",        std::to_string(chunk),
                                "-a",        (dir / "jobs.txt").string(),
                                m.ptnsb,     "sweep-task",
                                dir.string()};
  std::fprintf(stderr, "ptnsb: %s\n", shell_line(argv).c_str());
  g_forward_as.store(SIGTERM);  // parallel would let its jobs run to their end on SIGINT
  const int status = spawn_and_wait(argv, {});
  // parallel, stopped by a signal, exits before its jobs do: wait until every task of this
  // directory has let go of its shared lock, so that no run outlives the sweep.
  const int fd = open((dir / ".tasks.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  for (int k = 0; fd >= 0 && k < 600 && flock(fd, LOCK_EX | LOCK_NB) != 0; ++k) usleep(50000);
  if (fd >= 0) close(fd);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
    std::fprintf(stderr,
                 "ptnsb: GNU parallel is not installed (Debian: apt-get install "
                 "parallel); --engine serial needs nothing\n");
    return 2;
  }
  return finish(dir, m);
}

int run_slurm(const fs::path& dir, const Manifest& m, const SweepCommand& c, long chunk) {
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
  fs::create_directories(dir / "slurm");
  const fs::path abs = fs::absolute(dir);
  std::string script = "#!/bin/bash\n";
  script += "#SBATCH --job-name=ptnsb-" + m.name + "\n";
  script += "#SBATCH --array=" + array + "\n";
  script += "#SBATCH --output=" + (abs / "slurm" / "%A_%a.out").string() + "\n";
  script += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
  if (!c.partition.empty()) script += "#SBATCH --partition=" + c.partition + "\n";
  if (!c.time.empty()) script += "#SBATCH --time=" + c.time + "\n";
  if (!c.mem.empty()) script += "#SBATCH --mem=" + c.mem + "\n";
  script += "# ptnsb sweep '" + m.name + "': " + std::to_string(m.runs) + " runs, " +
            std::to_string(chunk) + " per array task; task T runs those of T*" +
            std::to_string(chunk) + " .. T*" + std::to_string(chunk) + "+" +
            std::to_string(chunk - 1) + " not done yet (a resubmission skips the done ones)\n";
  script += "exec " +
            shell_line(
                {m.ptnsb, "sweep-task", abs.string(), "--chunk", std::to_string(chunk), "--task"}) +
            " \"$SLURM_ARRAY_TASK_ID\"\n";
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
  const int status = spawn_and_wait(argv, out);
  const std::string said = read_text(out);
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

int run_sweep(const SweepCommand& c) {
  const SweepSpec spec = load_sweep_file(c.file);
  check_values(spec);
  validate_sweep(spec);
  Manifest m = make_manifest(spec);
  if (c.dry_run) {
    print_plan(spec, m, c.out);
    return 0;
  }
  if (c.out.empty()) {
    std::fprintf(stderr, "ptnsb: sweep: --out DIR is required (or --dry-run)\n");
    return 2;
  }
  if (c.engine != "serial" && c.engine != "parallel" && c.engine != "slurm") {
    std::fprintf(stderr, "ptnsb: sweep: --engine is serial, parallel or slurm, not '%s'\n",
                 c.engine.c_str());
    return 2;
  }
  const fs::path dir = c.out;
  try {
    fs::create_directories(dir);
    std::unique_ptr<DirectoryLock> lock;
    if (c.engine != "slurm") lock = std::make_unique<DirectoryLock>(dir);
    prepare_directory(dir, spec, m);
    fs::create_directories(dir / "runs" / ".partial");
    if (c.engine != "slurm") clean_partials(dir);
    if (c.retry_failed) retry_failed(dir, m.runs);
    const std::vector<long> pending = pending_runs(dir, m.runs);
    std::fprintf(stderr, "ptnsb: sweep '%s': %ld runs, %ld done, %zu to run (engine %s) -> %s\n",
                 m.name.c_str(), m.runs, m.runs - static_cast<long>(pending.size()), pending.size(),
                 c.engine.c_str(), dir.c_str());
    install_signal_forwarding();
    // Default chunks: Slurm's array at most kMaxArrayTasks long; for GNU parallel about 10 jobs
    // per job slot, at most 20 runs each, since every job starts one more process (sweep-task,
    // ~20 ms of CPU) beside its runs.
    const long slots = c.jobs > 0 ? c.jobs : std::max(1L, sysconf(_SC_NPROCESSORS_ONLN));
    const long chunk = c.chunk > 0              ? c.chunk
                       : c.engine == "slurm"    ? (m.runs + kMaxArrayTasks - 1) / kMaxArrayTasks
                       : c.engine == "parallel" ? std::clamp(m.runs / (10 * slots), 1L, 20L)
                                                : 1;
    if (c.engine == "serial") return run_serial(dir, m, pending);
    if (c.engine == "parallel") return run_parallel(dir, m, c, chunk);
    return run_slurm(dir, m, c, chunk);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "ptnsb: %s\n", e.what());
    return 2;
  }
}

int run_sweep_task(const SweepTaskCommand& c) {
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

}  // namespace ptnsb::app
