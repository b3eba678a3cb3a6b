// PNG sequences: one file per 1/fps of simulated time, frames at t0 and at t0 + duration both
// included (expected_frame_count), every file complete and of the requested size.
#include <gtest/gtest.h>

#include <fstream>

#include "render_test_support.hpp"

namespace ptnsb::render {
namespace {

TEST(ExpectedFrameCount, IncludesTheFramesAtBothEnds) {
  EXPECT_EQ(expected_frame_count(6.0, 30), 181);
  EXPECT_EQ(expected_frame_count(1.0, 30), 31);
  EXPECT_EQ(expected_frame_count(0.0, 30), 1);
  EXPECT_EQ(expected_frame_count(1.01, 10), 11);
  EXPECT_EQ(expected_frame_count(0.3, 10), 4);  // 0.3 * 10 = 2.9999999999999996
}

std::vector<std::filesystem::path> listing(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

struct Sequence {
  double dt;
  double fps;
};

class PngSequence : public ::testing::TestWithParam<Sequence> {};

TEST_P(PngSequence, OneDecodableFramePerFramePeriod) {
  const auto [dt, fps] = GetParam();
  const double duration = 1.0;
  const Model model = testing::paper_like_model(duration);
  RenderOptions options;
  options.out_dir = testing::fresh_directory("out");
  options.png = true;
  options.width = 320;
  options.height = 200;
  options.fps = fps;
  options.leader_path = {testing::leader_at(0), testing::leader_at(duration)};
  // A stale frame of an earlier, longer recording must not survive.
  std::filesystem::create_directories(options.out_dir / "frames");
  std::ofstream(options.out_dir / "frames/frame_000999.png") << "old";

  FrameRecorder recorder(model, options);
  testing::drive(recorder, model, dt, std::lround(duration / dt));
  ASSERT_EQ(recorder.error(), "");

  const long expected = expected_frame_count(duration, fps);
  EXPECT_EQ(recorder.frames_taken(), expected);
  EXPECT_EQ(recorder.frames_written(), expected);
  const auto files = listing(options.out_dir / "frames");
  ASSERT_EQ(static_cast<long>(files.size()), expected);
  for (long k = 0; k < expected; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06ld.png", k);
    EXPECT_EQ(files[static_cast<std::size_t>(k)].filename(), name);
  }
  const testing::Image first = testing::load_png(files.front());
  const testing::Image last = testing::load_png(files.back());
  EXPECT_EQ(first.width, 320);
  EXPECT_EQ(first.height, 200);
  EXPECT_EQ(last.width, 320);
  EXPECT_EQ(last.height, 200);
  EXPECT_NE(first.rgba, last.rgba) << "the agents moved, the frames must differ";
}

INSTANTIATE_TEST_SUITE_P(
    StepsAndRates, PngSequence,
    ::testing::Values(Sequence{0.01, 30},  // 31 frames at the first step past each frame time
                      Sequence{0.1, 30},   // dt > 1/fps: steps fill several frames
                      Sequence{0.001, 10}),
    [](const ::testing::TestParamInfo<Sequence>& param) {
      return "dt_" + std::to_string(std::lround(param.param.dt * 1000)) + "ms_fps_" +
             std::to_string(std::lround(param.param.fps));
    });

TEST(PngSequenceExact, ThirtyFpsForOneSecondIsThirtyOneFiles) {
  const Model model = testing::paper_like_model(1.0);
  RenderOptions options;
  options.out_dir = testing::fresh_directory("out");
  options.png = true;
  options.width = 64;
  options.height = 48;
  options.margin_pixels = 4;
  FrameRecorder recorder(model, options);
  testing::drive(recorder, model, 1e-3, 1000);
  EXPECT_EQ(listing(options.out_dir / "frames").size(), 31u);
  EXPECT_FALSE(std::filesystem::exists(options.out_dir / "frames/frame_000031.png"));
  EXPECT_TRUE(std::filesystem::exists(options.out_dir / "frames/frame_000030.png"));
}

}  // namespace
}  // namespace ptnsb::render
