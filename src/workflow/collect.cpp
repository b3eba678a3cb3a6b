// `ptnsb collect DIR`: every run's summary of a sweep in one table (results.csv, results.json),
// the missing and failed runs by index, and gnuplot figures of a metric against one or two axes.
#include <sys/wait.h>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "ptnsb/base/atomic_file.hpp"
#include "ptnsb/base/csv_schema.hpp"
#include "ptnsb/base/file_name.hpp"
#include "ptnsb/base/gnuplot_quote.hpp"
#include "ptnsb/base/output_directory.hpp"
#include "ptnsb/base/utf8.hpp"
#include "ptnsb/io/summary.hpp"
#include "ptnsb/io/summary_units.hpp"
#include "ptnsb/sim/monitor.hpp"
#include "workflow/collect.hpp"
#include "workflow/folder_text.hpp"
#include "workflow/json_integer.hpp"
#include "workflow/process.hpp"
#include "workflow/sweep_directory.hpp"

namespace ptnsb::workflow {
namespace {

using namespace sweep;
using nlohmann::json;

// One CSV field (RFC 4180), its text made well-formed UTF-8 first: reasons and values may come
// from files someone else wrote.
std::string csv_field(const std::string& text) {
  std::string out;
  csv::append_csv_field(out, well_formed_utf8(text));
  return out;
}

std::string cell(const json& value) {
  if (value.is_null()) return "";
  if (value.is_string()) return value.get<std::string>();
  return value.dump();
}

// A column value as JSON: the number it spells, else the text.
json typed(const std::string& text) {
  try {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size()) return value;
  } catch (const std::exception&) {
  }
  return text;
}

// "" if `summary` is a run summary of the schema this program writes (docs/outputs.md), else
// what is wrong with it.
std::string summary_schema_problem(const json& summary) {
  if (!summary.is_object()) {
    return std::string("summary.json is not a run summary: a JSON ") + summary.type_name() +
           ", expected an object";
  }
  const auto version = summary.find("schema_version");
  if (version == summary.end() || !version->is_number_integer() ||
      version->get<long>() != kSummarySchemaVersion) {
    return "summary.json is not a run summary of schema_version " +
           std::to_string(kSummarySchemaVersion) +
           (version == summary.end()
                ? std::string(" (it has none)")
                : " (it has " + version->dump(-1, ' ', false, json::error_handler_t::replace) +
                      ")");
  }
  const auto status = summary.find("status");
  RunStatus parsed{};
  if (status == summary.end() || !status->is_string() ||
      !parse_name(std::span<const EnumName<RunStatus>>(kRunStatusNames), status->get<std::string>(),
                  &parsed)) {
    return "summary.json has no valid status (expected " +
           name_list(std::span<const EnumName<RunStatus>>(kRunStatusNames)) + ")";
  }
  for (const char* count : {"contacts", "steps"}) {
    const auto field = summary.find(count);
    if (field == summary.end() || !field->is_number_unsigned()) {
      return std::string("summary.json has no valid ") + count + " (expected a count >= 0)";
    }
  }
  return {};
}

struct Row {
  long index = 0;
  std::string status;  ///< completed, failed, missing
  int exit_code = 0;
  std::string reason;
  json metrics = json::object();  ///< the summary's top-level numbers and booleans
};

struct Plot {
  std::string metric;
  std::vector<std::string> axes;  ///< one or two columns
};

Plot parse_plot(const std::string& text, const Manifest& m) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    throw std::invalid_argument("--plot expects METRIC:AXIS or METRIC:AXIS,AXIS2, got '" + text +
                                "'");
  }
  Plot p;
  p.metric = text.substr(0, colon);
  std::stringstream rest(text.substr(colon + 1));
  std::string axis;
  while (std::getline(rest, axis, ',')) {
    if (std::find(m.columns.begin(), m.columns.end(), axis) == m.columns.end()) {
      std::string known;
      for (const std::string& c : m.columns) known += (known.empty() ? "" : ", ") + c;
      throw std::invalid_argument("--plot " + text + ": '" + axis +
                                  "' is not an axis of the sweep (axes: " + known + ")");
    }
    p.axes.push_back(axis);
  }
  if (p.axes.empty() || p.axes.size() > 2) {
    throw std::invalid_argument("--plot " + text + ": give one or two axes");
  }
  return p;
}

