#pragma once
/// Peak resident memory of this process, for summary.json and the scaling benchmark.
#include <cstdint>

namespace ptnsb {

/// The process's peak resident set size in bytes: VmHWM of /proc/self/status, else getrusage's
/// ru_maxrss; 0 if neither is available.
std::int64_t peak_rss_bytes();

/// The current resident set size in bytes (VmRSS), 0 if unavailable.
std::int64_t current_rss_bytes();

}  // namespace ptnsb
