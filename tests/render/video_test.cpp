// MP4 output: ffprobe must count the expected frames at the requested rate and duration.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ptnsb/render/external_program.hpp"
#include "render_test_support.hpp"

namespace ptnsb::render {
namespace {

/// ffprobe's JSON for the first video stream, frames counted by decoding.
nlohmann::json probe(const std::filesystem::path& file) {
  const std::filesystem::path ffprobe = find_program("ffprobe");
  if (ffprobe.empty()) {
    ADD_FAILURE() << "ffprobe not found on PATH: install the Debian package 'ffmpeg'";
    return {};
  }
  const std::string command = ffprobe.string() +
                              " -v error -count_frames -select_streams v:0 -show_entries "
                              "stream=codec_name,pix_fmt,width,height,nb_read_frames,r_frame_rate"
                              " -show_entries format=duration -of json '" +
                              file.string() + "'";
  FILE* pipe = popen(command.c_str(), "r");
  std::string text;
  char buffer[4096];
  while (pipe && std::fgets(buffer, sizeof buffer, pipe)) text += buffer;
  const int status = pipe ? pclose(pipe) : -1;
  if (status != 0) {
    ADD_FAILURE() << "ffprobe failed (" << status << ") on " << file << ": " << text;
    return {};
  }
  return nlohmann::json::parse(text);
}

void record_video(const std::filesystem::path& dir, int width, int height, double fps,
                  double duration, RenderOptions options = {}) {
  const Model model = testing::paper_like_model(duration);
  options.out_dir = dir;
  options.video = true;
  options.width = width;
  options.height = height;
  options.fps = fps;
  FrameRecorder recorder(model, options);
  testing::drive(recorder, model, 0.01, std::lround(duration / 0.01));
  ASSERT_EQ(recorder.error(), "");
  EXPECT_EQ(recorder.frames_written(), expected_frame_count(duration, fps));
}

TEST(Video, Mp4HasTheExpectedFramesRateAndDuration) {
  ASSERT_FALSE(find_program("ffmpeg").empty()) << "install the Debian package 'ffmpeg'";
  const auto dir = testing::fresh_directory("out");
  record_video(dir, 320, 240, 30, 2.0);
  ASSERT_TRUE(std::filesystem::exists(dir / "video.mp4"));
  EXPECT_FALSE(std::filesystem::exists(dir / "video.mp4.tmp"));
  const nlohmann::json info = probe(dir / "video.mp4");
  ASSERT_TRUE(info.contains("streams") && !info["streams"].empty()) << info.dump();
  const auto& stream = info["streams"][0];
  EXPECT_EQ(stream["codec_name"], "h264");
  EXPECT_EQ(stream["pix_fmt"], "yuv420p");
  EXPECT_EQ(stream["width"], 320);
  EXPECT_EQ(stream["height"], 240);
  EXPECT_EQ(stream["r_frame_rate"], "30/1");
  EXPECT_EQ(std::stol(stream["nb_read_frames"].get<std::string>()), 61);  // 2 s * 30 + 1
  EXPECT_NEAR(std::stod(info["format"]["duration"].get<std::string>()), 61.0 / 30.0, 0.02);
}

TEST(Video, OddSizesArePaddedToEven) {
  const auto dir = testing::fresh_directory("out");
  record_video(dir, 161, 121, 25, 0.4);
  const nlohmann::json info = probe(dir / "video.mp4");
  ASSERT_TRUE(info.contains("streams") && !info["streams"].empty()) << info.dump();
  EXPECT_EQ(info["streams"][0]["width"], 162);
  EXPECT_EQ(info["streams"][0]["height"], 122);
  EXPECT_EQ(std::stol(info["streams"][0]["nb_read_frames"].get<std::string>()), 11);
}

TEST(Video, FailingFfmpegKeepsTheEarlierVideoAndSaysWhy) {
  const auto dir = testing::fresh_directory("out");
  std::ofstream(dir / "video.mp4") << "earlier video";
  const Model model = testing::paper_like_model(0.2);
  RenderOptions options;
  options.out_dir = dir;
  options.video = true;
  options.width = 64;
  options.height = 48;
  options.margin_pixels = 4;
  options.video_preset = "nosuchpreset";  // x264 refuses it
  FrameRecorder recorder(model, options);
  testing::drive(recorder, model, 0.01, 20);
  EXPECT_NE(recorder.error().find("ffmpeg"), std::string::npos) << recorder.error();
  std::ifstream in(dir / "video.mp4");
  std::stringstream content;
  content << in.rdbuf();
  EXPECT_EQ(content.str(), "earlier video");
  EXPECT_FALSE(std::filesystem::exists(dir / "video.mp4.tmp"));
}

}  // namespace
}  // namespace ptnsb::render
