// A run folder from someone else may hold symbolic links where ptnsb writes (`ptnsb run --out DIR
// --force`, `ptnsb figures DIR`): each output replaces a link, never writes through it, so a link
// to a file of the user's cannot have that file overwritten.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../test_support.hpp"
#include "ptnsb/base/atomic_file.hpp"
#include "ptnsb/io/csv_recorder.hpp"
#if PTNSB_HAVE_RENDER
#include "ptnsb/render/figures.hpp"
#include "ptnsb/render/render_error.hpp"
#endif

namespace ptnsb {
namespace {

namespace fs = std::filesystem;

using testing::fresh_directory;
using testing::read_file;

TEST(PlantedLinks, WholeFileOutputsReplaceALinkAndItsTemporaryNeverFollowThem) {
  const fs::path dir = fresh_directory("atomic");
  const fs::path victim = dir / "victim.txt";
  std::ofstream(victim) << "the user's file\n";
  fs::create_directories(dir / "run");
  fs::create_symlink(victim, dir / "run" / "summary.json.tmp");
  fs::create_symlink(victim, dir / "run" / "contacts.csv");
  write_file_atomically(dir / "run" / "summary.json", "{}\n");
  write_file_atomically(dir / "run" / "contacts.csv", "step\n");
  EXPECT_EQ(read_file(victim), "the user's file\n");
  EXPECT_EQ(read_file(dir / "run" / "summary.json"), "{}\n");
  EXPECT_FALSE(fs::is_symlink(dir / "run" / "contacts.csv"));
  EXPECT_FALSE(fs::exists(dir / "run" / "summary.json.tmp"));
}

TEST(PlantedLinks, TrajectoryCsvReplacesALink) {
  const fs::path dir = fresh_directory("trajectory");
  const fs::path victim = dir / "victim.txt";
  std::ofstream(victim) << "the user's file\n";
  fs::create_symlink(victim, dir / "trajectory.csv");
  { TrajectoryRecorder recorder(dir / "trajectory.csv", 1); }
  EXPECT_EQ(read_file(victim), "the user's file\n");
  EXPECT_FALSE(fs::is_symlink(dir / "trajectory.csv"));
}

#if PTNSB_HAVE_RENDER
TEST(PlantedLinks, FiguresReplaceLinkedTemporariesAndRefuseALinkedFolder) {
  const fs::path dir = fresh_directory("figures");
  const fs::path victim = dir / "victim.txt";
  std::ofstream(victim) << "the user's file\n";
  const fs::path run = dir / "run";
  fs::create_directories(run / "figures");
  std::string csv = "t,agent,x,y,u_x,u_y,phat_x,phat_y,formation_error,nearest_distance,conflict\n";
  for (int k = 0; k <= 10; ++k) {
    const std::string t = std::to_string(k * 0.1);
    csv += t + ",0," + t + ",0,1,0," + t + ",0,0,1,0\n" + t + ",1," + t + ",1,1,0," + t +
           ",0,0.1,1,0\n";
  }
  std::ofstream(run / "trajectory.csv") << csv;
  for (const char* name : {"fig2_trajectories.png.tmp", "fig3_formation_error.svg.tmp",
                           "trajectories.dat.tmp", "figures.gp.tmp"}) {
    fs::create_symlink(victim, run / "figures" / name);
  }
  const render::FigureFiles files = render::make_figures(run, {});
  EXPECT_EQ(files.png.size(), 4u);
  EXPECT_EQ(read_file(victim), "the user's file\n");
  // figures/ itself a link: the figures would land wherever it points.
  const fs::path other = dir / "other";
  fs::create_directories(other);
  fs::remove_all(run / "figures");
  fs::create_symlink(other, run / "figures");
  EXPECT_THROW(render::make_figures(run, {}), render::RenderError);
  EXPECT_TRUE(fs::is_empty(other));
}

// `ptnsb figures DIR` of a folder whose trajectory.csv is a link to /dev/zero: one endless line
// was read until the memory ran out. Only a regular file is read.
TEST(PlantedLinks, FiguresRefuseATrajectoryThatIsNotARegularFile) {
  const fs::path run = fresh_directory("zero");
  fs::create_symlink("/dev/zero", run / "trajectory.csv");
  try {
    render::make_figures(run, {});
    ADD_FAILURE() << "a trajectory.csv linked to /dev/zero was read";
  } catch (const render::RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("is not a regular file"), std::string::npos) << e.what();
  }
}
#endif

}  // namespace
}  // namespace ptnsb
