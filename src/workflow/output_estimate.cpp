#include "workflow/output_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <system_error>

#include "ptnsb/model/model.hpp"
#include "ptnsb/safety/liveness_messages.hpp"
#include "ptnsb/sim/network_stage.hpp"
#include "workflow/viewer.hpp"

namespace fs = std::filesystem;

namespace ptnsb::workflow {
namespace {

// Every rate below was measured with the release build on this project's own scenes; where an
// output depends on what is drawn, the busiest measurement is used, so the estimate errs high.
//
// trajectory.csv: 159 bytes per row on paper-corrected (30005 rows), 166 on swarm-1k with 200 and
// with 1000 followers (`ptnsb run ... --every 1`, file size / rows). Shortest round-trip numbers,
// so a row cannot exceed 11 fields of at most 24 characters.
constexpr double kTrajectoryBytesPerRow = 170;
// Robots that turn: heading, body_x, body_y as float32 decimals, and x, y (q_i) in double.
// Measured on robotarium-arena: 110 bytes per row as point robots, 167 as diff_drive.
constexpr double kTrajectoryRobotBytesPerRow = 60;
constexpr double kTrajectoryHeaderBytes = 80;
// received.csv: 16.4 bytes per row on swarm-1k-range (`ptnsb run swarm-1k-range --duration 0.1
// --every 1`, (file size - 22) / rows), 14.1 on paper-lossy (6 s). A row is t, two names and an
// age; longer names and times with more digits make it longer, so the estimate takes about twice.
constexpr double kReceivedBytesPerRow = 30;
// ways.csv: 30.6 bytes per row on room-door, 28.0 on serpentine, 32.0 on pillars-gaps; at most 4,
// 10 and 7 corners ahead of one follower, and 3.75, 10 and 3.75 rows per follower in the busiest
// recorded step (`ptnsb run SCENE`, the rows of ways.csv per t and agent). The estimate takes 10
// corners ahead of every follower at every recorded step, of 36 bytes each.
constexpr double kWaysBytesPerFollowerRow = 10 * 36;
// figures/: the .dat files gnuplot reads plus the PNG and SVG figures, per trajectory row: 186
// (paper-corrected, 6 s), 169 (60 s) and 201 (swarm-1k with 200 followers, 2 s).
constexpr double kFigureBytesPerRow = 210;
// video.mp4 (H.264, x264 ultrafast, crf 23), bytes per frame per pixel: 0.005 on paper-corrected,
// 0.058 on 200 followers, 0.094 on 1000 followers (video size / frames / (width x height)).
constexpr double kVideoBytesPerPixel = 0.1;
// frames/*.png (zlib level 1), bytes per pixel: 0.057 on paper-corrected, 0.43 on 200 followers,
// 0.75 on 1000 followers; an incompressible RGB frame would be 3.
constexpr double kPngBytesPerPixel = 1.0;
// summary.json (at most a few kB, plus the radii and times to target of up to 1000 followers) and
// contacts.csv's header.
constexpr double kFixedBytes = 64e3;
// followers.csv: 92 bytes per row on swarm-10k, 89 on pillars-1k, 98 on crowd-antipodal (`ptnsb
// run SCENE --duration 0.02 --no-trajectory`, (file size - header) / rows). Seven shortest
// round-trip numbers of at most 25 characters, the agent number, a count and a name of 16 bytes
// stay within 200.
constexpr double kFollowersBytesPerFollower = 200;
constexpr double kFollowersHeaderBytes = 104;

// Memory. Per follower: peak_rss_bytes of summary.json from
//   ptnsb run scenes/swarm-100k.yaml --duration 1 --no-trajectory --no-video --no-figures
// (248.7 MB) minus that of paper-corrected with the same options (56.2 MB), divided by 100000:
// 1925 bytes for the model, the controller's state and workspace, and Box2D's bodies, fixtures,
// broad-phase proxies and contacts.
constexpr double kRunBytesPerFollower = 2000;
// Neighbours seen late or noisy (`sensing.delay`, `position_noise`): besides the sensor's ring of
// d + 1 positions (16 bytes each), the seen positions, their start, each step's noise and the
// judge's grid on the true positions. `ptnsb run swarm-100k --duration 0.5 --no-trajectory
// --no-video --no-figures --no-viewer --set 'sensing={delay: 0.4, position_noise: 0.001}'` (80
// steps) peaked 196.3 MB above `--set 'sensing={delay: 0}'`: 1963 bytes per follower, 81 x 16 for
// the ring and 667 for the rest. Rounded up.
constexpr double kPerceivedBytesPerFollower = 800;
// An obstacle's Box2D fixture, its entry in the obstacle index and its place in the model: 520
// to 730 bytes each, measured with `ptnsb run` of 2 followers among 1e4, 1e5 and 1e6 generated
// pillars for 2 steps (peak RSS less a run without obstacles; docs/bounds.md). Rounded up.
constexpr double kRunBytesPerObstacle = 800;
// followers.csv is made in one string before it is written (reserved, so no doubling), beside
// each follower's outcome in the metrics and its copy in the recorded run (2 x 24 bytes) and the
// straight-line bound's list (4 bytes).
constexpr double kFollowersMemoryBytesPerFollower = kFollowersBytesPerFollower + 52;
// The trajectory recorder formats a whole step before one write: the same run with
// `--every 1000000` instead of --no-trajectory peaked 326 bytes per follower higher (one row per
// follower in a std::string that grows by doubling).
constexpr double kTrajectoryBufferBytesPerFollower = 2 * kTrajectoryBytesPerRow;
// Rendering (OSMesa/llvmpipe context, frame queue, PNG encoders): paper-corrected with --frames at
// 1280x720 peaked 78.5 MB above headless, at 2560x1440 223 MB: 52 bytes per pixel (about 13 RGBA
// frames in flight) plus 30 MB. With --video instead of --frames: 10 bytes per pixel in-process,
// and 16 more since the video has a thread of its own with its queue of drawn images
// (`/usr/bin/time -f %M ptnsb run -q --no-figures --no-viewer` peaked at 116.2 MB against
// 101.3 MB before it, at 1280x720).
constexpr double kRenderFixedBytes = 30e6;
constexpr double kPngMemoryBytesPerPixel = 52;
constexpr double kVideoMemoryBytesPerPixel = 26;
// ffmpeg (a child process, but the same machine's memory): VmHWM 83.6 MB at 1280x720 and 156 MB at
// 2560x1440, polled from /proc/<pid>/status during a 3 s run: 27 bytes per pixel plus 59 MB.
constexpr double kFfmpegFixedBytes = 60e6;
constexpr double kFfmpegBytesPerPixel = 27;
// Figures, after the run: trajectory.csv read back into a table and each .dat file built in memory
// before it is written. paper-corrected for 60 s (300005 rows) peaked 59.8 MB higher with --figures
// than without (/usr/bin/time -f %M): 199 bytes per row. gnuplot's own memory is not counted.
constexpr double kFigureMemoryBytesPerRow = 200;
// viewer.html, after the run: its frames in memory, then the page as JSON, escaped and assembled
// (three copies of the page at most), bounded by the page's limit.
constexpr double kViewerMemoryCopies = 4;

// One world of a Batch besides its followers: what a run's estimate leaves out, as a process has
// it once. `PYTHONPATH=build/release/python python3 tests/bench/batch_memory.py` (the resident
// memory 1024 worlds add, per world, after each ran to its end): 106.5 kB per world of paper (4
// followers, whose share of the estimate is 9 kB) with Box2D and 32.5 kB with the integrator;
// 247.1 and 107.5 kB on crowd-permutation (100 followers, 211 kB of estimate). The peak RSS
// (/usr/bin/time -f %M) of `ptnsb sweep --engine batch --jobs 1` over 256 against 1 run of
// paper-random-starts (0.1 s), each world's folder written as it ends, grew by 131 kB a world; of
// 144 followers of crowd-permutation by 323 kB, estimated 324 kB. A b2World holds a 100 kB stack
// allocator, which a small world touches most of. Rounded up from the sweep's.
constexpr double kBox2DWorldFixedBytes = 150e3;
constexpr double kIntegratorWorldFixedBytes = 40e3;

// A number from the environment, or NaN when the variable is unset or not a number.
double from_environment(const char* name) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return NAN;
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  return *end == '\0' && value >= 0 ? value : NAN;
}

}  // namespace

