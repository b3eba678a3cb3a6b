#include "ptnsb/render/external_program.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "ptnsb/base/output_directory.hpp"
#include "ptnsb/render/render_error.hpp"

extern char** environ;

namespace ptnsb::render {

std::filesystem::path find_program(const std::string& name) {
  if (name.find('/') != std::string::npos)
    return access(name.c_str(), X_OK) == 0 ? std::filesystem::path(name) : std::filesystem::path();
  const char* path = std::getenv("PATH");
  std::stringstream entries(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(entries, dir, ':')) {
    // An empty PATH entry means the current directory.
    const std::filesystem::path base =
        dir.empty() ? std::filesystem::current_path() : std::filesystem::path(dir);
    const std::filesystem::path candidate = base / name;
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec) && access(candidate.c_str(), X_OK) == 0)
      return candidate;
  }
  return {};
}

std::filesystem::path require_program(const std::string& who, const std::string& name,
                                      const std::string& debian_package) {
  std::filesystem::path found = find_program(name);
  if (found.empty())
    throw RenderError(who + ": program '" + name +
                      "' not found on PATH; install the Debian package '" + debian_package +
                      "' (apt-get install " + debian_package + ")");
  return found;
}

ChildProcess::ChildProcess(const std::filesystem::path& program,
                           const std::vector<std::string>& arguments,
                           const std::filesystem::path& log_file, bool pipe_stdin,
                           const std::filesystem::path& working_directory)
    : log_file_(log_file) {
  int pipe_fds[2] = {-1, -1};
  if (pipe_stdin && pipe2(pipe_fds, O_CLOEXEC) != 0)
    throw RenderError("render: cannot create a pipe: " + std::string(std::strerror(errno)));
  // A video frame is about 1.4 MB (1280x720 YUV): a pipe of 1 MB (the usual maximum,
  // /proc/sys/fs/pipe-max-size) instead of 64 kB takes it in one or two writes, not twenty. Where
  // it is refused the default pipe only costs time.
  if (pipe_stdin) (void)fcntl(pipe_fds[1], F_SETPIPE_SZ, 1 << 20);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (pipe_stdin)
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[0], STDIN_FILENO);
  else
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  // The log may sit in a folder from someone else: created new, never through a planted link.
  int log_fd = -1;
  try {
    log_fd = create_fresh_file(log_file);
  } catch (const std::exception& e) {
    if (pipe_stdin) {
      close(pipe_fds[0]);
      close(pipe_fds[1]);
    }
    posix_spawn_file_actions_destroy(&actions);
    throw RenderError(std::string("render: ") + e.what());
  }
  posix_spawn_file_actions_adddup2(&actions, log_fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, log_fd, STDERR_FILENO);
  // After the log is opened: a relative log path is the caller's, not the child's. The program
  // is then started by its absolute path (a relative one would be looked up from the new folder).
  std::filesystem::path executable = program;
  if (!working_directory.empty()) {
    posix_spawn_file_actions_addchdir_np(&actions, working_directory.c_str());
    executable = std::filesystem::absolute(program);
  }

  std::vector<std::string> argv_storage;
  argv_storage.push_back(program.string());
  argv_storage.insert(argv_storage.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (auto& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);

  // Its own process group: the SIGINT a terminal sends to the run's group must not reach the
  // encoder, which the run closes itself on the way out (a killed ffmpeg loses the video).
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  const int rc =
      posix_spawn(&pid_, executable.c_str(), &actions, &attributes, argv.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  close(log_fd);
  if (pipe_stdin) close(pipe_fds[0]);
  if (rc != 0) {
    if (pipe_stdin) close(pipe_fds[1]);
    pid_ = -1;
    throw RenderError("render: cannot start " + program.string() + ": " + std::strerror(rc));
  }
  stdin_fd_ = pipe_stdin ? pipe_fds[1] : -1;
}

ChildProcess::~ChildProcess() {
  if (!waited_) wait();
}

bool ChildProcess::write_all(const void* data, std::size_t size) {
  if (stdin_fd_ < 0) {
    last_error_ = "stdin is closed";
    return false;
  }
  // A write to a pipe whose reader has gone raises SIGPIPE in the writing thread, which would
  // kill the whole process. Block it in this thread for the write; the pending signal is then
  // consumed so that it never fires later.
  sigset_t pipe_set, old_set;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old_set);
  const auto* bytes = static_cast<const unsigned char*>(data);
  bool ok = true;
  while (size > 0) {
    const ssize_t n = ::write(stdin_fd_, bytes, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      last_error_ = errno == EPIPE ? "the program stopped reading its input"
                                   : std::string(std::strerror(errno));
      ok = false;
      break;
    }
    bytes += n;
    size -= static_cast<std::size_t>(n);
  }
  if (!ok) {
    const timespec zero{0, 0};
    while (sigtimedwait(&pipe_set, nullptr, &zero) == SIGPIPE) {
    }
  }
  pthread_sigmask(SIG_SETMASK, &old_set, nullptr);
  return ok;
}

int ChildProcess::wait() {
  if (waited_) return status_;
  if (stdin_fd_ >= 0) {
    close(stdin_fd_);
    stdin_fd_ = -1;
  }
  waited_ = true;
  if (pid_ < 0) return status_ = 127;
  int raw = 0;
  while (waitpid(pid_, &raw, 0) < 0) {
    if (errno != EINTR) return status_ = 127;
  }
  if (WIFEXITED(raw))
    status_ = WEXITSTATUS(raw);
  else if (WIFSIGNALED(raw))
    status_ = 128 + WTERMSIG(raw);
  else
    status_ = 127;
  return status_;
}

std::string ChildProcess::log_tail(std::size_t max_bytes) const {
  std::ifstream in(log_file_, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.size() > max_bytes) text = "..." + text.substr(text.size() - max_bytes);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

}  // namespace ptnsb::render
