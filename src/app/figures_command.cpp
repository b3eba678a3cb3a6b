// `ptnsb figures DIR`: the paper's Figures 2-5 from a finished run's directory.
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "commands.hpp"
#include "workflow/render_plan.hpp"

namespace ptnsb::app {

int figures(const std::string& run_dir) {
  const std::filesystem::path dir(run_dir);
  for (const char* needed : {"trajectory.csv", "summary.json"}) {
    const std::filesystem::path file = dir / needed;
    std::error_code ec;
    if (std::filesystem::is_regular_file(file, ec)) continue;
    if (std::filesystem::exists(file, ec) || std::filesystem::is_symlink(file, ec)) {
      std::fprintf(stderr,
                   "ptnsb: figures: %s is not a regular file (a link to a device, a FIFO, a "
                   "directory or a broken link); expected the %s of a run\n",
                   file.c_str(), needed);
    } else {
      std::fprintf(stderr, "ptnsb: figures: %s has no %s; expected the --out directory of a run\n",
                   run_dir.c_str(), needed);
    }
    return 2;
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
