#pragma once
/// The Monitor that turns a run into PNG frames and/or an MP4, off the simulation thread.
#include <memory>
#include <string>

#include "ptnsb/render/camera.hpp"
#include "ptnsb/render/frame.hpp"
#include "ptnsb/render/frame_schedule.hpp"
#include "ptnsb/render/render_options.hpp"
#include "ptnsb/sim/monitor.hpp"

namespace ptnsb::render {

/// The worker thread that draws and writes the frames (internal: render/async_frame_writer.hpp).
class AsyncFrameWriter;

/// Records frames of a run. Purely passive: it copies positions, headings, leader, errors and new
/// contact points out of each due snapshot and never writes to the model or state, so a run gives
/// the same results with or without it.
///
/// Usage from the app:
///
///     render::RenderOptions options;
///     options.out_dir = run_dir;  options.video = true;  // and/or options.png = true
///     options.leader_path = sampled_leader_path;          // for the fitted camera
///     render::FrameRecorder recorder(model, options);    // throws RenderError on bad options
///     ... add &recorder to the run's monitors, run ...
///     if (!recorder.error().empty()) report(recorder.error());
///
/// PNG frame k (see expected_frame_count) is taken at the first snapshot (on_step, or on_end's
/// final snapshot) whose time is >= t0 + k / fps, video frame k at t0 + k / video_fps; if one step
/// passes several frame times (dt > 1/fps), that snapshot fills each of them, so the video keeps
/// simulated time. Every step between frames adds to the trails (decimated to half a pixel).
class FrameRecorder : public Monitor {
 public:
  /// Validates options (RenderError) and starts the worker (OSMesa context, ffmpeg).
  FrameRecorder(const Model& model, RenderOptions options);
  ~FrameRecorder() override;

  /// Copies the snapshot if a frame is due. Returns "" unless options.stop_run_on_error and a
  /// sink has failed.
  std::string on_step(const Snapshot& snapshot) override;
  /// Takes the last frame if due; with options.finish_on_end (the default) then finish(), else
  /// the frames still queued are drawn and written while the caller goes on.
  void on_end(const Snapshot& final_snapshot, const RunEnd& end) override;
  /// Flushes, joins the worker and finalizes the MP4; returns error(). Takes no frame after it.
  /// Idempotent.
  std::string finish();

  /// The first error of the worker ("" if none); final after finish().
  std::string error() const;
  /// PNG frames taken (frames on `fps`), or video frames when recording only the video.
  long frames_taken() const {
    return options_.png || !options_.video ? next_frame_ : next_video_frame_;
  }
  long video_frames_taken() const { return next_video_frame_; }
  long frames_written() const;
  const Camera& fixed_camera() const { return camera_; }
  std::string context_description() const;

  /// The static frame data of `model` (edges from options.edges when set, else the graph's).
  static FrameScene scene_from(const Model& model, const RenderOptions& options);
  /// The fit-mode camera: starts, leader start, leader_path (+ offsets) and extra_points.
  static Camera fit_camera(const Model& model, const RenderOptions& options);
  /// What fit_camera() shows: the box of those points (with R about the followers' and their
  /// targets) and the obstacles.
  static Bounds fit_bounds(const Model& model, const RenderOptions& options);

 private:
  void take(const Snapshot& snapshot);
  void add_trail_point(int agent, double time, const Vec2& position);

  RenderOptions options_;
  double t0_ = 0;
  Camera camera_;
  std::unique_ptr<AsyncFrameWriter> writer_;
  long next_frame_ = 0;
  long next_video_frame_ = 0;
  double trail_step_ = 0;               ///< metres: half a pixel of the camera that draws
  std::vector<Vec2> last_trail_point_;  ///< per agent (leader last), NaN before the first
  std::vector<TrailPoint> pending_trail_;
  std::size_t contacts_sent_ = 0;
  bool ended_ = false;
  bool finished_ = false;
  std::string end_error_;
};

}  // namespace ptnsb::render
