#include "ptnsb/render/camera.hpp"

#include <gtest/gtest.h>

namespace ptnsb::render {
namespace {

TEST(Camera, MapsWorldToPixelsWithRowZeroOnTop) {
  Camera camera;
  camera.centre = Vec2(1, 2);
  camera.scale = 50;
  camera.width = 200;
  camera.height = 100;
  // The centre goes to the image centre; +x goes right, +y goes up (smaller row).
  EXPECT_EQ(camera.to_pixel(Vec2(1, 2)), Vec2(100, 50));
  EXPECT_EQ(camera.to_pixel(Vec2(2, 2)), Vec2(150, 50));
  EXPECT_EQ(camera.to_pixel(Vec2(1, 3)), Vec2(100, 0));
  const Vec2 world(-0.3, 2.7);
  EXPECT_NEAR((camera.to_world(camera.to_pixel(world)) - world).norm(), 0, 1e-12);
}

TEST(Camera, FitShowsTheWholeBoxWithTheMargin) {
  Bounds bounds;
  bounds.add(Vec2(-2, -1));
  bounds.add(Vec2(6, 3));
  const Camera camera = Camera::fit(bounds, 1280, 720, 20);
  const Vec2 low = camera.to_pixel(bounds.min), high = camera.to_pixel(bounds.max);
  EXPECT_GE(low.x(), 20 - 1e-9);
  EXPECT_LE(high.x(), 1260 + 1e-9);
  EXPECT_LE(low.y(), 700 + 1e-9);  // y up: the box's bottom is the larger row
  EXPECT_GE(high.y(), 20 - 1e-9);
  // The binding side touches the margin exactly: the width (8 m in 1240 px) here.
  EXPECT_NEAR(camera.scale, 1240.0 / 8.0, 1e-12);
  EXPECT_NEAR(low.x(), 20, 1e-9);
  EXPECT_NEAR(camera.to_pixel(Vec2(2, 1)).x(), 640, 1e-9);
}

TEST(Camera, EmptyBoundsGiveAUsableCamera) {
  const Camera camera = Camera::fit(Bounds{}, 64, 64, 0);
  EXPECT_GT(camera.scale, 0);
  EXPECT_TRUE(camera.centre.allFinite());
}

}  // namespace
}  // namespace ptnsb::render
