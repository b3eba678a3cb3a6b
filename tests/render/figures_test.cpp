// Figures 2-5 from a synthetic trajectory.csv: PNGs decode at the requested size, SVGs exist,
// the distance data are computed from the positions.
#include "ptnsb/render/figures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "ptnsb/render/external_program.hpp"
#include "ptnsb/render/render_error.hpp"
#include "ptnsb/render/trajectory_table.hpp"
#include "render_test_support.hpp"

namespace ptnsb::render {
namespace {

/// Writes run_dir/trajectory.csv for the synthetic paper-like run, every `every`-th of 1 ms steps.
void write_csv(const std::filesystem::path& run_dir, double duration, int every) {
  const Model model = testing::paper_like_model(duration);
  std::ofstream out(run_dir / "trajectory.csv");
  out << "t,agent,x,y,u_x,u_y,phat_x,phat_y,formation_error,nearest_distance,conflict\n";
  const long steps = std::lround(duration / 1e-3);
  for (long k = 0; k <= steps; k += every) {
    const double t = static_cast<double>(k) * 1e-3;
    const State s = testing::state_at(model, t);
    const Vec2 uL = (testing::leader_at(t + 1e-6) - testing::leader_at(t)) / 1e-6;
    auto nearest = [&](const Vec2& p, int self) {
      double d = kInfinity;
      for (int j = 0; j < 4; ++j)
        if (j != self) d = std::min(d, (p - s.position[static_cast<std::size_t>(j)]).norm());
      return d;
    };
    out << t << ",0," << s.leader_position.x() << ',' << s.leader_position.y() << ',' << uL.x()
        << ',' << uL.y() << ',' << s.leader_position.x() << ',' << s.leader_position.y() << ",0,"
        << nearest(s.leader_position, -1) << ",0\n";
    for (int i = 0; i < 4; ++i) {
      const auto fi = static_cast<std::size_t>(i);
      const Vec2 p = s.position[fi];
      const double error = (p - s.leader_position - model.followers[fi].offset).norm();
      const Vec2 u = uL + 2 * (s.leader_position + model.followers[fi].offset - p);
      out << t << ',' << i + 1 << ',' << p.x() << ',' << p.y() << ',' << u.x() << ',' << u.y()
          << ',' << s.leader_position.x() << ',' << s.leader_position.y() << ',' << error << ','
          << nearest(p, i) << ',' << (nearest(p, i) <= 0.5 ? 1 : 0) << '\n';
    }
  }
}

TEST(Figures, WritesFourPngsAndSvgsFromTrajectoryCsv) {
  ASSERT_FALSE(find_program("gnuplot").empty()) << "install the Debian package 'gnuplot-nox'";
  const auto run_dir = testing::fresh_directory("run");
  write_csv(run_dir, 6.0, 10);
  FigureOptions options;
  options.radii = {0.1, 0.1, 0.1, 0.1};
  options.width = 900;
  options.height = 640;
  const FigureFiles files = make_figures(run_dir, options);
  ASSERT_EQ(files.png.size(), 4u);
  ASSERT_EQ(files.svg.size(), 4u);
  for (const char* name :
       {"fig2_trajectories", "fig3_formation_error", "fig4_inputs", "fig5_distances"}) {
    const auto png = run_dir / "figures" / (std::string(name) + ".png");
    const auto svg = run_dir / "figures" / (std::string(name) + ".svg");
    const testing::Image image = testing::load_png(png);
    EXPECT_EQ(image.width, 900) << png;
    // Fig. 2 is as tall as its data needs at that width, at most the others' height
    if (std::string(name) == "fig2_trajectories") {
      EXPECT_LE(image.height, 640) << png;
      EXPECT_GE(image.height, 200) << png;
    } else {
      EXPECT_EQ(image.height, 640) << png;
    }
    std::ifstream in(svg);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find("<svg"), std::string::npos) << svg;
    EXPECT_NE(text.str().find("</svg>"), std::string::npos) << svg << " is incomplete";
    EXPECT_FALSE(std::filesystem::exists(png.string() + ".tmp"));
  }
  EXPECT_TRUE(std::filesystem::exists(run_dir / "figures/figures.gp"));
}

TEST(Figures, PairwiseDistancesAreComputedFromPositions) {
  ASSERT_FALSE(find_program("gnuplot").empty()) << "install the Debian package 'gnuplot-nox'";
  const auto run_dir = testing::fresh_directory("run");
  write_csv(run_dir, 1.0, 100);
  make_figures(run_dir, {});
  const TrajectoryTable table = read_trajectory_csv(run_dir / "trajectory.csv");
  std::ifstream in(run_dir / "figures/distances.dat");
  std::string header, row;
  std::getline(in, header);
  EXPECT_EQ(header, "# t d_1_2 d_1_3 d_1_4 d_2_3 d_2_4 d_3_4");
  for (std::size_t k = 0; k < table.times.size(); ++k) {
    ASSERT_TRUE(std::getline(in, row));
    std::istringstream fields(row);
    double t = 0;
    fields >> t;
    EXPECT_DOUBLE_EQ(t, table.times[k]);
    for (int i = 1; i <= 4; ++i)
      for (int j = i + 1; j <= 4; ++j) {
        double d = 0;
        fields >> d;
        EXPECT_NEAR(d, (table.at(k, i).position - table.at(k, j).position).norm(), 1e-8);
      }
  }
}

TEST(Figures, MalformedCsvIsReportedWithTheLine) {
  const auto run_dir = testing::fresh_directory("run");
  std::ofstream(run_dir / "trajectory.csv") << "t,agent,x,y\n0,0,1,2\n";
  try {
    make_figures(run_dir, {});
    FAIL() << "expected RenderError";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("line 1: header is 't,agent,x,y'"), std::string::npos)
        << e.what();
  }
  std::ofstream(run_dir / "trajectory.csv")
      << "t,agent,x,y,u_x,u_y,phat_x,phat_y,formation_error,nearest_distance,conflict\n"
         "0,0,0,0,0,0,0,0,0,1,0\n0,1,1,0,0,0,0,0,0,1,0\n0.1,0,0,0,0,0,0,0,0,1,0\n"
         "0.1,2,1,0,0,0,0,0,0,1,0\n";
  try {
    read_trajectory_csv(run_dir / "trajectory.csv");
    FAIL() << "expected RenderError";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("line 5: agent 2 where agent 1 was expected"),
              std::string::npos)
        << e.what();
  }
}

