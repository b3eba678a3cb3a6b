#pragma once
/// What a run will write to disk and hold in memory, estimated before it starts, so that `ptnsb
/// run` can refuse a run that cannot fit instead of failing hours into it (docs/bounds.md).
#include <filesystem>
#include <string>

namespace ptnsb {
struct Model;
}

namespace ptnsb::workflow {

/// The inputs that size a run's outputs and memory.
struct RunSize {
  long followers = 0;
  long obstacles = 0;    ///< static obstacles, explicit and generated
  long steps = 0;        ///< model.step_count(): the run has steps + 1 snapshots
  long every = 0;        ///< trajectory.csv records one step in `every`; 0: no trajectory.csv
  bool figures = false;  ///< figures/ (drawn from trajectory.csv after the run)
  long frames = 0;       ///< frames drawn, for video.mp4 and/or frames/
  bool video = false;    ///< video.mp4
  bool png = false;      ///< frames/*.png
  int width = 0, height = 0;
  bool viewer = false;  ///< viewer.html (at most kMaxViewerBytes, workflow/viewer.hpp)
  /// Robots that turn: trajectory.csv's rows and the page's frames carry heading and body
  /// position too (docs/robots.md).
  bool robot_columns = false;
  /// `sensing:` with a delay of d steps (or noise): the d + 1 past positions each follower's
  /// own-position sensor keeps (PositionSensor::Of::own); 0 without.
  long own_position_slots = 0;
  /// `sensing:` with a delay of d steps on the neighbours (or position noise): the d + 1 past
  /// positions per follower of the seen-position sensor, and the state copy stage 2 reads; 0
  /// without.
  long seen_position_slots = 0;
  /// `network:`: the bytes of its histories, queues and counters (NetworkStage::memory_estimate).
  double network_bytes = 0;
  /// `network:`: its links (NetworkModel::links), one row each per recorded step of received.csv.
  long network_links = 0;
  /// Obstacles with the way-finding layer on: ways.csv's corners, per recorded step.
  bool ways = false;
};

/// The model's part of a RunSize: followers, obstacles, steps and the robot columns; the caller
/// adds what its outputs are.
RunSize run_size_of(const Model& model);

/// Estimated bytes, each part from a rate measured on this program's own outputs (the constants
/// in output_estimate.cpp say how). contacts.csv is not included: it grows with the contacts, which
/// no estimate can know (a scene that passes the check has none, or few).
struct OutputEstimate {
  double trajectory_rows = 0;  ///< rows of trajectory.csv, header excluded
  double trajectory_bytes = 0, figures_bytes = 0, video_bytes = 0, frames_bytes = 0;
  double viewer_bytes = 0;
  double received_bytes = 0;   ///< received.csv: a network's links, per recorded step
  double ways_bytes = 0;       ///< ways.csv: the corners ahead of followers on a way
  double followers_bytes = 0;  ///< followers.csv, one row per follower
  double fixed_bytes = 0;      ///< summary.json and contacts.csv with no contacts
  double memory_bytes = 0;     ///< the run's own memory (followers, buffers, rendering, ffmpeg)
  /// Sum of the file sizes.
  double disk_bytes() const {
    return trajectory_bytes + figures_bytes + video_bytes + frames_bytes + viewer_bytes +
           received_bytes + ways_bytes + followers_bytes + fixed_bytes;
  }
};

OutputEstimate estimate_outputs(const RunSize& size);

/// The memory of one world of a Batch (runner/batch.hpp) of `model`: the run's own memory with no
/// outputs (estimate_outputs of run_size_of(model)), plus what a run shares with its process but
/// a world has of its own: its plant (with Box2D, a b2World and its allocators) and its stepper's
/// fixed buffers.
double world_memory_bytes(const Model& model, bool box2d_plant);

/// Bytes an unprivileged writer may still write to the file system that will hold `out`:
/// std::filesystem::space(...).available of `out` or of its nearest existing parent; -1 if unknown
/// (also on a pseudo file system such as /proc, which reports no capacity).
/// For tests only, the environment variable PTNSB_TEST_FREE_DISK_BYTES replaces the figure.
double free_disk_bytes(const std::filesystem::path& out);

/// MemAvailable of /proc/meminfo in bytes; -1 if unknown. For tests only, the environment variable
/// PTNSB_TEST_AVAILABLE_MEMORY_BYTES replaces the figure.
double available_memory_bytes();

/// "1.63 GB", "950 bytes": three significant digits in decimal units.
std::string describe_bytes(double bytes);

}  // namespace ptnsb::workflow
