// finish_run_folder (workflow/finish_run_folder.hpp), the one end of `ptnsb run` and Python's
// ptnsb.run(out=...): a viewer that cannot be made fails the run, in the result and on disk, and
// loses no other output.
#include "workflow/finish_run_folder.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "ptnsb/checks/assumptions.hpp"
#include "test_support.hpp"

namespace ptnsb {
namespace {

namespace fs = std::filesystem;

RecordedRun record_short_run(const fs::path& dir) {
  const Model model = testing::scene("paper-corrected", {{"duration", "0.2"}});
  RecordOptions options;
  options.out = dir;
  return record_run(model, check_scene(model), options);
}

nlohmann::json summary_on_disk(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  return nlohmann::json::parse(in);
}

TEST(FinishRunFolder, AFailedViewerFailsTheRunAndSaysSoInTheSummary) {
  const fs::path dir = testing::fresh_directory("finish_viewer_fails");
  RecordedRun recorded = record_short_run(dir);
  ASSERT_EQ(recorded.end.status, RunStatus::completed);
  // A trajectory.csv the viewer refuses: a header and nothing else.
  std::ofstream(dir / "trajectory.csv") << "not,a,trajectory\n";
  workflow::FinishDef def;
  def.out = dir;
  def.viewer = true;
  const workflow::FinishResult result = workflow::finish_run_folder(def, recorded);
  ASSERT_EQ(result.errors.size(), 1u);
  EXPECT_NE(result.errors[0].find("viewer:"), std::string::npos) << result.errors[0];
  EXPECT_EQ(recorded.end.status, RunStatus::failed);
  EXPECT_FALSE(fs::exists(dir / "viewer.html"));
  const nlohmann::json summary = summary_on_disk(dir);
  EXPECT_EQ(summary.at("status"), "failed");
  EXPECT_EQ(summary.at("reason"), result.errors[0]);
  EXPECT_EQ(summary.at("viewer_error"), result.errors[0]);
  EXPECT_GT(summary.at("render_seconds").get<double>(), 0.0);
  EXPECT_TRUE(fs::exists(dir / "followers.csv"));
}

TEST(FinishRunFolder, AGoodViewerKeepsTheRunCompleted) {
  const fs::path dir = testing::fresh_directory("finish_viewer_ok");
  RecordedRun recorded = record_short_run(dir);
  workflow::FinishDef def;
  def.out = dir;
  def.viewer = true;
  const workflow::FinishResult result = workflow::finish_run_folder(def, recorded);
  EXPECT_TRUE(result.errors.empty());
  EXPECT_EQ(result.written, std::vector<std::string>{"viewer.html"});
  EXPECT_TRUE(fs::exists(dir / "viewer.html"));
  const nlohmann::json summary = summary_on_disk(dir);
  EXPECT_EQ(summary.at("status"), "completed");
  EXPECT_FALSE(summary.contains("viewer_error"));
}

TEST(FinishRunFolder, NothingToDrawLeavesTheSummaryAsRecorded) {
  const fs::path dir = testing::fresh_directory("finish_nothing");
  RecordedRun recorded = record_short_run(dir);
  const std::string before = testing::read_file(dir / "summary.json");
  workflow::FinishDef def;
  def.out = dir;
  const workflow::FinishResult result = workflow::finish_run_folder(def, recorded);
  EXPECT_EQ(result.render_seconds, 0.0);
  EXPECT_EQ(testing::read_file(dir / "summary.json"), before);
  EXPECT_EQ(summary_on_disk(dir).at("render_seconds"), 0.0);
}

}  // namespace
}  // namespace ptnsb
