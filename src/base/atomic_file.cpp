#include "ptnsb/base/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace ptnsb {

std::filesystem::path temporary_path(const std::filesystem::path& path) {
  std::filesystem::path temporary = path;
  temporary += ".tmp";
  return temporary;
}

std::string rename_into_place(const std::filesystem::path& temporary,
                              const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (!ec) return {};
  std::error_code ignored;
  std::filesystem::remove(temporary, ignored);
  return "cannot rename " + temporary.string() + " to " + path.string() + ": " + ec.message();
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  const std::filesystem::path temporary = temporary_path(path);
  auto fail = [&](const char* what) {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    throw std::runtime_error("cannot " + std::string(what) + " " + path.string() + ": " + reason);
  };
  // A run folder may come from someone else: a temporary planted there as a symbolic link to a
  // file of the user's is removed (the link, not what it points to) before it is created.
  std::error_code ec;
  if (std::filesystem::is_symlink(temporary, ec)) std::filesystem::remove(temporary, ec);
  std::FILE* file = std::fopen(temporary.c_str(), "wbe");  // e: not inherited by child programs
  if (file == nullptr) fail("create");
  const bool written = std::fwrite(content.data(), 1, content.size(), file) == content.size();
  const bool flushed = std::fflush(file) == 0;
  if (std::fclose(file) != 0 || !written || !flushed) fail("write");
  if (const std::string error = rename_into_place(temporary, path); !error.empty()) {
    throw std::runtime_error(error);
  }
}

}  // namespace ptnsb