/// run_dir/trajectory.csv of `n` followers 0.1 s apart over `duration`: follower i (1-based)
/// has error i * exp(-t), input (i, -i) * exp(-t) and nearest distance 1 + i.
void write_crowd_csv(const std::filesystem::path& run_dir, int n, double duration) {
  std::ofstream out(run_dir / "trajectory.csv");
  out << "t,agent,x,y,u_x,u_y,phat_x,phat_y,formation_error,nearest_distance,conflict\n";
  for (int k = 0; k * 0.1 <= duration + 1e-9; ++k) {
    const double t = 0.1 * k, decay = std::exp(-t);
    out << t << ",0,0,0,0,0,0,0,0,1,0\n";
    for (int i = 1; i <= n; ++i)
      out << t << ',' << i << ',' << i << ",0," << i * decay << ',' << -i * decay << ",0,0,"
          << i * decay << ',' << 1 + i << ",0\n";
  }
}

/// The gnuplot commands of one figure in figures.gp (its PNG part).
std::string figure_script(const std::filesystem::path& run_dir, const std::string& name) {
  std::ifstream in(run_dir / "figures/figures.gp");
  std::stringstream text;
  text << in.rdbuf();
  const std::string all = text.str();
  const std::size_t from = all.find("# " + name + ".png");
  const std::size_t to = all.find("\n# ", from + 1);
  return from == std::string::npos ? "" : all.substr(from, to - from);
}

