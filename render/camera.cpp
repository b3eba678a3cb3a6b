#include "ptnsb/render/camera.hpp"

#include <algorithm>

namespace ptnsb::render {

Camera Camera::fit(const Bounds& bounds, int width, int height, double margin_pixels) {
  Vec2 centre(0, 0);
  Vec2 size(1, 1);
  if (!bounds.empty()) {
    centre = 0.5 * (bounds.min + bounds.max);
    size = (bounds.max - bounds.min).cwiseMax(Vec2(1e-6, 1e-6));
  }
  const double usable_w = std::max(1.0, width - 2 * margin_pixels);
  const double usable_h = std::max(1.0, height - 2 * margin_pixels);
  Camera camera;
  camera.centre = centre;
  camera.scale = std::min(usable_w / size.x(), usable_h / size.y());
  camera.width = width;
  camera.height = height;
  return camera;
}

Camera Camera::centred(const Vec2& centre, double span, int width, int height) {
  Camera camera;
  camera.centre = centre;
  camera.scale = std::min(width, height) / std::max(span, 1e-9);
  camera.width = width;
  camera.height = height;
  return camera;
}

}  // namespace ptnsb::render
