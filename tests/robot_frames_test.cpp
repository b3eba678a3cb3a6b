// Frames of robots that turn (docs/robots.md): the disc is drawn about the body p_i, not the
// controlled point q_i, with a nose from its centre along the heading and a dot at q_i; a point
// robot keeps its plain disc.
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

#include "ptnsb/model/model.hpp"
#include "ptnsb/model/state.hpp"
#include "ptnsb/render/frame_geometry.hpp"
#include "ptnsb/render/frame_recorder.hpp"
#include "ptnsb/render/palette.hpp"
#include "render/render_test_support.hpp"

namespace ptnsb::render {
namespace {

using testing::describe;

constexpr double kRadius = 0.2, kLookahead = 0.12;
const Vec2 kBody(0.3, -0.2);

/// One follower of radius 0.2 m whose body stands at kBody, a unicycle with lookahead 0.12 m, or
/// a point robot; its target (0.9, 0.8) and the leader more than 1 m from it.
Model one_robot(RobotModel robot) {
  Model model;
  model.name = "robot frames";
  model.params.t0 = 0;
  model.params.T = 1;
  model.params.R = 0.5;
  Follower f;
  f.name = "1";
  f.start = kBody;
  f.offset = Vec2(1.7, 1.5);
  f.radius = kRadius;
  f.robot.model = robot;
  f.robot.lookahead = robot == RobotModel::point ? 0.0 : kLookahead;
  model.followers.push_back(f);
  model.leader_start = Vec2(-0.8, -0.7);
  model.dt = 1e-3;
  model.duration = 0;  // one frame, at t0
  return model;
}

/// The state with the body at kBody and heading `theta`: q = p + l (cos theta, sin theta).
State at_heading(const Model& model, double theta) {
  State state;
  state.leader_position = model.leader_start;
  state.heading = {theta};
  state.position = {kBody + model.followers[0].robot.lookahead * heading_vector(theta)};
  state.estimate = {state.leader_position};
  state.conflict_latch = {0};
  return state;
}

/// The frame of `state` as drawn by a FrameRecorder, 640 x 480, about 145 pixels per metre; the
/// camera that drew it in `camera`.
testing::Image draw(const Model& model, const State& state, const std::string& name,
                    Camera& camera) {
  RenderOptions options;
  options.out_dir = testing::fresh_directory(name);
  options.png = true;
  options.width = 640;
  options.height = 480;
  options.edges = std::vector<Edge>{};
  options.extra_points = {Vec2(-1, -1), Vec2(1, 1)};
  {
    FrameRecorder recorder(model, options);
    camera = recorder.fixed_camera();
    std::vector<FollowerCommand> commands(1);
    const Snapshot snapshot{model, state, commands, Vec2(0, 0), {}};
    recorder.on_end(snapshot, RunEnd{});
    EXPECT_EQ(recorder.error(), "");
  }
  return testing::load_png(options.out_dir / "frames/frame_000000.png");
}

// A third of the way from the centre to the rim along the heading (short of the dot at q), the
// nose darkens the disc; with the heading turned by pi the same pixel is the disc's own colour and
// the nose is on the other side. The disc itself stays about the body, and the dot marks q.
TEST(RobotFrames, NoseAlongTheHeadingDiscAboutTheBody) {
  const Model model = one_robot(RobotModel::unicycle);
  const double theta = 0.6;
  const Vec2 e = heading_vector(theta);
  Camera camera;
  const testing::Image ahead = draw(model, at_heading(model, theta), "ahead", camera);
  const testing::Image turned =
      draw(model, at_heading(model, theta + std::numbers::pi), "turned", camera);
  ASSERT_EQ(ahead.width, 640);
  ASSERT_EQ(turned.width, 640);
  ASSERT_GT(kRadius * camera.scale, 20) << "the disc must be large enough to probe";
  const Colour colour = follower_colour(0, 1);
  auto pixel = [&](const Vec2& world) { return camera.to_pixel(world); };
  auto darker = [](Colour a, Colour b) { return a.r + a.g + a.b + 60 < b.r + b.g + b.b; };

  const Vec2 front = kBody + 0.35 * kRadius * e, back = kBody - 0.35 * kRadius * e;
  EXPECT_NE(ahead.at(pixel(front)), turned.at(pixel(front)))
      << "ahead of the centre the frame does not depend on the heading: "
      << describe(ahead.at(pixel(front)));
  EXPECT_TRUE(darker(ahead.at(pixel(front)), colour))
      << "no nose ahead of the centre: " << describe(ahead.at(pixel(front)));
  EXPECT_EQ(turned.at(pixel(front)), colour) << describe(turned.at(pixel(front)));
  EXPECT_EQ(ahead.at(pixel(back)), colour) << describe(ahead.at(pixel(back)));
  EXPECT_TRUE(darker(turned.at(pixel(back)), colour))
      << "the turned robot's nose is not behind: " << describe(turned.at(pixel(back)));

  // The disc is about p, not q: inside it just short of its rim behind the centre, outside it
  // ahead of the rim (both would be the other way round about q = p + 0.12 e).
  const Vec2 inside = kBody - 0.8 * kRadius * e, outside = kBody + 1.15 * kRadius * e;
  EXPECT_EQ(ahead.at(pixel(inside)), colour) << describe(ahead.at(pixel(inside)));
  EXPECT_EQ(ahead.at(pixel(outside)), kBackground) << describe(ahead.at(pixel(outside)));
  // The dot at q: a white core.
  const Vec2 q = kBody + kLookahead * e;
  EXPECT_EQ(ahead.at(pixel(q)), (Colour{255, 255, 255, 255})) << describe(ahead.at(pixel(q)));
}

// A robot of a few pixels (the paper-unicycle's are about 4 at the default camera) still shows
// its heading: the nose reaches kMinNosePixels from the centre, out of the disc, along the
// heading and not behind it; turned by pi, the other way.
TEST(RobotFrames, TinyRobotsNoseReachesOutOfItsDisc) {
  const Model model = one_robot(RobotModel::unicycle);
  const double theta = 2.5;  // up and left: clear of the leader and the target
  const Vec2 e = heading_vector(theta);
  RenderOptions options;
  Camera camera;
  auto draw_far = [&](double heading, const std::string& name) {
    options.out_dir = testing::fresh_directory(name);
    options.png = true;
    options.width = 640;
    options.height = 480;
    options.edges = std::vector<Edge>{};
    options.extra_points = {Vec2(-20, -20), Vec2(20, 20)};  // about 9 pixels per metre
    {
      FrameRecorder recorder(model, options);
      camera = recorder.fixed_camera();
      std::vector<FollowerCommand> commands(1);
      const Snapshot snapshot{model, at_heading(model, heading), commands, Vec2(0, 0), {}};
      recorder.on_end(snapshot, RunEnd{});
      EXPECT_EQ(recorder.error(), "");
    }
    return testing::load_png(options.out_dir / "frames/frame_000000.png");
  };
  const testing::Image ahead = draw_far(theta, "tiny-ahead");
  const testing::Image turned = draw_far(theta + std::numbers::pi, "tiny-turned");
  const double r = kRadius * camera.scale;
  ASSERT_LT(r, 5) << "the disc must be tiny";
  const double unit = std::max(1.0, camera.height / 720.0);
  // beyond the rim, short of the nose's end: 0.8 of the shortest nose, at least 1.5 px past r
  const double reach = std::max(0.8 * kMinNosePixels * unit, r + 1.5);
  const Vec2 c = camera.to_pixel(kBody);
  const Vec2 dir(e.x(), -e.y());  // the image's y grows downwards
  const Vec2 front = c + reach * dir, back = c - reach * dir;
  auto dark = [](Colour a) {
    return a.r + a.g + a.b + 200 < kBackground.r + kBackground.g + kBackground.b;
  };
  EXPECT_TRUE(dark(ahead.at(front))) << "no nose " << reach << " px ahead of a disc of " << r
                                     << " px: " << describe(ahead.at(front));
  EXPECT_EQ(ahead.at(back), kBackground) << describe(ahead.at(back));
  EXPECT_TRUE(dark(turned.at(back))) << "the turned robot's nose: " << describe(turned.at(back));
  EXPECT_EQ(turned.at(front), kBackground) << describe(turned.at(front));
}

// A point robot at the same place has no nose: its disc is its colour all round the centre.
TEST(RobotFrames, PointRobotHasNoNose) {
  const Model model = one_robot(RobotModel::point);
  const Vec2 e = heading_vector(0.6);
  Camera camera;
  const testing::Image image = draw(model, at_heading(model, 0.6), "point", camera);
  ASSERT_EQ(image.width, 640);
  const Colour colour = follower_colour(0, 1);
  for (const double s : {0.5, -0.5, 0.0})
    EXPECT_EQ(image.at(camera.to_pixel(kBody + s * kRadius * e)), colour) << s;
}

}  // namespace
}  // namespace ptnsb::render