// A file name made of a metric's and axes' names, which a sweep file or sweep.json from someone
// else chose: safe_file_name(), with '.' as '-' (time.dt -> time-dt).
std::string plot_file_name(std::string text) {
  for (char& c : text) {
    if (c == '.') c = '-';
  }
  return safe_file_name(text, "_");
}

// An axis's label: the metric or scene key with its unit (summary.json's units table, the
// parameter table), "min_distance (m)"; a pure number or a key without a unit has none.
std::string axis_label(const std::string& key) {
  const std::string_view unit = summary_field_unit(key);
  return unit.empty() || unit == "1" ? key : key + " (" + std::string(unit) + ")";
}

// gnuplot's point type of series k: open shapes first (square, circle, triangles, diamond), then
// crosses, so that a marker over another of the same place leaves the one beneath in view.
int series_point_type(std::size_t k) {
  static constexpr int kPointTypes[] = {4, 6, 8, 10, 12, 1, 2, 3};
  return kPointTypes[k % std::size(kPointTypes)];
}

// Writes DIR/plots/<metric>_vs_<axis>[_by_<axis2>].{dat,gp} and draws .png and .svg with gnuplot.
// Every completed run with a numeric metric is a point; with repeats, a line joins the means.
std::string draw(const fs::path& dir, const Manifest& m,
                 const std::vector<std::vector<std::string>>& values, const std::vector<Row>& rows,
                 const Plot& p) {
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(m.columns.begin(), m.columns.end(), name) -
                                    m.columns.begin());
  };
  const std::size_t x = column(p.axes[0]);
  const bool grouped = p.axes.size() == 2;
  const std::size_t g = grouped ? column(p.axes[1]) : 0;
  // Groups in order of first appearance; within each, x values with all their points.
  std::vector<std::string> groups;
  std::map<std::string, std::map<double, std::vector<double>>> points;
  bool numeric_x = true;
  std::vector<std::string> x_order;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!typed(values[i][x]).is_number()) numeric_x = false;
    if (std::find(x_order.begin(), x_order.end(), values[i][x]) == x_order.end()) {
      x_order.push_back(values[i][x]);
    }
  }
  long plotted = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].status != "completed") continue;
    const auto it = rows[i].metrics.find(p.metric);
    if (it == rows[i].metrics.end() || !it->is_number()) continue;
    const std::string group = grouped ? values[i][g] : "";
    if (std::find(groups.begin(), groups.end(), group) == groups.end()) groups.push_back(group);
    const double xv =
        numeric_x ? std::stod(values[i][x])
                  : static_cast<double>(std::find(x_order.begin(), x_order.end(), values[i][x]) -
                                        x_order.begin());
    points[group][xv].push_back(it->get<double>());
    ++plotted;
  }
  if (plotted == 0) {
    return "--plot " + p.metric + ": no completed run has a numeric '" + p.metric + "'";
  }
  const fs::path plots = dir / "plots";
  // A sweep directory may come from someone else (base/output_directory.hpp): a plots/ that is a
  // link is refused, and the four files are made in a folder just made here (gnuplot writes its
  // images by name), then renamed into plots/: a planted link there is replaced, never followed.
  ensure_output_directory(plots, "collect --plot");
  const PrivateDirectory work(plots, "plot");
  std::string base = plot_file_name(p.metric) + "_vs_" + plot_file_name(p.axes[0]) +
                     (grouped ? "_by_" + plot_file_name(p.axes[1]) : "");
  std::string dat = "# " + p.axes[0] + " " + p.metric + " (every run), then the mean per " +
                    p.axes[0] + (grouped ? "; one block per " + p.axes[1] : "") + "\n";
  for (const std::string& group : groups) {
    dat += "# " + (grouped ? p.axes[1] + " = " + group : std::string("all")) + "\n";
    for (const auto& [xv, ys] : points[group]) {
      for (double y : ys) dat += json(xv).dump() + " " + json(y).dump() + "\n";
    }
    dat += "\n\n";
    for (const auto& [xv, ys] : points[group]) {
      double sum = 0;
      for (double y : ys) sum += y;
      dat += json(xv).dump() + " " + json(sum / static_cast<double>(ys.size())).dump() + "\n";
    }
    dat += "\n\n";
  }
  write_file_atomically(work / (base + ".dat"), dat);
  // No user text in the script but through gnuplot_quote(): a single-quoted literal, in which
  // gnuplot expands no backticks and no macros, on one line (docs/security.md).
  const auto q = [](const std::string& text) { return gnuplot_quote(text); };
  std::string gp;
  const bool log_x = m.log[x];
  gp += "# " + base + ": the metric against the sweep's axis, from ../results.csv; redraw with " +
        "`gnuplot " + base + ".gp`\n";
  gp += "set xlabel " + q(axis_label(p.axes[0])) + "\nset ylabel " + q(axis_label(p.metric)) +
        "\nset grid\nset key outside right\n";
  if (log_x) gp += "set logscale x\n";
  if (!numeric_x) {
    gp += "set xtics (";
    for (std::size_t k = 0; k < x_order.size(); ++k) {
      gp += (k ? ", " : "") + q(x_order[k]) + " " + std::to_string(k);
    }
    gp += ")\nset xrange [-0.5:" + std::to_string(x_order.size()) + "-0.5]\n";
  }
  gp += "set title " + q(m.name + ": " + p.metric) + "\n";
  const std::string data = q(base + ".dat");
  std::string plot = "plot ";
  // Each series its own colour, open marker and dash pattern, so that two series of equal values
  // still show both (the dashes interleave, the markers differ); the key shows line and marker.
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const std::string title = grouped ? q(p.axes[1] + " = " + groups[k]) : q("runs");
    const std::string style = " lc " + std::to_string(k + 1) + " pt " +
                              std::to_string(series_point_type(k)) + " dt " +
                              std::to_string(k % 5 + 1);
    plot += (k ? ", " : "") + data + " index " + std::to_string(2 * k) +
            " using 1:2 with points ps 0.8" + style + " notitle, " + data + " index " +
            std::to_string(2 * k + 1) + " using 1:2 with linespoints lw 2 ps 1.4" + style +
            " title " + title;
  }
  gp += "set terminal pngcairo noenhanced size 900,600\nset output " + q(base + ".png") + "\n" +
        plot + "\n";
  gp += "set terminal svg noenhanced size 900,600\nset output " + q(base + ".svg") + "\n" + plot +
        "\n";
  write_file_atomically(work / (base + ".gp"), gp);
  // In its own folder, so that the script names its files without the sweep's path.
  const int status = spawn_and_wait(
      {{"gnuplot", base + ".gp"}, work / (base + ".log"), work.path(), Launch::exec});
  std::error_code ec;
  fs::remove(plots / (base + ".log"), ec);  // an earlier run's; a link is removed, not followed
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    (void)work.move_out(base + ".log", plots / (base + ".log"));
    return "gnuplot failed on " + (plots / (base + ".gp")).string() + " (see " +
           (plots / (base + ".log")).string() + ")";
  }
  for (const char* extension : {".dat", ".gp", ".png", ".svg"}) {
    if (const std::string error = work.move_out(base + extension, plots / (base + extension));
        !error.empty()) {
      return error;
    }
  }
  std::fprintf(stderr, "ptnsb: collect: %s.png and .svg (%ld points)\n", (plots / base).c_str(),
               plotted);
  return {};
}

