#include "ptnsb/render/trajectory_table.hpp"

#include <vector>

#include "ptnsb/base/csv_reader.hpp"
#include "ptnsb/render/render_error.hpp"

namespace ptnsb::render {
namespace {

// One checked row (csv::TrajectoryReader) as the figures and frames use it.
TrajectoryRow row_of(const std::vector<double>& v, bool robot_columns) {
  TrajectoryRow row;
  row.position = Vec2(v[2], v[3]);
  row.input = Vec2(v[4], v[5]);
  row.estimate = Vec2(v[6], v[7]);
  row.formation_error = v[8];
  row.nearest_distance = v[9];
  row.conflict = v[10] != 0;
  row.body = row.position;
  if (robot_columns) {
    row.heading = v[11];
    row.body = Vec2(v[12], v[13]);
  }
  return row;
}

}  // namespace

TrajectoryTable read_trajectory_csv(const std::filesystem::path& file) {
  try {
    csv::TrajectoryReader reader(file);
    TrajectoryTable table;
    table.robot_columns = reader.robot_columns();
    std::vector<double> values;
    while (reader.next(values)) {
      if (reader.agent() == 0) table.times.push_back(values[0]);
      table.rows.push_back(row_of(values, table.robot_columns));
    }
    table.agent_count = reader.agent_count();
    return table;
  } catch (const csv::CsvError& e) {
    throw RenderError(std::string("figures: ") + e.what());
  }
}

}  // namespace ptnsb::render
