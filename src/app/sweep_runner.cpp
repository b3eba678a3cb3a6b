#include "sweep_runner.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "commands.hpp"
#include "ptnsb/base/atomic_file.hpp"

namespace ptnsb::app::sweep {

std::atomic<int> g_stop_signal{0};
std::atomic<int> g_forward_as{0};

namespace {

std::atomic<pid_t> g_child{0};

extern "C" void on_stop_signal(int signal_number) {
  if (g_stop_signal.exchange(signal_number) == 0) {
    const pid_t child = g_child.load();
    const int forward = g_forward_as.load();
    // its process group: the child and its own
    if (child > 0) kill(-child, forward != 0 ? forward : signal_number);
  }
}

std::string hostname() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string() + ": " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The last non-empty line of a run's log: the reason ptnsb run gave when it wrote no summary.
std::string last_line(const fs::path& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  return last;
}

void append_log(const fs::path& dir, long index, const std::string& status) {
  const std::string line = std::to_string(index) + " " + status + " " + hostname() + " " +
                           std::to_string(getpid()) + "\n";
  const int fd = open((dir / "runs.log").c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return;
  // One write(2) of a short line with O_APPEND: lines of concurrent tasks never interleave.
  [[maybe_unused]] const ssize_t n = write(fd, line.data(), line.size());
  close(fd);
}

}  // namespace

std::string to_string(Outcome o) {
  switch (o) {
    case Outcome::completed:
      return "completed";
    case Outcome::failed:
      return "failed";
    case Outcome::interrupted:
      return "interrupted";
    case Outcome::duplicate:
      return "duplicate";
  }
  return "failed";
}

nlohmann::json Manifest::to_json() const {
  return {{"sweep_format", 1},      {"name", name},       {"source", source}, {"scene", scene},
          {"ptnsb", ptnsb},         {"columns", columns}, {"log", log},       {"fixed_set", fixed},
          {"run_options", options}, {"runs", runs}};
}

Manifest Manifest::from_json(const nlohmann::json& j) {
  Manifest m;
  m.name = j.at("name").get<std::string>();
  m.source = j.at("source").get<std::string>();
  m.scene = j.at("scene").get<std::string>();
  m.ptnsb = j.at("ptnsb").get<std::string>();
  m.columns = j.at("columns").get<std::vector<std::string>>();
  m.log = j.at("log").get<std::vector<bool>>();
  m.fixed = j.at("fixed_set").get<std::vector<std::string>>();
  m.options = j.at("run_options").get<std::vector<std::string>>();
  m.runs = j.at("runs").get<long>();
  return m;
}

Manifest read_manifest(const fs::path& dir) {
  const fs::path path = dir / "sweep.json";
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    throw std::invalid_argument(dir.string() +
                                " is not a sweep directory (no sweep.json; `ptnsb sweep SWEEP "
                                "--out DIR` makes one)");
  }
  try {
    return Manifest::from_json(nlohmann::json::parse(read_text(path)));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + ": not a sweep manifest: " + e.what());
  }
}

namespace {

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t tab = line.find('\t', start);
    out.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
    if (tab == std::string::npos) return out;
    start = tab + 1;
  }
}

std::vector<std::string> parse_run_line(const std::string& line, const Manifest& m, long index,
                                        const fs::path& dir) {
  std::vector<std::string> fields = split_tabs(line);
  if (fields.size() != m.columns.size() + 1 || fields[0] != std::to_string(index)) {
    throw std::runtime_error((dir / "runs.tsv").string() + ": line of run " +
                             std::to_string(index) + " is malformed");
  }
  fields.erase(fields.begin());
  return fields;
}

}  // namespace

std::vector<std::vector<std::string>> read_runs(const fs::path& dir, const Manifest& m) {
  std::ifstream in(dir / "runs.tsv");
  if (!in) throw std::runtime_error("cannot read " + (dir / "runs.tsv").string());
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<std::string>> out;
  out.reserve(static_cast<std::size_t>(m.runs));
  for (long index = 0; index < m.runs; ++index) {
    if (!std::getline(in, line)) {
      throw std::runtime_error((dir / "runs.tsv").string() + " ends before run " +
                               std::to_string(index));
    }
    out.push_back(parse_run_line(line, m, index, dir));
  }
  return out;
}

fs::path run_dir(const fs::path& dir, long index) {
  return dir / "runs" / std::to_string(index);
}
fs::path marker_path(const fs::path& dir, long index) {
  return run_dir(dir, index) / "sweep-run.json";
}
bool is_done(const fs::path& dir, long index) {
  struct stat st {};
  return stat(marker_path(dir, index).c_str(), &st) == 0;
}

std::vector<std::string> run_arguments(const Manifest& m, const std::vector<std::string>& values,
                                       const fs::path& out) {
  std::vector<std::string> argv{"run", m.scene};
  for (const std::string& f : m.fixed) argv.insert(argv.end(), {"--set", f});
  for (std::size_t k = 0; k < m.columns.size(); ++k) {
    argv.insert(argv.end(), {"--set", m.columns[k] + "=" + values[k]});
  }
  argv.insert(argv.end(), {"--out", out.string()});
  argv.insert(argv.end(), m.options.begin(), m.options.end());
  return argv;
}

std::string shell_line(const std::vector<std::string>& argv) {
  std::string out;
  for (const std::string& a : argv) {
    const bool plain = !a.empty() && a.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                         "0123456789_-+=.,/:@%") == std::string::npos;
    std::string quoted = a;
    if (!plain) {
      quoted = "'";
      for (char c : a) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
      quoted += "'";
    }
    out += (out.empty() ? "" : " ") + quoted;
  }
  return out;
}

