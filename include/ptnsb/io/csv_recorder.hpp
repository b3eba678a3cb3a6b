#pragma once
/// Tidy CSV of a run, one row per recorded step and agent (docs/outputs.md).
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "ptnsb/checks/run_metrics.hpp"
#include "ptnsb/sim/monitor.hpp"

namespace ptnsb {

/// A CSV file streamed during a run, one block of rows per recorded step: every `every`-th step
/// and always the last one. The header goes first; each step's rows are formatted whole and
/// written with one fwrite, so a run stopped between steps leaves only whole lines; an I/O error
/// stops the run. trajectory.csv and received.csv record the same steps.
class SampledCsvRecorder : public Monitor {
 public:
  ~SampledCsvRecorder() override;
  SampledCsvRecorder(const SampledCsvRecorder&) = delete;
  SampledCsvRecorder& operator=(const SampledCsvRecorder&) = delete;

  std::string on_step(const Snapshot& snapshot) override;
  void on_end(const Snapshot& final_snapshot, const RunEnd& end) override;
  /// Error from writing or closing the file (empty if none).
  const std::string& error() const { return error_; }

 protected:
  /// Creates `path` (a planted symbolic link is replaced, never followed) and writes `header`
  /// and a newline; throws std::runtime_error if it cannot create it.
  SampledCsvRecorder(const std::filesystem::path& path, long every, std::string_view header);
  /// Appends the rows of one recorded step to `line`.
  virtual void format(const Snapshot& snapshot, std::string& line) = 0;

 private:
  void write(const Snapshot& snapshot);
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  long every_ = 1;
  long last_written_ = -1;
  std::string line_;
  std::string error_;
};

/// Streams `trajectory.csv`: t,agent,x,y,u_x,u_y,phat_x,phat_y,formation_error,nearest_distance,
/// conflict. Agent 0 is the leader (phat = its position, formation error 0, nearest distance to the
/// nearest follower); agents 1..N are the followers in scene order. Numbers are shortest
/// round-trip decimals (x and y of the float's when they are float32 values, as Box2D's are), so
/// two identical runs give byte-identical files.
class TrajectoryRecorder : public SampledCsvRecorder {
 public:
  /// Opens `path` for writing; throws std::runtime_error if it cannot. `robot_columns` adds
  /// heading, body_x and body_y (csv::kTrajectoryRobotColumns): for a model with robots that turn
  /// (Model::has_turning_robots()).
  TrajectoryRecorder(const std::filesystem::path& path, long every = 1, bool robot_columns = false);

 private:
  void format(const Snapshot& snapshot, std::string& line) override;
  bool robot_columns_ = false;
};

/// Streams `received.csv` (csv::kReceivedHeader) for a model with a network: per recorded step,
/// one row per link of NetworkModel::links, the age (s) of the value its receiver holds from its
/// sender, State::heard_sent_step to now. The viewer fades a link whose value is old and lists a
/// follower's ages.
class ReceivedRecorder : public SampledCsvRecorder {
 public:
  ReceivedRecorder(const std::filesystem::path& path, long every = 1);

 private:
  void format(const Snapshot& snapshot, std::string& line) override;
};

/// Streams `ways.csv` (csv::kWaysHeader) for a model with obstacles and the way-finding layer on:
/// per recorded step, the corners still ahead of each follower steered along a way this step
/// (FollowerCommand::way_steered), from the one it steers towards to the way's end. The viewer
/// draws the selected follower's.
class WaysRecorder : public SampledCsvRecorder {
 public:
  WaysRecorder(const std::filesystem::path& path, long every = 1);

 private:
  void format(const Snapshot& snapshot, std::string& line) override;
};

/// Writes contacts.csv at the end of the run (write_contacts_csv); never stops the run.
class ContactsRecorder : public Monitor {
 public:
  explicit ContactsRecorder(std::filesystem::path path) : path_(std::move(path)) {}
  std::string on_step(const Snapshot&) override { return {}; }
  void on_end(const Snapshot& final_snapshot, const RunEnd& end) override;
  const std::string& error() const { return error_; }

 private:
  std::filesystem::path path_;
  std::string error_;
};

/// Writes `contacts.csv` (step,t,agent_a,agent_b,name_a,name_b,x,y), one row per Box2D contact,
/// atomically; names are quoted per RFC 4180 when they need it.
void write_contacts_csv(const std::filesystem::path& path, const Model& model,
                        std::span<const ContactEvent> contacts);

}  // namespace ptnsb

namespace ptnsb {

/// Writes `links.csv` (csv::kLinksHeader), one row per link of the model's network in
/// NetworkModel::links order, from a run's counters (RunEnd::links).
void write_links_csv(const std::filesystem::path& path, const Model& model,
                     std::span<const LinkCounters> links, long steps);

/// Writes `followers.csv` (csv::kFollowersHeader), one row per follower in scene order, from the
/// scene and what the run measured (RunMetrics::follower_outcomes), atomically; throws
/// std::runtime_error naming the file if it cannot be written.
void write_followers_csv(const std::filesystem::path& path, const Model& model,
                         const RunMetrics& metrics);

}  // namespace ptnsb
