// libFuzzer target: sweep files, and `ptnsb collect` over run folders made of arbitrary bytes.
//
// An input is parts separated by lines "--8<--": the first is a sweep file, loaded and validated
// (SceneError is the only expected refusal); each further pair is one run's sweep-run.json and
// summary.json in a generated sweep directory, which collect() then merges. Whatever the bytes,
// collect must not crash, and must count a run it cannot judge as failed rather than completed.
// Build and run: see docs/fuzzing.md.
#include <fcntl.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "ptnsb/scene/sweep.hpp"
#include "workflow/collect.hpp"
#include "workflow/sweep_directory.hpp"

namespace fs = std::filesystem;

namespace {

// Runs of the generated sweep at most (a pair of parts each).
constexpr std::size_t kMaxRuns = 16;

std::vector<std::string> split(std::string_view text) {
  std::vector<std::string> parts;
  constexpr std::string_view kCut = "\n--8<--\n";
  while (true) {
    const std::size_t at = text.find(kCut);
    parts.emplace_back(text.substr(0, at));
    if (at == std::string_view::npos) return parts;
    text.remove_prefix(at + kCut.size());
  }
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

const fs::path& scratch() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("ptnsb-sweep-fuzz-" + std::to_string(getpid()));
    fs::create_directories(d);
    std::atexit([] {
      fs::remove_all(fs::temp_directory_path() / ("ptnsb-sweep-fuzz-" + std::to_string(getpid())));
    });
    return d;
  }();
  return dir;
}

void fuzz_sweep_file(const std::string& text) {
  const fs::path file = scratch() / "sweep.yaml";
  write(file, text);
  try {
    const ptnsb::SweepSpec spec = ptnsb::load_sweep_file(file);
    // Validating loads the base scene once per value: a few runs keep every input fast.
    if (spec.run_count() <= 8) ptnsb::validate_sweep(spec);
  } catch (const ptnsb::SceneError&) {
    // Rejected with a message: the expected outcome for most inputs.
  }
}

void fuzz_collect(const std::vector<std::string>& parts) {
  const std::size_t runs = std::min(kMaxRuns, (parts.size() - 1) / 2);
  if (runs == 0) return;
  const fs::path dir = scratch() / "sweep";
  fs::remove_all(dir);
  fs::create_directories(dir / "runs");
  ptnsb::workflow::sweep::Manifest m;
  m.name = "fuzz";
  m.scene = "paper-corrected";
  m.columns = {"gamma"};
  m.log = {false};
  m.runs = static_cast<long>(runs);
  write(dir / "sweep.json", m.to_json().dump());
  std::string table = "index\tgamma\n";
  for (std::size_t i = 0; i < runs; ++i)
    table += std::to_string(i) + "\t" + std::to_string(i) + "\n";
  write(dir / "runs.tsv", table);
  for (std::size_t i = 0; i < runs; ++i) {
    const fs::path run = ptnsb::workflow::sweep::run_dir(dir, static_cast<long>(i));
    fs::create_directories(run);
    write(run / "sweep-run.json", parts[1 + 2 * i]);
    write(run / "summary.json", parts[2 + 2 * i]);
  }
  // collect reports on stderr: quiet for the fuzzer's hundreds of thousands of inputs (a crash
  // still leaves libFuzzer's artifact and a non-zero exit).
  std::fflush(stderr);
  const int saved = dup(STDERR_FILENO);
  const int null = open("/dev/null", O_WRONLY);
  dup2(null, STDERR_FILENO);
  (void)ptnsb::workflow::collect({dir.string(), {}});
  std::fflush(stderr);
  dup2(saved, STDERR_FILENO);
  close(saved);
  close(null);
  // Every run collect called completed has a summary of the schema.
  std::ifstream in(dir / "results.json");
  const nlohmann::json results = nlohmann::json::parse(in);
  for (const nlohmann::json& run : results.at("runs")) {
    if (run.at("status") != "completed") continue;
    const std::string summary = parts[2 + 2 * run.at("index").get<std::size_t>()];
    const nlohmann::json parsed = nlohmann::json::parse(summary, nullptr, false);
    if (!parsed.is_object() || !parsed.contains("schema_version")) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::string> parts =
      split(std::string_view(reinterpret_cast<const char*>(data), size));
  fuzz_sweep_file(parts[0]);
  fuzz_collect(parts);
  return 0;
}
