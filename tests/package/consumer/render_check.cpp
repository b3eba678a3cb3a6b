// Links ptnsb::render from an install: the frame count of the paper's 6 s run at 30 fps, and the
// version of the library linked.
#include <cstdio>

#include "ptnsb/base/version.hpp"
#include "ptnsb/render/frame_recorder.hpp"

int main() {
  const long frames = ptnsb::render::expected_frame_count(6.0, 30.0);
  std::printf("%s: %ld frames for 6 s at 30 fps\n", ptnsb::version_line().c_str(), frames);
  return frames == 181 ? 0 : 1;
}
