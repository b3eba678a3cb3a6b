#include "ptnsb/base/text_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

namespace ptnsb {

TextFileError::TextFileError(Kind kind, std::filesystem::path path, std::string reason,
                             std::uintmax_t size, std::uintmax_t limit)
    : std::runtime_error(path.string() + ": " + reason),
      kind_(kind),
      path_(std::move(path)),
      reason_(std::move(reason)),
      size_(size),
      limit_(limit) {}

namespace {

// The kind of a file that is not a regular file, as a phrase.
const char* file_type(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Closes the descriptor on every way out.
struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string read_text_file(const std::filesystem::path& path, std::uintmax_t max_bytes,
                           std::string_view what) {
  using Kind = TextFileError::Kind;
  const std::string name(what);
  // O_NONBLOCK: opening a FIFO must not wait for a writer (the type is checked next).
  Descriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY)};
  if (file.fd < 0) {
    const int error = errno;
    throw TextFileError(error == ENOENT ? Kind::not_found : Kind::cannot_open, path,
                        "cannot open the " + name + ": " + std::strerror(error));
  }
  struct stat info {};
  if (::fstat(file.fd, &info) != 0) {
    throw TextFileError(Kind::cannot_read, path,
                        "cannot read the " + name + ": " + std::strerror(errno));
  }
  if (S_ISDIR(info.st_mode)) {
    throw TextFileError(Kind::not_regular, path, "is a directory; expected a " + name);
  }
  if (!S_ISREG(info.st_mode)) {
    throw TextFileError(
        Kind::not_regular, path,
        std::string("is ") + file_type(info.st_mode) + ", not a regular file; expected a " + name);
  }
  const auto too_large = [&](std::uintmax_t size) {
    return TextFileError(Kind::too_large, path,
                         "the " + name + " is " + std::to_string(size) +
                             " bytes, more than the limit of " + std::to_string(max_bytes) +
                             " bytes",
                         size, max_bytes);
  };
  const auto size = static_cast<std::uintmax_t>(info.st_size);
  const std::uintmax_t read_cap = max_bytes == UINTMAX_MAX ? max_bytes : max_bytes + 1;
  if (size > max_bytes) throw too_large(size);
  std::string content;
  content.resize(static_cast<std::size_t>(size) + 1);  // one more: a file that grew is seen
  std::size_t filled = 0;
  for (;;) {
    if (filled == content.size()) {
      if (filled > max_bytes) throw too_large(filled);
      content.resize(static_cast<std::size_t>(
          std::min<std::uintmax_t>(read_cap, 2 * std::uintmax_t{content.size()} + 4096)));
    }
    const ssize_t got = ::read(file.fd, content.data() + filled, content.size() - filled);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw TextFileError(Kind::cannot_read, path,
                          "cannot read the " + name + ": " + std::strerror(errno));
    }
    if (got == 0) break;
    filled += static_cast<std::size_t>(got);
  }
  if (filled > max_bytes) throw too_large(filled);
  content.resize(filled);
  return content;
}

}  // namespace ptnsb
