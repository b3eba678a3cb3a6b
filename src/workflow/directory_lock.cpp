#include "workflow/directory_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ptnsb::workflow {
namespace {

// The process that holds an flock on the file open as `fd`, from /proc/locks ("1: FLOCK
// ADVISORY WRITE <pid> <major>:<minor>:<inode> 0 EOF"), with its command line; "" if unknown.
std::string holder(int fd) {
  struct stat st {};
  if (fstat(fd, &st) != 0) return {};
  char id[64];
  std::snprintf(id, sizeof id, "%02x:%02x:%lu", major(st.st_dev), minor(st.st_dev),
                static_cast<unsigned long>(st.st_ino));
  std::ifstream locks("/proc/locks");
  std::string line;
  while (std::getline(locks, line)) {
    std::istringstream fields(line);
    std::string number, kind, mode, access, pid, file;
    fields >> number >> kind >> mode >> access >> pid >> file;
    if (kind != "FLOCK" || file != id || pid == std::to_string(getpid())) continue;
    std::ifstream cmdline("/proc/" + pid + "/cmdline", std::ios::binary);
    std::string command, arg;
    while (std::getline(cmdline, arg, '\0')) command += (command.empty() ? "" : " ") + arg;
    return "process " + pid + (command.empty() ? "" : ": " + command);
  }
  return {};
}

}  // namespace

DirectoryLock::DirectoryLock(const std::filesystem::path& path, const std::string& who) {
  std::error_code ec;
  const bool directory = std::filesystem::is_directory(path, ec);
  // A lock file planted as a link is replaced (a link to a missing file would have created it),
  // never opened through; a regular one is kept, as other holders lock the same file.
  const auto open_lock = [&] {
    return ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  };
  fd_ = directory ? open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC) : open_lock();
  if (!directory && fd_ < 0 && errno == ELOOP && ::unlink(path.c_str()) == 0) fd_ = open_lock();
  if (fd_ >= 0 && flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
  std::string by = fd_ >= 0 ? holder(fd_) : std::string();
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
  const std::filesystem::path dir = directory ? path : path.parent_path();
  throw std::invalid_argument(who + " is running in " + dir.string() + " (" +
                              (by.empty() ? "it holds a lock on " + path.string() : by) + ")");
}

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) close(fd_);
}

DirectoryLock::DirectoryLock(DirectoryLock&& other) noexcept : fd_(other.fd_) {
  other.fd_ = -1;
}

DirectoryLock& DirectoryLock::operator=(DirectoryLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

}  // namespace ptnsb::workflow
