#include "ptnsb/render/video_encoder.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "ptnsb/base/output_directory.hpp"
#include "ptnsb/render/render_error.hpp"

namespace ptnsb::render {

// ffmpeg 5.1 exits 0 when it cannot write the index (a disk that fills at the end: "Error writing
// trailer"); the file it leaves starts as a video and plays as nothing.
std::string mp4_file_problem(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (!in || ec) return "it cannot be read";
  if (size == 0) return "it is empty";
  bool has_index = false, has_frames = false;
  std::uintmax_t at = 0;
  for (int box = 0; at < size; ++box) {
    unsigned char header[16];
    in.seekg(static_cast<std::streamoff>(at));
    if (size - at < 8 || !in.read(reinterpret_cast<char*>(header), 8))
      return "it ends inside a box header at byte " + std::to_string(at);
    std::uintmax_t length = (std::uintmax_t{header[0]} << 24) | (std::uintmax_t{header[1]} << 16) |
                            (std::uintmax_t{header[2]} << 8) | header[3];
    const std::string type(reinterpret_cast<const char*>(header + 4), 4);
    if (length == 1) {  // a 64-bit size follows
      if (size - at < 16 || !in.read(reinterpret_cast<char*>(header + 8), 8))
        return "it ends inside the size of box '" + type + "'";
      length = 0;
      for (int k = 8; k < 16; ++k) length = (length << 8) | header[k];
    } else if (length == 0) {  // the box runs to the end of the file
      length = size - at;
    }
    if (box == 0 && type != "ftyp") return "it does not start with an 'ftyp' box";
    if (length < 8 || length > size - at)
      return "box '" + type + "' at byte " + std::to_string(at) + " claims " +
             std::to_string(length) + " bytes, " + std::to_string(size - at) + " are left";
    has_index = has_index || type == "moov";
    has_frames = has_frames || type == "mdat";
    at += length;
  }
  if (!has_frames) return "it has no frames ('mdat' box)";
  if (!has_index) return "it has no index ('moov' box: \"moov atom not found\")";
  return {};
}

VideoEncoder::VideoEncoder(VideoSettings settings) : settings_(std::move(settings)) {
  const std::filesystem::path ffmpeg = require_program("render", "ffmpeg", "ffmpeg");
  std::filesystem::path folder = settings_.file.parent_path();
  if (folder.empty()) folder = ".";
  // The run folder may come from someone else (base/output_directory.hpp): ffmpeg writes the
  // video and its log by name in a folder made here for it, and finish() renames the video into
  // place, replacing a planted link instead of writing through it.
  try {
    ensure_output_directory(folder, "render");
    work_ = std::make_unique<PrivateDirectory>(folder, "video");
  } catch (const std::runtime_error& e) {
    throw RenderError(std::string("render: ") + e.what());
  }
  temporary_ = *work_ / settings_.file.filename().string();
  log_ = settings_.file;
  log_ += ".log";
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
      settings_.file.filename().string()};
  ffmpeg_ =
      std::make_unique<ChildProcess>(ffmpeg, arguments, *work_ / "ffmpeg.log", true, work_->path());
}

VideoEncoder::~VideoEncoder() {
  // Without finish(): ffmpeg is stopped and its folder, the partial video in it, removed.
  if (!finished_ && ffmpeg_) ffmpeg_->wait();
}

std::string VideoEncoder::fail(const std::string& what) {
  finished_ = true;
  // The log is kept beside the video's name for the user to read; the partial file goes with
  // the private folder.
  std::error_code ec;
  std::filesystem::remove(log_, ec);  // an earlier run's; a link is removed, not followed
  const bool kept = work_->move_out("ffmpeg.log", log_).empty();
  return "render: " + what + (kept ? " (log: " + log_.string() + ")" : std::string());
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
    throw RenderError(fail("ffmpeg stopped accepting frames after " + std::to_string(frames_) +
                           " (" + ffmpeg_->last_error() + ", exit status " +
                           std::to_string(status) + "): " + ffmpeg_->log_tail()));
  }
  ++frames_;
}

void VideoEncoder::finish() {
  if (finished_) return;
  const int status = ffmpeg_->wait();
  if (status != 0) {
    throw RenderError(fail("ffmpeg failed with exit status " + std::to_string(status) +
                           " writing " + settings_.file.string() + ": " + ffmpeg_->log_tail()));
  }
  // Its exit status is not enough: at -loglevel error anything in the log is an error ffmpeg
  // reported and survived, and the file must be a whole MP4.
  if (const std::string said = ffmpeg_->log_tail(); !said.empty()) {
    throw RenderError(fail("ffmpeg exited 0 but reported an error writing " +
                           settings_.file.string() + ": " + said));
  }
  if (const std::string problem = mp4_file_problem(temporary_); !problem.empty()) {
    throw RenderError(fail("ffmpeg exited 0 but " + settings_.file.string() +
                           " is not a complete MP4: " + problem));
  }
  finished_ = true;
  if (const std::string error = work_->move_out(temporary_.filename().string(), settings_.file);
      !error.empty()) {
    throw RenderError("render: " + error);
  }
  std::error_code ec;
  std::filesystem::remove(log_, ec);  // an earlier failure's log
}

}  // namespace ptnsb::render
