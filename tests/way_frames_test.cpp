// The planned way on the frames and the video (--way, RenderOptions::way_follower): dashes in the
// selected follower's colour from it through the corners ahead of it, drawn by `ptnsb run` from
// the commands and by `ptnsb render` from ways.csv; a --way that cannot be drawn is refused before
// anything is written.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "ptnsb/model/model.hpp"
#include "ptnsb/model/state.hpp"
#include "ptnsb/render/frame_recorder.hpp"
#include "ptnsb/render/palette.hpp"
#include "ptnsb/render/render_error.hpp"
#include "render/render_test_support.hpp"
#include "test_support.hpp"

namespace ptnsb::render {
namespace {

namespace fs = std::filesystem;
using testing::describe;

// Two followers of radius 0.05 m; follower 0 at the origin, its way's corners (1, 0), then (1, 1).
Model two_followers() {
  Model model;
  model.name = "way frames";
  model.params.t0 = 0;
  model.params.T = 1;
  model.params.R = 0.5;
  for (int i = 0; i < 2; ++i) {
    Follower f;
    f.name = std::to_string(i + 1);
    f.start = Vec2(0, -1.0 * i);
    f.offset = Vec2(1, 1 - i);
    f.radius = 0.05;
    model.followers.push_back(f);
  }
  model.leader_start = Vec2(-1, -1);
  model.dt = 1e-3;
  model.duration = 0;  // one frame, at t0
  return model;
}

struct Drawn {
  testing::Image image;
  Camera camera;
};

// The one frame of the two followers, follower 0 steered along its way, with way_follower `way`.
Drawn draw(int way, const std::string& name) {
  const Model model = two_followers();
  RenderOptions options;
  options.out_dir = testing::fresh_directory(name);
  options.png = true;
  options.width = 640;
  options.height = 480;
  options.edges = std::vector<Edge>{};
  options.show_activation_rings = false;
  options.extra_points = {Vec2(-1.5, -1.5), Vec2(1.5, 1.5)};
  options.way_follower = way;
  Drawn drawn;
  {
    FrameRecorder recorder(model, options);
    drawn.camera = recorder.fixed_camera();
    State state = State::initial(model);
    std::vector<FollowerCommand> commands(2);
    auto plan = std::make_shared<WayPlan>();
    plan->points = {Vec2(1, 0), Vec2(1, 1)};
    commands[0].way_steered = true;
    commands[0].way_update = WayUpdate::planned;
    commands[0].way_plan = plan;
    commands[0].way_next = 0;
    const Snapshot snapshot{model, state, commands, Vec2(0, 0), {}};
    recorder.on_end(snapshot, RunEnd{});
    EXPECT_EQ(recorder.error(), "");
  }
  drawn.image = testing::load_png(options.out_dir / "frames/frame_000000.png");
  return drawn;
}

int channel_distance(Colour a, Colour b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

// The colour over the background at alpha 230, not the background.
bool looks_like(Colour pixel, Colour colour) {
  return channel_distance(pixel, colour) <= 40 && channel_distance(pixel, kBackground) >= 100;
}

// Along the way from follower 0 at 0 m: dashes of 10 pixels with gaps of 6 (at 720 rows: the unit
// is 1 pixel at 480 rows). A pixel in a dash is the follower's colour (over the background at
// alpha 230), one in a gap the background; a frame without way_follower has no dash at all.
TEST(WayFrames, TheSelectedFollowersWayIsDashedInItsColour) {
  const Drawn with = draw(0, "with");
  const Drawn without = draw(-1, "without");
  const Colour colour = follower_colour(0, 2);
  const Camera& camera = with.camera;
  const Vec2 from = camera.to_pixel(Vec2(0, 0)), corner = camera.to_pixel(Vec2(1, 0));
  const Vec2 along = (corner - from).normalized();
  const double disc = 0.05 * camera.scale;
  ASSERT_LT(disc, 12) << "the disc would hide the second dash";
  for (double at : {21.0, 37.0, 53.0}) {  // the middles of dashes 2, 3 and 4 (16 px apart)
    const Vec2 p = from + at * along;
    EXPECT_TRUE(looks_like(with.image.at(p), colour))
        << "at " << at << " px: " << describe(with.image.at(p));
    EXPECT_LE(channel_distance(without.image.at(p), kBackground), 3)
        << "without the way, at " << at << " px: " << describe(without.image.at(p));
  }
  for (double at : {13.0, 29.0, 45.0}) {  // in the gaps
    const Vec2 p = from + at * along;
    EXPECT_LE(channel_distance(with.image.at(p), kBackground), 3)
        << "gap at " << at << " px: " << describe(with.image.at(p));
  }
  // Past the corner the line turns to (1, 1): a dash on the second piece too.
  const Vec2 second = camera.to_pixel(Vec2(1, 0.5));
  const double length = (corner - from).norm() + (second - corner).norm();
  const double phase = std::fmod(length, 16.0);
  const Vec2 up = (camera.to_pixel(Vec2(1, 1)) - corner).normalized();
  const Vec2 in_dash = second + (phase < 5 ? 5 - phase : 21 - phase) * up;
  EXPECT_TRUE(looks_like(with.image.at(in_dash), colour)) << describe(with.image.at(in_dash));
}

TEST(WayFrames, AWayFollowerOutsideTheModelIsRefused) {
  const Model model = two_followers();
  RenderOptions options;
  options.way_follower = 2;
  try {
    FrameRecorder recorder(model, options);
    FAIL() << "expected a RenderError";
  } catch (const RenderError& e) {
    EXPECT_STREQ(e.what(), "render: way_follower must be a follower, 0..1, or -1 for none, got 2");
  }
}

// The real program with `args` (no shell).
ptnsb::testing::ProgramResult ptnsb(const fs::path& dir, std::vector<std::string> args) {
  return ptnsb::testing::run_program(PTNSB_BINARY, dir, std::move(args));
}

// Pixels that differ between two frames, and how many of them are follower 1's colour with the
// way and not without it (the dashes; the legend's swatch has about 20 such pixels).
struct Difference {
  long pixels = 0, coloured = 0;
};
Difference difference(const testing::Image& with, const testing::Image& without) {
  Difference d;
  const Colour colour = follower_colour(0, 4);
  for (int y = 0; y < with.height; ++y) {
    for (int x = 0; x < with.width; ++x) {
      if (channel_distance(with.at(x, y), without.at(x, y)) <= 8) continue;
      ++d.pixels;
      if (looks_like(with.at(x, y), colour) && !looks_like(without.at(x, y), colour)) {
        ++d.coloured;
      }
    }
  }
  return d;
}

// room-door at t = 2 s: follower 1 is steered through the door. `ptnsb run --way 1` draws its
// way, and `ptnsb render --way 1` draws it again from ways.csv: hundreds of pixels in follower
// 1's colour that the frames without --way do not have.
TEST(WayFrames, RunAndRenderDrawTheWayOfTheFollowerNamed) {
  const fs::path dir = testing::fresh_directory("room-door");
  const std::vector<std::string> run = {"run",          "room-door",   "--duration", "2",
                                        "--fps",        "1",           "--frames",   "--no-video",
                                        "--no-figures", "--no-viewer", "-q"};
  auto with_args = run;
  with_args.insert(with_args.end(), {"--out", (dir / "with").string(), "--way", "1"});
  auto without_args = run;
  without_args.insert(without_args.end(), {"--out", (dir / "without").string()});
  const auto with_run = ptnsb(dir, with_args);
  ASSERT_EQ(with_run.status, 0) << with_run.err;
  const auto without_run = ptnsb(dir, without_args);
  ASSERT_EQ(without_run.status, 0) << without_run.err;
  const Difference in_run = difference(testing::load_png(dir / "with/frames/frame_000002.png"),
                                       testing::load_png(dir / "without/frames/frame_000002.png"));
  EXPECT_GT(in_run.coloured, 200) << in_run.pixels << " pixels differ";
  // Drawn again from the folder: ways.csv's corners, as the run recorded them.
  fs::remove_all(dir / "with/frames");
  const auto redraw =
      ptnsb(dir, {"render", (dir / "with").string(), "--frames", "--fps", "1", "--way", "1"});
  ASSERT_EQ(redraw.status, 0) << redraw.err;
  fs::remove_all(dir / "without/frames");
  const auto redraw_without =
      ptnsb(dir, {"render", (dir / "without").string(), "--frames", "--fps", "1"});
  ASSERT_EQ(redraw_without.status, 0) << redraw_without.err;
  const Difference offline = difference(testing::load_png(dir / "with/frames/frame_000002.png"),
                                        testing::load_png(dir / "without/frames/frame_000002.png"));
  EXPECT_GT(offline.coloured, 200) << offline.pixels << " pixels differ";
}

// A --way that names no follower, a scene without the way-finding layer, no frames to draw it
// on, or a folder without ways.csv: exit 2 with the cause, and no folder written.
TEST(WayFrames, AWayThatCannotBeDrawnIsRefusedBeforeAnythingIsWritten) {
  const fs::path dir = testing::fresh_directory("refused");
  auto refused = [&](std::vector<std::string> args, const std::string& message) {
    const auto o = ptnsb(dir, std::move(args));
    EXPECT_EQ(o.status, 2) << o.err;
    EXPECT_NE(o.err.find(message), std::string::npos) << o.err;
  };
  const std::string out = (dir / "out").string();
  refused({"run", "room-door", "--frames", "--no-video", "--way", "9", "--out", out},
          "--way: no follower '9' in the scene 'room-door'; expected a follower's name or its "
          "number, 1 to 4");
  refused({"run", "paper-corrected", "--frames", "--way", "1", "--out", out},
          "--way 1: the scene 'paper-corrected' has no way-finding layer");
  refused({"run", "room-door", "--no-video", "--way", "1", "--out", out},
          "--way 1 draws the planned way on the frames and the video, and neither is drawn: add "
          "--frames or --video");
  EXPECT_FALSE(fs::exists(out));
  const auto plain = ptnsb(dir, {"run", "room-door", "--duration", "0.2", "--no-video",
                                 "--no-figures", "--no-viewer", "--out", out, "-q"});
  ASSERT_EQ(plain.status, 0) << plain.err;
  fs::remove(dir / "out/ways.csv");
  refused({"render", out, "--frames", "--way", "1"}, "has no ways.csv, which --way needs");
  EXPECT_FALSE(fs::exists(dir / "out/frames"));
}

}  // namespace
}  // namespace ptnsb::render
