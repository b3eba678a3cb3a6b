#include "workflow/render_plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "workflow/viewer.hpp"

#if PTNSB_HAVE_RENDER
#include <nlohmann/json.hpp>

#include "ptnsb/base/text_file.hpp"
#include "ptnsb/io/summary.hpp"
#include "ptnsb/render/external_program.hpp"
#include "ptnsb/render/figures.hpp"
#include "ptnsb/render/frame_schedule.hpp"
#include "ptnsb/render/render_error.hpp"
#include "render/render_loader.hpp"
#include "workflow/folder_text.hpp"
#endif

namespace fs = std::filesystem;

namespace ptnsb::workflow {
namespace {

// viewer.html is plain text drawn by the browser: it needs only trajectory.csv, and room for two
// frames and the names in its size limit.
bool plan_viewer(Output wanted, bool have_trajectory, int followers,
                 std::vector<std::string>& notes) {
  if (wanted == Output::off) return false;
  if (!have_trajectory) {
    if (wanted == Output::on) {
      throw std::invalid_argument("--viewer needs trajectory.csv: drop --no-trajectory");
    }
    return false;
  }
  if (followers > kMaxViewerFollowers) {
    const std::string why = "viewer.html holds at most " + std::to_string(kMaxViewerFollowers) +
                            " followers (" + std::to_string(followers) + " here)";
    if (wanted == Output::on) throw std::invalid_argument("--viewer: " + why);
    notes.push_back("no viewer: " + why);
    return false;
  }
  return true;
}

}  // namespace

int way_follower(const RenderRequest& c, const Model& model) {
  if (c.way.empty()) return -1;
  for (int i = 0; i < model.follower_count(); ++i) {
    if (model.followers[static_cast<std::size_t>(i)].name == c.way) return i;
  }
  char* end = nullptr;
  const long number = std::strtol(c.way.c_str(), &end, 10);
  if (*end == '\0' && number >= 1 && number <= model.follower_count()) {
    return static_cast<int>(number - 1);
  }
  throw std::invalid_argument("--way: no follower '" + c.way + "' in the scene '" + model.name +
                              "'; expected a follower's name or its number, 1 to " +
                              std::to_string(model.follower_count()));
}

#if PTNSB_HAVE_RENDER
namespace {

// The leader's path over the run, integrated as the run does (p_L += dt u_L(t)), with at most
// ~4000 samples: the fitted camera must contain it.
std::vector<Vec2> sample_leader_path(const Model& model) {
  const long steps = model.step_count();
  const long stride = std::max(1L, steps / 4000);
  std::vector<Vec2> path;
  Vec2 leader = model.leader_start;
  path.push_back(leader);
  for (long k = 0; k < steps; k += stride) {
    const double t = model.time_at(k);
    const long span = std::min(stride, steps - k);
    if (model.leader_path) {
      leader = model.leader_path->position(model.time_at(k + span));  // the recorded path
    } else {
      leader += static_cast<double>(span) * model.dt * model.leader_velocity(t);
    }
    path.push_back(leader);
  }
  return path;
}

// The recorder's options for `plan`: the one place they are made from the request, so that the
// options checked while planning are the ones the recorder gets. The renderer's default border
// is shrunk on frames so small that it would leave no image (it must stay below half the shorter
// side): every size from 16 pixels on can be drawn.
render::RenderOptions frame_options(const RenderRequest& c, const Model& model,
                                    const std::filesystem::path& out, bool video, bool png) {
  render::RenderOptions o;
  o.way_follower = way_follower(c, model);
  o.out_dir = out;
  o.video = video;
  o.png = png;
  o.width = c.width;
  o.height = c.height;
  o.fps = c.fps;
  o.video_fps = c.video_fps;
  o.show_axes = c.axes;
  o.margin_pixels =
      std::min(render::RenderOptions{}.margin_pixels, std::min(c.width, c.height) / 4.0);
  o.camera = c.camera;
  o.title = c.title;
  o.finish_on_end = !c.finish_later;
  return o;
}

// One drawn output's decision: whether it was asked for, and what it needs.
struct OutputDecision {
  Output wanted = Output::automatic;
  bool small_enough = true;  ///< at most kMaxFollowersToDraw followers
  std::string what;          ///< "video", "figures": the output and its flag
  std::string tool;          ///< the program it needs
  std::string package;       ///< the Debian package of the program
  int followers = 0;
};

bool decide(const OutputDecision& d, std::vector<std::string>& notes) {
  if (d.wanted == Output::off) return false;
  if (render::find_program(d.tool).empty()) {
    if (d.wanted == Output::on) {
      throw std::invalid_argument(d.what + " needs the program '" + d.tool +
                                  "', which is not on PATH; install the Debian package '" +
                                  d.package + "'");
    }
    notes.push_back("no " + d.what + ": '" + d.tool + "' is not installed (Debian package '" +
                    d.package + "')");
    return false;
  }
  if (d.wanted == Output::automatic && !d.small_enough) {
    notes.push_back("no " + d.what + " by default for " + std::to_string(d.followers) +
                    " followers (more than " + std::to_string(kMaxFollowersToDraw) +
                    "); ask for it with --" + d.what);
    return false;
  }
  return true;
}

}  // namespace

RenderPlan plan_render(const RenderRequest& c, const Model& model, bool have_trajectory) {
  RenderPlan plan;
  plan.viewer = plan_viewer(c.viewer, have_trajectory, model.follower_count(), plan.notes);
  const bool small = model.follower_count() <= kMaxFollowersToDraw;
  plan.video =
      decide({c.video, small, "video", "ffmpeg", "ffmpeg", model.follower_count()}, plan.notes);
  plan.frames = c.frames;
  Output figures = c.figures;
  if (!have_trajectory && figures != Output::off) {
    if (figures == Output::on) {
      throw std::invalid_argument("--figures needs trajectory.csv: drop --no-trajectory");
    }
    figures = Output::off;
  }
  plan.figures = decide(
      {figures, small, "figures", "gnuplot", "gnuplot-nox", model.follower_count()}, plan.notes);
  // Counted in double (render::expected_frame_count's formula), so that no count wraps. PNGs are
  // taken at --fps, the video at its own rate.
  const double png_frames = std::floor(model.duration * c.fps + 1e-6) + 1;
  const double video_frames = std::floor(model.duration * c.video_fps + 1e-6) + 1;
  const double limit = static_cast<double>(kMaxFrames);
  if (plan.video && c.video == Output::automatic && !(video_frames <= limit)) {
    plan.video = false;
    plan.notes.push_back("no video by default for more than " + std::to_string(kMaxFrames) +
                         " frames (" + std::to_string(static_cast<int>(c.video_fps)) +
                         " per simulated second); ask for it with --video");
  }
  if (!c.way.empty()) {
    way_follower(c, model);  // names a follower, or throws
    if (!(model.params.wayfinding && model.has_obstacles())) {
      throw std::invalid_argument(
          "--way " + c.way + ": the scene '" + model.name +
          "' has no way-finding layer (it needs obstacles and parameters.wayfinding true), so "
          "no follower has a planned way to draw");
    }
    if (!plan.video && !plan.frames) {
      throw std::invalid_argument("--way " + c.way +
                                  " draws the planned way on the frames and the video, and "
                                  "neither is drawn: add --frames or --video");
    }
  }
  if (plan.video || plan.frames) {
    // out "": the real one is made only after every check has passed
    try {
      render::validate(frame_options(c, model, ".", plan.video, plan.frames));
    } catch (const render::RenderError& e) {
      throw std::invalid_argument(e.what());
    }
    const bool png_too_many = plan.frames && !(png_frames <= limit);
    if (png_too_many || (plan.video && !(video_frames <= limit))) {
      char text[240];
      std::snprintf(text, sizeof text,
                    "%.7g %s (duration %g s x %s %g, plus the first), more than the %ld a run "
                    "may draw (docs/bounds.md)",
                    png_too_many ? png_frames : video_frames,
                    png_too_many ? "frames" : "video frames", model.duration,
                    png_too_many ? "--fps" : "the video's rate", png_too_many ? c.fps : c.video_fps,
                    kMaxFrames);
      throw std::invalid_argument(std::string(text) + ": " +
                                  (png_too_many ? "lower --fps or --duration, or drop --frames"
                                                : "lower --duration, or drop the video "
                                                  "(--no-video)"));
    }
    plan.frame_count =
        std::max(plan.frames ? render::expected_frame_count(model.duration, c.fps) : 0L,
                 plan.video ? render::expected_frame_count(model.duration, c.video_fps) : 0L);
    // Frames are drawn by the render module (OSMesa), loaded here, the first time one is asked
    // for: a missing or broken module is refused before anything is written, as a missing ffmpeg.
    try {
      render::load_render_module();
    } catch (const render::RenderError& e) {
      throw std::invalid_argument(e.what());
    }
  }
  return plan;
}

std::unique_ptr<Monitor> make_frame_recorder(const RenderRequest& c, const Model& model,
                                             const fs::path& out, const RenderPlan& plan,
                                             std::vector<Vec2> leader_path) {
  if (!plan.video && !plan.frames) return nullptr;
  render::RenderOptions o = frame_options(c, model, out, plan.video, plan.frames);
  o.leader_path = leader_path.empty() ? sample_leader_path(model) : std::move(leader_path);
  return std::make_unique<render::ModuleFrameRecorder>(model, o);
}

std::string frame_recorder_error(const Monitor* recorder) {
  const auto* frames = dynamic_cast<const render::ModuleFrameRecorder*>(recorder);
  return frames != nullptr ? frames->error() : std::string();
}

std::string finish_frame_recorder(Monitor* recorder) {
  auto* frames = dynamic_cast<render::ModuleFrameRecorder*>(recorder);
  return frames != nullptr ? frames->finish() : std::string();
}

std::string make_run_figures(const fs::path& out) {
  try {
    // Through the bounded reader: a summary.json of someone else's folder may be a 6 GB file.
    const fs::path summary_file = out / "summary.json";
    render::FigureOptions options;
    try {
      const nlohmann::json summary = nlohmann::json::parse(read_text(summary_file));
      const nlohmann::json& p = summary.at("parameters");
      options.t0 = p.at("t0").get<double>();
      options.T = p.at("T").get<double>();
      options.R = p.at("R").get<double>();
      options.radii = read_summary_radii(summary);
      options.obstacles = read_summary_obstacles(summary);
    } catch (const TextFileError&) {
      throw;  // it names the file already
    } catch (const std::exception& e) {
      throw std::runtime_error(summary_file.string() + ": " + e.what() +
                               " (expected the summary.json of a run)");
    }
    render::make_figures(out, options);
    return {};
  } catch (const std::exception& e) {
    // The renderer's own messages (RenderError) start with "figures: " already.
    const std::string message = e.what();
    return message.starts_with("figures: ") ? message : "figures: " + message;
  }
}

#else  // built without the renderer (-DPTNSB_BUILD_RENDER=OFF)

RenderPlan plan_render(const RenderRequest& c, const Model& model, bool have_trajectory) {
  if (c.video == Output::on || c.figures == Output::on || c.frames || !c.way.empty()) {
    throw std::invalid_argument("this ptnsb was built without the renderer (PTNSB_BUILD_RENDER)");
  }
  RenderPlan plan;
  plan.viewer = plan_viewer(c.viewer, have_trajectory, model.follower_count(), plan.notes);
  return plan;
}
std::unique_ptr<Monitor> make_frame_recorder(const RenderRequest&, const Model&, const fs::path&,
                                             const RenderPlan&, std::vector<Vec2>) {
  return nullptr;
}
std::string frame_recorder_error(const Monitor*) {
  return {};
}
std::string finish_frame_recorder(Monitor*) {
  return {};
}
std::string make_run_figures(const fs::path&) {
  return "figures: this ptnsb was built without the renderer (PTNSB_BUILD_RENDER)";
}

#endif

}  // namespace ptnsb::workflow
