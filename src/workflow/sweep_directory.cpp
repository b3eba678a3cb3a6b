#include "sweep_directory.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "ptnsb/base/atomic_file.hpp"
#include "ptnsb/base/host.hpp"
#include "ptnsb/base/output_directory.hpp"
#include "workflow/folder_text.hpp"
#include "workflow/json_integer.hpp"

namespace ptnsb::workflow::sweep {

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
  const std::optional<std::int64_t> runs = json_integer(j.at("runs"), 0, INT32_MAX);
  if (!runs)
    throw std::invalid_argument("sweep.json's runs is not a run count: " + j.at("runs").dump());
  m.runs = static_cast<long>(*runs);
  return m;
}

Manifest make_manifest(const SweepSpec& s, const std::string& ptnsb) {
  Manifest m;
  m.name = s.name;
  std::error_code ec;
  m.source = fs::absolute(s.source, ec).lexically_normal().string();
  m.scene = s.scene;
  m.ptnsb = ptnsb;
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

// JSON text of the directory's files. Text from outside (a run's last log line, a sweep's name)
// may be ill-formed UTF-8: such bytes become U+FFFD instead of failing the write.
std::string to_text(const nlohmann::json& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

// The name of this process's attempt at run `index`: <index>.<host>.<pid>.
std::string partial_name(long index) {
  return std::to_string(index) + "." + hostname() + "." + std::to_string(getpid());
}

// The host and pid of a partial name (false if it is none).
bool parse_partial_name(const std::string& name, std::string& host, long& pid) {
  const std::size_t first = name.find('.'), last = name.rfind('.');
  if (first == std::string::npos || last == first) return false;
  host = name.substr(first + 1, last - first - 1);
  pid = std::strtol(name.c_str() + last + 1, nullptr, 10);
  return true;
}

void append_log(const fs::path& dir, long index, const std::string& status) {
  const std::string line = std::to_string(index) + " " + status + " " + hostname() + " " +
                           std::to_string(getpid()) + "\n";
  // Appended to; a link planted at its name is replaced, never written through.
  int fd = -1;
  try {
    fd = create_fresh_file(dir / "runs.log", true);
  } catch (const std::runtime_error&) {
    return;
  }
  // One write(2) of a short line with O_APPEND: lines of concurrent tasks never interleave.
  [[maybe_unused]] const ssize_t n = write(fd, line.data(), line.size());
  close(fd);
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

// A sweep directory may come from someone else: a runs/ or runs/.partial that is a link would
// have every run written wherever it points (base/output_directory.hpp).
static void ensure_runs_folders(const fs::path& dir) {
  ensure_output_directory(dir / "runs", "sweep");
  ensure_output_directory(dir / "runs" / ".partial", "sweep");
}

void prepare_directory(const fs::path& dir, const SweepSpec& s, const Manifest& m) {
  const std::string table = runs_table(s);
  if (fs::exists(dir / "sweep.json")) {
    const Manifest old = read_manifest(dir);
    const bool same = old.scene == m.scene && old.columns == m.columns && old.fixed == m.fixed &&
                      old.options == m.options && old.runs == m.runs &&
                      read_text_or_empty(dir / "runs.tsv") == table;
    if (!same) {
      throw std::invalid_argument(dir.string() + " holds another sweep (its sweep.json or " +
                                  "runs.tsv differs from " + s.source + "); choose another --out");
    }
    if (old.ptnsb != m.ptnsb || old.source != m.source) {
      write_file_atomically(dir / "sweep.json", to_text(m.to_json()));
    }
  } else {
    ensure_runs_folders(dir);
    write_file_atomically(dir / "runs.tsv", table);
    write_file_atomically(dir / "sweep.yaml", read_text(s.source));
    write_file_atomically(dir / "sweep.json", to_text(m.to_json()));  // last: DIR is a sweep
  }
  ensure_runs_folders(dir);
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

std::vector<long> pending_runs(const fs::path& dir, long runs) {
  std::vector<long> out;
  for (long i = 0; i < runs; ++i) {
    if (!is_done(dir, i)) out.push_back(i);
  }
  return out;
}

fs::path make_partial_dir(const fs::path& dir, long index) {
  const fs::path partial = dir / "runs" / ".partial" / partial_name(index);
  std::error_code ec;
  fs::remove_all(partial, ec);
  fs::create_directories(partial, ec);
  if (ec) throw std::runtime_error("cannot create " + partial.string() + ": " + ec.message());
  return partial;
}

void clean_partials(const fs::path& dir) {
  std::error_code ec;
  const std::string here = hostname();
  for (const auto& entry : fs::directory_iterator(dir / "runs" / ".partial", ec)) {
    std::string host;
    long pid = 0;
    if (!parse_partial_name(entry.path().filename().string(), host, pid) || host != here) continue;
    if (pid > 0 && (kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH)) continue;
    fs::remove_all(entry.path(), ec);
  }
}

Outcome finish_attempt(const fs::path& dir, long index, const fs::path& partial, Outcome outcome,
                       const nlohmann::json& marker) {
  std::error_code ec;
  if (outcome == Outcome::interrupted) {
    fs::remove_all(partial, ec);
    append_log(dir, index, to_string(outcome));
    return outcome;
  }
  // No fsync: it costs about 15 ms a file here (a sixth of a paper run). A crashed process or
  // node cannot leave a renamed run incomplete; only a power loss of the machine holding DIR
  // could, and collect reports such a run as failed (unreadable), which --retry-failed reruns.
  write_file_atomically(partial / "sweep-run.json", to_text(marker));
  const fs::path target = run_dir(dir, index);
  if (rename(partial.c_str(), target.c_str()) != 0) {
    const int error = errno;
    fs::remove_all(partial, ec);
    if (error == EEXIST || error == ENOTEMPTY) return Outcome::duplicate;  // another was first
    std::error_code link_ec;
    if (fs::is_symlink(target, link_ec)) {
      throw std::runtime_error(target.string() +
                               " is a symbolic link; expected the run's own folder (ptnsb does "
                               "not write through links: remove the link)");
    }
    throw std::runtime_error("cannot rename " + partial.string() + " to " + target.string() + ": " +
                             std::strerror(error));
  }
  append_log(dir, index, to_string(outcome));
  return outcome;
}

nlohmann::json attempt_marker(const Manifest& m, long index, const std::vector<std::string>& values,
                              const AttemptEnd& attempt) {
  nlohmann::json values_json = nlohmann::json::object();
  for (std::size_t k = 0; k < m.columns.size(); ++k) values_json[m.columns[k]] = values[k];
  return {{"index", index},
          {"status", to_string(attempt.outcome)},
          {"exit_code", attempt.exit_code},
          {"reason", attempt.reason},
          {"values", values_json},
          {"seconds", attempt.seconds},
          {"host", hostname()}};
}

std::string failure_reason(const fs::path& partial, int exit_code) {
  std::string reason;
  try {
    const nlohmann::json summary = nlohmann::json::parse(read_text(partial / "summary.json"));
    if (summary.is_object()) reason = summary.value("reason", std::string());
  } catch (const std::exception&) {
  }
  if (reason.empty()) {
    // The last non-empty line of the run's log: the reason ptnsb run gave when it wrote no
    // summary.
    std::ifstream in(partial / "run.log");
    std::string line;
    while (std::getline(in, line)) {
      if (line.find_first_not_of(" \t\r") != std::string::npos) reason = line;
    }
  }
  return reason.empty() ? "exit " + std::to_string(exit_code) : reason;
}

long forget_failed_runs(const fs::path& dir, long runs) {
  long forgotten = 0;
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
    ++forgotten;
  }
  return forgotten;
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

}  // namespace ptnsb::workflow::sweep
