#pragma once
/// Finding and running the external programs the renderer uses (ffmpeg, ffprobe, gnuplot).
#include <filesystem>
#include <string>
#include <vector>

namespace ptnsb::render {

/// The full path of `name` on PATH, or an empty path if it is not there (or not executable).
std::filesystem::path find_program(const std::string& name);

/// find_program or throw RenderError "<who>: program 'ffmpeg' not found on PATH; install the
/// Debian package 'ffmpeg'".
std::filesystem::path require_program(const std::string& who, const std::string& name,
                                      const std::string& debian_package);

/// A child process started with posix_spawn. Its stdin is a pipe when `pipe_stdin`; its stdout
/// and stderr go to `log_file` (truncated) so that errors can be quoted. It runs in
/// `working_directory` when one is given (gnuplot does, so that its script names its files by
/// fixed relative names and no path enters the script).
class ChildProcess {
 public:
  ChildProcess(const std::filesystem::path& program, const std::vector<std::string>& arguments,
               const std::filesystem::path& log_file, bool pipe_stdin,
               const std::filesystem::path& working_directory = {});
  ~ChildProcess();  ///< closes stdin and waits if wait() was not called
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// Writes all of `size` bytes to the child's stdin; false if the child closed it (EPIPE) or
  /// another error happened (then see last_error()). Does not raise SIGPIPE in this thread.
  bool write_all(const void* data, std::size_t size);
  /// Closes stdin and waits for the child; returns its exit status (128 + signal if killed).
  int wait();
  /// The last lines of the log file (for error messages).
  std::string log_tail(std::size_t max_bytes = 2000) const;
  const std::string& last_error() const { return last_error_; }

 private:
  int pid_ = -1;
  int stdin_fd_ = -1;
  bool waited_ = false;
  int status_ = 0;
  std::filesystem::path log_file_;
  std::string last_error_;
};

}  // namespace ptnsb::render
