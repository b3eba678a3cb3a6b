#pragma once
/// Everything that configures a recording: outputs, image size, frame rate, camera, decorations.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ptnsb/base/enum_names.hpp"
#include "ptnsb/model/graph.hpp"
#include "ptnsb/model/types.hpp"

namespace ptnsb::render {

/// How the view is chosen.
enum class CameraMode {
  fit,     ///< one fixed view for the whole run, fitted before the run (see RenderOptions)
  follow,  ///< centred on the formation (leader + mean offset) each frame, fixed zoom
};
inline constexpr EnumName<CameraMode> kCameraModeNames[] = {{CameraMode::fit, "fit"},
                                                            {CameraMode::follow, "follow"}};
inline std::span<const EnumName<CameraMode>> enum_names(CameraMode) {
  return kCameraModeNames;
}

/// Options of a FrameRecorder, Box2D-style: every field has a usable default. Frames are taken on
/// simulated time: PNG frame k shows the first snapshot whose time is >= t0 + k / fps, video frame
/// k the first whose time is >= t0 + k / video_fps.
struct RenderOptions {
  std::filesystem::path out_dir;  ///< PNGs go to out_dir/frames/, the video to out_dir/video_file
  bool png = false;               ///< write out_dir/frames/frame_000000.png, ...
  bool video = false;             ///< pipe frames into ffmpeg to write an H.264 MP4
  int width = 1280;               ///< pixels, 16..8192
  int height = 720;               ///< pixels, 16..8192
  double fps = 30;                ///< PNG frames per simulated second, (0, 1000]
  /// The video's frames per simulated second, also the file's frame rate, so that video time is
  /// simulated time whatever `fps` the PNG frames use; (0, 1000].
  double video_fps = 30;
  CameraMode camera = CameraMode::fit;

  /// Fit mode: points the leader is expected to visit (e.g. its path sampled from u_L before the
  /// run). The view contains each of them and, around each, the formation (point + every offset).
  std::vector<Vec2> leader_path;
  /// Fit mode: further world points the view must contain.
  std::vector<Vec2> extra_points;
  /// Free border around the fitted box, in pixels.
  double margin_pixels = 24;
  /// Follow mode: metres shown along the shorter image side; 0 = three times the formation size.
  double follow_span = 0;

  /// Length of the fading trails, >= 0 (0: no trails). Trails are fed on every simulation step
  /// and decimated to half a pixel, so they keep the simulation's resolution at any fps.
  double trail_seconds = 2;
  bool show_activation_rings = true;  ///< faint ring of radius R around each follower
  bool show_edges = true;             ///< directed communication edges sender -> receiver
  bool show_scale_bar = true;         ///< a bar of 1, 2 or 5 x 10^k metres, bottom left
  bool show_axes = false;             ///< a light grid in metres with its coordinates labelled
  /// Edges to draw; when unset, the model's graph edges (model.graph.edges()) are drawn.
  std::optional<std::vector<Edge>> edges;
  std::string title;  ///< first overlay line; empty: the model's name
  /// A follower (0-based) whose planned way the frames draw: a dashed line in its colour from it
  /// through the corners still ahead of it to its target, at every frame where the way-finding
  /// layer steers it along one (docs/obstacles.md); -1: none. At most the model's follower count.
  int way_follower = -1;

  /// Multisample anti-aliasing samples; 0 (default) uses the mesh's 1-pixel alpha fringe instead,
  /// which looks alike and is ~5x cheaper on llvmpipe. Falls back to 0 if refused.
  int msaa_samples = 0;
  /// Memory the frames waiting to be drawn may take (their copied positions, trails and contacts:
  /// about 2 kB a frame on the paper's scene), 1 MB..4 GB. The simulation waits only when it is
  /// full, so drawing does not slow the run down; at least one frame is always queued.
  std::size_t queue_bytes = std::size_t{64} << 20;
  int png_compression_level = 1;  ///< zlib level 1..9 (1: fastest, ~9 ms per 1280x720 frame)
  int png_threads = 2;            ///< PNG encoder threads, 1..16 (files are still written in order)

  std::string video_file = "video.mp4";    ///< name inside out_dir
  std::string video_preset = "ultrafast";  ///< x264 preset (ultrafast: ~1.7x veryfast speed)
  int video_crf = 23;                      ///< x264 constant rate factor, 0..51

  /// When true, a failed sink (disk full, ffmpeg died) makes on_step return the error, which
  /// stops the run; by default the run goes on and the error is reported by error().
  bool stop_run_on_error = false;
  /// When true (default), on_end waits until the last frame is written and the video finalized.
  /// When false, on_end only queues the last frame and FrameRecorder::finish() waits, so that the
  /// caller may do other work (the figures) while the video is finished.
  bool finish_on_end = true;
};

/// Throws RenderError naming the first invalid field, what was expected and what was given,
/// e.g. "render: width must be between 16 and 8192, got 0". Also checks that ffmpeg is on PATH
/// when `video` is set.
void validate(const RenderOptions& options);

}  // namespace ptnsb::render
