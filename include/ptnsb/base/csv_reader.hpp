#pragma once
/// Reading trajectory.csv and contacts.csv back: the one definition of a valid file, shared by the
/// figures and `ptnsb render`'s frames (render/trajectory_table.hpp) and viewer.html
/// (workflow/viewer.hpp), so that a file one of them draws the other does not refuse. The columns
/// are csv_schema.hpp's.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <istream>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ptnsb::csv {

/// A file that is not a valid trajectory.csv: what() is "FILE line N: reason" ("FILE: reason"
/// when no line is at fault); the callers prefix it with their own name ("figures: ").
class CsvError : public std::runtime_error {
 public:
  CsvError(const std::filesystem::path& file, long line, const std::string& reason);
  long line() const { return line_; }
  const std::string& reason() const { return reason_; }

 private:
  long line_;
  std::string reason_;
};

/// The longest line of trajectory.csv read: a row is at most 14 numbers of at most 24 characters
/// (number_format.hpp's shortest round trip) and 13 commas, 349 bytes. A longer line (a sparse
/// 6 GB file is one line of NULs) is an error at its line number, read no further than this.
inline constexpr std::size_t kMaxTrajectoryLineBytes = 4096;
/// The longest line of contacts.csv read: a row holds two follower names, each at most a 16 MiB
/// scene's text, quoted with every '"' doubled.
inline constexpr std::size_t kMaxContactsLineBytes = std::size_t{64} << 20;

/// The next line of `in` into `line`, without its '\n' and a final '\r'; false at the end of the
/// file. At most `max_bytes` are kept: a longer line throws CsvError(file, line_number, "line is
/// longer than MAX bytes; expected WHAT") after reading max_bytes + 1 of it, so no line of a file
/// from someone else takes more memory than the bound.
bool read_line(std::istream& in, std::string& line, std::size_t max_bytes,
               const std::filesystem::path& file, long line_number, std::string_view what);

/// trajectory.csv row by row, checked as it is read. A valid file is what the run's writer makes:
///  - a regular file (not a link to /dev/zero, a FIFO) whose first line is kTrajectoryHeader or
///    kTrajectoryRobotHeader (a final CR on any line is dropped);
///  - then one row per recorded step and agent, no blank line, each with the header's number of
///    fields, every field a number as std::from_chars reads it and the writer writes it
///    (number_format.hpp: no leading '+', no spaces; "inf" and "nan" only outside t and agent,
///    as a lone follower's nearest_distance is inf);
///  - agent an integer; each step lists agents 0 (the leader) to N in order, every step the same
///    N >= 1, all its rows at the leader's t, and t increases from step to step;
///  - at least one step, the last one complete;
///  - no line longer than kMaxTrajectoryLineBytes.
class TrajectoryReader {
 public:
  /// Opens `file` and checks its header; throws CsvError.
  explicit TrajectoryReader(const std::filesystem::path& file);

  /// The next row's fields into `values` (columns() of them); false at the end of the file, after
  /// checking that the last step is complete. Throws CsvError on the first fault.
  bool next(std::vector<double>& values);

  bool robot_columns() const { return robot_columns_; }
  int columns() const { return columns_; }
  /// Agents per step (N + 1), known once the second step begins or the file ends; 0 before.
  int agent_count() const { return agent_count_; }
  /// The agent of the row last read (0: the leader), and whether it began a step.
  int agent() const { return agent_; }
  long steps() const { return steps_; }  ///< steps begun so far
  long line() const { return line_; }    ///< of the row last read
  const std::filesystem::path& file() const { return file_; }

 private:
  [[noreturn]] void fail(const std::string& reason) const;
  void check_row(const std::vector<double>& values);

  std::filesystem::path file_;
  std::ifstream in_;
  std::string text_;
  bool robot_columns_ = false;
  int columns_ = 0;
  int agent_count_ = 0;
  int agent_ = -1;
  int expected_agent_ = 0;
  long steps_ = 0;
  long line_ = 1;
  double step_time_ = 0;
};

/// One row of contacts.csv, as the viewer and `ptnsb render` read it back.
struct ContactRow {
  long step = 0;
  double t = 0;
  std::string agent_a, agent_b, name_a, name_b;  ///< agent numbers (or "obstacle:k"), names
  double x = 0, y = 0;
};

/// contacts.csv of a run folder, at most `limit` rows; an absent file has none. Valid as
/// trajectory.csv is: a regular file, kContactsHeader, no blank line, 8 fields per row (RFC 4180
/// quoting, csv::append_csv_field), step, t, x, y finite numbers, no line longer than
/// kMaxContactsLineBytes. Throws CsvError.
std::vector<ContactRow> read_contacts_csv(const std::filesystem::path& file, std::size_t limit);

/// received.csv of a run folder, read for the viewer: `ends` names each link's sender and
/// receiver (NetworkModel::links order, as the writer names them), `samples` is the number of
/// steps trajectory.csv records, and the ages of the samples `keep` selects come back sample after
/// sample, link after link (float32, s). Valid as contacts.csv is: a regular file,
/// kReceivedHeader, then per sample one row per link in order with its names, one t per sample
/// increasing, each age a finite number >= 0, exactly `samples` samples. Throws CsvError naming
/// the line.
std::vector<float> read_received_csv(const std::filesystem::path& file,
                                     std::span<const std::pair<std::string, std::string>> ends,
                                     long samples, const std::function<bool(long)>& keep);

/// ways.csv of a run folder, read for the viewer, at the steps `times` holds (increasing: the
/// kept frames' times, as trajectory.csv gives them); rows at other times are skipped. Frame k's
/// rows are [starts[k], starts[k + 1]) of `agents` (follower indices from 0) and `points` (x, y
/// float32 pairs), each follower's corners in order. Valid as contacts.csv is: a regular file,
/// kWaysHeader, 5 fields per row, t not decreasing, agent a follower's number in [1, followers],
/// corners 0, 1, ... for each follower and step, x and y finite. Throws CsvError naming the line.
struct WaysFrames {
  std::vector<std::uint32_t> starts;
  std::vector<std::uint32_t> agents;
  std::vector<float> points;
};
WaysFrames read_ways_csv(const std::filesystem::path& file, int followers,
                         std::span<const double> times);

/// Splits one CSV line into fields per RFC 4180 (quoted fields, doubled quotes); false when a
/// quote is not closed.
bool split_csv(std::string_view line, std::vector<std::string>& fields);

}  // namespace ptnsb::csv