// The run's sweep-run.json into row: status, exit code and reason, judged (someone else's folder).
void read_marker(const fs::path& dir, long i, Row& row) {
  try {
    const json marker = json::parse(read_text(marker_path(dir, i)));
    row.status = marker.value("status", "failed");
    row.reason = marker.value("reason", "");
    // Someone else's folder: an exit code that is not an integer of int's range (3.4e38, say)
    // is not converted (a float-to-int overflow is undefined); the run is failed, with why.
    const auto code = marker.find("exit_code");
    const std::optional<std::int64_t> exit_code = code == marker.end()
                                                      ? std::optional<std::int64_t>(0)
                                                      : json_integer(*code, INT_MIN, INT_MAX);
    const bool code_ok = exit_code.has_value();
    if (code_ok) row.exit_code = static_cast<int>(*exit_code);
    if (!code_ok) {
      row.reason = "sweep-run.json's exit_code " + code->dump() + " is not an exit code";
      row.status = "failed";
    } else if (row.status != "completed" && row.status != "failed") {
      row.reason = "sweep-run.json's status is '" + row.status + "', not completed or failed";
      row.status = "failed";
    }
  } catch (const std::exception& e) {
    row.status = "failed";
    row.reason = std::string("unreadable sweep-run.json: ") + e.what();
  }
}

