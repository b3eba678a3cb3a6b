#include "ptnsb/render/render_options.hpp"

#include <cmath>
#include <sstream>

#include "ptnsb/render/external_program.hpp"
#include "ptnsb/render/render_error.hpp"

namespace ptnsb::render {
namespace {

template <typename T>
void check_range(const char* field, T value, T low, T high) {
  if (!(value >= low && value <= high)) {
    std::ostringstream message;
    message << "render: " << field << " must be between " << low << " and " << high << ", got "
            << value;
    throw RenderError(message.str());
  }
}

}  // namespace

void validate(const RenderOptions& options) {
  check_range("width", options.width, 16, 8192);
  check_range("height", options.height, 16, 8192);
  if (!(options.fps > 0 && options.fps <= 1000))
    throw RenderError("render: fps must be in (0, 1000], got " + std::to_string(options.fps));
  if (!(options.video_fps > 0 && options.video_fps <= 1000))
    throw RenderError("render: video_fps must be in (0, 1000], got " +
                      std::to_string(options.video_fps));
  if (!(options.trail_seconds >= 0 && std::isfinite(options.trail_seconds)))
    throw RenderError("render: trail_seconds must be a finite number >= 0, got " +
                      std::to_string(options.trail_seconds));
  if (!(options.follow_span >= 0 && std::isfinite(options.follow_span)))
    throw RenderError("render: follow_span must be >= 0 (0 = automatic), got " +
                      std::to_string(options.follow_span));
  if (!(options.margin_pixels >= 0 &&
        2 * options.margin_pixels < std::min(options.width, options.height)))
    throw RenderError("render: margin_pixels must be >= 0 and leave room for the image, got " +
                      std::to_string(options.margin_pixels));
  check_range("msaa_samples", options.msaa_samples, 0, 16);
  if (options.queue_bytes < (std::size_t{1} << 20) || options.queue_bytes > (std::size_t{4} << 30))
    throw RenderError("render: queue_bytes must be between 1 MB and 4 GB, got " +
                      std::to_string(options.queue_bytes));
  check_range("png_compression_level", options.png_compression_level, 1, 9);
  check_range("png_threads", options.png_threads, 1, 16);
  check_range("video_crf", options.video_crf, 0, 51);
  for (const Vec2& p : options.leader_path)
    if (!p.allFinite()) throw RenderError("render: leader_path contains a non-finite point");
  for (const Vec2& p : options.extra_points)
    if (!p.allFinite()) throw RenderError("render: extra_points contains a non-finite point");
  if ((options.png || options.video) && options.out_dir.empty())
    throw RenderError("render: out_dir must be set when png or video output is requested");
  if (options.video) {
    if (options.video_file.empty() || options.video_file.find('/') != std::string::npos)
      throw RenderError("render: video_file must be a plain file name, got '" + options.video_file +
                        "'");
    if (options.video_preset.empty() ||
        options.video_preset.find_first_not_of("abcdefghijklmnopqrstuvwxyz") != std::string::npos)
      throw RenderError(
          "render: video_preset must be an x264 preset name such as 'veryfast', "
          "got '" +
          options.video_preset + "'");
    require_program("render", "ffmpeg", "ffmpeg");
  }
}

}  // namespace ptnsb::render
