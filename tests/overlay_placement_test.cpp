// The frames' info panel and legend stay off the scene: robotarium-arena's walls span the frame's
// height, and both panels once covered its top wall; they go down the left side then, with the
// scene beside them, and stay in the top corners where those are free.
#include <gtest/gtest.h>

#include <string>

#include "ptnsb/model/model.hpp"
#include "ptnsb/model/state.hpp"
#include "ptnsb/render/frame_recorder.hpp"
#include "ptnsb/render/palette.hpp"
#include "render/render_test_support.hpp"

namespace ptnsb::render {
namespace {

constexpr double kHalfWidth = 1.6, kHalfHeight = 1.0, kWall = 0.05;

/// robotarium-arena's shape: 20 followers of radius 0.055 m in a 3.2 m x 2 m box of four walls
/// (polygons kWall thick, outside the box), R = 0.25, each at its target.
Model arena_model(bool walls) {
  Model model;
  model.name = "arena";
  model.params.t0 = 0;
  model.params.T = 5;
  model.params.R = 0.25;
  for (int i = 0; i < 20; ++i) {
    Follower f;
    f.name = std::to_string(i + 1);
    f.start = Vec2(-1.2 + 0.6 * (i % 5), -0.6 + 0.4 * (i / 5));
    f.offset = f.start;
    f.radius = 0.055;
    model.followers.push_back(f);
  }
  const double x = kHalfWidth, y = kHalfHeight, w = kWall;
  if (walls) {
    model.obstacles = {
        Obstacle::polygon({{-x - w, y}, {x + w, y}, {x + w, y + w}, {-x - w, y + w}}),
        Obstacle::polygon({{-x - w, -y - w}, {x + w, -y - w}, {x + w, -y}, {-x - w, -y}}),
        Obstacle::polygon({{-x - w, -y}, {-x, -y}, {-x, y}, {-x - w, y}}),
        Obstacle::polygon({{x, -y}, {x + w, -y}, {x + w, y}, {x, y}})};
  }
  model.leader_start = Vec2(0, 0);
  model.dt = 1e-2;
  model.duration = 0;  // one frame, at t0
  return model;
}

testing::Image draw_arena(const Model& model, const std::string& name, Camera& camera) {
  RenderOptions options;
  options.out_dir = testing::fresh_directory(name);
  options.png = true;
  options.edges = std::vector<Edge>{};
  State state;
  state.leader_position = model.leader_start;
  for (const Follower& f : model.followers) {
    state.position.push_back(f.start);
    state.estimate.push_back(model.leader_start);
    state.conflict_latch.push_back(0);
  }
  {
    FrameRecorder recorder(model, options);
    camera = recorder.fixed_camera();
    std::vector<FollowerCommand> commands(model.followers.size());
    const Snapshot snapshot{model, state, commands, Vec2(0, 0), {}};
    recorder.on_end(snapshot, RunEnd{});
    EXPECT_EQ(recorder.error(), "");
  }
  return testing::load_png(options.out_dir / "frames/frame_000000.png");
}

// Every pixel along the middle of each of the four walls is the obstacle's colour: no panel lies
// over any of them.
TEST(OverlayPlacement, PanelsLeaveTheArenasWallsInView) {
  Camera camera;
  const testing::Image image = draw_arena(arena_model(true), "arena", camera);
  ASSERT_EQ(image.width, 1280);
  ASSERT_EQ(image.height, 720);
  int covered = 0, probed = 0;
  std::string first;
  auto probe = [&](const Vec2& world) {
    const Vec2 p = camera.to_pixel(world);
    ASSERT_TRUE(p.x() >= 0 && p.y() >= 0 && p.x() < 1280 && p.y() < 720)
        << "wall point " << world.transpose() << " is outside the frame";
    ++probed;
    if (image.at(p) != kObstacleColour) {
      if (covered++ == 0)
        first = testing::describe(image.at(p)) + " at pixel " + std::to_string(p.x()) + ", " +
                std::to_string(p.y());
    }
  };
  const double mid = 0.5 * kWall;
  for (double x = -kHalfWidth; x <= kHalfWidth; x += 0.02) {
    probe(Vec2(x, kHalfHeight + mid));
    probe(Vec2(x, -kHalfHeight - mid));
  }
  for (double y = -kHalfHeight; y <= kHalfHeight; y += 0.02) {
    probe(Vec2(-kHalfWidth - mid, y));
    probe(Vec2(kHalfWidth + mid, y));
  }
  EXPECT_EQ(covered, 0) << covered << " of " << probed
                        << " pixels along the walls are not the wall's colour, e.g. " << first
                        << " (a panel over the wall)";
  // and the scene is not shrunk much for it: the arena still spans over 55% of the frame's width
  EXPECT_GT(2 * kHalfWidth * camera.scale, 0.55 * 1280) << camera.scale << " px/m";
}

// A scene that leaves the top corners free (a narrow column of followers, fitted to the height)
// keeps the panels there and its camera as fitted.
TEST(OverlayPlacement, FreeCornersKeepTheFittedCamera) {
  Model small = arena_model(false);
  for (Follower& f : small.followers) {
    f.start.x() *= 0.1;
    f.offset.x() *= 0.1;
  }
  Camera camera;
  (void)draw_arena(small, "small", camera);
  RenderOptions options;
  const Camera fitted = FrameRecorder::fit_camera(small, options);
  EXPECT_EQ(camera.scale, fitted.scale);
  EXPECT_EQ(camera.centre, fitted.centre);
}

}  // namespace
}  // namespace ptnsb::render
