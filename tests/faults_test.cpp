// Faults during a run, through the real program: signals, non-finite values, full disks and
// unwritable directories. Every output a run leaves must be whole and parseable.
#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <gtest/gtest.h>

#include <poll.h>
#include <sys/inotify.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cerrno>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "ptnsb/base/atomic_file.hpp"
#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/io/csv_recorder.hpp"
#include "test_support.hpp"

namespace ptnsb {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

fs::path faults_dir(const std::string& name) {
  return testing::fresh_directory("faults_" + name);
}

/// The real binary as a child process, stdout and stderr to files in `dir`.
class Child {
 public:
  /// `file_size_limit` > 0: no file the child writes may grow past it (RLIMIT_FSIZE, SIGXFSZ
  /// ignored), so a write past it fails with EFBIG as one on a full disk fails with ENOSPC.
  Child(const fs::path& dir, std::vector<std::string> args, rlim_t file_size_limit = 0)
      : dir_(dir) {
    pid_ = ::fork();
    if (pid_ == 0) {
      if (!std::freopen((dir / "stdout.txt").c_str(), "w", stdout) ||
          !std::freopen((dir / "stderr.txt").c_str(), "w", stderr)) {
        ::_exit(127);
      }
      if (file_size_limit > 0) {
        std::signal(SIGXFSZ, SIG_IGN);
        const rlimit limit{file_size_limit, file_size_limit};
        if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(127);
      }
      std::vector<char*> argv;
      static std::string binary = PTNSB_BINARY;
      argv.push_back(binary.data());
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(binary.c_str(), argv.data());
      ::_exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0 && !waited_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  pid_t pid() const { return pid_; }
  /// Exit status, or -2 - signal if killed by a signal. Blocks until the child exits: nothing
  /// here waits on a clock, ctest's TIMEOUT bounds a child that never does.
  int wait() {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    waited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -2 - WTERMSIG(status);
  }
  std::string err() const { return read(dir_ / "stderr.txt"); }

 private:
  fs::path dir_;
  pid_t pid_ = -1;
  bool waited_ = false;
};

/// Rows of a CSV that must end with a newline, each with `fields` fields.
void expect_whole_csv(const fs::path& path, std::size_t fields, std::size_t min_rows) {
  const std::string text = read(path);
  ASSERT_FALSE(text.empty()) << path;
  EXPECT_EQ(text.back(), '\n') << path << " ends inside a line";
  std::stringstream lines(text);
  std::size_t rows = 0;
  for (std::string line; std::getline(lines, line); ++rows) {
    const auto commas = static_cast<std::size_t>(std::count(line.begin(), line.end(), ','));
    ASSERT_EQ(commas + 1, fields) << path << " row " << rows << ": " << line;
  }
  EXPECT_GE(rows, min_rows) << path;
}

/// Blocks until `file`, in the directory `out` that `child` creates in `dir`, holds more than
/// `bytes`: woken by inotify on every change in `dir` and `out`, never by a clock. False if the
/// child exits first (a pidfd wakes it then).
bool wait_until_larger(const fs::path& dir, const fs::path& out, const fs::path& file,
                       std::uintmax_t bytes, const Child& child) {
  const int events = ::inotify_init1(IN_CLOEXEC);
  // pidfd_open through syscall(): glibc 2.36's <sys/pidfd.h> lacks extern "C" for C++.
  const int exited = static_cast<int>(::syscall(SYS_pidfd_open, child.pid(), 0));
  if (events < 0 || exited < 0) return false;
  const std::uint32_t changes = IN_CREATE | IN_MODIFY | IN_CLOSE_WRITE | IN_MOVED_TO;
  ::inotify_add_watch(events, dir.c_str(), changes);
  bool watching_out = false, larger = false;
  while (true) {
    // Each watch is added before the check it serves, so no change between the two is missed.
    if (!watching_out && fs::is_directory(out)) {
      watching_out = ::inotify_add_watch(events, out.c_str(), changes) >= 0;
    }
    std::error_code ec;
    if (fs::file_size(file, ec) > bytes && !ec) {
      larger = true;
      break;
    }
    pollfd fds[2] = {{events, POLLIN, 0}, {exited, POLLIN, 0}};
    if (::poll(fds, 2, -1) < 0 && errno != EINTR) break;
    if (fds[1].revents != 0) break;  // the child has exited
    char buffer[4096];
    if (fds[0].revents != 0 && ::read(events, buffer, sizeof buffer) < 0 && errno != EINTR) break;
  }
  ::close(exited);
  ::close(events);
  return larger;
}

nlohmann::json summary_of(const fs::path& out) {
  return nlohmann::json::parse(read(out / "summary.json"));  // throws if half-written
}

void interrupt_with(int signal_number, int expected_status) {
  const fs::path dir = faults_dir("signal" + std::to_string(signal_number));
  const fs::path out = dir / "out";
  // 1e8 steps (minutes at the least), of which every 1000th is written: the run cannot end before
  // the signal, which is sent once it has written some whole steps.
  Child child(dir, {"run", "paper-corrected", "--duration", "1e5", "--every", "1000", "--out",
                    out.string()});
  ASSERT_TRUE(wait_until_larger(dir, out, out / "trajectory.csv", 64 * 1024, child))
      << "the run ended before writing 64 kB: " << child.err();
  ASSERT_EQ(::kill(child.pid(), signal_number), 0);
  ASSERT_EQ(child.wait(), expected_status) << child.err();
  expect_whole_csv(out / "trajectory.csv", 11, 10);
  expect_whole_csv(out / "contacts.csv", 8, 1);
  const nlohmann::json summary = summary_of(out);
  EXPECT_EQ(summary["status"], "interrupted");
  EXPECT_NE(summary["reason"].get<std::string>().find("interrupted by a signal after step"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(out / "summary.json.tmp"));
  fs::remove_all(dir);
}

TEST(Faults, SigintLeavesWholeOutputsAndExits130) {
  interrupt_with(SIGINT, 130);
}
TEST(Faults, SigtermLeavesWholeOutputsAndExits143) {
  interrupt_with(SIGTERM, 143);
}
// A closed terminal or a dropped ssh session: the run is stopped as by SIGTERM, not lost.
TEST(Faults, SighupLeavesWholeOutputsAndExits129) {
  interrupt_with(SIGHUP, 129);
}

// A scene whose follower '3' has a disturbance that is NaN at step 1 only. With 400001 samples the
// pre-run check samples every 3rd step (it samples at most 200000 times) and cannot see it: the
// run must catch it and stop, naming the follower, the step and the formula.
const char* const kNanAtStepOne = R"(time: {dt: 1.0e-3, duration: 400}
parameters: {gamma: 1}
leader: {input: ["0", "0"]}
followers:
  - {start: [1, 0], offset: [1, 0]}
  - {start: [-1, 0], offset: [-1, 0]}
  - {start: [0, -1], offset: [0, -1], disturbance: ["0", "(t > 0.0005 && t < 0.0015) ? sqrt(-1) : 0"]}
  - {start: [0, 1], offset: [0, 1]}
graph: {type: chain}
)";

TEST(Faults, NonFiniteFormulaMissedBySamplingStopsTheRunNamingTheFollower) {
  const fs::path dir = faults_dir("nan");
  std::ofstream(dir / "nan.yaml") << kNanAtStepOne;
  const Model model = load_scene_file(dir / "nan.yaml");
  const SampledBounds bounds = sample_bounds(model);
  ASSERT_EQ(bounds.stride, 3);
  ASSERT_TRUE(bounds.finite) << "the pre-run check was meant to miss this one";

  const fs::path out = dir / "out";
  Child child(dir, {"run", (dir / "nan.yaml").string(), "--out", out.string()});
  ASSERT_EQ(child.wait(), 1) << child.err();
  const std::string reason =
      "non-finite disturbance w_y of follower '3' = NaN at step 1 (t = 0.001): formula "
      "'(t > 0.0005 && t < 0.0015) ? sqrt(-1) : 0'";
  EXPECT_NE(child.err().find(reason), std::string::npos) << child.err();
  const nlohmann::json summary = summary_of(out);
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_EQ(summary["reason"], reason);
  expect_whole_csv(out / "trajectory.csv", 11, 1 + 5);  // header and step 0 of L and 4 followers
  fs::remove_all(dir);
}

TEST(Faults, NonFiniteLeaderInputStopsTheLibraryRunNamingIt) {
  const Model model =
      testing::scene("paper-corrected", {{"leader.input", "[\"5*sin(pi*t/3)\", \"1/(t-0.5)\"]"}});
  RunEnd end;
  testing::run_metrics(model, &end);
  EXPECT_EQ(end.status, RunStatus::failed);
  EXPECT_EQ(end.steps, 500);
  EXPECT_EQ(end.reason,
            "non-finite leader input u_L,y = inf at step 500 (t = 0.5): formula '1/(t-0.5)'");
}

TEST(Faults, ScenesWithErrorsAreRefusedBeforeTheOutputDirectory) {
  const fs::path dir = faults_dir("refused");
  const fs::path out = dir / "out";
  Child child(dir, {"run", "paper-corrected", "--set", "disturbance=[\"0\", \"1/(t-1)\"]", "--out",
                    out.string()});
  ASSERT_EQ(child.wait(), 2) << child.err();
  EXPECT_NE(child.err().find("error: disturbance[1] '1/(t-1)' gives inf at t = 1 (step 1000)"),
            std::string::npos)
      << child.err();
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

TEST(Faults, StrictRefusesAssumptionViolations) {
  const fs::path dir = faults_dir("strict");
  Child child(dir, {"run", "paper", "--strict", "--out", (dir / "out").string()});
  ASSERT_EQ(child.wait(), 2) << child.err();
  EXPECT_NE(child.err().find("--strict"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

TEST(Faults, WarningsAreRunAndRecordedInTheSummary) {
  const fs::path dir = faults_dir("warnings");
  Child child(dir, {"run", "paper", "--duration", "0.01", "--out", (dir / "out").string()});
  ASSERT_EQ(child.wait(), 0) << child.err();
  EXPECT_NE(child.err().find("ptnsb: warning: gamma = 3 is below"), std::string::npos);
  const nlohmann::json summary = summary_of(dir / "out");
  EXPECT_EQ(summary["status"], "completed");
  ASSERT_EQ(summary["assumption_violations"].size(), 1u);
  EXPECT_EQ(summary["check"]["verdict"], "warnings");
  EXPECT_EQ(summary["check"]["leader_input"]["sup_abs_y"], 5.0);  // 5 cos(pi t / 3) at t = 0
  EXPECT_EQ(summary["check"]["lemma1"]["p_diagonal"].size(), 4u);
  fs::remove_all(dir);
}

TEST(Faults, ExistingOutputIsKeptWithoutForce) {
  const fs::path dir = faults_dir("force");
  fs::create_directories(dir / "out");
  std::ofstream(dir / "out" / "summary.json") << "precious\n";
  Child child(dir,
              {"run", "paper-corrected", "--duration", "0.01", "--out", (dir / "out").string()});
  ASSERT_EQ(child.wait(), 2) << child.err();
  EXPECT_NE(child.err().find("pass --force"), std::string::npos);
  EXPECT_EQ(read(dir / "out" / "summary.json"), "precious\n");
  Child forced(dir, {"run", "paper-corrected", "--duration", "0.01", "--force", "--out",
                     (dir / "out").string()});
  ASSERT_EQ(forced.wait(), 0) << forced.err();
  EXPECT_EQ(summary_of(dir / "out")["status"], "completed");
  fs::remove_all(dir);
}

TEST(Faults, UnwritableOutputDirectoryIsAClearError) {
  const fs::path dir = faults_dir("unwritable");
  // /proc refuses new directories even to root (the tests run as root in CI).
  Child child(dir, {"run", "paper-corrected", "--duration", "0.01", "--out", "/proc/ptnsb/out"});
  ASSERT_EQ(child.wait(), 2) << child.err();
  EXPECT_NE(child.err().find("ptnsb: cannot create output directory /proc/ptnsb/out: "),
            std::string::npos)
      << child.err();
  std::ofstream(dir / "a-file") << "x";
  Child file(dir, {"run", "paper-corrected", "--out", (dir / "a-file").string()});
  ASSERT_EQ(file.wait(), 2);
  EXPECT_NE(file.err().find("exists and is not a directory"), std::string::npos) << file.err();
  fs::remove_all(dir);
}

#if PTNSB_HAVE_RENDER  // figures need the renderer; the tsan preset builds without it
TEST(Faults, AFigureFailureIsRecordedInTheSummary) {
  const fs::path dir = faults_dir("figures");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  std::ofstream(out / "figures") << "a file where the figures directory should be\n";
  Child child(dir, {"run", "paper-corrected", "--duration", "0.2", "--force", "--no-video",
                    "--figures", "--out", out.string()});
  ASSERT_EQ(child.wait(), 1) << child.err();
  const nlohmann::json summary = summary_of(out);
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_EQ(summary["reason"].get<std::string>().rfind("figures: ", 0), 0u) << summary["reason"];
  EXPECT_EQ(summary["figures_error"], summary["reason"]);
  EXPECT_GT(fs::file_size(out / "trajectory.csv"), 100u);  // the other outputs are kept
  fs::remove_all(dir);
}
#endif

// A full disk, as a file-size limit: ptnsb replaces whatever is at an output's name (a planted
// link, or a device node such as /dev/full's), so the failing write has to come from the system.
// A write past RLIMIT_FSIZE fails with EFBIG ("File too large") where a full disk gives ENOSPC;
// both take the same path through the writers.
constexpr rlim_t kSmallDisk = 100 * 1024;  // trajectory.csv needs about 4.7 MB, the rest < 10 kB

TEST(Faults, FullDiskFailsTheRunWithAClearMessage) {
  const fs::path dir = faults_dir("full");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  Child child(dir, {"run", "paper-corrected", "--force", "--out", out.string(), "--no-video"},
              kSmallDisk);
  ASSERT_EQ(child.wait(), 1) << child.err();
  const std::string reason =
      "cannot write " + (out / "trajectory.csv").string() + ": File too large";
  EXPECT_NE(child.err().find(reason), std::string::npos) << child.err();
  const nlohmann::json summary = summary_of(out);
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_EQ(summary["reason"], reason);
  fs::remove_all(dir);
}

TEST(Faults, AtomicWriteOnAFullDiskKeepsThePreviousFile) {
  const fs::path dir = faults_dir("atomic");
  const fs::path path = dir / "summary.json";
  write_file_atomically(path, "old\n");
  // A device node at the temporary's name is replaced, not written to (it could be a link's
  // stand-in); the full disk is this process's own file-size limit, lifted again after.
  (void)::mknod((dir / "summary.json.tmp").c_str(), S_IFCHR | 0666, makedev(1, 7));
  rlimit before{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &before), 0);
  const auto previous_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = before;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  try {
    write_file_atomically(path, std::string(1 << 16, 'x'));
    ADD_FAILURE() << "writing past the file-size limit succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write " + path.string() + ": File too large");
  }
  ::setrlimit(RLIMIT_FSIZE, &before);
  std::signal(SIGXFSZ, previous_handler);
  EXPECT_EQ(read(path), "old\n");
  EXPECT_FALSE(fs::exists(fs::symlink_status(dir / "summary.json.tmp")));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ptnsb
