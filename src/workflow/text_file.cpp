#include "workflow/text_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ptnsb::workflow {

namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) {
    throw std::runtime_error("cannot read " + path.string() + ": it does not exist");
  }
  if (!fs::is_regular_file(status)) {
    throw std::runtime_error("cannot read " + path.string() + ": not a regular file");
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > kMaxTextFileBytes) {
    throw std::runtime_error("cannot read " + path.string() + ": " + std::to_string(size) +
                             " bytes, more than the " + std::to_string(kMaxTextFileBytes) +
                             " a run folder's file may have");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string() + ": " + std::strerror(errno));
  // Read to the end (a file may have grown since its size was taken), never past the bound.
  std::string text;
  text.reserve(static_cast<std::size_t>(ec ? 0 : size));
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxTextFileBytes) {
      throw std::runtime_error("cannot read " + path.string() + ": more than " +
                               std::to_string(kMaxTextFileBytes) + " bytes");
    }
  }
  if (in.bad()) throw std::runtime_error("cannot read " + path.string() + ": read error");
  return text;
}

std::string read_text_or_empty(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(path, ec))) return {};
  return read_text(path);
}

}  // namespace ptnsb::workflow