OutputEstimate estimate_outputs(const RunSize& s) {
  OutputEstimate e;
  const auto followers = static_cast<double>(s.followers);
  if (s.every > 0) {
    // Steps 0, every, 2 every, ... and always the last one.
    const long recorded = s.steps / s.every + 1 + (s.steps % s.every != 0 ? 1 : 0);
    e.trajectory_rows = static_cast<double>(recorded) * (followers + 1);
    e.trajectory_bytes =
        kTrajectoryHeaderBytes +
        e.trajectory_rows *
            (kTrajectoryBytesPerRow + (s.robot_columns ? kTrajectoryRobotBytesPerRow : 0.0));
    if (s.figures) e.figures_bytes = e.trajectory_rows * kFigureBytesPerRow;
    e.received_bytes =
        static_cast<double>(recorded) * static_cast<double>(s.network_links) * kReceivedBytesPerRow;
    if (s.ways) e.ways_bytes = static_cast<double>(recorded) * followers * kWaysBytesPerFollowerRow;
  }
  const double pixels = static_cast<double>(s.width) * static_cast<double>(s.height);
  const auto frames = static_cast<double>(s.frames);
  if (s.video) e.video_bytes = frames * pixels * kVideoBytesPerPixel;
  if (s.png) e.frames_bytes = frames * pixels * kPngBytesPerPixel;
  e.fixed_bytes = kFixedBytes;
  e.followers_bytes = kFollowersHeaderBytes + followers * kFollowersBytesPerFollower;

  e.memory_bytes = followers * (kRunBytesPerFollower + kFollowersMemoryBytesPerFollower) +
                   static_cast<double>(s.obstacles) * kRunBytesPerObstacle;
  if (s.every > 0) e.memory_bytes += (followers + 1) * kTrajectoryBufferBytesPerFollower;
  // The own-position sensor's ring: d + 1 positions of 16 bytes per follower.
  e.memory_bytes += followers * static_cast<double>(s.own_position_slots) * 16;
  if (s.seen_position_slots > 0) {
    e.memory_bytes +=
        followers * (static_cast<double>(s.seen_position_slots) * 16 + kPerceivedBytesPerFollower);
  }
  e.memory_bytes += s.network_bytes;
  if (s.video || s.png) {
    e.memory_bytes += kRenderFixedBytes;
    // The frames waiting to be drawn (render::RenderOptions::queue_bytes, 64 MB at most): each
    // holds a position and heading per agent (24 bytes) and its share of the trails; the loop may
    // run ahead of the drawing by all of them.
    e.memory_bytes += std::min(64e6, frames * (followers + 1) * 48);
  }
  if (s.png) e.memory_bytes += pixels * kPngMemoryBytesPerPixel;
  if (s.video) {
    e.memory_bytes += pixels * (kVideoMemoryBytesPerPixel + kFfmpegBytesPerPixel);
    e.memory_bytes += kFfmpegFixedBytes;
  }
  // viewer.html: every recorded sample's frame, up to the page's limit (it decimates in time).
  if (s.viewer && s.every > 0) {
    const double samples = e.trajectory_rows / (followers + 1);
    // the page and its static part (names, radii, offsets, neighbours: 39 bytes per follower on
    // swarm-100k, 60 counted), then every sample, up to the limit
    e.viewer_bytes = std::ceil(std::min(
        kMaxViewerBytes,
        kViewerFixedBytes + followers * 60 +
            samples * (followers * (kViewerBytesPerFollowerFrame +
                                    (s.robot_columns ? kViewerBytesPerRobotFollowerFrame : 0.0)) +
                       32)));
    e.memory_bytes += kViewerMemoryCopies * e.viewer_bytes;
  }
  // The figures are drawn after the run, but the model is still loaded: counted on top.
  if (s.figures) e.memory_bytes += e.trajectory_rows * kFigureMemoryBytesPerRow;
  return e;
}

