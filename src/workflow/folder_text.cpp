#include "workflow/folder_text.hpp"

#include "ptnsb/base/text_file.hpp"

namespace ptnsb::workflow {

namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  return read_text_file(path, kMaxTextFileBytes, path.filename().string());
}

std::string read_text_or_empty(const fs::path& path) {
  try {
    return read_text(path);
  } catch (const TextFileError& e) {
    if (e.kind() == TextFileError::Kind::not_found) return {};
    throw;
  }
}

}  // namespace ptnsb::workflow