void install_signal_forwarding() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaction(s, &action, nullptr);
}

int spawn_and_wait(const std::vector<std::string>& argv, const fs::path& log, Launch launch) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  std::fflush(nullptr);  // nothing buffered here is written twice by a child that returns
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("cannot fork: ") + std::strerror(errno));
  if (pid == 0) {
    setpgid(0, 0);  // the sweep forwards each stop signal exactly once, to this group
    prctl(PR_SET_PDEATHSIG, SIGTERM);  // and a killed sweep leaves no run behind
    if (getppid() != parent) _exit(143);
    for (int s : {SIGINT, SIGTERM, SIGHUP}) signal(s, SIG_DFL);
    if (!log.empty()) {
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd < 0) _exit(126);
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    if (launch == Launch::in_process) {
      // This program's own command line, as if exec'd: the process ends through exit(), so
      // ptnsb run's outputs are closed as they would be at the end of main().
      std::exit(command_line_main(static_cast<int>(argv.size()), args.data()));
    }
    execvp(args[0], args.data());
    std::fprintf(stderr, "ptnsb: cannot run %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  setpgid(pid, pid);  // also from here, so that no signal can arrive before the group exists
  g_child.store(pid);
  // A stop that arrived before the child was known is forwarded now.
  if (const int s = g_stop_signal.load(); s != 0) {
    kill(-pid, g_forward_as.load() != 0 ? g_forward_as.load() : s);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  g_child.store(0);
  return status;
}

Launch run_launch(const Manifest& m) {
  if (const char* force = std::getenv("PTNSB_SWEEP_EXEC");
      force != nullptr && *force != '\0' && std::string(force) != "0") {
    return Launch::exec;
  }
  std::error_code ec;
  const bool same = fs::equivalent(m.ptnsb, "/proc/self/exe", ec);
  return same && !ec ? Launch::in_process : Launch::exec;
}

Result execute(const fs::path& dir, const Manifest& m, long index,
               const std::vector<std::string>& values) {
  Result result;
  if (is_done(dir, index)) {
    result.outcome = Outcome::duplicate;
    return result;
  }
  const auto start = std::chrono::steady_clock::now();
  const fs::path partial =
      dir / "runs" / ".partial" /
      (std::to_string(index) + "." + hostname() + "." + std::to_string(getpid()));
  std::error_code ec;
  fs::remove_all(partial, ec);
  fs::create_directories(partial, ec);
  if (ec) {
    throw std::runtime_error("cannot create " + partial.string() + ": " + ec.message());
  }
  std::vector<std::string> argv = run_arguments(m, values, partial);
  argv.insert(argv.begin(), m.ptnsb);
  argv.push_back("--force");  // run.log is already in the directory
  const int status = spawn_and_wait(argv, partial / "run.log", run_launch(m));
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  nlohmann::json summary;
  bool have_summary = false;
  try {
    summary = nlohmann::json::parse(read_text(partial / "summary.json"));
    have_summary = summary.is_object();
  } catch (const std::exception&) {
  }
  if (WIFSIGNALED(status)) {
    const int s = WTERMSIG(status);
    const bool crash = s == SIGSEGV || s == SIGABRT || s == SIGFPE || s == SIGBUS || s == SIGILL;
    result.exit_code = 128 + s;
    result.outcome = crash ? Outcome::failed : Outcome::interrupted;
    result.reason = std::string(crash ? "crashed" : "killed") + " by signal " + std::to_string(s) +
                    " (" + strsignal(s) + ")";
  } else {
    result.exit_code = WEXITSTATUS(status);
    const std::string said = have_summary ? summary.value("reason", std::string()) : "";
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
        result.reason = !said.empty() ? said : last_line(partial / "run.log");
        if (result.reason.empty()) result.reason = "exit " + std::to_string(result.exit_code);
    }
  }
  if (result.outcome == Outcome::interrupted) {
    fs::remove_all(partial, ec);
    append_log(dir, index, "interrupted");
    return result;
  }
  nlohmann::json values_json = nlohmann::json::object();
  for (std::size_t k = 0; k < m.columns.size(); ++k) values_json[m.columns[k]] = values[k];
  const nlohmann::json marker = {{"index", index},
                                 {"status", to_string(result.outcome)},
                                 {"exit_code", result.exit_code},
                                 {"reason", result.reason},
                                 {"values", values_json},
                                 {"seconds", result.seconds},
                                 {"host", hostname()}};
  // No fsync: it costs about 15 ms a file here (a sixth of a paper run). A crashed process or
  // node cannot leave a renamed run incomplete; only a power loss of the machine holding DIR
  // could, and collect reports such a run as failed (unreadable), which --retry-failed reruns.
  write_file_atomically(partial / "sweep-run.json", marker.dump(2) + "\n");
  const fs::path target = run_dir(dir, index);
  if (rename(partial.c_str(), target.c_str()) != 0) {
    const int error = errno;
    fs::remove_all(partial, ec);
    if (error == EEXIST || error == ENOTEMPTY) {  // another attempt finished it first
      result.outcome = Outcome::duplicate;
      return result;
    }
    throw std::runtime_error("cannot rename " + partial.string() + " to " + target.string() + ": " +
                             std::strerror(error));
  }
  append_log(dir, index, to_string(result.outcome));
  return result;
}

std::string index_ranges(const std::vector<long>& ids) {
  std::string out;
  for (std::size_t k = 0; k < ids.size();) {
    std::size_t j = k;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += std::to_string(ids[k]);
    if (j > k) {
      out += '-';
      out += std::to_string(ids[j]);
    }
    k = j + 1;
  }
  return out;
}

}  // namespace ptnsb::app::sweep
