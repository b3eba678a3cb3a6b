#pragma once
/// What `ptnsb` says on stderr. Errors and warnings always; everything else (the banner, notes,
/// the result lines, progress) only without --quiet.
#include <cstdarg>
#include <cstdio>

namespace ptnsb::app {

/// --quiet: set once, before the command runs.
inline bool& quiet_flag() {
  static bool quiet = false;
  return quiet;
}
inline bool quiet() {
  return quiet_flag();
}

/// An informational line on stderr (printf-style), dropped with --quiet.
__attribute__((format(printf, 1, 2))) inline void info(const char* format, ...) {
  if (quiet()) return;
  va_list args;
  va_start(args, format);
  std::vfprintf(stderr, format, args);
  va_end(args);
}

}  // namespace ptnsb::app
