#include "ptnsb/render/video_encoder.hpp"

#include <cstdio>
#include <system_error>

#include "ptnsb/render/render_error.hpp"

namespace ptnsb::render {

VideoEncoder::VideoEncoder(VideoSettings settings) : settings_(std::move(settings)) {
  const std::filesystem::path ffmpeg = require_program("render", "ffmpeg", "ffmpeg");
  temporary_ = settings_.file;
  temporary_ += ".tmp";
  log_ = settings_.file;
  log_ += ".log";
  std::error_code ec;
  if (settings_.file.has_parent_path())
    std::filesystem::create_directories(settings_.file.parent_path(), ec);
  if (ec)
    throw RenderError("render: cannot create directory " + settings_.file.parent_path().string() +
                      ": " + ec.message());
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.9g", settings_.fps);
  const std::vector<std::string> arguments = {
      "-hide_banner", "-nostats", "-loglevel", "error", "-y",
      // input: raw RGBA frames on stdin, row 0 on top
      "-f", "rawvideo", "-pix_fmt", "rgba", "-s",
      std::to_string(settings_.width) + "x" + std::to_string(settings_.height), "-framerate", rate,
      "-i", "-",
      // output: H.264, yuv420p (needs even sizes), moov atom first
      "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-preset", settings_.preset,
      "-crf", std::to_string(settings_.crf), "-pix_fmt", "yuv420p", "-r", rate, "-movflags",
      "+faststart", "-f", "mp4", temporary_.string()};
  ffmpeg_ = std::make_unique<ChildProcess>(ffmpeg, arguments, log_, true);
}

VideoEncoder::~VideoEncoder() {
  if (!finished_ && ffmpeg_) {
    ffmpeg_->wait();
    std::error_code ec;
    std::filesystem::remove(temporary_, ec);
  }
}

void VideoEncoder::write(const std::uint8_t* rgba) {
  const std::size_t size =
      static_cast<std::size_t>(settings_.width) * static_cast<std::size_t>(settings_.height) * 4;
  if (!ffmpeg_->write_all(rgba, size)) {
    const int status = ffmpeg_->wait();
    finished_ = true;
    std::error_code ec;
    std::filesystem::remove(temporary_, ec);
    throw RenderError("render: ffmpeg stopped accepting frames after " + std::to_string(frames_) +
                      " (" + ffmpeg_->last_error() + ", exit status " + std::to_string(status) +
                      "): " + ffmpeg_->log_tail());
  }
  ++frames_;
}

void VideoEncoder::finish() {
  if (finished_) return;
  finished_ = true;
  const int status = ffmpeg_->wait();
  std::error_code ec;
  if (status != 0) {
    std::filesystem::remove(temporary_, ec);
    throw RenderError("render: ffmpeg failed with exit status " + std::to_string(status) +
                      " writing " + settings_.file.string() + ": " + ffmpeg_->log_tail() +
                      " (log: " + log_.string() + ")");
  }
  std::filesystem::rename(temporary_, settings_.file, ec);
  if (ec)
    throw RenderError("render: cannot rename " + temporary_.string() + " to " +
                      settings_.file.string() + ": " + ec.message());
  std::filesystem::remove(log_, ec);
}

}  // namespace ptnsb::render
