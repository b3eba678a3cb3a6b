#include "workflow/process.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "ptnsb/base/output_directory.hpp"

namespace ptnsb::workflow {

std::atomic<int> g_stop_signal{0};
std::atomic<int> g_forward_as{0};

namespace {

std::atomic<pid_t> g_child{0};
ProgramMain g_program_main = nullptr;

extern "C" void on_stop_signal(int signal_number) {
  if (g_stop_signal.exchange(signal_number) == 0) {
    const pid_t child = g_child.load();
    const int forward = g_forward_as.load();
    // its process group: the child and its own
    if (child > 0) kill(-child, forward != 0 ? forward : signal_number);
  }
}

}  // namespace

void install_signal_forwarding() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaction(s, &action, nullptr);
}

void set_program_main(ProgramMain main) {
  g_program_main = main;
}

int spawn_and_wait(const SpawnDef& def) {
  std::vector<char*> args;
  for (const std::string& a : def.argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const bool call_main = def.launch == Launch::fork_no_exec && g_program_main != nullptr;
  const pid_t parent = getpid();
  // The log may sit in a folder from someone else: created new, never through a planted link.
  const int log_fd = def.log.empty() ? -1 : create_fresh_file(def.log);
  std::fflush(nullptr);  // nothing buffered here is written twice by a child that returns
  const pid_t pid = fork();
  if (pid < 0) {
    if (log_fd >= 0) close(log_fd);
    throw std::runtime_error(std::string("cannot fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    setpgid(0, 0);  // the parent forwards each stop signal exactly once, to this group
    prctl(PR_SET_PDEATHSIG, SIGTERM);  // and a killed parent leaves no child behind
    if (getppid() != parent) _exit(143);
    for (int s : {SIGINT, SIGTERM, SIGHUP}) signal(s, SIG_DFL);
    // A stop forwarded between fork() and here reached the parent's handler, inherited: it
    // recorded the signal in this copy and forwarded it nowhere. Honour it now, or it is lost.
    if (const int s = g_stop_signal.load(); s != 0) _exit(128 + s);
    if (log_fd >= 0) {
      dup2(log_fd, STDOUT_FILENO);
      dup2(log_fd, STDERR_FILENO);
      close(log_fd);
    }
    if (!def.cwd.empty() && chdir(def.cwd.c_str()) != 0) {
      std::fprintf(stderr, "ptnsb: cannot enter %s: %s\n", def.cwd.c_str(), std::strerror(errno));
      _exit(126);
    }
    if (call_main) {
      // This program's own command line, as if exec'd: the process ends through exit(), so
      // ptnsb run's outputs are closed as they would be at the end of main().
      std::exit(g_program_main(static_cast<int>(def.argv.size()), args.data()));
    }
    execvp(args[0], args.data());
    std::fprintf(stderr, "ptnsb: cannot run %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  if (log_fd >= 0) close(log_fd);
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

std::string self_path() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the ptnsb program (/proc/self/exe)");
  return self.string();
}

}  // namespace ptnsb::workflow
