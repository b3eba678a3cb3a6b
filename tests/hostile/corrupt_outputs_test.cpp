// A corrupt output is never reported as success: a disk that fills while ffmpeg writes the video's
// index fails the render and keeps the earlier video. The full disk is a file-size limit
// (RLIMIT_FSIZE, with SIGXFSZ ignored, so a write past it fails with EFBIG as a full disk fails
// with ENOSPC) on the render and the ffmpeg it starts.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "../test_support.hpp"

namespace ptnsb {
namespace {

// The video needs the renderer: a build without it (the TSan preset) has nothing to test here.
#if PTNSB_HAVE_RENDER
namespace fs = std::filesystem;

using testing::fresh_directory;
using testing::read_file;

/// Runs `argv` with its output in `log` and, if `file_size_limit` > 0, that limit on every file
/// it (and its children) write; its exit status.
int run_limited(std::vector<std::string> argv, const fs::path& log, rlim_t file_size_limit) {
  std::vector<char*> args;
  for (std::string& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen(log.c_str(), "w", stdout) || dup2(fileno(stdout), STDERR_FILENO) < 0) _exit(126);
    if (file_size_limit > 0) {
      signal(SIGXFSZ, SIG_IGN);  // inherited through exec: writes fail instead of killing
      const rlimit limit{file_size_limit, file_size_limit};
      if (setrlimit(RLIMIT_FSIZE, &limit) != 0) _exit(126);
    }
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::vector<std::string> litter(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(".ptnsb-", 0) == 0 || entry.path().extension() == ".tmp") names.push_back(name);
  }
  return names;
}

TEST(CorruptOutputs, AVideoWhoseIndexDidNotFitFailsTheRenderAndKeepsTheEarlierVideo) {
  ASSERT_TRUE(fs::exists("/usr/bin/ffmpeg")) << "install ffmpeg: bash .ci/setup tests";
  const fs::path dir = fresh_directory("full_disk");
  const fs::path run = dir / "run";
  ASSERT_EQ(run_limited({PTNSB_BINARY, "run", "paper-corrected", "--out", run.string(),
                         "--duration", "3", "--no-video", "--no-figures", "--quiet"},
                        dir / "run.log", 0),
            0)
      << read_file(dir / "run.log");
  ASSERT_EQ(run_limited({PTNSB_BINARY, "render", run.string(), "--video"}, dir / "first.log", 0), 0)
      << read_file(dir / "first.log");
  const std::string earlier = read_file(run / "video.mp4");
  ASSERT_GT(earlier.size(), 10000u);
  // Room for every frame but not for the whole index, which ffmpeg writes last: it logs "Error
  // writing trailer ... File too large" and exits 0.
  const rlim_t limit = earlier.size() - 300;
  const int status =
      run_limited({PTNSB_BINARY, "render", run.string(), "--video"}, dir / "second.log", limit);
  const std::string said = read_file(dir / "second.log");
  EXPECT_NE(status, 0) << said;
  EXPECT_TRUE(testing::contains(said, "video.mp4")) << said;
  EXPECT_TRUE(testing::contains(said, "File too large")) << said;
  EXPECT_TRUE(read_file(run / "video.mp4") == earlier) << "the earlier video was replaced";
  EXPECT_TRUE(fs::exists(run / "video.mp4.log")) << "ffmpeg's log is kept for the user";
  EXPECT_EQ(litter(run), std::vector<std::string>{});
}
#endif

}  // namespace
}  // namespace ptnsb