// More than 10 followers: Figs. 3-5 draw the median and the extremes over followers (from
// over_followers.dat, whose numbers are checked here) instead of one line each.
TEST(Figures, ManyFollowersAreDrawnAsTheirMedianAndExtremes) {
  ASSERT_FALSE(find_program("gnuplot").empty()) << "install the Debian package 'gnuplot-nox'";
  const auto run_dir = testing::fresh_directory("run");
  write_crowd_csv(run_dir, 11, 1.0);
  make_figures(run_dir, {});
  for (const char* figure : {"fig3_formation_error", "fig4_inputs", "fig5_distances"}) {
    const std::string script = figure_script(run_dir, figure);
    ASSERT_FALSE(script.empty()) << figure;
    EXPECT_EQ(script.find("title 'follower "), std::string::npos) << figure << ":\n" << script;
    EXPECT_NE(script.find("'over_followers.dat'"), std::string::npos) << figure;
    EXPECT_NE(script.find("median"), std::string::npos) << figure;
  }
  std::ifstream in(run_dir / "figures/over_followers.dat");
  std::string header, row;
  std::getline(in, header);
  ASSERT_TRUE(std::getline(in, row));  // t = 0: errors 1..11, u_x 1..11, u_y -11..-1
  std::istringstream fields(row);
  std::vector<double> v(11);
  for (double& x : v) fields >> x;
  const std::vector<double> expected = {0, 6, 11, 6, 1, 11, -6, -11, -1, 7, 2};
  for (std::size_t k = 0; k < v.size(); ++k) EXPECT_DOUBLE_EQ(v[k], expected[k]) << header;
  // Ten followers still get a line each.
  const auto ten = testing::fresh_directory("ten");
  write_crowd_csv(ten, 10, 1.0);
  make_figures(ten, {});
  EXPECT_NE(figure_script(ten, "fig3_formation_error").find("title 'follower 10'"),
            std::string::npos);
}

// The labels t0+T, t0+2T, t0+3T stand at three heights: however close the marks (T = 1 s in a
// 16 s run, the doorway's), no two can overlap.
TEST(Figures, TimeMarkLabelsNeverShareARow) {
  ASSERT_FALSE(find_program("gnuplot").empty()) << "install the Debian package 'gnuplot-nox'";
  const auto run_dir = testing::fresh_directory("run");
  write_crowd_csv(run_dir, 4, 16.0);
  make_figures(run_dir, {});
  const std::string script = figure_script(run_dir, "fig4_inputs");
  std::set<std::string> heights;
  int labels = 0;
  for (std::size_t at = script.find("set label "); at != std::string::npos;
       at = script.find("set label ", at + 1)) {
    const std::size_t graph = script.find(", graph ", at);
    const std::string rest = script.substr(graph + 8, 4);
    heights.insert(rest);
    ++labels;
  }
  EXPECT_EQ(labels, 6) << script;  // three marks in each of the two panels
  EXPECT_EQ(heights.size(), 3u) << script;
}

// The number after `key` in `text` ("set xrange [" -> its first number), or NaN.
double number_after(const std::string& text, const std::string& key, std::size_t from = 0) {
  const std::size_t at = text.find(key, from);
  return at == std::string::npos ? std::nan("")
                                 : std::strtod(text.c_str() + at + key.size(), nullptr);
}

