#include "ptnsb/render/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>

#include "ptnsb/base/atomic_file.hpp"
#include "ptnsb/base/gnuplot_quote.hpp"
#include "ptnsb/base/number_format.hpp"
#include "ptnsb/base/output_directory.hpp"
#include "ptnsb/render/camera.hpp"
#include "ptnsb/render/external_program.hpp"
#include "ptnsb/render/palette.hpp"
#include "ptnsb/render/render_error.hpp"
#include "ptnsb/render/trajectory_table.hpp"

namespace ptnsb::render {
namespace {

namespace fs = std::filesystem;

// Every string in the script is a gnuplot single-quoted literal (base/gnuplot_quote.hpp). No text
// of the user's reaches the script at all: gnuplot runs in the figures folder and the script
// names its files by fixed relative names, the titles are made of numbers.
std::string quoted(const char* text) {
  return gnuplot_quote(text);
}
std::string quoted(const std::string& text) {
  return gnuplot_quote(text);
}
std::string quoted(const fs::path& path) {
  return gnuplot_quote(path.string());
}

std::string hex(Colour c) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", c.r, c.g, c.b);
  return buffer;
}

// Shortest round-trip decimals, as in every output (base/number_format.hpp): a .dat value reads
// back to the double the CSV held.
std::string number(double value) {
  return format_number(value);
}

/// Writes `text` to `path` through path.tmp + rename.
void write_file(const fs::path& path, const std::string& text) {
  try {
    write_file_atomically(path, text);
  } catch (const std::runtime_error& e) {
    throw RenderError(std::string("figures: ") + e.what());
  }
}

std::size_t nearest_step(const TrajectoryTable& table, double time) {
  const auto it = std::lower_bound(table.times.begin(), table.times.end(), time);
  if (it == table.times.end()) return table.times.size() - 1;
  const std::size_t k = static_cast<std::size_t>(it - table.times.begin());
  if (k > 0 && time - table.times[k - 1] < *it - time) return k - 1;
  return k;
}

/// The data files gnuplot reads, by their names in the figures folder (where gnuplot runs).
struct DataFiles {
  fs::path trajectories, starts, polygons, errors, inputs, distances;
  std::vector<std::string> distance_titles;
  std::vector<double> polygon_times;
  bool pairwise = true;
  fs::path obstacle_areas, obstacle_segments;  ///< empty paths when there are no obstacles
  /// More than FigureOptions::max_followers_drawn_one_by_one: Figs. 3-5 draw the median and the
  /// extremes over followers from this file instead of one line per follower.
  fs::path over_followers;
  /// Everything Fig. 2 draws: the paths, starts, formation polygons and obstacles.
  Bounds fig2_bounds;
};

/// The median of `values` (reordered).
double median(std::vector<double>& values) {
  const std::size_t m = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(m), values.end());
  const double upper = values[m];
  if (values.size() % 2 == 1) return upper;
  return 0.5 * (upper +
                *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(m)));
}

