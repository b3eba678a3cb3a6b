#pragma once
/// The world-to-pixel mapping of a frame.
#include <vector>

#include "ptnsb/model/types.hpp"

namespace ptnsb::render {

/// An axis-aligned box in world coordinates (metres).
struct Bounds {
  Vec2 min{kInfinity, kInfinity};
  Vec2 max{-kInfinity, -kInfinity};
  bool empty() const { return !(min.x() <= max.x() && min.y() <= max.y()); }
  void add(const Vec2& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  /// Adds a disc of radius r around p.
  void add(const Vec2& p, double r) {
    add(p - Vec2(r, r));
    add(p + Vec2(r, r));
  }
};

/// Maps world coordinates (x right, y up, metres) to pixel coordinates of a W x H image whose row
/// 0 is the top row of the PNG / first row of the video frame:
///
///     pixel x = (X - cx) * s + W / 2
///     pixel y = H / 2 - (Y - cy) * s
///
/// where (cx, cy) = `centre` is the world point at the image centre and s = `scale` is in pixels
/// per metre, the same on both axes (square pixels, circles stay round). Pixel (i, j) (column i,
/// row j) covers [i, i+1) x [j, j+1); its centre is at pixel coordinates (i + 0.5, j + 0.5).
struct Camera {
  Vec2 centre{0, 0};
  double scale = 100;  ///< pixels per metre
  int width = 1280, height = 720;

  Vec2 to_pixel(const Vec2& world) const {
    return {(world.x() - centre.x()) * scale + 0.5 * width,
            0.5 * height - (world.y() - centre.y()) * scale};
  }
  Vec2 to_world(const Vec2& pixel) const {
    return {centre.x() + (pixel.x() - 0.5 * width) / scale,
            centre.y() - (pixel.y() - 0.5 * height) / scale};
  }

  /// The camera that shows all of `bounds` with `margin_pixels` free on every side, centred on
  /// the box. An empty or degenerate box is treated as a 1 m square around its centre (or 0).
  static Camera fit(const Bounds& bounds, int width, int height, double margin_pixels);
  /// A camera centred on `centre` showing `span` metres along the shorter image side.
  static Camera centred(const Vec2& centre, double span, int width, int height);
};

}  // namespace ptnsb::render
