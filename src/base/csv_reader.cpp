#include "ptnsb/base/csv_reader.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <string_view>
#include <system_error>

#include "ptnsb/base/csv_schema.hpp"

namespace ptnsb::csv {
namespace {

constexpr std::string_view kWhat = "the trajectory.csv of a run";

std::string located(const std::filesystem::path& file, long line, const std::string& reason) {
  return file.string() + (line > 0 ? " line " + std::to_string(line) : std::string()) + ": " +
         reason;
}

// Splits one CSV line into fields per RFC 4180 (quoted fields, doubled quotes); false when a
// quote is not closed.
bool split_csv_line(std::string_view line, std::vector<std::string>& fields) {
  fields.clear();
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(std::move(field));
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(std::move(field));
  return !quoted;
}

double number(std::string_view field, const std::filesystem::path& file, long line,
              std::string_view column) {
  double value = 0;
  const char* begin = field.data();
  const char* end = begin + field.size();
  const auto result = std::from_chars(begin, end, value);
  if (field.empty() || result.ec != std::errc() || result.ptr != end || !std::isfinite(value)) {
    throw CsvError(
        file, line,
        std::string(column) + " is '" + std::string(field) + "', expected a finite number");
  }
  return value;
}

}  // namespace

bool read_line(std::istream& in, std::string& line, std::size_t max_bytes,
               const std::filesystem::path& file, long line_number, std::string_view what) {
  line.clear();
  std::streambuf* buffer = in.rdbuf();
  if (buffer == nullptr || !in.good()) return false;
  bool extracted = false;
  for (;;) {
    const int c = buffer->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in.setstate(std::ios::eofbit);
      if (!extracted) return false;
      break;
    }
    extracted = true;
    if (c == '\n') break;
    if (line.size() == max_bytes) {
      throw CsvError(file, line_number,
                     "line is longer than " + std::to_string(max_bytes) + " bytes; expected " +
                         std::string(what));
    }
    line.push_back(static_cast<char>(c));
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

CsvError::CsvError(const std::filesystem::path& file, long line, const std::string& reason)
    : std::runtime_error(located(file, line, reason)), line_(line), reason_(reason) {}

TrajectoryReader::TrajectoryReader(const std::filesystem::path& file) : file_(file) {
  // A run folder may come from someone else: a trajectory.csv that is a link to /dev/zero or a
  // FIFO would be read without end (or block), so only a regular file is opened.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    line_ = 0;
    fail(std::filesystem::exists(file, ec)
             ? "is not a regular file (expected the trajectory.csv of a run)"
             : "is missing (expected the trajectory.csv of a run; a run with --no-trajectory or "
               "every=0 has none)");
  }
  in_.open(file, std::ios::binary);
  if (!in_) {
    line_ = 0;
    fail("cannot be opened (expected the trajectory.csv of a run)");
  }
  if (!read_line(in_, text_, kMaxTrajectoryLineBytes, file_, line_, kWhat)) {
    fail("empty file, expected the header line");
  }
  // With robots that turn, three more columns follow (heading, body_x, body_y).
  robot_columns_ = text_ == kTrajectoryRobotHeader;
  if (text_ != kTrajectoryHeader && !robot_columns_) {
    fail("header is '" + text_ + "', expected '" + std::string(kTrajectoryHeader) + "'");
  }
  columns_ = static_cast<int>(kTrajectoryColumns.size() +
                              (robot_columns_ ? kTrajectoryRobotColumns.size() : 0));
}

void TrajectoryReader::fail(const std::string& reason) const {
  throw CsvError(file_, line_, reason);
}

bool TrajectoryReader::next(std::vector<double>& values) {
  if (!read_line(in_, text_, kMaxTrajectoryLineBytes, file_, line_ + 1, kWhat)) {
    if (steps_ == 0) fail("no data rows");
    if (agent_count_ == 0) agent_count_ = expected_agent_;
    if (expected_agent_ != agent_count_) fail("the last step is incomplete");
    if (agent_count_ < 2) fail("no follower rows (agents 1..N)");
    return false;
  }
  ++line_;
  if (text_.empty()) fail("blank line (every line is a row of a step)");
  values.resize(static_cast<std::size_t>(columns_));
  std::string_view rest(text_);
  int count = 0;
  for (;;) {
    const std::size_t comma = rest.find(',');
    const std::string_view field = rest.substr(0, comma);
    if (count < columns_) {
      double& value = values[static_cast<std::size_t>(count)];
      const auto result = std::from_chars(field.data(), field.data() + field.size(), value);
      // t and agent must be finite; any other column may be "inf" or "nan" as the writer puts
      // them (number_format.hpp: a lone follower's nearest_distance is inf).
      if (field.empty() || result.ec != std::errc() || result.ptr != field.data() + field.size() ||
          (count < 2 && !std::isfinite(value))) {
        fail("column " + std::to_string(count + 1) + " (" +
             std::string(count < static_cast<int>(kTrajectoryColumns.size())
                             ? kTrajectoryColumns[static_cast<std::size_t>(count)]
                             : kTrajectoryRobotColumns[static_cast<std::size_t>(count) -
                                                       kTrajectoryColumns.size()]) +
             ") is '" + std::string(field) + "', expected a number" +
             (count < 2 ? " (finite)" : ""));
      }
    }
    ++count;
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  if (count != columns_) {
    fail(std::to_string(count) + " fields, expected " + std::to_string(columns_));
  }
  check_row(values);
  return true;
}

void TrajectoryReader::check_row(const std::vector<double>& values) {
  const double t = values[0];
  if (!(values[1] >= 0 && values[1] <= 1e9)) fail("agent is not an index >= 0");
  const auto agent = static_cast<int>(values[1]);
  if (agent != values[1]) fail("agent is not an index >= 0");
  if (agent == 0) {
    if (steps_ > 0) {
      if (agent_count_ == 0) agent_count_ = expected_agent_;
      if (expected_agent_ != agent_count_) {
        fail("the step at t = " + std::to_string(step_time_) + " has " +
             std::to_string(expected_agent_) + " agents, expected " + std::to_string(agent_count_));
      }
      if (!(t > step_time_)) fail("t is not after the last step's");
    }
    ++steps_;
    step_time_ = t;
    expected_agent_ = 0;
  }
  if (steps_ == 0) fail("the first row must be agent 0 (the leader)");
  if (agent != expected_agent_) {
    fail("agent " + std::to_string(agent) + " where agent " + std::to_string(expected_agent_) +
         " was expected (rows of a step must list agents 0..N in order)");
  }
  if (t != step_time_) fail("time differs from the leader row of the same step");
  if (agent_count_ > 0 && agent >= agent_count_) fail("more agents than in the first step");
  agent_ = agent;
  ++expected_agent_;
}

WaysFrames read_ways_csv(const std::filesystem::path& file, int followers,
                         std::span<const double> times) {
  namespace fs = std::filesystem;
  std::error_code ec;
  constexpr std::string_view what = "the ways.csv of a run";
  if (!fs::is_regular_file(file, ec))
    throw CsvError(file, 0, "is not a regular file (expected the ways.csv of a run)");
  std::ifstream in(file, std::ios::binary);
  std::string line;
  read_line(in, line, kWaysHeader.size() + 1, file, 1, what);
  if (line != kWaysHeader) {
    throw CsvError(file, 1,
                   "the header is '" + line + "', expected '" + std::string(kWaysHeader) + "'");
  }
  WaysFrames out;
  out.starts.assign(1, 0);
  std::vector<std::string> fields;
  long line_number = 1;
  double last_time = -std::numeric_limits<double>::infinity();
  long last_agent = 0, last_corner = -1;
  std::size_t frame = 0;  // the first kept frame not before the row's time
  const auto whole = [&](const std::string& field, std::string_view column) {
    const double value = number(field, file, line_number, column);
    if (value != std::floor(value) || std::abs(value) > 1e9) {
      throw CsvError(file, line_number,
                     std::string(column) + " is '" + field + "', expected a whole number");
    }
    return static_cast<long>(value);
  };
  while (read_line(in, line, kMaxContactsLineBytes, file, line_number + 1, what)) {
    ++line_number;
    if (line.empty()) throw CsvError(file, line_number, "blank line (every line is a corner)");
    if (!split_csv(line, fields) || fields.size() != 5) {
      throw CsvError(file, line_number, "expected 5 fields (" + std::string(kWaysHeader) + ")");
    }
    const double t = number(fields[0], file, line_number, "t");
    if (t < last_time) throw CsvError(file, line_number, "t decreases");
    const long agent = whole(fields[1], "agent");
    if (agent < 1 || agent > followers) {
      throw CsvError(file, line_number,
                     "agent is " + fields[1] + ", expected a follower's number from 1 to " +
                         std::to_string(followers));
    }
    const long corner = whole(fields[2], "corner");
    const bool same_way = t == last_time && agent == last_agent;
    if (corner != (same_way ? last_corner + 1 : 0)) {
      throw CsvError(file, line_number,
                     "corner is " + fields[2] + ", expected " +
                         std::to_string(same_way ? last_corner + 1 : 0) +
                         " (each way's corners count from 0, in order)");
    }
    if (!same_way && t == last_time && agent < last_agent) {
      throw CsvError(file, line_number,
                     "agent " + fields[1] + " comes after agent " + std::to_string(last_agent) +
                         " at the same t");
    }
    const double x = number(fields[3], file, line_number, "x");
    const double y = number(fields[4], file, line_number, "y");
    last_time = t;
    last_agent = agent;
    last_corner = corner;
    while (frame < times.size() && times[frame] < t) {
      out.starts.push_back(static_cast<std::uint32_t>(out.agents.size()));
      ++frame;
    }
    if (frame < times.size() && times[frame] == t) {
      out.agents.push_back(static_cast<std::uint32_t>(agent - 1));
      out.points.push_back(static_cast<float>(x));
      out.points.push_back(static_cast<float>(y));
    }
  }
  while (out.starts.size() < times.size() + 1) {
    out.starts.push_back(static_cast<std::uint32_t>(out.agents.size()));
  }
  return out;
}

bool split_csv(std::string_view line, std::vector<std::string>& fields) {
  return split_csv_line(line, fields);
}

std::vector<ContactRow> read_contacts_csv(const std::filesystem::path& file, std::size_t limit) {
  namespace fs = std::filesystem;
  std::vector<ContactRow> rows;
  std::error_code ec;
  if (!fs::exists(file, ec)) return rows;  // a folder may have none
  if (!fs::is_regular_file(file, ec))
    throw CsvError(file, 0, "is not a regular file (expected the contacts.csv of a run)");
  std::ifstream in(file, std::ios::binary);
  std::string line;
  constexpr std::string_view what = "the contacts.csv of a run";
  // The header is known: no more of its line is read than it has.
  read_line(in, line, kContactsHeader.size() + 1, file, 1, what);
  if (line != csv::kContactsHeader) {
    throw CsvError(file, 1,
                   "the header is '" + line + "', expected '" + std::string(kContactsHeader) + "'");
  }
  std::vector<std::string> fields;
  long line_number = 1;
  while (rows.size() < limit &&
         read_line(in, line, kMaxContactsLineBytes, file, line_number + 1, what)) {
    ++line_number;
    if (line.empty()) throw CsvError(file, line_number, "blank line (every line is a contact)");
    if (!split_csv(line, fields) || fields.size() != 8) {
      throw CsvError(file, line_number, "expected 8 fields (" + std::string(kContactsHeader) + ")");
    }
    ContactRow c;
    c.step = static_cast<long>(number(fields[0], file, line_number, "step"));
    c.t = number(fields[1], file, line_number, "t");
    c.agent_a = fields[2];
    c.agent_b = fields[3];
    c.name_a = fields[4];
    c.name_b = fields[5];
    c.x = number(fields[6], file, line_number, "x");
    c.y = number(fields[7], file, line_number, "y");
    rows.push_back(std::move(c));
  }
  return rows;
}

std::vector<float> read_received_csv(const std::filesystem::path& file,
                                     std::span<const std::pair<std::string, std::string>> ends,
                                     long samples, const std::function<bool(long)>& keep) {
  namespace fs = std::filesystem;
  std::error_code ec;
  constexpr std::string_view what = "the received.csv of a run";
  if (!fs::is_regular_file(file, ec))
    throw CsvError(file, 0, "is not a regular file (expected the received.csv of a run)");
  std::ifstream in(file, std::ios::binary);
  std::string line;
  read_line(in, line, kReceivedHeader.size() + 1, file, 1, what);
  if (line != kReceivedHeader) {
    throw CsvError(file, 1,
                   "the header is '" + line + "', expected '" + std::string(kReceivedHeader) + "'");
  }
  const auto links = static_cast<long>(ends.size());
  std::vector<float> ages;
  std::vector<std::string> fields;
  long line_number = 1, rows = 0;
  double sample_time = 0, last_time = -std::numeric_limits<double>::infinity();
  while (read_line(in, line, kMaxContactsLineBytes, file, line_number + 1, what)) {
    ++line_number;
    if (line.empty()) throw CsvError(file, line_number, "blank line (every line is a link's age)");
    if (!split_csv(line, fields) || fields.size() != 4) {
      throw CsvError(file, line_number, "expected 4 fields (" + std::string(kReceivedHeader) + ")");
    }
    const long sample = links > 0 ? rows / links : 0;
    const long link = links > 0 ? rows % links : 0;
    if (sample >= samples) {
      throw CsvError(file, line_number,
                     "more rows than " + std::to_string(samples) + " recorded steps of " +
                         std::to_string(links) + " links (trajectory.csv's steps)");
    }
    const double t = number(fields[0], file, line_number, "t");
    if (link == 0) {
      if (!(t > last_time)) throw CsvError(file, line_number, "t does not increase");
      sample_time = last_time = t;
    } else if (t != sample_time) {
      throw CsvError(file, line_number, "t differs from its step's first row");
    }
    const auto& [sender, receiver] = ends[static_cast<std::size_t>(link)];
    if (fields[1] != sender || fields[2] != receiver) {
      throw CsvError(file, line_number,
                     "link " + fields[1] + " -> " + fields[2] + ", expected " + sender + " -> " +
                         receiver + " (the scene's network, in links.csv's order)");
    }
    const double age = number(fields[3], file, line_number, "age");
    if (!(age >= 0) || !std::isfinite(age))
      throw CsvError(file, line_number, "age is not a finite number >= 0");
    if (keep(sample)) ages.push_back(static_cast<float>(age));
    ++rows;
  }
  if (rows != samples * links) {
    throw CsvError(file, line_number,
                   std::to_string(rows) + " rows, expected " + std::to_string(samples * links) +
                       " (" + std::to_string(samples) + " recorded steps of " +
                       std::to_string(links) + " links)");
  }
  return ages;
}

}  // namespace ptnsb::csv