DataFiles write_data(const TrajectoryTable& table, const fs::path& dir,
                     const FigureOptions& options) {
  DataFiles files{"trajectories.dat",
                  "starts.dat",
                  "polygons.dat",
                  "formation_error.dat",
                  "inputs.dat",
                  "distances.dat",
                  {},
                  {},
                  true,
                  {},
                  {},
                  {},
                  {}};
  const int n = table.follower_count();
  const std::size_t steps = table.times.size();

  // Fig. 2: one gnuplot data block (index) per agent, leader first; starts; polygons.
  std::ostringstream trajectories;
  trajectories << "# x y; index 0 = leader, index i = follower i\n";
  for (int a = 0; a <= n; ++a) {
    trajectories << "# agent " << a << "\n";
    for (std::size_t k = 0; k < steps; ++k) {
      const Vec2& p = table.at(k, a).position;
      files.fig2_bounds.add(p);
      trajectories << number(p.x()) << ' ' << number(p.y()) << '\n';
    }
    trajectories << "\n\n";
  }
  write_file(dir / files.trajectories, trajectories.str());

  // Obstacles: circles and polygons as closed outlines (filled), segments as lines; one block
  // (a blank line apart) each.
  if (!options.obstacles.empty()) {
    std::ostringstream areas, segments;
    areas << "# x y; one closed outline per circle or polygon obstacle\n";
    segments << "# x y; one segment obstacle per block\n";
    bool any_area = false, any_segment = false;
    for (const Obstacle& o : options.obstacles) {
      if (o.shape == ObstacleShape::segment) {
        any_segment = true;
        for (const Vec2& q : o.points) {
          files.fig2_bounds.add(q);
          segments << number(q.x()) << ' ' << number(q.y()) << '\n';
        }
        segments << "\n";
        continue;
      }
      any_area = true;
      std::vector<Vec2> outline = o.points;
      if (o.shape == ObstacleShape::circle) {
        outline.clear();
        for (int k = 0; k < 48; ++k) {
          const double a = 2 * std::numbers::pi * k / 48;
          outline.push_back(o.center + o.radius * Vec2(std::cos(a), std::sin(a)));
        }
      }
      for (std::size_t k = 0; k <= outline.size(); ++k) {
        const Vec2& q = outline[k % outline.size()];
        files.fig2_bounds.add(q);
        areas << number(q.x()) << ' ' << number(q.y()) << '\n';
      }
      areas << "\n";
    }
    if (any_area) {
      files.obstacle_areas = "obstacle_areas.dat";
      write_file(dir / files.obstacle_areas, areas.str());
    }
    if (any_segment) {
      files.obstacle_segments = "obstacle_segments.dat";
      write_file(dir / files.obstacle_segments, segments.str());
    }
  }

  std::ostringstream starts;
  starts << "# agent x y at t = " << number(table.times.front()) << "\n";
  for (int a = 0; a <= n; ++a)
    starts << a << ' ' << number(table.at(0, a).position.x()) << ' '
           << number(table.at(0, a).position.y()) << '\n';
  write_file(dir / files.starts, starts.str());

  // Formation polygons: followers ordered by angle around their centroid, closed.
  std::vector<double> marks = {table.times.front()};
  for (int l = 1; l <= 3; ++l) marks.push_back(options.t0 + l * options.T);
  marks.push_back(table.times.back());
  std::ostringstream polygons;
  polygons << "# x y; one block per time\n";
  for (double mark : marks) {
    if (mark < table.times.front() - 1e-12 || mark > table.times.back() + 1e-12) continue;
    const std::size_t k = nearest_step(table, mark);
    if (!files.polygon_times.empty() && table.times[k] == files.polygon_times.back()) continue;
    files.polygon_times.push_back(table.times[k]);
    Vec2 centroid(0, 0);
    for (int a = 1; a <= n; ++a) centroid += table.at(k, a).position;
    centroid /= n;
    std::vector<int> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 1);
    std::sort(order.begin(), order.end(), [&](int i, int j) {
      const Vec2 di = table.at(k, i).position - centroid, dj = table.at(k, j).position - centroid;
      return std::atan2(di.y(), di.x()) < std::atan2(dj.y(), dj.x());
    });
    polygons << "# t = " << number(table.times[k]) << "\n";
    for (std::size_t m = 0; m <= order.size(); ++m) {
      const Vec2& p = table.at(k, order[m % order.size()]).position;
      polygons << number(p.x()) << ' ' << number(p.y()) << '\n';
    }
    polygons << "\n\n";
  }
  write_file(dir / files.polygons, polygons.str());

  // Fig. 3 and 4: one row per step.
  std::ostringstream errors, inputs;
  errors << "# t";
  for (int a = 1; a <= n; ++a) errors << " e_" << a;
  errors << '\n';
  inputs << "# t ux_leader uy_leader";
  for (int a = 1; a <= n; ++a) inputs << " ux_" << a << " uy_" << a;
  inputs << '\n';
  for (std::size_t k = 0; k < steps; ++k) {
    errors << number(table.times[k]);
    inputs << number(table.times[k]);
    for (int a = 0; a <= n; ++a) {
      const TrajectoryRow& row = table.at(k, a);
      if (a > 0) errors << ' ' << number(row.formation_error);
      inputs << ' ' << number(row.input.x()) << ' ' << number(row.input.y());
    }
    errors << '\n';
    inputs << '\n';
  }
  write_file(dir / files.errors, errors.str());
  write_file(dir / files.inputs, inputs.str());

  // Figs. 3-5 of many followers: the median and the extremes over followers, one row per step.
  if (n > options.max_followers_drawn_one_by_one) {
    files.over_followers = "over_followers.dat";
    std::ostringstream over;
    over << "# over the " << n << " followers at each t: t median_error max_error median_u_x "
         << "min_u_x max_u_x median_u_y min_u_y max_u_y median_nearest min_nearest\n";
    std::vector<double> values(static_cast<std::size_t>(n));
    for (std::size_t k = 0; k < steps; ++k) {
      over << number(table.times[k]);
      for (int column = 0; column < 4; ++column) {
        for (int a = 1; a <= n; ++a) {
          const TrajectoryRow& row = table.at(k, a);
          values[static_cast<std::size_t>(a - 1)] = column == 0   ? row.formation_error
                                                    : column == 1 ? row.input.x()
                                                    : column == 2 ? row.input.y()
                                                                  : row.nearest_distance;
        }
        const auto [low, high] = std::minmax_element(values.begin(), values.end());
        const double lowest = *low, highest = *high;
        over << ' ' << number(median(values));
        if (column == 0) {
          over << ' ' << number(highest);
        } else if (column == 3) {
          over << ' ' << number(lowest);
        } else {
          over << ' ' << number(lowest) << ' ' << number(highest);
        }
      }
      over << '\n';
    }
    write_file(dir / files.over_followers, over.str());
  }

  // Fig. 5: pairwise distances computed here (or the CSV's nearest distance for large N).
  files.pairwise = n <= options.max_followers_for_pairs;
  std::ostringstream distances;
  distances << "# t";
  if (files.pairwise) {
    for (int i = 1; i <= n; ++i)
      for (int j = i + 1; j <= n; ++j) {
        files.distance_titles.push_back("|p_" + std::to_string(i) + " - p_" + std::to_string(j) +
                                        "|");
        distances << " d_" << i << '_' << j;
      }
  } else {
    for (int i = 1; i <= n; ++i) {
      files.distance_titles.push_back("nearest to " + std::to_string(i));
      distances << " nearest_" << i;
    }
  }
  distances << '\n';
  for (std::size_t k = 0; k < steps; ++k) {
    distances << number(table.times[k]);
    if (files.pairwise) {
      for (int i = 1; i <= n; ++i)
        for (int j = i + 1; j <= n; ++j)
          distances << ' ' << number((table.at(k, i).position - table.at(k, j).position).norm());
    } else {
      for (int i = 1; i <= n; ++i) distances << ' ' << number(table.at(k, i).nearest_distance);
    }
    distances << '\n';
  }
  write_file(dir / files.distances, distances.str());
  return files;
}