// The metric columns: every summary's scalar fields, in order of first appearance.
struct MetricColumns {
  std::vector<std::string> names;
  std::set<std::string> seen;
};

// The summary of a run from someone else's folder is read bounded and judged against the
// schema: a completed run without a valid summary is counted failed, with the reason.
void read_summary(const fs::path& dir, long i, Row& row, MetricColumns& columns) {
  std::string problem;
  json summary;
  try {
    const std::string text = read_text_or_empty(run_dir(dir, i) / "summary.json");
    if (text.empty()) {
      problem = "no summary.json";
    } else {
      summary = json::parse(text);
      problem = summary_schema_problem(summary);
    }
  } catch (const std::exception& e) {
    problem = std::string("unreadable summary.json: ") + e.what();
  }
  if (problem.empty()) {
    for (const auto& [key, value] : summary.items()) {
      if (!(value.is_number() || value.is_boolean() || value.is_null())) continue;
      row.metrics[key] = value;
      if (columns.seen.insert(key).second) columns.names.push_back(key);
    }
    if (row.reason.empty() && summary.contains("reason") && summary["reason"].is_string()) {
      row.reason = summary["reason"].get<std::string>();
    }
  } else if (row.status == "completed") {
    row.status = "failed";
    row.reason = problem;
  } else if (row.reason.empty()) {
    row.reason = problem;
  }
}

// Every run, read from the sweep directory.
struct CollectedRuns {
  std::vector<Row> rows;
  std::vector<std::string> metrics;  // ordered by order_metrics()
  std::vector<long> missing, failed;
};

CollectedRuns read_rows(const fs::path& dir, const Manifest& m) {
  CollectedRuns out;
  out.rows.resize(static_cast<std::size_t>(m.runs));
  MetricColumns columns;
  for (long i = 0; i < m.runs; ++i) {
    Row& row = out.rows[static_cast<std::size_t>(i)];
    row.index = i;
    if (!is_done(dir, i)) {
      row.status = "missing";
      out.missing.push_back(i);
      continue;
    }
    read_marker(dir, i, row);
    read_summary(dir, i, row, columns);
    if (row.status != "completed") out.failed.push_back(i);
  }
  out.metrics = std::move(columns.names);
  order_result_metrics(out.metrics);
  return out;
}

// results.csv and the `runs` of results.json.
struct ResultTables {
  std::string csv;
  json runs = json::array();
};

ResultTables result_tables(const Manifest& m, const std::vector<std::vector<std::string>>& values,
                           const CollectedRuns& collected) {
  ResultTables out;
  std::string& csv = out.csv;
  csv = "index";
  for (const std::string& col : m.columns) {
    csv += ',';
    csv += csv_field(col);
  }
  csv += ",status,exit_code";
  for (const std::string& k : collected.metrics) {
    csv += ',';
    csv += csv_field(k);
  }
  csv += ",reason\n";
  for (std::size_t i = 0; i < collected.rows.size(); ++i) {
    const Row& row = collected.rows[i];
    csv += std::to_string(row.index);
    json run_values = json::object();
    for (std::size_t k = 0; k < m.columns.size(); ++k) {
      csv += ',';
      csv += csv_field(values[i][k]);
      run_values[m.columns[k]] = typed(values[i][k]);
    }
    csv += ',';
    csv += row.status;
    csv += ',';
    if (row.status != "missing") csv += std::to_string(row.exit_code);
    for (const std::string& k : collected.metrics) {
      const auto it = row.metrics.find(k);
      csv += ',';
      if (it != row.metrics.end()) csv += csv_field(cell(*it));
    }
    csv += ',';
    csv += csv_field(row.reason);
    csv += '\n';
    json entry = {{"index", row.index}, {"values", run_values}, {"status", row.status}};
    if (row.status != "missing") {
      entry["exit_code"] = row.exit_code;
      entry["reason"] = row.reason;
      entry["metrics"] = row.metrics;
    }
    out.runs.push_back(std::move(entry));
  }
  return out;
}

