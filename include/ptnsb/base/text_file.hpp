#pragma once
/// Bounded reads of whole text files that may come from someone else (scene files, sweep files,
/// the files of a run folder): the file is opened without blocking, must be a regular file, and
/// its size is checked against the caller's limit before a byte of it is read, so a link to
/// /dev/zero, a FIFO or a 40 GiB file is refused at once instead of filling the memory.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace ptnsb {

/// Why read_text_file refused or failed. what() is "<path>: <reason>".
class TextFileError : public std::runtime_error {
 public:
  enum class Kind {
    not_found,    ///< no such file (ENOENT)
    not_regular,  ///< a directory, FIFO, device or socket
    too_large,    ///< size() > limit()
    cannot_open,  ///< open(2) failed for another reason (permissions, ...)
    cannot_read,  ///< read(2) failed
  };
  TextFileError(Kind kind, std::filesystem::path path, std::string reason, std::uintmax_t size = 0,
                std::uintmax_t limit = 0);
  Kind kind() const { return kind_; }
  const std::filesystem::path& path() const { return path_; }
  /// The message without the path, e.g. "is a directory; expected a scene file".
  const std::string& reason() const { return reason_; }
  std::uintmax_t size() const { return size_; }    ///< the file's size (too_large only)
  std::uintmax_t limit() const { return limit_; }  ///< the caller's max_bytes (too_large only)

 private:
  Kind kind_;
  std::filesystem::path path_;
  std::string reason_;
  std::uintmax_t size_, limit_;
};

/// The whole content of the regular file `path`, at most `max_bytes` long. `what` names the file
/// in messages ("scene file", "sweep file", "summary.json"). Links are followed; what they lead
/// to must be a regular file. Throws TextFileError:
///   "<path>: is a directory; expected a <what>",
///   "<path>: is a FIFO (or a character device, ...), not a regular file; expected a <what>",
///   "<path>: the <what> is <size> bytes, more than the limit of <max_bytes> bytes",
///   "<path>: cannot open the <what>: <strerror>", "<path>: cannot read the <what>: <strerror>".
/// The size is taken from the open file (fstat), and the read stops at max_bytes + 1 bytes, so a
/// file that grows after the check is refused too.
std::string read_text_file(const std::filesystem::path& path, std::uintmax_t max_bytes,
                           std::string_view what);

}  // namespace ptnsb
