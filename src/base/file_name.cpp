#include "ptnsb/base/file_name.hpp"

namespace ptnsb {

std::string safe_file_name(std::string_view text, std::string_view fallback) {
  constexpr std::size_t kMaxLength = 100;
  std::string name;
  for (const char c : text.substr(0, kMaxLength)) {
    const bool safe = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '-' || c == '_' || c == '.';
    name += safe ? c : '_';
  }
  // No leading or trailing dot: ".", "..", ".hidden" and "name." are none of them a plain name.
  if (!name.empty() && name.front() == '.') name.front() = '_';
  if (!name.empty() && name.back() == '.') name.back() = '_';
  return name.empty() ? std::string(fallback) : name;
}

}  // namespace ptnsb