/// Vertical dashed lines at t0 + lT (the last one, t0+3T, red), each labelled. The labels stand
/// at three heights (graph 0.93, 0.85, 0.77), so that they never overlap however close the
/// marks are (a 16 s run with T = 1 s puts them 1/16 of the width apart).
constexpr const char* kMarkLabelHeights[3] = {"0.93", "0.85", "0.77"};

std::string time_marks(const FigureOptions& o, double t_end) {
  std::ostringstream s;
  s << "unset arrow; unset label\n";
  for (int l = 1; l <= 3; ++l) {
    const double t = o.t0 + l * o.T;
    if (t > t_end) continue;
    s << "set arrow from " << number(t) << ", graph 0 to " << number(t)
      << ", graph 1 nohead dt 2 lw " << (l == 3 ? "1.5" : "1") << " lc rgb "
      << (l == 3 ? "'#cc0000'" : "'#999999'") << " front\n";
    s << "set label "
      << quoted(l == 1   ? "t_0+T"
                : l == 2 ? "t_0+2T"
                         : "t_0+3T")
      << " at " << number(t) << ", graph " << kMarkLabelHeights[l - 1]
      << " left offset character 0.4, 0 front tc rgb " << (l == 3 ? "'#cc0000'" : "'#666666'")
      << "\n";
  }
  return s.str();
}

std::string follower_colour_hex(int follower_1_based, int follower_count) {
  return hex(follower_colour(follower_1_based - 1, follower_count));
}

