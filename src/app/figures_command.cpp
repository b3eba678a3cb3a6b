// `ptnsb figures DIR`: the paper's Figures 2-5 from a finished run's directory.
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "workflow/render_plan.hpp"

namespace ptnsb::app {

int figures(const std::string& run_dir) {
  const std::filesystem::path dir(run_dir);
  for (const char* needed : {"trajectory.csv", "summary.json"}) {
    if (!std::filesystem::is_regular_file(dir / needed)) {
      std::fprintf(stderr, "ptnsb: figures: %s has no %s; expected the --out directory of a run\n",
                   run_dir.c_str(), needed);
      return 2;
    }
  }
  const std::string error = workflow::make_run_figures(dir);
  if (!error.empty()) {
    std::fprintf(stderr, "ptnsb: %s\n", error.c_str());
    return 1;
  }
  std::fprintf(stderr, "ptnsb: wrote %s/figures/fig{2,3,4,5}_*.{png,svg}\n", run_dir.c_str());
  return 0;
}

}  // namespace ptnsb::app
