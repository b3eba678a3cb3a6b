#include "ptnsb/base/output_directory.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace ptnsb {

void ensure_output_directory(const std::filesystem::path& directory, std::string_view what) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::symlink_status(directory, ec);
  if (std::filesystem::is_symlink(status)) {
    throw std::runtime_error(std::string(what) + ": " + directory.string() +
                             " is a symbolic link; expected a folder of its own (ptnsb does not "
                             "write through links: remove the link, or choose another folder)");
  }
  if (!std::filesystem::exists(status)) {
    std::filesystem::create_directories(directory, ec);
    if (ec) {
      throw std::runtime_error(std::string(what) + ": cannot create " + directory.string() + ": " +
                               ec.message());
    }
    return;
  }
  if (!std::filesystem::is_directory(status)) {
    throw std::runtime_error(std::string(what) + ": " + directory.string() +
                             " exists and is not a folder; expected a folder (remove it, or "
                             "choose another folder)");
  }
}

int create_fresh_file(const std::filesystem::path& path, bool append) {
  const int flags = O_WRONLY | O_CREAT | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY;
  if (append) {
    // A regular file is appended to; anything else at the name (a link) is replaced.
    const int fd = ::open(path.c_str(), flags | O_APPEND, 0644);
    if (fd >= 0) {
      struct stat info {};
      if (::fstat(fd, &info) == 0 && S_ISREG(info.st_mode)) return fd;
      ::close(fd);
    }
  }
  // unlink removes a link itself, never what it points to; a folder at the name stays and the
  // open below then names it.
  if (::unlink(path.c_str()) != 0 && errno != ENOENT && errno != EISDIR && errno != EPERM) {
    throw std::runtime_error("cannot replace " + path.string() + ": " + std::strerror(errno));
  }
  const int fd = ::open(path.c_str(), flags | O_EXCL | (append ? O_APPEND : 0), 0644);
  if (fd < 0) {
    throw std::runtime_error("cannot create " + path.string() + ": " + std::strerror(errno));
  }
  return fd;
}

PrivateDirectory::PrivateDirectory(const std::filesystem::path& parent, std::string_view what) {
  std::string name = (parent / (".ptnsb-" + std::string(what) + "-XXXXXX")).string();
  if (::mkdtemp(name.data()) == nullptr) {
    throw std::runtime_error("cannot create a folder in " + parent.string() + ": " +
                             std::strerror(errno));
  }
  path_ = name;
}

PrivateDirectory::~PrivateDirectory() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string PrivateDirectory::move_out(std::string_view name,
                                       const std::filesystem::path& destination) const {
  const std::filesystem::path source = path_ / name;
  std::error_code ec;
  std::filesystem::rename(source, destination, ec);
  if (!ec) return {};
  return "cannot rename " + source.string() + " to " + destination.string() + ": " + ec.message();
}

}  // namespace ptnsb
