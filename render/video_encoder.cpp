#include "ptnsb/render/video_encoder.hpp"

#include <cstdio>
#include <system_error>

#include "ptnsb/base/atomic_file.hpp"
#include "ptnsb/render/render_error.hpp"

namespace ptnsb::render {

VideoEncoder::VideoEncoder(VideoSettings settings) : settings_(std::move(settings)) {
  const std::filesystem::path ffmpeg = require_program("render", "ffmpeg", "ffmpeg");
  temporary_ = temporary_path(settings_.file);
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
      // input: raw yuv420p frames on stdin (converted here, padded to even sizes), row 0 on top
      "-f", "rawvideo", "-pix_fmt", "yuv420p", "-color_range", "tv", "-colorspace", "bt470bg", "-s",
      std::to_string(even_width()) + "x" + std::to_string(even_height()), "-framerate", rate, "-i",
      "-",
      // output: H.264, moov atom first
      "-c:v", "libx264", "-preset", settings_.preset, "-crf", std::to_string(settings_.crf),
      "-pix_fmt", "yuv420p", "-r", rate, "-movflags", "+faststart", "-f", "mp4",
      temporary_.string()};
  ffmpeg_ = std::make_unique<ChildProcess>(ffmpeg, arguments, log_, true);
}

VideoEncoder::~VideoEncoder() {
  if (!finished_ && ffmpeg_) {
    ffmpeg_->wait();
    std::error_code ec;
    std::filesystem::remove(temporary_, ec);
  }
}

// RGBA -> yuv420p, BT.601 limited range (what ffmpeg's own conversion produces by default), with
// the 2x2 chroma average. Doing it here sends ffmpeg 1.5 instead of 4 bytes per pixel and spares it
// the conversion: measured on 1280x720, ffmpeg encodes yuv420p input about 1.8x faster than RGBA.
// Odd sizes are padded to even with black, as yuv420p needs.
void VideoEncoder::convert(const std::uint8_t* rgba) {
  const int w = settings_.width, h = settings_.height, W = even_width(), H = even_height();
  // Every byte is written below: no clearing (the buffer keeps its size from frame to frame).
  yuv_.resize(static_cast<std::size_t>(W) * H * 3 / 2);
  std::uint8_t* y_plane = yuv_.data();
  std::uint8_t* u_plane = y_plane + static_cast<std::size_t>(W) * H;
  std::uint8_t* v_plane = u_plane + static_cast<std::size_t>(W / 2) * (H / 2);
  if (w == W && h == H) {
    // Even sizes (the usual case): plain loops the compiler vectorizes, luma per row, then chroma
    // per two rows; the same integer arithmetic as the padded case below.
    for (int y = 0; y < H; ++y) {
      const std::uint8_t* row = rgba + static_cast<std::size_t>(y) * w * 4;
      std::uint8_t* out = y_plane + static_cast<std::size_t>(y) * W;
      for (int x = 0; x < W; ++x) {
        const int r = row[4 * x], g = row[4 * x + 1], b = row[4 * x + 2];
        out[x] = static_cast<std::uint8_t>(((66 * r + 129 * g + 25 * b + 128) >> 8) + 16);
      }
    }
    for (int y = 0; y < H; y += 2) {
      const std::uint8_t* row0 = rgba + static_cast<std::size_t>(y) * w * 4;
      const std::uint8_t* row1 = row0 + static_cast<std::size_t>(w) * 4;
      std::uint8_t* u = u_plane + static_cast<std::size_t>(y / 2) * (W / 2);
      std::uint8_t* v = v_plane + static_cast<std::size_t>(y / 2) * (W / 2);
      for (int x = 0; x < W / 2; ++x) {
        // + 2: rounding of the 2x2 average
        const int r = (row0[8 * x] + row0[8 * x + 4] + row1[8 * x] + row1[8 * x + 4] + 2) >> 2;
        const int g =
            (row0[8 * x + 1] + row0[8 * x + 5] + row1[8 * x + 1] + row1[8 * x + 5] + 2) >> 2;
        const int b =
            (row0[8 * x + 2] + row0[8 * x + 6] + row1[8 * x + 2] + row1[8 * x + 6] + 2) >> 2;
        u[x] = static_cast<std::uint8_t>(((-38 * r - 74 * g + 112 * b + 128) >> 8) + 128);
        v[x] = static_cast<std::uint8_t>(((112 * r - 94 * g - 18 * b + 128) >> 8) + 128);
      }
    }
    return;
  }
  auto pixel = [&](int x, int y, int c) -> int {
    if (x >= w || y >= h) return 0;  // padding: black
    return rgba[(static_cast<std::size_t>(y) * w + x) * 4 + c];
  };
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const int r = pixel(x, y, 0), g = pixel(x, y, 1), b = pixel(x, y, 2);
      y_plane[static_cast<std::size_t>(y) * W + x] =
          static_cast<std::uint8_t>(((66 * r + 129 * g + 25 * b + 128) >> 8) + 16);
    }
  }
  for (int y = 0; y < H / 2; ++y) {
    for (int x = 0; x < W / 2; ++x) {
      int r = 0, g = 0, b = 0;
      for (int k = 0; k < 4; ++k) {
        r += pixel(2 * x + (k & 1), 2 * y + (k >> 1), 0);
        g += pixel(2 * x + (k & 1), 2 * y + (k >> 1), 1);
        b += pixel(2 * x + (k & 1), 2 * y + (k >> 1), 2);
      }
      r = (r + 2) / 4;
      g = (g + 2) / 4;
      b = (b + 2) / 4;
      const std::size_t at = static_cast<std::size_t>(y) * (W / 2) + x;
      u_plane[at] = static_cast<std::uint8_t>(((-38 * r - 74 * g + 112 * b + 128) >> 8) + 128);
      v_plane[at] = static_cast<std::uint8_t>(((112 * r - 94 * g - 18 * b + 128) >> 8) + 128);
    }
  }
}

void VideoEncoder::write(const std::uint8_t* rgba) {
  convert(rgba);
  if (!ffmpeg_->write_all(yuv_.data(), yuv_.size())) {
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
  if (const std::string error = rename_into_place(temporary_, settings_.file); !error.empty()) {
    throw RenderError("render: " + error);
  }
  std::filesystem::remove(log_, ec);
}

}  // namespace ptnsb::render
