// Rendering is passive: the same scene gives the same summary and trajectory with frames and video.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "ptnsb/io/csv_recorder.hpp"
#include "ptnsb/io/summary.hpp"
#include "ptnsb/render/frame_recorder.hpp"
#include "test_support.hpp"

namespace ptnsb {
namespace {

namespace fs = std::filesystem;

// Runs the scene into `dir`, optionally with PNG frames and video; returns the summary without
// its measurements of the machine (wall-clock time and peak memory, which rendering does change).
nlohmann::json run_into(const Model& model, const fs::path& dir, bool render) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  MetricsMonitor metrics;
  TrajectoryRecorder trajectory(dir / "trajectory.csv");
  std::vector<Monitor*> monitors{&metrics, &trajectory};
  std::unique_ptr<render::FrameRecorder> frames;
  if (render) {
    render::RenderOptions options;
    options.out_dir = dir;
    options.png = true;
    options.video = true;
    options.width = 320;
    options.height = 240;
    frames = std::make_unique<render::FrameRecorder>(model, options);
    monitors.push_back(frames.get());
  }
  const RunEnd end = run_simulation(model, monitors);
  if (frames) {
    EXPECT_EQ(frames->error(), "");
  }
  nlohmann::json summary = make_summary(model, metrics.metrics(), end, check_model(model));
  summary.erase("wall_seconds");
  summary.erase("peak_rss_bytes");
  return summary;
}

TEST(Rendering, DoesNotChangeTheSimulation) {
  const Model model = testing::scene("paper-corrected", {{"time.duration", "2"}});
  const fs::path base = testing::fresh_directory("render_passive");
  const nlohmann::json plain = run_into(model, base / "plain", false);
  const nlohmann::json rendered = run_into(model, base / "rendered", true);
  EXPECT_EQ(plain.dump(), rendered.dump());
  EXPECT_EQ(testing::read_file(base / "plain" / "trajectory.csv"),
            testing::read_file(base / "rendered" / "trajectory.csv"));
  long pngs = 0;
  for (const auto& entry : fs::directory_iterator(base / "rendered" / "frames")) {
    pngs += entry.path().extension() == ".png";
  }
  EXPECT_EQ(pngs, render::expected_frame_count(2.0, 30));
  EXPECT_GT(fs::file_size(base / "rendered" / "video.mp4"), 1000u);
}

}  // namespace
}  // namespace ptnsb