// What collect wrote, and the failed and missing runs, on stderr.
void print_counts(const fs::path& dir, const Manifest& m, const CollectedRuns& collected,
                  long completed) {
  const std::vector<long>& failed = collected.failed;
  const std::vector<long>& missing = collected.missing;
  std::fprintf(stderr,
               "ptnsb: collect: %ld runs: %ld completed, %zu failed, %zu missing -> %s, %s\n",
               m.runs, completed, failed.size(), missing.size(), (dir / "results.csv").c_str(),
               (dir / "results.json").c_str());
  constexpr std::size_t kShownReasons = 20;
  for (std::size_t k = 0; k < failed.size() && k < kShownReasons; ++k) {
    const Row& row = collected.rows[static_cast<std::size_t>(failed[k])];
    std::fprintf(stderr, "  failed %ld (exit %d): %s\n", row.index, row.exit_code,
                 row.reason.c_str());
  }
  if (failed.size() > kShownReasons) {
    std::fprintf(stderr, "  ... failed: %s\n", index_ranges(failed).c_str());
  }
  if (!missing.empty()) {
    std::fprintf(stderr, "  missing (not run, or not finished): %s\n",
                 index_ranges(missing).c_str());
  }
}

}  // namespace

void order_result_metrics(std::vector<std::string>& metrics) {
  static const std::vector<std::string> kFirst = {"contacts",
                                                  "collision_free",
                                                  "min_distance",
                                                  "min_clearance",
                                                  "observer_error_at_prescribed_time",
                                                  "max_observer_error_after_prescribed_time",
                                                  "formation_error_at_prescribed_time",
                                                  "max_formation_error_after_prescribed_time",
                                                  "max_input_norm",
                                                  "time_to_formation",
                                                  "formation_lower_bound",
                                                  "efficiency",
                                                  "converged_fraction_at_prescribed_time",
                                                  "nonfinite_values"};
  std::stable_sort(metrics.begin(), metrics.end(), [&](const std::string& a, const std::string& b) {
    const auto rank = [&](const std::string& k) {
      return std::find(kFirst.begin(), kFirst.end(), k) - kFirst.begin();
    };
    return rank(a) < rank(b);
  });
}

int collect(const CollectDef& c) {
  const fs::path dir = c.dir;
  Manifest m;
  std::vector<std::vector<std::string>> values;
  std::vector<Plot> plots;
  try {
    m = read_manifest(dir);
    values = read_runs(dir, m);
    for (const std::string& p : c.plots) plots.push_back(parse_plot(p, m));
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "ptnsb: collect: %s\n", e.what());
    return 2;
  }
  const CollectedRuns collected = read_rows(dir, m);
  const ResultTables tables = result_tables(m, values, collected);
  const long completed =
      m.runs - static_cast<long>(collected.missing.size() + collected.failed.size());
  const json results = {{"sweep", m.name},
                        {"scene", m.scene},
                        {"columns", m.columns},
                        {"metrics", collected.metrics},
                        {"runs_total", m.runs},
                        {"completed", completed},
                        {"failed", collected.failed},
                        {"missing", collected.missing},
                        {"runs", tables.runs}};
  write_file_atomically(dir / "results.csv", tables.csv);
  write_file_atomically(dir / "results.json",
                        results.dump(1, ' ', false, json::error_handler_t::replace) + "\n");
  print_counts(dir, m, collected, completed);
  int status = collected.missing.empty() ? 0 : 1;
  for (const Plot& p : plots) {
    const std::string error = draw(dir, m, values, collected.rows, p);
    if (!error.empty()) {
      std::fprintf(stderr, "ptnsb: collect: %s\n", error.c_str());
      status = 1;
    }
  }
  return status;
}

}  // namespace ptnsb::workflow
