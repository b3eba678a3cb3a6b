#pragma once
/// What a run renders besides its CSV and JSON: the video, PNG frames and the figures. The plan
/// is made before anything is written (a missing ffmpeg or render module refuses the run then);
/// the frames are drawn by the render module (render/render_loader.hpp), loaded only when a frame
/// is asked for, so that a headless run never loads OSMesa.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "ptnsb/model/model.hpp"
#include "ptnsb/render/render_options.hpp"
#include "ptnsb/sim/monitor.hpp"

namespace ptnsb::workflow {

/// Whether an output is made: by default (`automatic`) when the scene is small enough for it to be
/// useful and its tool (ffmpeg, gnuplot) is installed; `on` insists (and fails without the tool).
enum class Output { automatic, on, off };

/// What the caller asks to be drawn (`ptnsb run`'s options).
struct RenderRequest {
  Output video = Output::automatic;    ///< DIR/video.mp4
  Output figures = Output::automatic;  ///< DIR/figures/fig{2,3,4,5}_*.{png,svg}
  bool frames = false;                 ///< DIR/frames/frame_000000.png, ...
  Output viewer = Output::automatic;   ///< DIR/viewer.html (workflow/viewer.hpp): on by default
  double fps = 30;                     ///< PNG frames (--frames) per simulated second
  double video_fps = 30;  ///< the video's frames per simulated second (its rate: real time)
  bool axes = false;      ///< a grid in metres with coordinates on the frames (--axes)
  int width = 1280, height = 720;
  render::CameraMode camera = render::CameraMode::fit;
  std::string title;  ///< the frames' overlay: the scene and its overrides
  /// --way: the follower (its name, or its number from 1) whose planned way the frames and the
  /// video draw (render::RenderOptions::way_follower); "" none.
  std::string way;
  /// The recorder's on_end does not wait for the video: finish_frame_recorder() does, so that the
  /// figures are made while it is finished (`ptnsb run`, through finish_run_folder).
  bool finish_later = false;
};

/// The decisions for one run, made before anything is written.
struct RenderPlan {
  bool video = false, frames = false, figures = false;
  bool viewer = false;  ///< needs trajectory.csv; no tool, no renderer
  /// Frames drawn when video or frames is set: duration x fps + 1 PNGs, duration x video_fps + 1
  /// video frames; the larger of the two.
  long frame_count = 0;
  std::vector<std::string> notes;  ///< why an automatic output is off, for stderr
};

/// Frames a run may draw: frames/ numbers them frame_000000 to frame_999999, and a million frames
/// take about two hours to encode at the measured 133 frames/s (9 hours of video at 30 fps).
inline constexpr long kMaxFrames = 1000000;

/// Followers above which nothing is drawn automatically (a frame or figure of thousands of
/// followers is slow to make and unreadable).
inline constexpr int kMaxFollowersToDraw = 200;

/// Resolves Output::automatic (on for scenes of at most kMaxFollowersToDraw followers whose tool
/// is installed) and checks the options; when frames are planned, loads the render module. Throws
/// std::invalid_argument naming what is wrong (an explicitly requested output whose program is
/// missing, a bad size or fps, more than kMaxFrames frames, no usable render module).
RenderPlan plan_render(const RenderRequest& request, const Model& model, bool have_trajectory);

/// request.way's follower (0-based): the one of that name, else of that number from 1; -1 when
/// request.way is "". Throws std::invalid_argument naming the scene's followers otherwise.
int way_follower(const RenderRequest& request, const Model& model);

/// The video/frame recorder for the plan (nullptr when neither is wanted). The fitted camera
/// contains `leader_path` (the leader's recorded positions, when redrawing a run folder), or the
/// leader's path integrated from the model when it is empty. Throws on failure to start (no
/// OpenGL context, ffmpeg cannot start).
std::unique_ptr<Monitor> make_frame_recorder(const RenderRequest& request, const Model& model,
                                             const std::filesystem::path& out,
                                             const RenderPlan& plan,
                                             std::vector<Vec2> leader_path = {});
/// The recorder's first error ("" if none or no recorder).
std::string frame_recorder_error(const Monitor* recorder);
/// Waits for the recorder's queued frames and its video (nothing without a recorder); returns its
/// first error ("" if none).
std::string finish_frame_recorder(Monitor* recorder);

/// Figures 2-5 into out/figures from out/trajectory.csv and summary.json; returns "" or the error.
std::string make_run_figures(const std::filesystem::path& out);

}  // namespace ptnsb::workflow
