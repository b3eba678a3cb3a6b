#include "ptnsb/io/peak_memory.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <fstream>
#include <string>

namespace ptnsb {
namespace {

// A "Key:   123 kB" line of /proc/self/status, in bytes; -1 if absent.
std::int64_t status_kilobytes(const std::string& key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + ":", 0) == 0) return std::stoll(line.substr(key.size() + 1)) * 1024;
  }
  return -1;
}

}  // namespace

std::int64_t peak_rss_bytes() {
  if (const std::int64_t hwm = status_kilobytes("VmHWM"); hwm >= 0) return hwm;
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) == 0) return static_cast<std::int64_t>(usage.ru_maxrss) * 1024;
  return 0;
}

std::int64_t current_rss_bytes() {
  return std::max<std::int64_t>(0, status_kilobytes("VmRSS"));
}

}  // namespace ptnsb
