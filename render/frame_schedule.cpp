#include "ptnsb/render/frame_schedule.hpp"

#include <cmath>

namespace ptnsb::render {

long frames_due(double time, double t0, double fps) {
  const double k = std::floor((time - t0) * fps + 1e-6);
  return k < 0 ? 0 : static_cast<long>(k) + 1;
}

long expected_frame_count(double duration, double fps) {
  return frames_due(duration, 0, fps);
}

}  // namespace ptnsb::render
