// The run folder and its files as a user's script sees them (docs/outputs.md): scene.yaml
// reproduces the run, summary.json's keys are snake_case, said once and documented, CSV text is
// quoted per RFC 4180, contacts.csv and trajectory.csv share their vocabulary and their t, and
// the command line's --progress, --quiet, `scene --list` and `check --json` behave as --help says.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "ptnsb/base/csv_schema.hpp"
#include "ptnsb/base/number_format.hpp"
#include "ptnsb/base/scene_label.hpp"
#include "ptnsb/base/version.hpp"
#include "ptnsb/io/summary_units.hpp"
#include "ptnsb/model/parameter_table.hpp"
#include "test_support.hpp"

namespace ptnsb {
namespace {

namespace fs = std::filesystem;

/// A fresh, empty directory for one test.
fs::path outputs_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("ptnsb_outputs_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

using Result = testing::ProgramResult;

/// Runs the real binary with `args` (no shell), stdout and stderr to files in `dir`; `env` is
/// added to the environment of the child only.
Result ptnsb(const fs::path& dir, std::vector<std::string> args,
             const std::map<std::string, std::string>& env = {}) {
  return testing::run_program(PTNSB_BINARY, dir, std::move(args), env);
}

/// One CSV record per RFC 4180 (no embedded newlines in our files): fields split at commas
/// outside double quotes, quotes removed, doubled quotes made single.
std::vector<std::string> parse_csv_record(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted) {
      if (c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
        fields.back() += '"';
        ++k;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

/// The records of a CSV file, header first.
std::vector<std::vector<std::string>> read_csv(const fs::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(testing::read_file(path));
  for (std::string line; std::getline(in, line);) rows.push_back(parse_csv_record(line));
  return rows;
}

const std::vector<std::string> kNoMedia = {"--no-video", "--no-figures"};

std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// --- CSV text and numbers ----------------------------------------------------------------------

TEST(CsvField, QuotesOnlyWhatNeedsItAndParsesBack) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"plain", "plain"},
      {"a,b", "\"a,b\""},
      {"say \"hi\"", "\"say \"\"hi\"\"\""},
      {"", ""},
      {"line\nbreak", "\"line\nbreak\""},
      {"cr\r", "\"cr\r\""},
      {" spaced ", " spaced "},
      {"\"", "\"\"\"\""}};
  for (const auto& [text, expected] : cases) {
    std::string out;
    csv::append_csv_field(out, text);
    EXPECT_EQ(out, expected) << text;
  }
  // Three fields with the awkward ones in the middle: the columns stay where they were.
  std::string line = "1,";
  csv::append_csv_field(line, "a,b");
  line += ',';
  csv::append_csv_field(line, "x\"y,\"z");
  line += ",2";
  EXPECT_EQ(parse_csv_record(line), (std::vector<std::string>{"1", "a,b", "x\"y,\"z", "2"}));
}

TEST(NumberFormat, FloatsPrintAsTheFloatsShortestDecimal) {
  auto text = [](double v) {
    std::string out;
    append_number_or_float(out, v);
    return out;
  };
  EXPECT_EQ(text(static_cast<double>(0.3F)), "0.3");  // not 0.30000001192092896
  EXPECT_EQ(text(static_cast<double>(-1.2345678F)), "-1.2345678");
  EXPECT_EQ(text(0.3), "0.3");                        // a double that is no float
  EXPECT_EQ(text(0.1 + 0.2), "0.30000000000000004");  // stays exact
  EXPECT_EQ(text(1e300), "1e+300");                   // beyond float's range
  EXPECT_EQ(text(0.5), "0.5");
  EXPECT_EQ(text(std::nan("")), "nan");
  // The float's decimal reads back to the same float.
  const float f = 0.29714566F;
  const std::string s = text(static_cast<double>(f));
  float back = 0;
  std::from_chars(s.data(), s.data() + s.size(), back);
  EXPECT_EQ(back, f);
}

// --- scene.yaml --------------------------------------------------------------------------------

// Runs `scene` with `overrides`, then the run folder's scene.yaml with none: the same trajectory.
void expect_scene_yaml_reproduces(const std::string& test, const std::string& scene,
                                  const std::vector<std::string>& overrides) {
  const fs::path dir = outputs_dir(test);
  const Result first =
      ptnsb(dir, std::vector<std::string>{"run", scene, "--out", (dir / "a").string()} + overrides +
                     kNoMedia);
  ASSERT_EQ(first.status, 0) << first.err;
  ASSERT_TRUE(fs::is_regular_file(dir / "a" / "scene.yaml"));
  const Result again =
      ptnsb(dir, std::vector<std::string>{"run", (dir / "a" / "scene.yaml").string(), "--out",
                                          (dir / "b").string()} +
                     kNoMedia);
  ASSERT_EQ(again.status, 0) << again.err;
  const std::string a = testing::read_file(dir / "a" / "trajectory.csv");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == testing::read_file(dir / "b" / "trajectory.csv"))
      << "scene.yaml does not reproduce the run of " << scene;
  // The rerun is the same scene: same name, and scene.yaml written again is the same scene.
  const auto sa = nlohmann::json::parse(testing::read_file(dir / "a" / "summary.json"));
  const auto sb = nlohmann::json::parse(testing::read_file(dir / "b" / "summary.json"));
  EXPECT_EQ(sa["scene"], sb["scene"]);
  EXPECT_EQ(sa["parameters"], sb["parameters"]);
  EXPECT_EQ(sa["steps"], sb["steps"]);
}

TEST(RunFolder, SceneYamlReproducesPaperCorrectedWithSet) {
  expect_scene_yaml_reproduces("paper", "paper-corrected",
                               {"--set", "gamma=6.5", "--set", "c=1.4", "--duration", "2"});
}

TEST(RunFolder, SceneYamlReproducesAProceduralCrowd) {
  expect_scene_yaml_reproduces(
      "crowd", testing::scenes_dir() + "/crowd-antipodal.yaml",
      {"--set", "generate.followers.count=12", "--set", "generate.seed=5", "--duration", "3"});
}

TEST(RunFolder, SummarySaysWhichCodeAndWhichCommandMadeIt) {
  const fs::path dir = outputs_dir("provenance");
  const fs::path out = dir / "with space";
  const Result r =
      ptnsb(dir, {"run", "paper-corrected", "--duration", "0.5", "--set", "gamma=6.5", "--dt",
                  "2e-3", "--out", out.string(), "--no-video", "--no-figures"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = nlohmann::json::parse(testing::read_file(out / "summary.json"));
  EXPECT_EQ(s["schema_version"], 2);
  EXPECT_EQ(s["ptnsb_version"], std::string(version()));
  EXPECT_EQ(s["git_commit"], std::string(git_commit()));
  // In the order given, the values as typed.
  EXPECT_EQ(s["overrides"], nlohmann::json({"duration=0.5", "gamma=6.5", "dt=2e-3"}));
  EXPECT_EQ(s["command_line"].get<std::string>(),
            std::string(PTNSB_BINARY) +
                " run paper-corrected --duration 0.5 --set gamma=6.5 --dt 2e-3 --out '" +
                out.string() + "' --no-video --no-figures");
  // The order given is the order applied: the last dt wins.
  EXPECT_EQ(s["dt"], 2e-3);
  // The name stays the scene's; the label names the overrides, in the summary and the banner.
  EXPECT_EQ(s["scene"], "paper-corrected");
  EXPECT_EQ(s["scene_label"], "paper-corrected (duration=0.5, gamma=6.5, dt=2e-3)");
  EXPECT_NE(r.err.find("running 'paper-corrected (duration=0.5, gamma=6.5, dt=2e-3)'"),
            std::string::npos)
      << r.err;
  // scene.yaml: the effective values, and the name unchanged.
  const std::string yaml = testing::read_file(out / "scene.yaml");
  EXPECT_NE(yaml.find("name: paper-corrected\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("gamma: 6.5\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("dt: 2e-3"), std::string::npos) << yaml;
}

TEST(RunFolder, LabelIsTheNameThenTheOverrides) {
  EXPECT_EQ(scene_label("paper", std::vector<std::string>{}), "paper");
  EXPECT_EQ(scene_label("paper", std::vector<std::string>{"gamma=6"}), "paper (gamma=6)");
  EXPECT_EQ(scene_label("paper", std::vector<std::string>{"gamma=6", "dt=5e-4"}),
            "paper (gamma=6, dt=5e-4)");
}

#if PTNSB_HAVE_RENDER
// The video's overlay names the overrides as the banner does. `--set description=...` changes the
// label and nothing else, so the first frame differs from an unmodified run's only by its title.
TEST(RunFolder, OverlayTitleIsTheLabel) {
  const fs::path dir = outputs_dir("overlay");
  auto frame = [&](const std::string& name, std::vector<std::string> extra) {
    const Result r =
        ptnsb(dir, std::vector<std::string>{"run", "--duration", "0.05", "--frames", "--no-video",
                                            "--no-figures", "--fps", "20", "--width", "320",
                                            "--height", "180", "--out", (dir / name).string()} +
                       extra);
    EXPECT_EQ(r.status, 0) << r.err;
    return testing::read_file(dir / name / "frames" / "frame_000000.png");
  };
  const std::string plain = frame("a", {});
  ASSERT_GT(plain.size(), 100u);
  EXPECT_EQ(plain, frame("b", {})) << "frames are not deterministic: this test cannot tell";
  EXPECT_NE(plain, frame("c", {"--set", "description=changed"}))
      << "the overlay does not show the override";
}
#endif

// --- contacts.csv and trajectory.csv -----------------------------------------------------------

// Two followers driven into each other, named to break a naive CSV writer.
constexpr const char* kCollision = R"(name: collision-course
time: {dt: 1.0e-3, duration: 0.4}
parameters: {R: 0.5, avoidance: false}
leader: {start: [0, 0], input: ["0", "0"]}
followers:
  - {name: "a,b", start: [-1, 0], offset: [0, 0], radius: 0.1, initial_estimate: [0, 0]}
  - {name: "say \"hi\"", start: [1, 0], offset: [0.05, 0], radius: 0.12, initial_estimate: [0, 0]}
graph: {edges: [[L, "a,b"], [L, "say \"hi\""]]}
)";

TEST(Contacts, NamesAreQuotedAndTIsTheInstantOfTheTouchingPositions) {
  const fs::path dir = outputs_dir("contacts");
  std::ofstream(dir / "collision.yaml") << kCollision;
  const Result r = ptnsb(dir, std::vector<std::string>{"run", (dir / "collision.yaml").string(),
                                                       "--out", (dir / "run").string()} +
                                  kNoMedia);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto contacts = read_csv(dir / "run" / "contacts.csv");
  ASSERT_GE(contacts.size(), 2u);
  EXPECT_EQ(contacts[0], (std::vector<std::string>{"step", "t", "agent_a", "agent_b", "name_a",
                                                   "name_b", "x", "y"}));
  const std::vector<std::string>& c = contacts[1];
  ASSERT_EQ(c.size(), 8u);
  EXPECT_EQ(c[2], "1");
  EXPECT_EQ(c[3], "2");
  EXPECT_EQ(c[4], "a,b");
  EXPECT_EQ(c[5], "say \"hi\"");

  // trajectory.csv: the row of agent a at step k is the (k * 3 + 1)-th record (leader first).
  const auto rows = read_csv(dir / "run" / "trajectory.csv");
  ASSERT_EQ(rows[0][1], "agent");
  const long step = std::stol(c[0]);
  auto row = [&](long k, int agent) {
    return rows.at(static_cast<std::size_t>(k * 3 + agent + 1));
  };
  // The same t, written the same way, as the trajectory's rows of that step.
  EXPECT_EQ(c[1], row(step, 1)[0]);
  auto distance = [&](long k) {
    const auto a = row(k, 1), b = row(k, 2);
    return std::hypot(std::stod(a[2]) - std::stod(b[2]), std::stod(a[3]) - std::stod(b[3]));
  };
  // At that instant the bodies touch (0.1 + 0.12, in float); one step earlier they did not.
  EXPECT_LE(distance(step), 0.22 + 1e-6);
  EXPECT_GT(distance(step - 1), 0.22);
}

TEST(Trajectory, FollowerPositionsAreTheFloatsShortestDecimals) {
  const fs::path dir = outputs_dir("floats");
  const Result r = ptnsb(
      dir, std::vector<std::string>{"run", "--duration", "0.2", "--out", (dir / "run").string()} +
               kNoMedia);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = read_csv(dir / "run" / "trajectory.csv");
  ASSERT_GT(rows.size(), 100u);
  long checked = 0;
  for (std::size_t k = 6; k < rows.size(); ++k) {  // after step 0 (the scene's own starts)
    if (rows[k][1] == "0") continue;               // the leader is integrated in double
    for (int column : {2, 3}) {
      const std::string& text = rows[k][column];
      float value = 0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
      ASSERT_TRUE(error == std::errc() && end == text.data() + text.size()) << text;
      std::string shortest;
      append_float(shortest, value);
      EXPECT_EQ(text, shortest) << "row " << k;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

// --- JSON: snake_case, said once, documented ---------------------------------------------------

// Every key of `j` (recursively) that is not snake_case, with its path. Keys of a `parameters`
// object are the scene format's parameter names (T, R, ...), checked against the table instead.
void collect_bad_keys(const nlohmann::json& j, const std::string& path,
                      std::vector<std::string>& bad) {
  static const std::regex snake("^[a-z][a-z0-9]*(_[a-z0-9]+)*$");
  if (j.is_array()) {
    for (std::size_t k = 0; k < j.size(); ++k) {
      collect_bad_keys(j[k], path + "[" + std::to_string(k) + "]", bad);
    }
    return;
  }
  if (!j.is_object()) return;
  const bool parameters = path.ends_with("parameters");
  std::set<std::string> names{"t0"};
  for (const ParameterSpec& spec : parameter_table()) names.insert(std::string(spec.name));
  for (const auto& [key, value] : j.items()) {
    const bool ok = parameters ? names.count(key) > 0 : std::regex_match(key, snake);
    if (!ok) bad.push_back(path + "." + key);
    collect_bad_keys(value, path + "." + key, bad);
  }
}

// Keys repeated inside one object of the JSON text (nlohmann keeps only the last: parse with a
// callback that sees every key).
std::vector<std::string> repeated_keys(const std::string& text) {
  std::vector<std::set<std::string>> open;
  std::vector<std::string> repeated;
  const nlohmann::json parsed_text = nlohmann::json::parse(
      text, [&](int /*depth*/, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
        using E = nlohmann::json::parse_event_t;
        if (event == E::object_start) open.emplace_back();
        if (event == E::object_end) open.pop_back();
        if (event == E::key && !open.back().insert(parsed.get<std::string>()).second) {
          repeated.push_back(parsed.get<std::string>());
        }
        return true;
      });
  EXPECT_FALSE(parsed_text.is_discarded());
  return repeated;
}

// The backticked names in the first column of the table under `## heading` of docs/outputs.md.
std::set<std::string> documented_keys(const std::string& heading) {
  const std::string doc = testing::read_file(PTNSB_SOURCE_DIR "/docs/outputs.md");
  const std::size_t start = doc.find("\n## " + heading + "\n");
  EXPECT_NE(start, std::string::npos) << heading;
  if (start == std::string::npos) return {};
  const std::size_t end = doc.find("\n## ", start + 1);
  std::istringstream section(doc.substr(start, end - start));
  std::set<std::string> keys;
  static const std::regex name("`([a-z0-9_]+)`");
  for (std::string line; std::getline(section, line);) {
    if (!line.starts_with("| `")) continue;
    const std::string first = line.substr(1, line.find('|', 1) - 1);
    for (std::sregex_iterator it(first.begin(), first.end(), name), stop; it != stop; ++it) {
      keys.insert((*it)[1]);
    }
  }
  return keys;
}

std::set<std::string> top_level_keys(const nlohmann::json& j) {
  std::set<std::string> keys;
  for (const auto& [key, value] : j.items()) keys.insert(key);
  return keys;
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += " " + s;
  return out;
}

std::vector<std::string> difference(const std::set<std::string>& a,
                                    const std::set<std::string>& b) {
  std::vector<std::string> out;
  for (const std::string& s : a) {
    if (b.count(s) == 0) out.push_back(s);
  }
  return out;
}

TEST(Schema, SummaryKeysAreSnakeCaseSaidOnceAndDocumented) {
  const fs::path dir = outputs_dir("schema");
  const Result r = ptnsb(
      dir, std::vector<std::string>{"run", "--duration", "0.5", "--out", (dir / "run").string()} +
               kNoMedia);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string text = testing::read_file(dir / "run" / "summary.json");
  const auto summary = nlohmann::json::parse(text);
  std::vector<std::string> bad;
  collect_bad_keys(summary, "summary", bad);
  EXPECT_TRUE(bad.empty()) << "not snake_case:" << joined(bad);
  EXPECT_TRUE(repeated_keys(text).empty()) << "repeated:" << joined(repeated_keys(text));
  // Nothing said twice: the embedded check and the parameters repeat no top-level key of the
  // summary (convergence_tolerance was both until schema 2).
  for (const char* part : {"check", "parameters"}) {
    for (const auto& [key, value] : summary.at(part).items()) {
      EXPECT_FALSE(summary.contains(key)) << part << "." << key << " repeats summary." << key;
    }
  }
  // Every written key documented, every documented key written (figures_error only when the
  // figures failed, viewer_error when the viewer did; obstacle_geometry only in a scene with
  // obstacles, so the doorway's keys count).
  const std::set<std::string> documented = documented_keys("`summary.json`");
  std::set<std::string> written = top_level_keys(summary);
  written.insert("figures_error");
  written.insert("viewer_error");
  const Result doorway = ptnsb(
      dir, std::vector<std::string>{"run", testing::scenes_dir() + "/doorway.yaml", "--duration",
                                    "0.1", "--out", (dir / "doorway").string()} +
               kNoMedia);
  ASSERT_EQ(doorway.status, 0) << doorway.err;
  const auto with_obstacles =
      nlohmann::json::parse(testing::read_file(dir / "doorway" / "summary.json"));
  for (const std::string& key : top_level_keys(with_obstacles)) written.insert(key);
  // A network's keys come only with one (docs/imperfect-information.md).
  const Result lossy =
      ptnsb(dir, std::vector<std::string>{"run", "paper-lossy", "--duration", "0.1", "--out",
                                          (dir / "lossy").string()} +
                     kNoMedia);
  ASSERT_EQ(lossy.status, 0) << lossy.err;
  for (const std::string& key :
       top_level_keys(nlohmann::json::parse(testing::read_file(dir / "lossy" / "summary.json"))))
    written.insert(key);
  // So do the sensing and actuation sections'.
  const Result noisy =
      ptnsb(dir, std::vector<std::string>{"run", "crowd-noisy", "--duration", "0.1", "--out",
                                          (dir / "noisy").string()} +
                     kNoMedia);
  ASSERT_EQ(noisy.status, 0) << noisy.err;
  for (const std::string& key :
       top_level_keys(nlohmann::json::parse(testing::read_file(dir / "noisy" / "summary.json"))))
    written.insert(key);
  EXPECT_TRUE(difference(written, documented).empty())
      << "written, not in docs/outputs.md:" << joined(difference(written, documented));
  EXPECT_TRUE(difference(documented, written).empty())
      << "in docs/outputs.md, not written:" << joined(difference(documented, written));
}

// The unit of each field named in the table under "## Units of `summary.json`" of
// docs/outputs.md, by its path ("check.box2d.dt", "radii[]"); a field without a unit maps to "".
std::map<std::string, std::string> documented_units() {
  const std::string doc = testing::read_file(PTNSB_SOURCE_DIR "/docs/outputs.md");
  const std::size_t start = doc.find("\n## Units of `summary.json`\n");
  EXPECT_NE(start, std::string::npos) << "docs/outputs.md has no units section";
  if (start == std::string::npos) return {};
  const std::size_t end = doc.find("\n## ", start + 1);
  std::istringstream section(doc.substr(start, end - start));
  std::map<std::string, std::string> units;
  static const std::regex name("`([a-z0-9_.\\[\\]]+)`");
  for (std::string line; std::getline(section, line);) {
    if (!line.starts_with("| `")) continue;
    const std::size_t bar = line.find('|', 1);
    const std::string first = line.substr(1, bar - 1);
    std::string unit = line.substr(bar + 1, line.find('|', bar + 1) - bar - 1);
    unit.erase(0, unit.find_first_not_of(' '));
    unit.erase(unit.find_last_not_of(' ') + 1);
    for (std::sregex_iterator it(first.begin(), first.end(), name), stop; it != stop; ++it) {
      units[(*it)[1]] = unit;
    }
  }
  return units;
}

// Every numeric leaf of `j` by its path, arrays as "[]": "check.lemma1.p_diagonal[]".
void numeric_paths(const nlohmann::json& j, const std::string& path, std::set<std::string>& out) {
  if (j.is_object()) {
    for (const auto& [key, value] : j.items())
      numeric_paths(value, path.empty() ? key : path + "." + key, out);
  } else if (j.is_array()) {
    for (const auto& value : j) numeric_paths(value, path + "[]", out);
  } else if (j.is_number()) {
    out.insert(path);
  }
}

// Every number a run's summary.json holds has a unit in docs/outputs.md (or, for parameters, in
// the parameter table that docs/scenes.md prints): the default scene's run, and the doorway's,
// whose obstacles, deadlocks and check of narrow doorways add nested numbers.
TEST(Schema, EveryNumericSummaryFieldHasAUnit) {
  const fs::path dir = outputs_dir("units");
  std::set<std::string> paths;
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"run", "--duration", "0.5", "--out", (dir / "default").string()},
        // Without the way-finding layer, whose way through the doorway has no deadlocks.
        std::vector<std::string>{"run", testing::scenes_dir() + "/doorway.yaml", "--set",
                                 "wayfinding=false", "--out", (dir / "doorway").string()},
        // Every number of a network: a rate, a range, an edge's own delay and loss.
        std::vector<std::string>{"run", "paper-lossy", "--duration", "0.2", "--set",
                                 "network.rate=500", "--set", "network.range=10", "--set",
                                 "network.edges=[{from: L, to: \"1\", delay: 0.01, loss: 0.1}]",
                                 "--out", (dir / "network").string()},
        // Every number of the sensing and actuation sections: both noises bounded, a gain cap.
        std::vector<std::string>{"run", "crowd-noisy", "--duration", "0.1", "--set",
                                 "sensing.localisation_noise={gaussian: 0.01, bound: 0.02}",
                                 "--set", "sensing.position_noise={gaussian: 0.01, bound: 0.02}",
                                 "--set", "actuation.noise=0.1", "--out",
                                 (dir / "noisy").string()}}) {
    const Result r = ptnsb(dir, args + kNoMedia);
    ASSERT_EQ(r.status, 0) << r.err;
    numeric_paths(nlohmann::json::parse(testing::read_file(args.back() + "/summary.json")), "",
                  paths);
  }
  ASSERT_TRUE(paths.count("deadlocks[].t") && paths.count("check.obstacles.narrow_doorways[].gap"))
      << "the doorway's run no longer has the nested numbers this test is for";
  ASSERT_TRUE(paths.count("network.edges[].loss.probability") && paths.count("network.range"))
      << "the network run no longer has the nested numbers this test is for";
  const std::map<std::string, std::string> units = documented_units();
  std::vector<std::string> missing;
  for (const std::string& path : paths) {
    if (path.starts_with("parameters.") && path != "parameters.t0") {
      const ParameterSpec* spec = find_parameter(path.substr(std::string("parameters.").size()));
      if (spec == nullptr || spec->unit.empty()) missing.push_back(path + " (parameter table)");
      continue;
    }
    const auto it = units.find(path);
    if (it == units.end() || it->second.empty()) missing.push_back(path);
  }
  EXPECT_TRUE(missing.empty()) << "numeric fields of summary.json without a unit:"
                               << joined(missing);
}

// docs/outputs.md's units table is the code's (ptnsb/io/summary_units.hpp, which collect --plot
// labels its axes with): the same fields, each with the same unit (the doc's remark in
// parentheses aside: "count (follower-samples)" is "count").
TEST(Schema, UnitsTableIsTheCodes) {
  const std::map<std::string, std::string> documented = documented_units();
  std::vector<std::string> differ;
  for (const auto& [field, unit] : documented) {
    const std::string_view code = summary_field_unit(field);
    const std::string doc_unit = unit.substr(0, unit.find(" ("));
    if (code != doc_unit)
      differ.push_back(field + ": docs/outputs.md '" + doc_unit + "', the code '" +
                       std::string(code) + "'");
  }
  for (const SummaryFieldUnit& entry : kSummaryFieldUnits)
    if (!documented.contains(std::string(entry.field)))
      differ.push_back(std::string(entry.field) + ": in the code, not in docs/outputs.md");
  EXPECT_TRUE(differ.empty()) << "the units of docs/outputs.md and of summary_units.hpp differ:"
                              << joined(differ);
  EXPECT_EQ(summary_field_unit("min_distance"), "m");
  EXPECT_EQ(summary_field_unit("parameters.R"), "m");
  EXPECT_EQ(summary_field_unit("time.dt"), "s");
}

// The result line says the verdict first, then the paper's metrics: a crowd that formed after
// t0 + 3T reads as formed (it once led with "formation error at t0+3T 1.733"), the paper's
// values as printed as not formed, with the count of followers away.
TEST(ResultLine, SaysTheVerdictFirst) {
  const fs::path dir = outputs_dir("verdict");
  const Result formed =
      ptnsb(dir, std::vector<std::string>{"run", testing::scenes_dir() + "/crowd-antipodal.yaml",
                                          "--out", (dir / "crowd").string()} +
                     kNoMedia);
  ASSERT_EQ(formed.status, 0) << formed.err;
  const auto crowd = nlohmann::json::parse(testing::read_file(dir / "crowd" / "summary.json"));
  char expected[128];
  std::snprintf(expected, sizeof expected,
                "\n  formed at t = %.4g s, efficiency %.3gx the shortest-path bound; min distance",
                crowd.at("time_to_formation").get<double>(), crowd.at("efficiency").get<double>());
  EXPECT_NE(formed.err.find(expected), std::string::npos) << formed.err;
  EXPECT_EQ(crowd.at("followers_away_final"), 0);

  const Result paper = ptnsb(
      dir, std::vector<std::string>{"run", "paper", "--out", (dir / "paper").string()} + kNoMedia);
  ASSERT_EQ(paper.status, 0) << paper.err;
  EXPECT_NE(
      paper.err.find(
          "\n  not formed: 4 followers away, 0 unresolved deadlocks, 0 contacts; min distance"),
      std::string::npos)
      << paper.err;
}

// followers.csv: one row per follower with the scene's numbers and what the run measured, the
// same times to target as summary.json's (bit for bit: shortest round-trip decimals), the
// largest of which is time_to_formation; the deadlock events add up to the summary's. The
// doorway forms (without the way-finding layer its followers are held at the wall first), under
// max_speed = 2: its efficiency is the time to formation over the straight-line bound.
TEST(Verdicts, FollowersCsvAgreesWithTheSummary) {
  const fs::path dir = outputs_dir("followers_csv");
  const Result r =
      ptnsb(dir, std::vector<std::string>{"run", "doorway", "--set", "wayfinding=false",
                                          "--no-trajectory", "--out", (dir / "run").string()} +
                     kNoMedia);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto summary = nlohmann::json::parse(testing::read_file(dir / "run" / "summary.json"));
  const auto rows = read_csv(dir / "run" / "followers.csv");
  ASSERT_EQ(rows.size(), 5u);
  const std::vector<std::string> header = {
      "agent",          "name",           "radius",
      "start_x",        "start_y",        "offset_x",
      "offset_y",       "time_to_target", "final_formation_error",
      "deadlock_events"};
  EXPECT_EQ(rows[0], header);
  EXPECT_EQ(
      testing::read_file(dir / "run" / "followers.csv").substr(0, csv::kFollowersHeader.size()),
      csv::kFollowersHeader);
  EXPECT_EQ(rows[1], (std::vector<std::string>{"1", "1", "0.1", "-1.5", "0.3", "1", "0", rows[1][7],
                                               rows[1][8], rows[1][9]}));
  double latest = 0;
  long deadlocks = 0;
  const double tolerance = summary.at("parameters").at("convergence_tolerance").get<double>();
  for (std::size_t k = 1; k < rows.size(); ++k) {
    ASSERT_EQ(rows[k].size(), header.size());
    EXPECT_EQ(rows[k][0], std::to_string(k));
    ASSERT_FALSE(rows[k][7].empty()) << "the doorway forms: every follower has a time";
    const double time = std::stod(rows[k][7]);
    EXPECT_EQ(time, summary.at("time_to_target").at(k - 1).get<double>());
    latest = std::max(latest, time);
    EXPECT_LE(std::stod(rows[k][8]), tolerance);
    deadlocks += std::stol(rows[k][9]);
  }
  EXPECT_EQ(latest, summary.at("time_to_formation").get<double>());
  EXPECT_EQ(deadlocks, summary.at("deadlock_events").get<long>());
  EXPECT_GT(deadlocks, 0) << "the doorway no longer deadlocks: the column is not exercised";
  const double bound = summary.at("formation_lower_bound").get<double>();
  EXPECT_GT(bound, 0);
  EXPECT_DOUBLE_EQ(summary.at("efficiency").get<double>(), latest / bound);
  EXPECT_GE(summary.at("efficiency").get<double>(), 1.0);
  EXPECT_NE(r.err.find(", efficiency "), std::string::npos) << r.err;
}

TEST(Schema, CheckJsonKeysAreSnakeCaseSaidOnceAndDocumented) {
  const fs::path dir = outputs_dir("check_schema");
  const Result r = ptnsb(dir, {"check", "--json", "paper"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  std::vector<std::string> bad;
  collect_bad_keys(report, "check", bad);
  EXPECT_TRUE(bad.empty()) << "not snake_case:" << joined(bad);
  EXPECT_TRUE(repeated_keys(r.out).empty()) << "repeated:" << joined(repeated_keys(r.out));
  const std::set<std::string> documented = documented_keys("`ptnsb check --json`");
  const std::set<std::string> written = top_level_keys(report);
  EXPECT_TRUE(difference(written, documented).empty())
      << "written, not in docs/outputs.md:" << joined(difference(written, documented));
  EXPECT_TRUE(difference(documented, written).empty())
      << "in docs/outputs.md, not written:" << joined(difference(documented, written));
}

TEST(Schema, TheSchemaTestsCatchABadKey) {
  std::vector<std::string> bad;
  collect_bad_keys(nlohmann::json::parse(R"({"a": {"observer_error_at_T": 1},
      "parameters": {"T": 1, "gamma": 2}, "b": [{"P_diagonal": 0}]})"),
                   "x", bad);
  EXPECT_EQ(bad, (std::vector<std::string>{"x.a.observer_error_at_T", "x.b[0].P_diagonal"}));
  EXPECT_EQ(repeated_keys(R"({"a": 1, "b": {"a": 2, "c": 3, "c": 4}, "a": 5})"),
            (std::vector<std::string>{"c", "a"}));
}

// --- the command line --------------------------------------------------------------------------

TEST(Cli, CheckJsonOnABadSceneIsAJsonErrorAndExit2) {
  const fs::path dir = outputs_dir("check_error");
  std::ofstream(dir / "bad.yaml") << "name: bad\ntime: {dt: 1.0e-3, duration: 1}\nparameters:\n"
                                     "  gamma: [1, 2]\n";
  const Result r = ptnsb(dir, {"check", "--json", (dir / "bad.yaml").string()});
  EXPECT_EQ(r.status, 2);
  const auto j = nlohmann::json::parse(r.out);  // stdout is JSON, nothing else
  ASSERT_TRUE(j.contains("error")) << r.out;
  const auto& e = j["error"];
  EXPECT_EQ(e["file"], (dir / "bad.yaml").string());
  EXPECT_EQ(e["line"], 4);
  EXPECT_EQ(e["column"], 10);
  EXPECT_EQ(e["path"], "parameters.gamma");
  EXPECT_NE(e["message"].get<std::string>().find("expected a number"), std::string::npos);
  // A --set override has no line: null, not 0.
  const Result set = ptnsb(dir, {"check", "--json", "paper", "--set", "gamma=abc"});
  EXPECT_EQ(set.status, 2);
  const auto s = nlohmann::json::parse(set.out);
  EXPECT_TRUE(s["error"]["line"].is_null());
  EXPECT_EQ(s["error"]["file"], "--set gamma=abc");
}

TEST(Cli, SceneListNamesEveryBuiltInSceneWithItsDescription) {
  const fs::path dir = outputs_dir("list");
  const Result r = ptnsb(dir, {"scene", "--list"});
  ASSERT_EQ(r.status, 0) << r.err;
  int lines = 0;
  for (const EmbeddedScene& s : embedded_scenes()) {
    const std::regex line("(^|\n)" + std::string(s.name) + " +[A-Za-z0-9][^\n]+\n");
    EXPECT_TRUE(std::regex_search(r.out, line)) << s.name << " in:\n" << r.out;
    ++lines;
  }
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), lines);
  const Result one = ptnsb(dir, {"scene", "paper"});
  EXPECT_EQ(one.status, 0);
  EXPECT_NE(one.out.find("name: paper\n"), std::string::npos);
}

TEST(Cli, ProgressWithoutATerminalIsPlainLines) {
  const fs::path dir = outputs_dir("progress");
  const std::vector<std::string> run = {
      "run",   "--duration",           "3",          "--force",     "--no-trajectory",
      "--out", (dir / "run").string(), "--no-video", "--no-figures"};
  // stderr is a file here: auto gives plain lines, at the interval (shortened for the test).
  const Result lines = ptnsb(dir, run, {{"PTNSB_TEST_PROGRESS_SECONDS", "0.002"}});
  ASSERT_EQ(lines.status, 0) << lines.err;
  EXPECT_NE(lines.err.find("ptnsb: progress: "), std::string::npos) << lines.err;
  EXPECT_EQ(lines.err.find('\r'), std::string::npos);
  // At the real interval (10 s) a short run prints none.
  const Result quick = ptnsb(dir, run);
  EXPECT_EQ(quick.err.find("ptnsb: progress:"), std::string::npos) << quick.err;
  // never: none; always: the in-place line even into a file.
  const Result never = ptnsb(dir, run + std::vector<std::string>{"--progress", "never"},
                             {{"PTNSB_TEST_PROGRESS_SECONDS", "0.002"}});
  EXPECT_EQ(never.err.find("ptnsb: progress:"), std::string::npos) << never.err;
  const Result always = ptnsb(dir, run + std::vector<std::string>{"--progress", "always"});
  EXPECT_NE(always.err.find('\r'), std::string::npos);
  EXPECT_EQ(ptnsb(dir, run + std::vector<std::string>{"--progress", "sometimes"}).status, 2);
}

TEST(Cli, QuietLeavesOnlyWarningsAndErrorsOnStderr) {
  const fs::path dir = outputs_dir("quiet");
  // paper-corrected has a note (avoidance active from t0) and no warning: nothing at all.
  const Result clean = ptnsb(dir, std::vector<std::string>{"run", "--quiet", "--duration", "0.5",
                                                           "--out", (dir / "a").string()} +
                                      kNoMedia);
  ASSERT_EQ(clean.status, 0);
  EXPECT_EQ(clean.err, "");
  EXPECT_TRUE(fs::is_regular_file(dir / "a" / "summary.json"));
  // paper (gamma = 3) violates Assumption: its warnings stay, nothing else.
  const Result warned = ptnsb(dir, std::vector<std::string>{"run", "paper", "-q", "--duration",
                                                            "0.5", "--out", (dir / "b").string()} +
                                       kNoMedia);
  ASSERT_EQ(warned.status, 0);
  std::istringstream lines(warned.err);
  int count = 0;
  for (std::string line; std::getline(lines, line); ++count) {
    EXPECT_TRUE(line.starts_with("ptnsb: warning: ")) << line;
  }
  EXPECT_GT(count, 0);
  // Errors are still said.
  const Result refused =
      ptnsb(dir, {"run", "-q", "--set", "gamma=abc", "--out", (dir / "c").string()});
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("expected a number"), std::string::npos);
}

}  // namespace
}  // namespace ptnsb
