#pragma once
/// Progress of a long run on stderr (`ptnsb run --progress auto|always|never`):
///   auto    on a terminal, one line rewritten in place about 4 times a second; otherwise (a pipe,
///           a file, nohup, a batch log) a plain line about every 10 s of wall-clock time;
///   always  the in-place line even when stderr is not a terminal;
///   never   nothing.
/// For tests only, the environment variable PTNSB_TEST_PROGRESS_SECONDS replaces the 10 s.
#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "ptnsb/base/enum_names.hpp"
#include "ptnsb/sim/monitor.hpp"

namespace ptnsb {

enum class ProgressMode { automatic, always, never };
inline constexpr EnumName<ProgressMode> kProgressModeNames[] = {{ProgressMode::automatic, "auto"},
                                                                {ProgressMode::always, "always"},
                                                                {ProgressMode::never, "never"}};
inline std::span<const EnumName<ProgressMode>> enum_names(ProgressMode) {
  return kProgressModeNames;
}

class ProgressMonitor : public Monitor {
 public:
  explicit ProgressMonitor(ProgressMode mode = ProgressMode::automatic) {
    const bool terminal = isatty(STDERR_FILENO) != 0;
    style_ = mode == ProgressMode::never                ? Style::none
             : mode == ProgressMode::always || terminal ? Style::in_place
                                                        : Style::lines;
    if (style_ == Style::lines) {
      interval_ = std::chrono::seconds(10);
      if (const char* seconds = std::getenv("PTNSB_TEST_PROGRESS_SECONDS")) {
        interval_ = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(std::atof(seconds)));
      }
    }
  }

  std::string on_step(const Snapshot& s) override {
    if (style_ == Style::none) return {};
    const auto now = std::chrono::steady_clock::now();
    if (s.state.step == 0) start_ = last_ = now;
    if (style_ == Style::lines ? s.state.step == 0 || now - last_ < interval_
                               : s.state.step != 0 && now - last_ < interval_) {
      return {};
    }
    last_ = now;
    const long total = s.model.step_count();
    const double done =
        total > 0 ? static_cast<double>(s.state.step) / static_cast<double>(total) : 1;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double remaining = done > 0 ? elapsed * (1 - done) / done : 0;
    if (style_ == Style::lines) {
      std::fprintf(stderr,
                   "ptnsb: progress: %.1f%%, t = %.3f s, step %ld/%ld, %.1f s elapsed, ~%.1f s "
                   "left\n",
                   100 * done, s.state.time, s.state.step, total, elapsed, remaining);
    } else {
      std::fprintf(stderr, "\r  %5.1f%%  t = %.3f s  step %ld/%ld  %.1f s elapsed, ~%.1f s left   ",
                   100 * done, s.state.time, s.state.step, total, elapsed, remaining);
      shown_ = true;
    }
    std::fflush(stderr);
    return {};
  }
  void on_end(const Snapshot&, const RunEnd&) override {
    if (shown_) std::fprintf(stderr, "\r%*s\r", 78, "");
  }

 private:
  enum class Style { none, in_place, lines };
  Style style_ = Style::none;
  bool shown_ = false;
  std::chrono::steady_clock::duration interval_ = std::chrono::milliseconds(250);
  std::chrono::steady_clock::time_point start_{}, last_{};
};

}  // namespace ptnsb
