// MP4 output: ffprobe must count the expected frames at the requested rate and duration.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "ptnsb/render/external_program.hpp"
#include "ptnsb/render/video_encoder.hpp"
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
  options.video_fps = fps;  // the video's own rate (fps is the PNGs')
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

TEST(Video, ColoursSurviveTheConversionToYuv) {
  // Four solid quadrants; decoded back to RGB, each must be its colour within x264's loss.
  ASSERT_FALSE(find_program("ffmpeg").empty()) << "install the Debian package 'ffmpeg'";
  const std::filesystem::path dir = testing::fresh_directory("video_colours");
  const int w = 64, h = 48;
  const std::uint8_t colours[4][3] = {{230, 40, 30}, {20, 200, 60}, {30, 60, 220}, {250, 250, 240}};
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(w) * h * 4);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* c = colours[(y >= h / 2) * 2 + (x >= w / 2)];
      std::uint8_t* p = &rgba[(static_cast<std::size_t>(y) * w + x) * 4];
      p[0] = c[0], p[1] = c[1], p[2] = c[2], p[3] = 255;
    }
  }
  {
    VideoEncoder encoder({dir / "colours.mp4", w, h, 30, "ultrafast", 10});
    for (int k = 0; k < 5; ++k) encoder.write(rgba.data());
    encoder.finish();
  }
  const std::string command = find_program("ffmpeg").string() + " -v error -i '" +
                              (dir / "colours.mp4").string() +
                              "' -frames:v 1 -f rawvideo -pix_fmt rgb24 -";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3);
  const std::size_t got = std::fread(rgb.data(), 1, rgb.size(), pipe);
  ASSERT_EQ(pclose(pipe), 0);
  ASSERT_EQ(got, rgb.size());
  for (int q = 0; q < 4; ++q) {
    const int x = (q % 2) * w / 2 + w / 4, y = (q / 2) * h / 2 + h / 4;  // quadrant centres
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(rgb[(static_cast<std::size_t>(y) * w + x) * 3 + c], colours[q][c], 8)
          << "quadrant " << q << " channel " << c;
    }
  }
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

/// The names of what a video leaves behind in `dir` besides the video: its folder for ffmpeg
/// (.ptnsb-video-*) and temporaries.
std::vector<std::string> video_litter(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(".ptnsb-", 0) == 0 || entry.path().extension() == ".tmp") names.push_back(name);
  }
  return names;
}

TEST(Video, AnMp4IsCompleteOnlyWithWholeBoxesAndItsIndex) {
  const auto dir = testing::fresh_directory("mp4_boxes");
  record_video(dir, 160, 120, 10, 0.5);
  std::ifstream in(dir / "video.mp4", std::ios::binary);
  const std::string video{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_EQ(mp4_file_problem(dir / "video.mp4"), "");
  EXPECT_EQ(video_litter(dir), std::vector<std::string>{});
  const auto write = [&](const char* name, const std::string& bytes) {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    return mp4_file_problem(dir / name);
  };
  EXPECT_NE(write("empty.mp4", ""), "");
  EXPECT_NE(write("text.mp4", "not a video at all, but long enough to hold box headers"), "");
  EXPECT_NE(write("cut.mp4", video.substr(0, video.size() - 300)), "");
  EXPECT_NE(write("header_cut.mp4", video.substr(0, 36)), "");
  // The same boxes without the index: "moov atom not found" for a player.
  std::string without_index;
  for (std::size_t at = 0; at + 8 <= video.size();) {
    const auto byte = [&](std::size_t k) { return static_cast<std::uint8_t>(video[at + k]); };
    std::size_t length = (std::size_t{byte(0)} << 24) | (std::size_t{byte(1)} << 16) |
                         (std::size_t{byte(2)} << 8) | byte(3);
    if (length == 0) length = video.size() - at;
    ASSERT_GE(length, 8u);
    if (video.compare(at + 4, 4, "moov") != 0) without_index += video.substr(at, length);
    at += length;
  }
  ASSERT_LT(without_index.size(), video.size());
  EXPECT_NE(write("no_index.mp4", without_index).find("moov"), std::string::npos);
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
  EXPECT_EQ(video_litter(dir), std::vector<std::string>{});
  EXPECT_TRUE(std::filesystem::exists(dir / "video.mp4.log")) << "ffmpeg's log is kept";
}

}  // namespace
}  // namespace ptnsb::render
