#pragma once
// `ptnsb collect DIR`: every run's summary of a sweep in one table (results.csv, results.json),
// the missing and failed runs by index, and gnuplot figures of a metric against one or two axes.
#include <string>
#include <vector>

namespace ptnsb::workflow {

struct CollectDef {
  std::string dir;                 ///< the sweep directory
  std::vector<std::string> plots;  ///< METRIC:AXIS[,AXIS2], each drawn into DIR/plots/
};

/// results.csv's order of the summaries' metric columns: the paper's metrics first (README,
/// "Results"), then every other field as given (a stable sort). ptnsb.monte_carlo orders its
/// DataFrame's columns with it too.
void order_result_metrics(std::vector<std::string>& metrics);

/// Writes DIR/results.csv and results.json and the plots. Exit status: 0 every run done, 1 runs
/// missing or a plot failed, 2 bad input (not a sweep directory, a bad --plot).
int collect(const CollectDef& def);

}  // namespace ptnsb::workflow
