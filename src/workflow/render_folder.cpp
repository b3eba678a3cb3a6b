#include "workflow/render_folder.hpp"

#include <memory>
#include <optional>
#include <span>
#include <system_error>

#include "ptnsb/base/csv_reader.hpp"
#include "ptnsb/scene/scene.hpp"
#include "workflow/directory_lock.hpp"
#include "workflow/output_estimate.hpp"
#include "workflow/viewer.hpp"

#if PTNSB_HAVE_RENDER
#include "ptnsb/render/render_error.hpp"
#include "ptnsb/render/trajectory_table.hpp"
#include "render/render_loader.hpp"
#endif

namespace fs = std::filesystem;

namespace ptnsb::workflow {
namespace {

[[noreturn]] void bad_input(const std::string& message) {
  // the renderer's own messages (RenderError) start with "render: " already
  throw RenderFolderError(true, message.rfind("render: ", 0) == 0 ? message : "render: " + message);
}

// The file `name` of the run folder, which `output` needs; refused when it is not a regular file.
void need(const fs::path& dir, const char* name, const std::string& output, const char* expected) {
  std::error_code ec;
  const fs::path file = dir / name;
  if (fs::is_regular_file(file, ec)) return;
  if (fs::exists(file, ec) || fs::is_symlink(file, ec)) {
    bad_input(file.string() + " is not a regular file (a link to a device, a FIFO, a directory " +
              "or a broken link), and " + output + " needs it; expected " + expected);
  }
  bad_input(dir.string() + " has no " + name + ", which " + output + " needs; expected " +
            expected);
}

#if PTNSB_HAVE_RENDER
// Replays trajectory.csv through the render module's frame recorder, as the run would have.
void draw_frames(const fs::path& dir, const Model& model, const RenderRequest& request,
                 const RenderPlan& plan) {
  const render::TrajectoryTable table = render::read_trajectory_csv(dir / "trajectory.csv");
  if (table.follower_count() != model.follower_count()) {
    throw render::RenderError("trajectory.csv has " + std::to_string(table.follower_count()) +
                              " followers, scene.yaml " + std::to_string(model.follower_count()) +
                              ": expected the files of one run");
  }
  std::vector<ContactEvent> contacts;
  for (const ContactRow& c : read_contacts_csv(dir / "contacts.csv", 1000000)) {
    ContactEvent e;
    e.step = c.step;
    e.time = c.t;
    e.point = Vec2(c.x, c.y);
    contacts.push_back(e);
  }
  std::vector<Vec2> leader_path;
  for (std::size_t k = 0; k < table.times.size(); ++k)
    leader_path.push_back(table.at(k, 0).position);
  // --way: the corners ways.csv recorded at each of the trajectory's times, handed to the
  // recorder as the commands of a step steered along a way (Snapshot's way_ahead()).
  const int way = way_follower(request, model);
  csv::WaysFrames ways;
  std::vector<FollowerCommand> commands;
  if (way >= 0) {
    ways = csv::read_ways_csv(dir / "ways.csv", model.follower_count(), table.times);
    commands.resize(static_cast<std::size_t>(model.follower_count()));
  }
  const auto recorder = make_frame_recorder(request, model, dir, plan, std::move(leader_path));
  State state = State::initial(model);
  std::size_t seen = 0;
  const auto n = static_cast<std::size_t>(model.follower_count());
  for (std::size_t k = 0; k < table.times.size(); ++k) {
    state.time = table.times[k];
    state.step = static_cast<long>(k);
    state.leader_position = table.at(k, 0).position;
    for (std::size_t i = 0; i < n; ++i) {
      state.position[i] = table.at(k, static_cast<int>(i) + 1).position;
      // Robots that turn: the heading the frames draw the body and its nose from.
      if (table.robot_columns) state.heading[i] = table.at(k, static_cast<int>(i) + 1).heading;
      // A formation that changes shape: the targets of this time (State::initial sized them).
      if (!state.offset.empty()) state.offset[i] = model.offset_at(static_cast<int>(i), state.time);
    }
    while (seen < contacts.size() && contacts[seen].time <= state.time + 1e-12) ++seen;
    if (way >= 0) {
      auto plan_of_frame = std::make_shared<WayPlan>();
      for (std::uint32_t row = ways.starts[k]; row < ways.starts[k + 1]; ++row) {
        if (ways.agents[row] != static_cast<std::uint32_t>(way)) continue;
        plan_of_frame->points.emplace_back(ways.points[2 * row], ways.points[2 * row + 1]);
      }
      FollowerCommand& c = commands[static_cast<std::size_t>(way)];
      c.way_steered = !plan_of_frame->points.empty();
      c.way_update = WayUpdate::planned;
      c.way_next = 0;
      c.way_plan = std::move(plan_of_frame);
    }
    const Snapshot snapshot{model, state, commands, Vec2(0, 0), std::span(contacts.data(), seen)};
    if (k + 1 < table.times.size()) {
      recorder->on_step(snapshot);
    } else {
      RunEnd end;
      end.steps = static_cast<long>(k);
      recorder->on_end(snapshot, end);
    }
  }
  if (const std::string error = frame_recorder_error(recorder.get()); !error.empty()) {
    throw render::RenderError(error);
  }
}
#endif

// The folder is a run folder with the files what is asked for needs.
void check_folder(const RenderFolderDef& def) {
  const fs::path& dir = def.dir;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    bad_input(dir.string() + (fs::exists(dir, ec) ? " is not a directory" : " does not exist") +
              "; expected the --out directory of `ptnsb run` or Python's ptnsb.run(out=...)");
  }
  const fs::path summary = dir / "summary.json";
  if (!fs::is_regular_file(summary, ec)) {
    // A link to /dev/zero, a FIFO or a directory is there, but is no summary of a run.
    bad_input(fs::exists(summary, ec) || fs::is_symlink(summary, ec)
                  ? summary.string() +
                        " is not a regular file (a link to a device, a FIFO, a directory or a "
                        "broken link); expected the summary.json of a run"
                  : dir.string() +
                        " is not a run folder: it has no summary.json; expected the --out "
                        "directory of `ptnsb run` or Python's ptnsb.run(out=...)");
  }
  if (!def.video && !def.frames && !def.figures && !def.viewer) {
    bad_input("nothing to draw: ask for --video, --frames, --figures or --viewer");
  }
  const char* trajectory_expected =
      "the trajectory.csv of the run (a run with --no-trajectory, or every=0, has none: run it "
      "again to draw it)";
  if (def.viewer) need(dir, "trajectory.csv", "--viewer", trajectory_expected);
  if (def.figures) need(dir, "trajectory.csv", "--figures", trajectory_expected);
  if (def.video || def.frames) {
    const std::string what = def.video ? "--video" : "--frames";
    need(dir, "trajectory.csv", what, trajectory_expected);
    need(dir, "scene.yaml", what,
         "the scene.yaml the run wrote (a run of a scene made from text in Python has none)");
    if (!def.render.way.empty()) {
      need(dir, "ways.csv", "--way",
           "the ways.csv of a run with the way-finding layer among obstacles (a run with "
           "--no-trajectory, or without obstacles, has none)");
    }
  }
}

#if PTNSB_HAVE_RENDER
// The same estimate as a run's, for what is drawn here: refused when the disk cannot take it.
void check_disk_for_frames(const fs::path& dir, const Model& model, const RenderRequest& request,
                           const RenderPlan& plan) {
  RunSize size = run_size_of(model);  // its obstacles size the memory only, not the disk
  size.frames = plan.frame_count;
  size.video = plan.video;
  size.png = plan.frames;
  size.width = request.width;
  size.height = request.height;
  const OutputEstimate estimate = estimate_outputs(size);
  const double drawn = estimate.disk_bytes() - estimate.fixed_bytes - estimate.followers_bytes;
  const double free = free_disk_bytes(dir);
  if (free >= 0 && drawn > free) {
    bad_input("the " + std::string(plan.video ? "video" : "frames") + " would take about " +
              describe_bytes(drawn) + ", more than the " + describe_bytes(free) +
              " free on the file system of " + dir.string() + "; lower --fps, --width or --height");
  }
}

// The video and/or frames of the folder, from its scene.yaml and trajectory.csv.
void redraw_frames(const RenderFolderDef& def, std::vector<std::string>& written) {
  std::optional<Model> model;
  try {
    model.emplace(load_scene_file(def.dir / "scene.yaml"));
  } catch (const std::exception& e) {
    bad_input(std::string(e.what()) + " (expected the scene.yaml the run wrote)");
  }
  RenderRequest request = def.render;
  request.video = def.video ? Output::on : Output::off;
  request.figures = Output::off;
  request.viewer = Output::off;
  request.frames = def.frames;
  if (request.title.empty()) request.title = model->name;
  RenderPlan plan;
  try {
    plan = plan_render(request, *model, true);
  } catch (const std::invalid_argument& e) {
    bad_input(e.what());
  }
  check_disk_for_frames(def.dir, *model, request, plan);
  try {
    draw_frames(def.dir, *model, request, plan);
  } catch (const std::exception& e) {
    // the renderer's own messages (RenderError) start with "render: " already
    const std::string message = e.what();
    throw RenderFolderError(false,
                            message.rfind("render: ", 0) == 0 ? message : "render: " + message);
  }
  if (plan.video) written.emplace_back("video.mp4");
  if (plan.frames) written.emplace_back("frames/");
}
#endif

void redraw_viewer(const fs::path& dir, std::vector<std::string>& written) {
  const double free = free_disk_bytes(dir);
  if (free >= 0 && kMaxViewerBytes > free) {
    bad_input("viewer.html may take up to " + describe_bytes(kMaxViewerBytes) + ", more than the " +
              describe_bytes(free) + " free on the file system of " + dir.string());
  }
  try {
    write_viewer(dir);
  } catch (const std::exception& e) {
    throw RenderFolderError(false, e.what());
  }
  written.emplace_back("viewer.html");
}

}  // namespace

std::vector<std::string> render_run_folder(const RenderFolderDef& def) {
  check_folder(def);
  // No run may write into the folder while it is redrawn.
  std::optional<DirectoryLock> lock;
  try {
    lock.emplace(def.dir, "a run");
  } catch (const std::invalid_argument& e) {
    bad_input(e.what());
  }
  std::vector<std::string> written;
#if PTNSB_HAVE_RENDER
  if (def.video || def.frames) redraw_frames(def, written);
  if (def.figures) {
    if (const std::string error = make_run_figures(def.dir); !error.empty()) {
      throw RenderFolderError(false, "render: " + error);
    }
    written.emplace_back("figures/");
  }
#else
  if (def.video || def.frames || def.figures) {
    bad_input("this ptnsb was built without the renderer (PTNSB_BUILD_RENDER): only --viewer");
  }
#endif
  if (def.viewer) redraw_viewer(def.dir, written);
  return written;
}

}  // namespace ptnsb::workflow