// Fig. 2's page: the image is as tall as the data needs at the full width (a wide scene such as
// the doorway once filled a third of a 1100 x 800 image, under a key beside it), at most the
// other figures' height; the key goes in a strip below the plot, the margins are fixed, so that
// the plot's box and the data's ranges say where everything is (tests/render/figures_test.cpp).
struct Fig2Page {
  int width = 0, height = 0;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;  ///< the ranges: the data with 4% on each side
  int key_rows = 1;
};
constexpr int kFig2Left = 80, kFig2Right = 30, kFig2Top = 45, kFig2Bottom = 55, kFig2KeyRow = 22,
              kFig2KeyColumns = 4;

Fig2Page fig2_page(const DataFiles& d, int n, int width, int height) {
  const int entries = (d.obstacle_areas.empty() && d.obstacle_segments.empty() ? 0 : 1) +
                      (d.polygon_times.empty() ? 0 : 1) + (d.over_followers.empty() ? n : 1) + 3;
  Fig2Page page;
  page.width = width;
  page.key_rows = (entries + kFig2KeyColumns - 1) / kFig2KeyColumns;
  Bounds b = d.fig2_bounds;
  if (b.empty()) b.add(Vec2(0, 0), 1);
  const Vec2 size = (b.max - b.min).cwiseMax(Vec2(1e-6, 1e-6));
  const Vec2 pad = 0.04 * size;
  page.x0 = b.min.x() - pad.x();
  page.x1 = b.max.x() + pad.x();
  page.y0 = b.min.y() - pad.y();
  page.y1 = b.max.y() + pad.y();
  const double plot_w = width - kFig2Left - kFig2Right;
  const double fixed = kFig2Top + kFig2Bottom + page.key_rows * kFig2KeyRow + 10;
  const double wanted = fixed + plot_w * (page.y1 - page.y0) / (page.x1 - page.x0);
  page.height = static_cast<int>(std::clamp(std::ceil(wanted), fixed + 0.25 * plot_w,
                                            std::max<double>(height, fixed + 0.25 * plot_w)));
  return page;
}

std::string fig2(const DataFiles& d, int n, const Fig2Page& page) {
  std::ostringstream s;
  const double h = page.height, w = page.width;
  s << "set title 'Fig. 2: formation trajectories'\n"
       "set xlabel 'x (m)'; set ylabel 'y (m)'\nset size ratio -1\n"
    << "set lmargin at screen " << number(kFig2Left / w) << "; set rmargin at screen "
    << number(1 - kFig2Right / w) << "\nset tmargin at screen " << number(1 - kFig2Top / h)
    << "; set bmargin at screen " << number((kFig2Bottom + page.key_rows * kFig2KeyRow + 10) / h)
    << "\nset xrange [" << number(page.x0) << ":" << number(page.x1) << "]; set yrange ["
    << number(page.y0) << ":" << number(page.y1) << "]\n"
    << "set key at screen 0.5, screen " << number((page.key_rows * kFig2KeyRow + 5) / h)
    << " center top horizontal maxcols " << kFig2KeyColumns << " samplen 3\n"
    << "set grid lc rgb '#dddddd'\n";
  s << "plot ";
  const std::string obstacle = hex(kObstacleColour);
  if (!d.obstacle_areas.empty()) {
    s << quoted(d.obstacle_areas) << " with filledcurves closed fc rgb '" << obstacle
      << "' fs solid 0.85 noborder title 'obstacles', \\\n  ";
  }
  if (!d.obstacle_segments.empty()) {
    s << quoted(d.obstacle_segments) << " with lines lw 4 lc rgb '" << obstacle << "' title "
      << quoted(d.obstacle_areas.empty() ? "obstacles" : "") << ", \\\n  ";
  }
  for (std::size_t m = 0; m < d.polygon_times.size(); ++m) {
    std::string title;
    if (m == 0) {
      title = "formation at t =";
      for (double t : d.polygon_times) {
        title += ' ';
        title += number(std::round(t * 1000) / 1000);
      }
    }
    s << quoted(d.polygons) << " index " << m << " with linespoints dt 2 lw 1 pt 6 ps 0.8 "
      << "lc rgb '#888888' title " << quoted(title) << ", \\\n  ";
  }
  // The leader's path beneath the followers' and thinner: followers that ride on it (the
  // doorway's 1 and 2, offset along it) stay in view.
  s << quoted(d.trajectories)
    << " index 0 with lines lw 1.25 lc rgb 'black' title 'leader', \\\n  ";
  // Many followers: one key entry for all (their colours follow the index).
  const bool one_by_one = d.over_followers.empty();
  for (int a = 1; a <= n; ++a)
    // followers drawn first are wider, so that one on another's path shows beside it
    s << quoted(d.trajectories) << " index " << a << " with lines lw "
      << (one_by_one ? number(std::round(10 * (2 + 2.0 * (n - a) / std::max(n - 1, 1))) / 10) : "1")
      << " lc rgb '" << follower_colour_hex(a, n) << "' title "
      << (one_by_one ? quoted("follower " + std::to_string(a))
          : a == 1   ? quoted("followers 1-" + std::to_string(n) + " (colour by index)")
                     : quoted(""))
      << ", \\\n  ";
  s << quoted(d.starts) << " using 2:3 every ::1 with points pt 7 ps 1.3 lc rgb '#333333' "
    << "title 'follower starts', \\\n  " << quoted(d.starts)
    << " using 2:3 every ::0::0 with points pt 5 ps 1.5 lc rgb 'black' "
    << "title 'leader start'\n";
  s << "set size noratio\nunset lmargin; unset rmargin; unset tmargin; unset bmargin\n";
  return s.str();
}

