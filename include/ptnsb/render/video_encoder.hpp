#pragma once
/// H.264 MP4 output through an ffmpeg child process fed raw RGBA frames on a pipe.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "ptnsb/base/output_directory.hpp"
#include "ptnsb/render/external_program.hpp"

namespace ptnsb::render {

struct VideoSettings {
  std::filesystem::path file;  ///< final name, e.g. run/video.mp4
  int width = 1280, height = 720;
  double fps = 30;                   ///< the file's frame rate: video time = simulated time
  std::string preset = "ultrafast";  ///< x264 preset
  int crf = 23;
};

/// Why `file` is not a complete MP4 ("" if it is): its top-level boxes must chain from the first
/// byte to the last, start with `ftyp` and hold the frames (`mdat`) and the index (`moov`).
std::string mp4_file_problem(const std::filesystem::path& file);

/// Converts each RGBA frame to yuv420p (BT.601, limited range; odd sizes padded to even with
/// black) and pipes it to `ffmpeg -f rawvideo -pix_fmt yuv420p -s WxH -r fps -i - -c:v libx264
/// -movflags +faststart -f mp4 FILE.tmp`.
/// ffmpeg writes in a folder made for it beside FILE (`.ptnsb-video-XXXXXX`,
/// base/output_directory.hpp). finish() closes the pipe, checks ffmpeg's exit status, its log
/// (empty at -loglevel error unless it reported an error) and the file's MP4 boxes (the index
/// included), and renames the video to FILE, replacing a link there, never following it. On any
/// failure an earlier FILE is left untouched and ffmpeg's messages are kept in FILE.log.
class VideoEncoder {
 public:
  /// Throws RenderError if ffmpeg is not on PATH or cannot be started.
  explicit VideoEncoder(VideoSettings settings);
  ~VideoEncoder();  ///< without finish(): stops ffmpeg and removes the partial file
  /// Throws RenderError if ffmpeg has stopped reading (its log is quoted).
  void write(const std::uint8_t* rgba);
  /// Throws RenderError if ffmpeg fails.
  void finish();
  long frames_written() const { return frames_; }

 private:
  int even_width() const { return settings_.width + (settings_.width & 1); }
  int even_height() const { return settings_.height + (settings_.height & 1); }
  void convert(const std::uint8_t* rgba);
  std::vector<std::uint8_t> yuv_;
  VideoSettings settings_;
  /// Marks the encoder finished, keeps ffmpeg's log as FILE.log and returns the message.
  std::string fail(const std::string& what);
  std::filesystem::path temporary_, log_;  ///< the video in work_, and FILE.log
  std::unique_ptr<PrivateDirectory> work_;
  std::unique_ptr<ChildProcess> ffmpeg_;
  long frames_ = 0;
  bool finished_ = false;
};

}  // namespace ptnsb::render
