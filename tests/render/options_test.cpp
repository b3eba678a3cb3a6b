#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "ptnsb/render/external_program.hpp"
#include "ptnsb/render/render_error.hpp"
#include "ptnsb/render/render_options.hpp"

namespace ptnsb::render {
namespace {

std::string message_of(const RenderOptions& options) {
  try {
    validate(options);
  } catch (const RenderError& e) {
    return e.what();
  }
  return "";
}

TEST(RenderOptions, DefaultsAreValid) {
  EXPECT_EQ(message_of(RenderOptions{}), "");
}

TEST(RenderOptions, InvalidFieldsAreNamedWithTheValue) {
  RenderOptions options;
  options.width = 0;
  EXPECT_EQ(message_of(options), "render: width must be between 16 and 8192, got 0");
  options = {};
  options.height = 9000;
  EXPECT_EQ(message_of(options), "render: height must be between 16 and 8192, got 9000");
  options = {};
  options.fps = 0;
  EXPECT_NE(message_of(options).find("fps must be in (0, 1000]"), std::string::npos);
  options = {};
  options.queue_bytes = 1000;
  EXPECT_NE(message_of(options).find("queue_bytes"), std::string::npos);
  options = {};
  options.png = true;  // no out_dir
  EXPECT_NE(message_of(options).find("out_dir must be set"), std::string::npos);
}

/// Runs `body` with PATH pointing at an empty directory, then restores PATH.
template <typename Body>
void without_programs(Body body) {
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  setenv("PATH", "/nonexistent-ptnsb-path", 1);
  body();
  setenv("PATH", saved.c_str(), 1);
}

TEST(RenderOptions, MissingFfmpegIsReportedWithItsDebianPackage) {
  RenderOptions options;
  options.video = true;
  options.out_dir = "/tmp";
  std::string message;
  without_programs([&] { message = message_of(options); });
  EXPECT_NE(message.find("program 'ffmpeg' not found on PATH"), std::string::npos) << message;
  EXPECT_NE(message.find("Debian package 'ffmpeg'"), std::string::npos) << message;
}

TEST(ExternalProgram, FindsProgramsOnPath) {
  EXPECT_FALSE(find_program("sh").empty());
  EXPECT_TRUE(find_program("no-such-program-ptnsb").empty());
}

}  // namespace
}  // namespace ptnsb::render
