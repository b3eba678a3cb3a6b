// A frame of known positions: the colours at follower centres, just inside and just outside
// their true radii, at the background and at a contact point are what the Camera predicts.
#include <gtest/gtest.h>

#include "ptnsb/render/palette.hpp"
#include "render_test_support.hpp"

namespace ptnsb::render {
namespace {

using testing::describe;

struct KnownFrame {
  Model model;
  State state;
  std::vector<ContactEvent> contacts;
};

KnownFrame known_frame() {
  KnownFrame f;
  f.model = testing::paper_like_model(0);  // duration 0: exactly one frame, at t0
  const double radii[4] = {0.10, 0.15, 0.20, 0.25};
  const Vec2 positions[4] = {{1.5, 0.5}, {-1.5, 0.5}, {0.5, -1.5}, {-0.5, 1.5}};
  for (int i = 0; i < 4; ++i) {
    f.model.followers[static_cast<std::size_t>(i)].radius = radii[i];
    f.model.followers[static_cast<std::size_t>(i)].start = positions[i];
  }
  f.state.time = 0;
  f.state.leader_position = Vec2(0, 0);
  f.state.position.assign(positions, positions + 4);
  f.state.estimate.assign(4, Vec2(0, 0));
  ContactEvent contact;
  contact.point = Vec2(-1.2, -1.2);
  f.contacts.push_back(contact);
  return f;
}

/// The mapping documented in camera.hpp, written out here so that the test does not trust
/// Camera::to_pixel: pixel x = (X - cx) s + W/2, pixel y = H/2 - (Y - cy) s.
struct DocumentedMapping {
  Camera camera;
  Vec2 to_pixel(const Vec2& world) const {
    return {(world.x() - camera.centre.x()) * camera.scale + camera.width / 2.0,
            camera.height / 2.0 - (world.y() - camera.centre.y()) * camera.scale};
  }
};

/// One 640 x 480 PNG frame into a fresh directory, no edge lines crossing the probed pixels, the
/// view fixed by two corner points.
RenderOptions known_frame_options() {
  RenderOptions options;
  options.out_dir = testing::fresh_directory("out");
  options.png = true;
  options.width = 640;
  options.height = 480;
  options.edges = std::vector<Edge>{};
  options.extra_points = {Vec2(-2.5, -2.5), Vec2(2.5, 2.5)};
  return options;
}

/// Draws `f` as its one frame (at t0) and returns it, with the camera that drew it.
testing::Image draw(const KnownFrame& f, const RenderOptions& options, DocumentedMapping& camera) {
  {
    FrameRecorder recorder(f.model, options);
    camera.camera = recorder.fixed_camera();
    std::vector<FollowerCommand> commands(4);
    const Snapshot snapshot{f.model, f.state, commands, Vec2(0, 0), f.contacts};
    recorder.on_end(snapshot, RunEnd{});
    EXPECT_EQ(recorder.error(), "");
    EXPECT_EQ(recorder.frames_taken(), 1);
  }
  return testing::load_png(options.out_dir / "frames/frame_000000.png");
}

class FramePixels : public ::testing::TestWithParam<int> {};

TEST_P(FramePixels, MatchTheCameraMapping) {
  KnownFrame f = known_frame();
  RenderOptions options = known_frame_options();
  options.msaa_samples = GetParam();
  DocumentedMapping camera;
  const testing::Image image = draw(f, options, camera);
  ASSERT_EQ(image.width, 640);
  ASSERT_EQ(image.height, 480);

  for (int i = 0; i < 4; ++i) {
    const auto fi = static_cast<std::size_t>(i);
    const Vec2 centre = f.state.position[fi];
    const double r = f.model.followers[fi].radius;
    const Colour colour = follower_colour(i);
    const Vec2 probes_inside[3] = {centre, centre + Vec2(0.6 * r, 0), centre + Vec2(0, -0.6 * r)};
    for (const Vec2& p : probes_inside)
      EXPECT_EQ(image.at(camera.to_pixel(p)), colour)
          << "follower " << i << " at world (" << p.transpose() << ") got "
          << describe(image.at(camera.to_pixel(p)));
    // Outside the disc (1.6 r) but inside the activation ring (R = 0.5): background.
    const Vec2 probes_outside[2] = {centre + Vec2(1.6 * r, 0), centre + Vec2(0, 1.6 * r)};
    for (const Vec2& p : probes_outside)
      EXPECT_EQ(image.at(camera.to_pixel(p)), kBackground)
          << "outside follower " << i << " got " << describe(image.at(camera.to_pixel(p)));
    // Mirror images of the followers (a flipped y axis) are background.
    EXPECT_EQ(image.at(camera.to_pixel(Vec2(centre.x(), -centre.y()))), kBackground);
  }
  // Plain background between the agents, and the contact marker.
  EXPECT_EQ(image.at(camera.to_pixel(Vec2(0.8, 0.8))), kBackground);
  EXPECT_EQ(image.at(camera.to_pixel(Vec2(-1.0, -0.5))), kBackground);
  EXPECT_EQ(image.at(camera.to_pixel(f.contacts[0].point)), kContactColour);
  // Leader: the white core of the diamond at its position, dark just beside it.
  EXPECT_EQ(image.at(camera.to_pixel(Vec2(0, 0))), (Colour{255, 255, 255, 255}));
  EXPECT_EQ(image.at(camera.to_pixel(Vec2(0, 0)) + Vec2(6, 0)), kLeaderColour);
  // Every pixel is opaque (RGB file).
  for (std::size_t k = 3; k < image.rgba.size(); k += 4) ASSERT_EQ(image.rgba[k], 255);
  int w = 0, h = 0, channels = 0;
  ASSERT_TRUE(stbi_info((options.out_dir / "frames/frame_000000.png").c_str(), &w, &h, &channels));
  EXPECT_EQ(channels, 3) << "frames are written as opaque RGB";
}

// Obstacles are drawn in their own colour, filled (a polygon and a circle), under everything.
TEST(FramePixelsObstacles, ObstaclesAreFilledInTheirColour) {
  KnownFrame f = known_frame();
  f.model.obstacles = {
      Obstacle::polygon({Vec2(1.2, -1.8), Vec2(1.8, -1.8), Vec2(1.8, -1.2), Vec2(1.2, -1.2)}),
      Obstacle::circle(Vec2(-1.8, 1.8), 0.3)};
  DocumentedMapping camera;
  const testing::Image image = draw(f, known_frame_options(), camera);
  for (const Vec2& p : {Vec2(1.5, -1.5), Vec2(1.3, -1.7), Vec2(-1.8, 1.8), Vec2(-1.6, 1.8)}) {
    EXPECT_EQ(image.at(camera.to_pixel(p)), kObstacleColour)
        << "at (" << p.transpose() << ") got " << describe(image.at(camera.to_pixel(p)));
  }
  EXPECT_EQ(image.at(camera.to_pixel(Vec2(2.0, -1.5))), kBackground);
  EXPECT_EQ(image.at(camera.to_pixel(Vec2(-1.8, 2.2))), kBackground);
  // Distinct from every follower colour and from the leader.
  for (const Colour& c : kFollowerPalette) EXPECT_NE(c, kObstacleColour);
  EXPECT_NE(kLeaderColour, kObstacleColour);
}

INSTANTIATE_TEST_SUITE_P(WithAndWithoutMsaa, FramePixels, ::testing::Values(0, 4));

}  // namespace
}  // namespace ptnsb::render

