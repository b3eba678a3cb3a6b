#pragma once
/// What `ptnsb run` renders besides its CSV and JSON: the video, PNG frames and the figures.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "ptnsb/sim/monitor.hpp"

namespace ptnsb::app {

/// The decisions for one run, made before anything is written.
struct RenderPlan {
  bool video = false, frames = false, figures = false;
  long frame_count = 0;            ///< frames drawn when video or frames is set: duration x fps + 1
  std::vector<std::string> notes;  ///< why an automatic output is off, for stderr
};

/// Frames a run may draw: frames/ numbers them frame_000000 to frame_999999, and a million frames
/// take about two hours to encode at the measured 133 frames/s (9 hours of video at 30 fps).
inline constexpr long kMaxFrames = 1000000;

/// Resolves Output::automatic (on for scenes of at most kMaxFollowersToDraw followers whose tool
/// is installed) and checks the options; throws std::invalid_argument naming what is wrong (an
/// explicitly requested output whose program is missing, a bad size or fps, more than kMaxFrames
/// frames).
RenderPlan plan_render(const RunCommand& command, const Model& model, bool have_trajectory);

/// The video/frame recorder for the plan (nullptr when neither is wanted). Throws on failure to
/// start (no OpenGL context, ffmpeg cannot start).
std::unique_ptr<Monitor> make_frame_recorder(const RunCommand& command, const Model& model,
                                             const std::filesystem::path& out,
                                             const RenderPlan& plan);
/// The recorder's first error ("" if none or no recorder).
std::string frame_recorder_error(const Monitor* recorder);

/// Figures 2-5 into out/figures; returns "" or the error.
std::string make_run_figures(const std::filesystem::path& out);

/// Followers above which nothing is drawn automatically (a frame or figure of thousands of
/// followers is slow to make and unreadable).
inline constexpr int kMaxFollowersToDraw = 200;

}  // namespace ptnsb::app
