// Figures 2-5 from a synthetic trajectory.csv: PNGs decode at the requested size, SVGs exist,
// the distance data are computed from the positions.
#include "ptnsb/render/figures.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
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
    EXPECT_EQ(image.height, 640) << png;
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