namespace ptnsb::render {
namespace {

TEST(FrameEdges, DirectedEdgesAreDrawnBetweenSenderAndReceiver) {
  KnownFrame f = known_frame();
  RenderOptions options;
  options.out_dir = testing::fresh_directory("out");
  options.png = true;
  options.width = 640;
  options.height = 480;
  // The chain L -> 1 -> 2 of the default scene (followers 0-based).
  options.edges = std::vector<Edge>{{kLeader, 0, 1.0}, {0, 1, 1.0}};
  Camera camera;
  {
    FrameRecorder recorder(f.model, options);
    camera = recorder.fixed_camera();
    std::vector<FollowerCommand> commands(4);
    const Snapshot snapshot{f.model, f.state, commands, Vec2(0, 0), {}};
    recorder.on_end(snapshot, RunEnd{});
    ASSERT_EQ(recorder.error(), "");
  }
  const testing::Image image = testing::load_png(options.out_dir / "frames/frame_000000.png");
  ASSERT_EQ(image.width, 640);
  // Midpoints of the two edges are covered; the midpoint of a pair without an edge is not.
  auto midpoint_pixel = [&](const Vec2& a, const Vec2& b) {
    return image.at(camera.to_pixel(0.5 * (a + b)));
  };
  EXPECT_NE(midpoint_pixel(f.state.leader_position, f.state.position[0]), kBackground);
  // 1 -> 2 runs along y = 0.5 from x = 1.5 to -1.5: its midpoint (0, 0.5) is on the line.
  EXPECT_NE(midpoint_pixel(f.state.position[0], f.state.position[1]), kBackground);
  EXPECT_EQ(midpoint_pixel(f.state.position[1], f.state.position[2]), kBackground);
}

}  // namespace
}  // namespace ptnsb::render