std::string fig3(const DataFiles& d, int n, const FigureOptions& o, double t_end) {
  std::ostringstream s;
  s << "set multiplot layout 2,1 title 'Fig. 3: formation tracking errors ||p_i - p_0 - "
       "{/Symbol d}_i||'\n";
  s << "set key outside right top\nset grid lc rgb '#dddddd'\nset xlabel 't (s)'\n";
  for (int panel = 0; panel < 2; ++panel) {
    s << time_marks(o, t_end);
    if (panel == 0)
      s << "unset logscale y\nset ylabel 'error (m)'\n";
    else
      s << "set logscale y\nset format y '10^{%L}'\nset ylabel 'error (m), log scale'\n";
    s << "plot ";
    if (!d.over_followers.empty()) {  // columns 2, 3: median and max over followers
      for (const int column : {2, 3}) {
        s << quoted(d.over_followers) << " using 1:";
        if (panel == 0)
          s << column;
        else
          s << "($" << column << " > 1e-9 ? $" << column << " : 1e-9)";
        s << " with lines lw "
          << (column == 2 ? "2 lc rgb '#1f77b4' title 'median over the "
                          : "1.5 lc rgb '#d62728' title 'max over the ")
          << n << " followers'" << (column == 2 ? ", \\\n  " : "\n");
      }
      continue;
    }
    for (int a = 1; a <= n; ++a) {
      const int column = a + 1;
      s << quoted(d.errors) << " using 1:";
      if (panel == 0)
        s << column;
      else
        s << "($" << column << " > 1e-9 ? $" << column << " : 1e-9)";
      s << " with lines lw 1.5 lc rgb '" << follower_colour_hex(a, n) << "' title 'follower " << a
        << "'" << (a < n ? ", \\\n  " : "\n");
    }
  }
  s << "unset logscale y\nset format y '% h'\nunset multiplot\n";
  return s.str();
}

std::string fig4(const DataFiles& d, int n, const FigureOptions& o, double t_end) {
  std::ostringstream s;
  s << "set multiplot layout 2,1 title 'Fig. 4: control inputs u_i(t)'\n";
  s << "set key outside right top\nset grid lc rgb '#dddddd'\nset xlabel 't (s)'\n";
  for (int axis = 0; axis < 2; ++axis) {
    s << time_marks(o, t_end);
    s << "set ylabel " << quoted(axis == 0 ? "u_x (m/s)" : "u_y (m/s)") << "\nplot ";
    if (!d.over_followers.empty()) {
      // Columns 4-6 (u_x) or 7-9 (u_y): median, min, max over followers; the inputs are signed,
      // so the band between the min and the max shows both extremes.
      const int first = axis == 0 ? 4 : 7;
      s << quoted(d.over_followers) << " using 1:" << first + 1 << ":" << first + 2
        << " with filledcurves fc rgb '#9ecae1' fs transparent solid 0.5 noborder title "
        << quoted("min to max over the " + std::to_string(n) + " followers") << ", \\\n  "
        << quoted(d.over_followers) << " using 1:" << first
        << " with lines lw 2 lc rgb '#1f77b4' title 'median', \\\n  ";
    }
    for (int a = 1; a <= n && d.over_followers.empty(); ++a)
      s << quoted(d.inputs) << " using 1:" << (2 + 2 * a + axis) << " with lines lw 1.5 lc rgb '"
        << follower_colour_hex(a, n) << "' title 'follower " << a << "', \\\n  ";
    s << quoted(d.inputs) << " using 1:" << (2 + axis)
      << " with lines dt 2 lw 2 lc rgb 'black' title 'leader u_0'\n";
  }
  s << "unset multiplot\n";
  return s.str();
}

