#include "ptnsb/render/trajectory_table.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <string>
#include <string_view>

#include "ptnsb/base/csv_schema.hpp"
#include "ptnsb/render/render_error.hpp"

namespace ptnsb::render {
namespace {

constexpr std::string_view kHeader = csv::kTrajectoryHeader;
constexpr int kColumns = static_cast<int>(csv::kTrajectoryColumns.size());

[[noreturn]] void fail(const std::filesystem::path& file, long line, const std::string& what) {
  throw RenderError("figures: " + file.string() + " line " + std::to_string(line) + ": " + what);
}

double parse_number(std::string_view field, const std::filesystem::path& file, long line,
                    int column) {
  double value = 0;
  const char* begin = field.data();
  const char* end = field.data() + field.size();
  if (!field.empty() && *begin == '+') ++begin;
  const auto result = std::from_chars(begin, end, value);
  if (result.ec != std::errc() || result.ptr != end)
    fail(file, line,
         "column " + std::to_string(column + 1) + " is not a number: '" + std::string(field) + "'");
  return value;
}

}  // namespace

TrajectoryTable read_trajectory_csv(const std::filesystem::path& file) {
  // A run folder may come from someone else: a trajectory.csv that is a link to /dev/zero or a
  // FIFO would be read without end (or block), so only a regular file is opened.
  std::error_code ec;
  if (std::filesystem::exists(file, ec) && !std::filesystem::is_regular_file(file, ec))
    throw RenderError("figures: " + file.string() +
                      " is not a regular file (expected the trajectory.csv of a run)");
  std::ifstream in(file);
  if (!in)
    throw RenderError("figures: cannot open " + file.string() +
                      " (expected the trajectory.csv of a run)");
  std::string text;
  long line_number = 1;
  if (!std::getline(in, text)) fail(file, 1, "empty file, expected the header line");
  if (!text.empty() && text.back() == '\r') text.pop_back();
  // With robots that turn, three more columns follow (heading, body_x, body_y): the figures plot
  // x, y (the controlled point); `ptnsb render --frames` needs the heading to draw the body.
  const bool robot_columns = text == csv::kTrajectoryRobotHeader;
  if (text != kHeader && !robot_columns)
    fail(file, 1, "header is '" + text + "', expected '" + std::string(kHeader) + "'");
  constexpr int kRobotColumns = static_cast<int>(csv::kTrajectoryRobotColumns.size());
  const int columns = kColumns + (robot_columns ? kRobotColumns : 0);

  TrajectoryTable table;
  table.robot_columns = robot_columns;
  int expected_agent = 0;
  double step_time = 0;
  std::string_view fields[kColumns + kRobotColumns];
  while (std::getline(in, text)) {
    ++line_number;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.empty()) continue;
    std::string_view rest(text);
    int count = 0;
    for (;;) {
      const std::size_t comma = rest.find(',');
      if (count < columns) fields[count] = rest.substr(0, comma);
      ++count;
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
    if (count != columns)
      fail(file, line_number,
           std::to_string(count) + " fields, expected " + std::to_string(columns));
    double v[kColumns];
    for (int c = 0; c < kColumns; ++c) v[c] = parse_number(fields[c], file, line_number, c);
    const int agent = static_cast<int>(v[1]);
    if (agent != v[1] || agent < 0) fail(file, line_number, "agent is not an index >= 0");
    if (agent == 0) {
      if (!table.times.empty()) {
        if (table.agent_count == 0) table.agent_count = expected_agent;
        if (expected_agent != table.agent_count)
          fail(file, line_number,
               "step at t = " + std::to_string(step_time) + " has " +
                   std::to_string(expected_agent) + " agents, expected " +
                   std::to_string(table.agent_count));
      }
      table.times.push_back(v[0]);
      step_time = v[0];
      expected_agent = 0;
    }
    if (table.times.empty()) fail(file, line_number, "the first row must be agent 0 (the leader)");
    if (agent != expected_agent)
      fail(file, line_number,
           "agent " + std::to_string(agent) + " where agent " + std::to_string(expected_agent) +
               " was expected (rows of a step must list agents 0..N in order)");
    if (v[0] != step_time)
      fail(file, line_number, "time differs from the leader row of the same step");
    if ((table.agent_count > 0 && agent >= table.agent_count))
      fail(file, line_number, "more agents than in the first step");
    TrajectoryRow row;
    row.position = Vec2(v[2], v[3]);
    row.input = Vec2(v[4], v[5]);
    row.estimate = Vec2(v[6], v[7]);
    row.formation_error = v[8];
    row.nearest_distance = v[9];
    row.conflict = v[10] != 0;
    row.body = row.position;
    if (robot_columns) {
      row.heading = parse_number(fields[kColumns], file, line_number, kColumns);
      row.body = Vec2(parse_number(fields[kColumns + 1], file, line_number, kColumns + 1),
                      parse_number(fields[kColumns + 2], file, line_number, kColumns + 2));
    }
    table.rows.push_back(row);
    ++expected_agent;
  }
  if (table.times.empty()) fail(file, line_number, "no data rows");
  if (table.agent_count == 0) table.agent_count = expected_agent;
  if (expected_agent != table.agent_count) fail(file, line_number, "the last step is incomplete");
  if (table.agent_count < 2) fail(file, line_number, "no follower rows (agents 1..N)");
  return table;
}

}  // namespace ptnsb::render