double world_memory_bytes(const Model& model, bool box2d_plant) {
  return estimate_outputs(run_size_of(model)).memory_bytes +
         (box2d_plant ? kBox2DWorldFixedBytes : kIntegratorWorldFixedBytes);
}

double free_disk_bytes(const fs::path& out) {
  if (const double forced = from_environment("PTNSB_TEST_FREE_DISK_BYTES"); !std::isnan(forced)) {
    return forced;
  }
  std::error_code ec;
  fs::path at = fs::absolute(out, ec);
  if (ec) return -1;
  while (!fs::exists(at, ec)) {
    if (!at.has_relative_path()) return -1;
    at = at.parent_path();
  }
  const fs::space_info space = fs::space(at, ec);
  // A pseudo file system (/proc, /sys) reports no capacity at all: no figure to compare with (and
  // creating --out there fails with its own message).
  if (ec || space.capacity == 0) return -1;
  return static_cast<double>(space.available);
}

double available_memory_bytes() {
  if (const double forced = from_environment("PTNSB_TEST_AVAILABLE_MEMORY_BYTES");
      !std::isnan(forced)) {
    return forced;
  }
  std::ifstream meminfo("/proc/meminfo");
  for (std::string line; std::getline(meminfo, line);) {
    if (line.rfind("MemAvailable:", 0) == 0) return std::stod(line.substr(13)) * 1024;  // kB
  }
  return -1;
}

std::string describe_bytes(double bytes) {
  static const char* const kUnits[] = {"bytes", "kB", "MB", "GB", "TB", "PB", "EB"};
  double scaled = bytes;
  int unit = 0;
  while (scaled >= 1000 && unit < 6) {
    scaled /= 1000;
    ++unit;
  }
  char text[32];
  std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.3g %s", scaled, kUnits[unit]);
  return text;
}

RunSize run_size_of(const Model& model) {
  RunSize size;
  size.followers = model.follower_count();
  size.obstacles = static_cast<long>(model.obstacles.size());
  size.steps = model.step_count();
  size.robot_columns = model.has_turning_robots();
  if (measures_own_position(model.sensing, model.dt)) {
    size.own_position_slots = localisation_delay_steps(model.sensing, model.dt) + 1;
  }
  if (measures_seen_positions(model.sensing, model.dt)) {
    size.seen_position_slots = sensing_delay_steps(model.sensing, model.dt) + 1;
  }
  size.network_bytes = static_cast<double>(NetworkStage::memory_estimate(model) +
                                           LivenessMessages::memory_estimate(model));
  if (model.network.present) size.network_links = static_cast<long>(model.network.links.size());
  size.ways = model.params.wayfinding && model.has_obstacles();
  return size;
}

}  // namespace ptnsb::workflow
