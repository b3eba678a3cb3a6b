// Frames a reader can measure: the scale bar is as long as its label says through the
// camera, the palette keeps 20 followers apart and colours more by index, trails keep the
// simulation's resolution at a low fps, and the video's rate does not follow the PNGs' fps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <tuple>

#include "ptnsb/render/external_program.hpp"
#include "ptnsb/render/palette.hpp"
#include "render_test_support.hpp"
#include "text_overlay.hpp"

namespace ptnsb::render {
namespace {

using testing::describe;

/// CIE L*a*b* of an sRGB colour (D65), for colour differences as the eye sees them.
std::array<double, 3> lab(Colour c) {
  auto linear = [](std::uint8_t u) {
    const double v = u / 255.0;
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
  };
  const double r = linear(c.r), g = linear(c.g), b = linear(c.b);
  const double x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
  const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
  const double z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
  auto f = [](double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116; };
  return {116 * f(y) - 16, 500 * (f(x) - f(y)), 200 * (f(y) - f(z))};
}

/// CIE76 colour difference.
double difference(Colour a, Colour b) {
  const auto p = lab(a), q = lab(b);
  return std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
}

TEST(Palette, TwentyFollowersEachGetTheirOwnColour) {
  for (std::size_t i = 0; i < kFollowerPalette.size(); ++i) {
    for (std::size_t j = i + 1; j < kFollowerPalette.size(); ++j)
      EXPECT_GE(difference(kFollowerPalette[i], kFollowerPalette[j]), 20)
          << "followers " << i + 1 << " and " << j + 1 << ": " << describe(kFollowerPalette[i])
          << " " << describe(kFollowerPalette[j]);
    EXPECT_GE(difference(kFollowerPalette[i], kBackground), 40) << i + 1;
    EXPECT_GE(difference(kFollowerPalette[i], kLeaderColour), 40) << i + 1;
    EXPECT_GE(difference(kFollowerPalette[i], kObstacleColour), 20) << i + 1;
  }
  // Followers 1 and 11 of a 20-follower scene (the same colour while the palette had 10).
  EXPECT_NE(follower_colour(0, 20), follower_colour(10, 20));
}

TEST(Palette, MoreThanTwentyAreColouredByIndexWithoutRepeats) {
  for (const int n : {21, 64, 200}) {
    std::set<std::tuple<int, int, int>> seen;
    for (int i = 0; i < n; ++i) {
      const Colour c = follower_colour(i, n);
      seen.insert({c.r, c.g, c.b});
    }
    EXPECT_EQ(static_cast<int>(seen.size()), n) << n << " followers";
    EXPECT_EQ(follower_colour(0, n), kFollowerColourMap.front());
    EXPECT_EQ(follower_colour(n - 1, n), kFollowerColourMap.back());
  }
}

/// `model` (duration 0: one frame, at t0) drawn into one 640 x 480 PNG.
testing::Image one_frame(const Model& model, const State& state, RenderOptions options,
                         Camera& camera) {
  options.out_dir = testing::fresh_directory("out");
  options.png = true;
  options.width = 640;
  options.height = 480;
  options.edges = std::vector<Edge>{};
  {
    FrameRecorder recorder(model, options);
    camera = recorder.fixed_camera();
    std::vector<FollowerCommand> commands(model.followers.size());
    recorder.on_end(Snapshot{model, state, commands, Vec2(0, 0), {}}, RunEnd{});
    EXPECT_EQ(recorder.error(), "");
  }
  return testing::load_png(options.out_dir / "frames/frame_000000.png");
}

// The bar's dark run of pixels on its centre row is `metres` x pixels-per-metre long, where the
// pixels per metre are measured through the camera (two world points 1 m apart), not assumed.
TEST(ScaleBar, IsAsLongAsItsLabelThroughTheCamera) {
  const Model model = testing::paper_like_model(0);
  const State state = testing::state_at(model, 0);
  for (const double span : {2.5, 40.0}) {  // about 1 m, and a longer bar on a wider view
    RenderOptions options;
    options.extra_points = {Vec2(-span, -span), Vec2(span, span)};
    Camera camera;
    const testing::Image image = one_frame(model, state, options, camera);
    const double pixels_per_metre =
        (camera.to_pixel(Vec2(1, 0)) - camera.to_pixel(Vec2(0, 0))).norm();
    const ScaleBar bar = scale_bar(camera);
    if (span == 2.5) {
      EXPECT_EQ(bar.metres, 1) << "the 640 x 480 view of 5 m shows a 1 m bar";
    } else {
      EXPECT_GT(bar.metres, 1);
    }
    const int row = static_cast<int>(std::floor(bar.y));
    int first = -1, last = -1;
    for (int x = 0; x < image.width / 2; ++x) {
      if (image.at(x, row) == kScaleBarColour) {
        if (first < 0) first = x;
        last = x;
      }
    }
    ASSERT_GE(first, 0) << "no scale bar on row " << row;
    for (int x = first; x <= last; ++x)
      ASSERT_EQ(image.at(x, row), kScaleBarColour) << "the bar is broken at x = " << x;
    EXPECT_NEAR(last - first + 1, bar.metres * pixels_per_metre, 1.0)
        << bar.label << " at " << pixels_per_metre << " pixels per metre";
    // Nothing but the bar's panel on the row just below it.
    EXPECT_NE(image.at(first + 2, row + static_cast<int>(bar.thickness)), kScaleBarColour);
  }
}

TEST(ScaleBar, CanBeSwitchedOffAndAxesOn) {
  const Model model = testing::paper_like_model(0);
  const State state = testing::state_at(model, 0);
  RenderOptions options;
  options.extra_points = {Vec2(-2.5, -2.5), Vec2(2.5, 2.5)};
  options.show_scale_bar = false;
  options.show_axes = true;
  options.show_activation_rings = false;
  Camera camera;
  const testing::Image image = one_frame(model, state, options, camera);
  const ScaleBar bar = scale_bar(camera);
  const int row = static_cast<int>(std::floor(bar.y));
  for (int x = 0; x < image.width / 2; ++x) ASSERT_NE(image.at(x, row), kScaleBarColour) << x;
  // The grid line x = -2 m (a multiple of the 1 m step), away from every follower and label.
  const Vec2 on_line = camera.to_pixel(Vec2(-2, 1.2));
  EXPECT_EQ(image.at(on_line), kAxisColour) << describe(image.at(on_line));
  EXPECT_EQ(image.at(on_line + Vec2(6, 0)), kBackground);
}

// A follower on a circle of radius 1 m at a quarter turn per second, recorded at dt = 0.01 with
// one frame per second: the trail of the frame at t = 2 s must follow the arc between the frames
// (at t = 1.25, 1.5, 1.75 s), which a trail sampled at the frame rate would cut as a chord
// 0.29 m (tens of pixels) inside.
TEST(Trails, KeepTheSimulationsResolutionAtOneFramePerSecond) {
  Model model = testing::paper_like_model(2.0);
  model.followers.resize(1);
  model.followers[0].start = Vec2(1, 0);
  model.followers[0].offset = Vec2(1, 0);
  auto at = [](double t) {
    const double a = 0.5 * std::numbers::pi * t;
    return Vec2(std::cos(a), std::sin(a));
  };
  RenderOptions options;
  options.out_dir = testing::fresh_directory("out");
  options.png = true;
  options.width = 640;
  options.height = 480;
  options.fps = 1;
  options.trail_seconds = 2;
  options.show_activation_rings = false;
  options.show_scale_bar = false;
  options.edges = std::vector<Edge>{};
  options.extra_points = {Vec2(-1.5, -1.5), Vec2(1.5, 1.5)};
  Camera camera;
  {
    FrameRecorder recorder(model, options);
    camera = recorder.fixed_camera();
    std::vector<FollowerCommand> commands(1);
    for (long k = 0; k <= 200; ++k) {
      State state;
      state.step = k;
      state.time = 0.01 * static_cast<double>(k);
      state.leader_position = Vec2(0, 0);
      state.position = {at(state.time)};
      state.estimate = {Vec2(0, 0)};
      state.conflict_latch = {0};
      const Snapshot snapshot{model, state, commands, Vec2(0, 0), {}};
      if (k < 200) {
        ASSERT_EQ(recorder.on_step(snapshot), "");
      } else {
        recorder.on_end(snapshot, RunEnd{});
      }
    }
    ASSERT_EQ(recorder.error(), "");
    ASSERT_EQ(recorder.frames_taken(), 3);
  }
  const testing::Image image = testing::load_png(options.out_dir / "frames/frame_000002.png");
  for (const double t : {1.25, 1.5, 1.75}) {
    const Vec2 on_arc = camera.to_pixel(at(t));
    EXPECT_NE(image.at(on_arc), kBackground) << "no trail on the arc at t = " << t;
    // Half-way between the arc and the chord of the frames at 1 s and 2 s: nothing drawn.
    const Vec2 chord = 0.5 * (at(1) + at(2));
    const Vec2 between = camera.to_pixel(0.5 * (at(1.5) + chord));
    if (t == 1.5) {
      EXPECT_EQ(image.at(between), kBackground) << describe(image.at(between));
    }
  }
}

// ffprobe's frame rate and frame count of `file` ("30/1", 61).
std::pair<std::string, long> rate_and_frames(const std::filesystem::path& file) {
  const std::string command = find_program("ffprobe").string() +
                              " -v error -count_frames -select_streams v:0 -show_entries "
                              "stream=nb_read_frames,r_frame_rate -of csv=p=0 '" +
                              file.string() + "'";
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[256] = {};
  const bool read = pipe != nullptr && std::fgets(buffer, sizeof buffer, pipe) != nullptr;
  if (pipe != nullptr) pclose(pipe);
  if (!read) return {"", 0};
  std::string text(buffer);
  const std::size_t comma = text.find(',');
  return {text.substr(0, comma), std::stol(text.substr(comma + 1))};
}

// PNG frames at 2 per simulated second, the video still at 30 (real time): 5 PNGs and 61 video
// frames for 2 s.
TEST(VideoRate, DoesNotFollowThePngFps) {
  ASSERT_FALSE(find_program("ffprobe").empty()) << "install the Debian package 'ffmpeg'";
  const Model model = testing::paper_like_model(2.0);
  RenderOptions options;
  options.out_dir = testing::fresh_directory("out");
  options.png = true;
  options.video = true;
  options.width = 320;
  options.height = 240;
  options.fps = 2;
  {
    FrameRecorder recorder(model, options);
    testing::drive(recorder, model, 0.01, 200);
    ASSERT_EQ(recorder.error(), "");
    EXPECT_EQ(recorder.frames_taken(), 5);
    EXPECT_EQ(recorder.video_frames_taken(), 61);
  }
  long pngs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(options.out_dir / "frames"))
    pngs += entry.path().extension() == ".png";
  EXPECT_EQ(pngs, 5);
  const auto [rate, frames] = rate_and_frames(options.out_dir / "video.mp4");
  EXPECT_EQ(rate, "30/1");
  EXPECT_EQ(frames, 61);
}

}  // namespace
}  // namespace ptnsb::render
