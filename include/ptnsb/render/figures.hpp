#pragma once
#include "ptnsb/geometry/obstacle.hpp"
/// The paper's Figures 2-5 from a run directory, drawn by gnuplot.
#include <filesystem>
#include <vector>

namespace ptnsb::render {

/// Parameters the figures mark; passed in so that the figures do not depend on summary.json.
struct FigureOptions {
  double t0 = 0;  ///< prescribed-time marks at t0 + T, t0 + 2T, t0 + 3T
  double T = 1;
  double R = 0.5;                  ///< activation radius (Fig. 5 line)
  std::vector<double> radii;       ///< r_i per follower; Fig. 5 marks r_i + r_j (omitted if empty)
  int width = 1100, height = 800;  ///< PNG size in pixels (SVGs get the same size)
  /// Followers up to this count get all pairwise distances in Fig. 5; above, nearest distances.
  int max_followers_for_pairs = 12;
  /// Followers up to this count get one line each in Figs. 3-5; above, the median and the
  /// extremes over followers (max error, min and max input, min nearest distance).
  int max_followers_drawn_one_by_one = 10;
  /// Static obstacles, drawn in Fig. 2 in the frames' obstacle colour (summary.json's
  /// `obstacle_geometry`).
  std::vector<Obstacle> obstacles;
};

/// Files written by make_figures.
struct FigureFiles {
  std::vector<std::filesystem::path> png, svg, data;
  std::filesystem::path script;
};

/// Reads run_dir/trajectory.csv and writes into run_dir/figures/:
///   fig2_trajectories   x-y paths of leader and followers, formation polygon at t0, t0+T,
///                       t0+2T, t0+3T and the end, start markers;
///   fig3_formation_error  |p_i - p_L - delta_i| over t (linear, and log-y below), line at t0+3T;
///   fig4_inputs         u_x and u_y over t, two panels, leader input dashed;
///   fig5_distances      |p_i - p_j| for all pairs (N <= 12; else nearest distance), lines at
///                       r_i + r_j and R;
/// above max_followers_drawn_one_by_one followers, Figs. 3-5 draw the median and the extremes
/// over followers (over_followers.dat) instead of one line each;
/// each as .png and .svg, plus the .dat files and figures.gp gnuplot reads. Outputs are written
/// as .tmp and renamed only after gnuplot succeeded. Throws RenderError if gnuplot is missing or
/// fails, or the CSV is malformed.
FigureFiles make_figures(const std::filesystem::path& run_dir, const FigureOptions& options = {});

}  // namespace ptnsb::render
