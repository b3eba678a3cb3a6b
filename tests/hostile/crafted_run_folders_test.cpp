// Run folders crafted to crash or exhaust `ptnsb render DIR` and `ptnsb figures DIR`: degenerate
// obstacles in summary.json, a follower count no viewer can hold, sparse 6 GiB CSV files (a few
// kB on disk, one endless line of NULs), summary.json or trajectory.csv linked to /dev/zero. Each
// must be a clear error naming the file (and the line or element), and the program runs under a
// 1 GiB address-space limit, so that reading such a file whole fails the test with bad_alloc
// instead of taking the machine's memory.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "../test_support.hpp"

namespace ptnsb::testing {
namespace {

namespace fs = std::filesystem;

constexpr rlim_t kAddressSpaceLimit = rlim_t{1} << 30;
constexpr std::uintmax_t kSparseBytes = std::uintmax_t{6} << 30;

// A sanitizer build reserves terabytes of address space for its shadow memory at start, so it
// cannot run under an address-space limit: there the tests check the refusals and messages, and
// the release build checks them under the limit too.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

struct Outcome {
  int status = -1;  // the exit status, or 128 + the signal
  std::string output;
};

// `ptnsb ARGS...` with stdout and stderr to `log`, under kAddressSpaceLimit (RLIMIT_AS, set in
// the child between fork and exec).
Outcome ptnsb_limited(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> storage{PTNSB_BINARY};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    if (!kSanitized) {
      const rlimit limit{kAddressSpaceLimit, kAddressSpaceLimit};
      setrlimit(RLIMIT_AS, &limit);
    }
    const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = open("/dev/null", O_RDONLY);
    if (out < 0 || in < 0) _exit(126);
    dup2(in, STDIN_FILENO);
    dup2(out, STDOUT_FILENO);
    dup2(out, STDERR_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  Outcome outcome;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  outcome.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  outcome.output = read_file(log);
  return outcome;
}

// A short run of a shipped scene: the folder every crafted one is a copy of.
const fs::path& base_run() {
  static const fs::path dir = [] {
    const fs::path root = fresh_directory("crafted");
    const fs::path out = root / "base";
    const Outcome run =
        ptnsb_limited({"run", "paper-corrected", "--out", out.string(), "--no-video",
                       "--no-figures", "--no-viewer", "--set", "time.duration=0.05"},
                      root / "base.log");
    EXPECT_EQ(run.status, 0) << run.output;
    return out;
  }();
  return dir;
}

// A copy of the base run without scene.yaml (a folder of Python's ptnsb.run of a scene made from
// text: the viewer and the figures read summary.json's facts), with `edit` applied to the summary
// and, when given, `geometry` as the text of its obstacle_geometry.
fs::path crafted(const std::string& name, const std::function<void(nlohmann::json&)>& edit,
                 const std::string& geometry = {}) {
  const fs::path dir = base_run().parent_path() / name;
  fs::remove_all(dir);
  fs::copy(base_run(), dir, fs::copy_options::recursive);
  fs::remove(dir / "scene.yaml");
  nlohmann::json summary = nlohmann::json::parse(read_file(dir / "summary.json"));
  edit(summary);
  constexpr std::string_view kPlaceholder = "\"@GEOMETRY@\"";
  if (!geometry.empty()) summary["obstacle_geometry"] = "@GEOMETRY@";
  std::string text = summary.dump(2);
  if (!geometry.empty()) text.replace(text.find(kPlaceholder), kPlaceholder.size(), geometry);
  std::ofstream(dir / "summary.json") << text;
  return dir;
}

// The viewer and the figures of `dir` both fail with a message containing `file` and `what` (the
// figures where the program has its renderer: the TSan build has none).
void expect_refused(const fs::path& dir, const std::string& file, const std::string& what) {
  std::vector<std::vector<std::string>> commands = {{"render", dir.string(), "--viewer"}};
  if (PTNSB_HAVE_RENDER) commands.push_back({"figures", dir.string()});
  for (const std::vector<std::string>& command : commands) {
    const Outcome o =
        ptnsb_limited(command, dir.parent_path() / (dir.filename().string() + ".log"));
    EXPECT_TRUE(o.status == 1 || o.status == 2) << command[0] << ": status " << o.status << "\n"
                                                << o.output;
    EXPECT_TRUE(contains(o.output, (dir / file).string())) << command[0] << ": " << o.output;
    EXPECT_TRUE(contains(o.output, what)) << command[0] << ": " << o.output;
    EXPECT_FALSE(contains(o.output, "bad_alloc")) << o.output;
  }
}

TEST(CraftedRunFolders, DegenerateObstaclesInSummaryJsonAreErrorsNamingTheFileAndTheObstacle) {
  struct Case {
    const char* name;
    const char* geometry;  // summary.json's obstacle_geometry
    const char* expected;
  };
  const Case cases[] = {
      // Segmentation fault (exit 139) in bounding_box() before.
      {"empty-polygon", R"([{"type": "polygon", "points": []}])",
       "obstacle_geometry[0].points: expected at least 3 points, got 0"},
      {"two-point-polygon",
       R"([{"type": "circle", "center": [9, 9], "radius": 1},
           {"type": "polygon", "points": [[0, 0], [1, 0]]}])",
       "obstacle_geometry[1].points: expected at least 3 points, got 2"},
      {"negative-radius", R"([{"type": "circle", "center": [9, 9], "radius": -1}])",
       "obstacle_geometry[0].radius: expected a number > 0, got -1"},
      {"text-center", R"([{"type": "circle", "center": ["0", 0], "radius": 1}])",
       "obstacle_geometry[0].center[0]: expected a finite number, got \"0\""},
      {"one-point-segment", R"([{"type": "segment", "points": [[0, 0]]}])",
       "obstacle_geometry[0].points: expected a segment of 2 points, got 1"},
      {"null-point", R"([{"type": "polygon", "points": [[0, 0], null, [1, 1]]}])",
       "obstacle_geometry[0].points[1]: expected a point [x, y], got null"},
      {"unknown-type", R"([{"type": "hexagon"}])",
       "obstacle_geometry[0].type: expected \"circle\", \"segment\" or \"polygon\""},
      {"not-a-list", R"({"type": "circle"})", "obstacle_geometry: expected an array"},
      {"negative-follower-radius", "[]", "radii[2]: expected a finite number > 0, got -0.5"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path dir = crafted(
        c.name,
        [&](nlohmann::json& summary) {
          if (std::string(c.name) == "negative-follower-radius") summary["radii"][2] = -0.5;
        },
        c.geometry);
    expect_refused(dir, "summary.json", c.expected);
  }
}

TEST(CraftedRunFolders, AFollowerCountNoViewerHoldsIsRefusedBeforeAnythingIsMadeForIt) {
  // 2e7 took 4.4 GB and 40 s before "do not fit in a viewer"; under the limit, bad_alloc.
  for (const long followers : {20000000L, 50000000L}) {
    const fs::path dir =
        crafted("followers-" + std::to_string(followers),
                [&](nlohmann::json& summary) { summary["followers"] = followers; });
    const Outcome o = ptnsb_limited({"render", dir.string(), "--viewer"}, dir.string() + ".log");
    EXPECT_EQ(o.status, 1) << o.output;
    EXPECT_TRUE(contains(o.output, (dir / "summary.json").string() + ": " +
                                       std::to_string(followers) +
                                       " followers do not fit in a viewer of at most 16 MB"))
        << o.output;
  }
}

TEST(CraftedRunFolders, SparseSixGibibyteCsvFilesAreRefusedAtTheirFirstLongLine) {
  // One endless line of NULs: read whole (4.2 GB, then bad_alloc) before, or cut short silently.
  {
    const fs::path dir = crafted("sparse-contacts", [](nlohmann::json&) {});
    fs::resize_file(dir / "contacts.csv", kSparseBytes);  // its header, then NULs
    const Outcome o = ptnsb_limited({"render", dir.string(), "--viewer"}, dir.string() + ".log");
    EXPECT_EQ(o.status, 1) << o.output;
    EXPECT_TRUE(contains(
        o.output, (dir / "contacts.csv").string() + " line 2: line is longer than 67108864 bytes"))
        << o.output;
  }
  {
    const fs::path dir = crafted("sparse-contacts-header", [](nlohmann::json&) {});
    fs::resize_file(dir / "contacts.csv", 0);
    fs::resize_file(dir / "contacts.csv", kSparseBytes);  // NULs only
    const Outcome o = ptnsb_limited({"render", dir.string(), "--viewer"}, dir.string() + ".log");
    EXPECT_EQ(o.status, 1) << o.output;
    EXPECT_TRUE(contains(o.output, (dir / "contacts.csv").string() + " line 1: line is longer"))
        << o.output;
  }
  {
    const fs::path dir = crafted("sparse-trajectory", [](nlohmann::json&) {});
    const long lines = [&] {
      std::ifstream in(dir / "trajectory.csv");
      long n = 0;
      for (std::string line; std::getline(in, line);) ++n;
      return n;
    }();
    fs::resize_file(dir / "trajectory.csv", kSparseBytes);  // its rows, then NULs
    expect_refused(dir, "trajectory.csv",
                   " line " + std::to_string(lines + 1) + ": line is longer than 4096 bytes");
  }
  {
    const fs::path dir = crafted("sparse-trajectory-header", [](nlohmann::json&) {});
    fs::resize_file(dir / "trajectory.csv", 0);
    fs::resize_file(dir / "trajectory.csv", kSparseBytes);
    expect_refused(dir, "trajectory.csv", " line 1: line is longer than 4096 bytes");
  }
}

TEST(CraftedRunFolders, RunFilesLinkedToDevZeroAreSaidToBeNotRegularFiles) {
  // "it has no summary.json" before, for a summary.json that is there.
  for (const char* file : {"summary.json", "trajectory.csv"}) {
    SCOPED_TRACE(file);
    const fs::path dir = crafted(std::string("zero-") + file, [](nlohmann::json&) {});
    fs::remove(dir / file);
    fs::create_symlink("/dev/zero", dir / file);
    expect_refused(dir, file, " is not a regular file");
  }
}

}  // namespace
}  // namespace ptnsb::testing
