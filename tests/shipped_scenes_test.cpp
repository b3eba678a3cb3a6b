// The shipped scenes by name: every scenes/*.yaml is compiled in, `ptnsb scene --list` lists each
// with its description, and `ptnsb scene|check|run NAME` work from a directory with no scenes/.
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "ptnsb/base/shell_quote.hpp"
#include "ptnsb/scene/scene.hpp"
#include "test_support.hpp"

namespace ptnsb {
namespace {

namespace fs = std::filesystem;

// The stems of scenes/*.yaml and scenes/liveness/*.yaml.
std::set<std::string> files_in_scenes() {
  std::set<std::string> names;
  for (const fs::path& dir :
       {fs::path(testing::scenes_dir()), testing::scenes_dir() / fs::path("liveness")}) {
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
      if (e.path().extension() == ".yaml") names.insert(e.path().stem().string());
    }
  }
  return names;
}

TEST(ShippedScenes, EveryFileInScenesIsShippedByItsName) {
  std::set<std::string> shipped;
  for (const EmbeddedScene& s : embedded_scenes()) {
    shipped.insert(std::string(s.name));
    EXPECT_EQ(testing::read_file(testing::scenes_dir() + "/" + std::string(s.file)), s.yaml)
        << s.name;
    EXPECT_EQ(fs::path(s.file).stem().string(), s.name);
    EXPECT_FALSE(scene_description(s.yaml).empty()) << s.name << " has no description";
    EXPECT_EQ(find_embedded_scene(std::string(s.name) + ".yaml"), &s);
  }
  EXPECT_EQ(shipped, files_in_scenes());
  EXPECT_GE(shipped.size(), 12u);
  EXPECT_EQ(find_embedded_scene("no-such-scene"), nullptr);
  EXPECT_EQ(load_scene("doorway").name, "doorway");
  EXPECT_EQ(load_scene("doorway").source, "<built-in doorway>");
}

// The liveness benchmark's scenes (scenes/liveness/, docs/liveness.md) by name, as any other.
TEST(ShippedScenes, TheLivenessScenesAreShippedByName) {
  for (const char* name :
       {"swap-128", "doorway-narrow", "corridor-single-file", "crossing-4", "u-trap"}) {
    const EmbeddedScene* scene = find_embedded_scene(name);
    ASSERT_NE(scene, nullptr) << name;
    EXPECT_EQ(scene->file, "liveness/" + std::string(name) + ".yaml");
    EXPECT_EQ(load_scene(name).source, "<built-in " + std::string(name) + ">");
  }
}

// A path that is no file, whose stem is a shipped scene (`ptnsb run scenes/doorway.yaml` from
// outside the checkout), is answered with that name.
TEST(ShippedScenes, AMissingPathSuggestsTheShippedSceneOfItsStem) {
  for (const auto& [path, name] : std::vector<std::pair<std::string, std::string>>{
           {"scenes/doorway.yaml", "doorway"},
           {"no/such/dir/paper-corrected.yaml", "paper-corrected"},
           {"scenes/liveness/u-trap.yaml", "u-trap"},
           {"scenes/dorway.yaml", "doorway"}}) {
    try {
      load_scene(path);
      ADD_FAILURE() << path << " loaded";
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find("did you mean '" + name + "'?"), std::string::npos)
          << e.what();
    }
  }
}

struct Output {
  int status;
  std::string out, err;
};

// `ptnsb ARGS` (shell words) run in `dir`.
Output ptnsb_in(const fs::path& dir, const std::string& args) {
  const std::string command = "cd " + shell_quote(dir.string()) + " && " +
                              shell_quote(PTNSB_BINARY) + " " + args + " >stdout.txt 2>stderr.txt";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, testing::read_file(dir / "stdout.txt"),
          testing::read_file(dir / "stderr.txt")};
}

TEST(ShippedScenes, TheProgramFindsThemByNameFromAnyDirectory) {
  const fs::path dir = testing::fresh_directory("shipped_scenes");
  const Output list = ptnsb_in(dir, "scene --list");
  ASSERT_EQ(list.status, 0) << list.err;
  EXPECT_EQ(static_cast<std::size_t>(std::count(list.out.begin(), list.out.end(), '\n')),
            embedded_scenes().size())
      << list.out;
  EXPECT_NE(list.out.find("\ndoorway "), std::string::npos) << list.out;

  const Output print = ptnsb_in(dir, "scene doorway");
  EXPECT_EQ(print.status, 0) << print.err;
  ASSERT_NE(find_embedded_scene("doorway"), nullptr);
  EXPECT_EQ(print.out, find_embedded_scene("doorway")->yaml);

  const Output check = ptnsb_in(dir, "check doorway --json");
  EXPECT_EQ(check.status, 0) << check.err;
  EXPECT_NE(check.out.find("\"scene\""), std::string::npos) << check.out;

  const Output run =
      ptnsb_in(dir, "run doorway --duration 0.02 --no-video --no-figures -q --out r");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "r" / "summary.json"));
  // A run folder of the scene's name is not taken for the scene (its scene.yaml re-reads it).
  const Output same_name =
      ptnsb_in(dir, "run doorway --duration 0.02 --no-video --no-figures -q --out doorway");
  EXPECT_EQ(same_name.status, 0) << same_name.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "doorway" / "scene.yaml"));
  EXPECT_EQ(ptnsb_in(dir, "check doorway").status, 0);

  const Output typo = ptnsb_in(dir, "scene dorway");
  EXPECT_EQ(typo.status, 2);
  EXPECT_NE(typo.err.find("'dorway' is not a shipped scene; did you mean 'doorway'?"),
            std::string::npos)
      << typo.err;
  const Output check_typo = ptnsb_in(dir, "check dorway");
  EXPECT_EQ(check_typo.status, 2);
  EXPECT_NE(check_typo.err.find("did you mean 'doorway'?"), std::string::npos) << check_typo.err;

  // Indexed --set on the command line.
  const Output indexed = ptnsb_in(dir, "check doorway --json --set 'followers[*].radius=0.12'");
  EXPECT_EQ(indexed.status, 0) << indexed.err;
  const Output beyond = ptnsb_in(dir, "check doorway --set 'followers[9].radius=0.12'");
  EXPECT_EQ(beyond.status, 2);
  EXPECT_NE(beyond.err.find("followers[9]: index beyond the sequence"), std::string::npos)
      << beyond.err;
  fs::remove_all(dir);
}

// The program says the same, and runs a liveness scene by name from a directory without scenes/.
TEST(ShippedScenes, TheProgramSuggestsTheNameOfAMissingPathAndRunsLivenessScenes) {
  const fs::path dir = testing::fresh_directory("shipped_scenes_paths");
  const Output missing = ptnsb_in(dir, "run scenes/doorway.yaml --no-video --no-figures -q");
  EXPECT_EQ(missing.status, 2) << missing.err;
  EXPECT_NE(missing.err.find("scenes/doorway.yaml: no such scene file, and not a shipped scene; "
                             "did you mean 'doorway'?"),
            std::string::npos)
      << missing.err;
  const Output check = ptnsb_in(dir, "check u-trap --json");
  EXPECT_EQ(check.status, 0) << check.err;
  EXPECT_NE(check.out.find("<built-in u-trap>"), std::string::npos) << check.out;
}

}  // namespace
}  // namespace ptnsb
