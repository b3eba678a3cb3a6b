#include "ptnsb/base/version.hpp"

#include <string>

#ifndef PTNSB_VERSION
#error "PTNSB_VERSION is set by src/CMakeLists.txt"
#endif

namespace ptnsb {

std::string_view version() {
  return PTNSB_VERSION;
}

std::string version_line() {
  std::string line = "ptnsb " + std::string(version());
  if (!git_commit().empty()) line += " (commit " + std::string(git_commit()) + ")";
  return line;
}

}  // namespace ptnsb
