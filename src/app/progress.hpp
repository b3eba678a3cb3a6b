#pragma once
/// A one-line progress report on stderr for long runs, only when stderr is a terminal.
#include <unistd.h>
#include <chrono>
#include <cstdio>

#include "ptnsb/sim/monitor.hpp"

namespace ptnsb {

class ProgressMonitor : public Monitor {
 public:
  ProgressMonitor() : enabled_(isatty(STDERR_FILENO) != 0) {}

  std::string on_step(const Snapshot& s) override {
    if (!enabled_) return {};
    const auto now = std::chrono::steady_clock::now();
    if (s.state.step != 0 && now - last_ < std::chrono::milliseconds(250)) return {};
    last_ = now;
    if (s.state.step == 0) start_ = now;
    const long total = s.model.step_count();
    const double done =
        total > 0 ? static_cast<double>(s.state.step) / static_cast<double>(total) : 1;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double remaining = done > 0 ? elapsed * (1 - done) / done : 0;
    std::fprintf(stderr, "\r  %5.1f%%  t = %.3f s  step %ld/%ld  %.1f s elapsed, ~%.1f s left   ",
                 100 * done, s.state.time, s.state.step, total, elapsed, remaining);
    std::fflush(stderr);
    shown_ = true;
    return {};
  }
  void on_end(const Snapshot&, const RunEnd&) override {
    if (shown_) std::fprintf(stderr, "\r%*s\r", 78, "");
  }

 private:
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_{}, last_{};
};

}  // namespace ptnsb