std::string fig5(const DataFiles& d, int n, const FigureOptions& o, double t_end) {
  std::ostringstream s;
  s << "set title "
    << quoted(d.pairwise && d.over_followers.empty() ? "Fig. 5: distances between followers"
                                                     : "Fig. 5: distance to the nearest follower")
    << "\nset key outside right top\nset grid lc rgb '#dddddd'\nset xlabel 't (s)'\n"
       "set ylabel 'distance (m)'\nset yrange [0:*]\n";
  s << time_marks(o, t_end);
  s << "plot ";
  if (!d.over_followers.empty()) {  // columns 10, 11: median and min of the nearest distance
    s << quoted(d.over_followers)
      << " using 1:10 with lines lw 2 lc rgb '#1f77b4' title 'median distance to the nearest', "
         "\\\n  "
      << quoted(d.over_followers) << " using 1:11 with lines lw 1.5 lc rgb '#d62728' title "
      << quoted("min over the " + std::to_string(n) + " followers") << ", \\\n  ";
  }
  for (std::size_t c = 0; c < d.distance_titles.size() && d.over_followers.empty(); ++c)
    s << quoted(d.distances) << " using 1:" << (c + 2) << " with lines lw 1.5 lc "
      << ((c < kFollowerPalette.size()) ? "rgb '" + hex(kFollowerPalette[c]) + "'"
                                        : std::to_string(c + 1))
      << " title " << quoted(d.distance_titles[c]) << ", \\\n  ";
  // Contact distances r_i + r_j (distinct values, at most 3; else the smallest).
  std::vector<double> contact;
  for (int i = 0; i < n && !o.radii.empty(); ++i)
    for (int j = i + 1; j < n; ++j) {
      const double v = o.radii[static_cast<std::size_t>(i)] + o.radii[static_cast<std::size_t>(j)];
      if (std::none_of(contact.begin(), contact.end(),
                       [&](double c) { return std::abs(c - v) < 1e-12; }))
        contact.push_back(v);
    }
  std::sort(contact.begin(), contact.end());
  if (contact.size() > 3) contact.erase(contact.begin() + 1, contact.end());
  for (std::size_t c = 0; c < contact.size(); ++c)
    s << number(contact[c]) << " with lines dt 3 lw 2 lc rgb '#cc0000' title "
      << quoted((contact.size() == 1 && n > 2 && o.radii.size() > 2 &&
                         std::adjacent_find(o.radii.begin(), o.radii.end(),
                                            std::not_equal_to<>()) != o.radii.end()
                     ? std::string("min r_i + r_j = ")
                     : std::string("r_i + r_j = ")) +
                number(contact[c]))
      << ", \\\n  ";
  s << number(o.R) << " with lines dt 2 lw 2 lc rgb '#555555' title "
    << quoted("R = " + number(o.R)) << "\nset yrange [*:*]\n";
  return s.str();
}

}  // namespace