// Fig. 2 of a wide scene (a wall 26 m long beside the paper's 3 m of paths: the doorway's shape)
// fills its image: the ranges are the data's (every point of the .dat files inside, at most 10%
// more on a side), the image is as tall as the data at its width, so that the data's box, at
// `size ratio -1` in the fixed margins, covers over half of the image (a third of the height
// before); and the leader's line is drawn before (beneath) the followers' and thinner.
TEST(Figures, Fig2IsScaledToItsDataWithTheLeaderBeneath) {
  ASSERT_FALSE(find_program("gnuplot").empty()) << "install the Debian package 'gnuplot-nox'";
  const auto run_dir = testing::fresh_directory("run");
  write_csv(run_dir, 6.0, 10);
  FigureOptions options;
  options.radii = {0.1, 0.1, 0.1, 0.1};
  options.obstacles = {Obstacle::segment(Vec2(-12, -1.5), Vec2(14, -1.5))};
  make_figures(run_dir, options);
  const std::string script = figure_script(run_dir, "fig2_trajectories");
  ASSERT_FALSE(script.empty());
  const double width = number_after(script, "size "),
               height =
                   number_after(script, "size " + std::to_string(static_cast<int>(width)) + ",");
  const double x0 = number_after(script, "set xrange ["),
               x1 = number_after(script, ":", script.find("set xrange ["));
  const double y0 = number_after(script, "set yrange ["),
               y1 = number_after(script, ":", script.find("set yrange ["));
  const double left = number_after(script, "set lmargin at screen "),
               right = number_after(script, "set rmargin at screen "),
               top = number_after(script, "set tmargin at screen "),
               bottom = number_after(script, "set bmargin at screen ");
  ASSERT_FALSE(std::isnan(x0 + x1 + y0 + y1 + left + right + top + bottom + width + height))
      << "fig2 sets no explicit ranges and margins:\n"
      << script;
  // every point of the data files Fig. 2 reads lies inside the ranges, which add at most 10%
  double lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
  for (const char* file : {"trajectories.dat", "obstacle_segments.dat", "polygons.dat"}) {
    std::ifstream in(run_dir / "figures" / file);
    ASSERT_TRUE(in) << file;
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream row(line);
      double x = 0, y = 0;
      row >> x >> y;
      lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x), lo_y = std::min(lo_y, y),
      hi_y = std::max(hi_y, y);
    }
  }
  EXPECT_TRUE(x0 <= lo_x && hi_x <= x1 && y0 <= lo_y && hi_y <= y1)
      << "ranges [" << x0 << ", " << x1 << "] x [" << y0 << ", " << y1 << "], data [" << lo_x
      << ", " << hi_x << "] x [" << lo_y << ", " << hi_y << "]";
  EXPECT_LE(x1 - x0, 1.1 * (hi_x - lo_x));
  EXPECT_LE(y1 - y0, 1.1 * (hi_y - lo_y));
  // the data's box at size ratio -1 in the plot's box, against the whole image
  const double plot_w = (right - left) * width, plot_h = (top - bottom) * height;
  const double scale = std::min(plot_w / (x1 - x0), plot_h / (y1 - y0));
  const double used = (x1 - x0) * scale * (y1 - y0) * scale / (width * height);
  EXPECT_GE(used, 0.5) << "the data covers " << used << " of the " << width << " x " << height
                       << " image";
  EXPECT_GE((y1 - y0) * scale / height, 0.5)
      << "the data uses " << (y1 - y0) * scale / height << " of the image's height";
  // the leader's line (index 0) before every follower's, and thinner
  const std::size_t plot = script.find("\nplot ");
  const std::size_t leader = script.find("index 0 with lines lw", plot);
  const double leader_lw = number_after(script, "lw ", leader);
  for (int a = 1; a <= 4; ++a) {
    const std::size_t follower = script.find("index " + std::to_string(a) + " with lines lw", plot);
    ASSERT_NE(follower, std::string::npos) << script;
    EXPECT_LT(leader, follower) << "follower " << a << " is drawn beneath the leader's line";
    EXPECT_LT(leader_lw, number_after(script, "lw ", follower)) << "follower " << a;
  }
}

TEST(Figures, MissingGnuplotIsReportedWithItsDebianPackage) {
  const auto run_dir = testing::fresh_directory("run");
  write_csv(run_dir, 0.1, 10);
  const std::string saved = std::getenv("PATH") ? std::getenv("PATH") : "";
  setenv("PATH", "/nonexistent-ptnsb-path", 1);
  std::string message;
  try {
    make_figures(run_dir, {});
  } catch (const RenderError& e) {
    message = e.what();
  }
  setenv("PATH", saved.c_str(), 1);
  EXPECT_NE(message.find("program 'gnuplot' not found on PATH; install the Debian package "
                         "'gnuplot-nox'"),
            std::string::npos)
      << message;
}

}  // namespace
}  // namespace ptnsb::render
