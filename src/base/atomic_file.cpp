#include "ptnsb/base/atomic_file.hpp"

#include "ptnsb/base/output_directory.hpp"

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
  // A run folder may come from someone else: whatever is at the temporary's name (a planted
  // link) is replaced, never followed (output_directory.hpp).
  std::FILE* file = ::fdopen(create_fresh_file(temporary), "wb");
  if (file == nullptr) fail("create");
  const bool written = std::fwrite(content.data(), 1, content.size(), file) == content.size();
  const bool flushed = std::fflush(file) == 0;
  if (std::fclose(file) != 0 || !written || !flushed) fail("write");
  if (const std::string error = rename_into_place(temporary, path); !error.empty()) {
    throw std::runtime_error(error);
  }
}

}  // namespace ptnsb