FigureFiles make_figures(const fs::path& run_dir, const FigureOptions& options) {
  if (!(options.T > 0)) throw RenderError("figures: T must be > 0, got " + number(options.T));
  if (options.width < 100 || options.height < 100 || options.width > 8000 || options.height > 8000)
    throw RenderError("figures: width and height must be between 100 and 8000 pixels");
  const fs::path gnuplot = require_program("figures", "gnuplot", "gnuplot-nox");
  const TrajectoryTable table = read_trajectory_csv(run_dir / "trajectory.csv");
  const int n = table.follower_count();
  if (!options.radii.empty() && static_cast<int>(options.radii.size()) != n)
    throw RenderError("figures: radii has " + std::to_string(options.radii.size()) +
                      " entries but trajectory.csv has " + std::to_string(n) + " followers");

  const fs::path dir = run_dir / "figures";
  // A run folder may come from someone else (output_directory.hpp): a figures/ that is a link is
  // refused, and everything gnuplot and this function write is made in a folder just made here,
  // then renamed into figures/ (a planted link there is replaced, never written through).
  std::optional<PrivateDirectory> work;
  try {
    ensure_output_directory(dir, "figures");
    work.emplace(dir, "figures");
  } catch (const std::runtime_error& e) {
    throw RenderError(std::string(e.what()).rfind("figures", 0) == 0
                          ? e.what()
                          : std::string("figures: ") + e.what());
  }
  const DataFiles data = write_data(table, work->path(), options);
  const double t_end = table.times.back();

  struct Figure {
    std::string name, body;
    int width, height;
  };
  const Fig2Page page = fig2_page(data, n, options.width, options.height);
  const std::vector<Figure> figures = {
      {"fig2_trajectories", fig2(data, n, page), page.width, page.height},
      {"fig3_formation_error", fig3(data, n, options, t_end), options.width, options.height},
      {"fig4_inputs", fig4(data, n, options, t_end), options.width, options.height},
      {"fig5_distances", fig5(data, n, options, t_end), options.width, options.height}};
  FigureFiles result;
  std::ostringstream script;
  script << "# Generated by ptnsb (render/figures.cpp) from ../trajectory.csv; redraw in this "
            "folder with `gnuplot figures.gp`\nset encoding utf8\n";
  std::vector<std::string> outputs;
  for (const Figure& f : figures) {
    const std::string size = std::to_string(f.width) + "," + std::to_string(f.height);
    for (const char* extension : {".png", ".svg"}) {
      const std::string output = f.name + extension;
      outputs.push_back(output);
      script << "\n# " << output << "\nreset\n";
      if (std::string(extension) == ".png")
        script << "set terminal pngcairo size " << size
               << " enhanced font 'sans,12' background rgb 'white'\n";
      else
        script << "set terminal svg size " << size
               << " enhanced font 'sans,12' background rgb 'white'\n";
      script << "set output " << quoted(output) << "\n" << f.body << "unset output\n";
    }
  }
  write_file(*work / "figures.gp", script.str());

  int status = 0;
  std::string tail;
  {
    ChildProcess process(gnuplot, {"figures.gp"}, *work / "gnuplot.log", false, work->path());
    status = process.wait();
    tail = process.log_tail();
  }
  // gnuplot's log is kept beside the figures when it said anything, and always on a failure.
  const fs::path log = dir / "gnuplot.log";
  std::error_code ec;
  fs::remove(log, ec);  // an earlier run's; a link is removed, not followed
  if (!tail.empty() || status != 0) (void)work->move_out("gnuplot.log", log);
  if (status != 0) {
    throw RenderError("figures: gnuplot failed with exit status " + std::to_string(status) +
                      " on " + (dir / "figures.gp").string() + ": " + tail);
  }
  for (const std::string& output : outputs) {
    if (!fs::exists(*work / output))
      throw RenderError("figures: gnuplot did not write " + output + " (log: " + log.string() +
                        ")");
  }
  std::vector<fs::path> written = {
      data.trajectories,   data.starts,    data.polygons,       data.errors,
      data.inputs,         data.distances, data.obstacle_areas, data.obstacle_segments,
      data.over_followers, "figures.gp"};
  written.insert(written.end(), outputs.begin(), outputs.end());
  for (const fs::path& name : written) {
    if (name.empty()) continue;
    if (const std::string error = work->move_out(name.string(), dir / name); !error.empty()) {
      throw RenderError("figures: " + error);
    }
  }
  result.script = dir / "figures.gp";
  for (const std::string& output : outputs) {
    (fs::path(output).extension() == ".png" ? result.png : result.svg).push_back(dir / output);
  }
  result.data = {dir / data.trajectories, dir / data.starts, dir / data.polygons,
                 dir / data.errors,       dir / data.inputs, dir / data.distances};
  return result;
}

}  // namespace ptnsb::render
