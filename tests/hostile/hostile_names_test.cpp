// The hostile-name corpus (hostile_names.hpp) through every writer the library and the program
// have: a gnuplot script (the one quoting function and the figures), `ptnsb run` end to end
// (summary.json, scene.yaml, the figures), and contacts.csv. No command may run (the canary file
// must not appear), and every output must still parse: JSON by a JSON parser, CSV by RFC 4180,
// scene.yaml back to the same scene. A new writer of user text adds its test here.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "../test_support.hpp"
#include "hostile_names.hpp"
#include "ptnsb/base/gnuplot_quote.hpp"
#include "ptnsb/base/utf8.hpp"
#include "ptnsb/io/csv_recorder.hpp"
#include "ptnsb/scene/scene.hpp"
#if PTNSB_HAVE_RENDER
#include "ptnsb/render/external_program.hpp"
#include "ptnsb/render/figures.hpp"
#endif

extern char** environ;

namespace ptnsb::testing {
namespace {

namespace fs = std::filesystem;

/// A fresh, empty directory for the current test.

/// Every kCanary file under `dir` (a command ran where it was).
std::vector<fs::path> canaries(const fs::path& dir) {
  std::vector<fs::path> found;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().filename() == kCanary) found.push_back(entry.path());
  }
  return found;
}

/// Runs `argv` (no shell) in `cwd`, stdout and stderr to `log`; returns the exit status, or
/// 128 + the signal.
int run_program(const std::vector<std::string>& argv, const fs::path& cwd, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addchdir_np(&actions, cwd.c_str());
  std::vector<std::string> storage = argv;
  std::vector<char*> args;
  for (std::string& a : storage) args.push_back(a.data());
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// `text` as a YAML double-quoted scalar: every control character escaped, other bytes as they
/// are.
std::string yaml_quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\x%02x", u);
      out += escape;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

/// A short scene whose name and followers' names are `name` (the followers' suffixed: names are
/// unique).
std::string scene_named(const std::string& name) {
  return "name: " + yaml_quoted(name) +
         "\n"
         "time: {dt: 1.0e-3, duration: 0.05}\n"
         "leader: {start: [0, 0], input: [\"1\", \"0\"]}\n"
         "followers:\n"
         "  - {name: " +
         yaml_quoted(name + "1") +
         ", start: [0.5, 0.3], offset: [1, 0]}\n"
         "  - {name: " +
         yaml_quoted(name + "2") +
         ", start: [-0.5, 0.3], offset: [-1, 0]}\n"
         "graph: {type: chain}\n";
}

/// RFC 4180: fields separated by commas, records by CRLF (LF accepted); a field is either plain
/// (no comma, quote, CR or LF) or enclosed in quotes with each quote inside doubled. Returns the
/// records, or nothing if `text` breaks the grammar.
std::optional<std::vector<std::vector<std::string>>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> records;
  std::vector<std::string> record;
  std::size_t k = 0;
  while (k < text.size()) {
    std::string field;
    if (text[k] == '"') {
      ++k;
      for (;;) {
        if (k >= text.size()) return std::nullopt;  // unclosed quote
        if (text[k] == '"') {
          if (k + 1 < text.size() && text[k + 1] == '"') {
            field += '"';
            k += 2;
            continue;
          }
          ++k;
          break;
        }
        field += text[k++];
      }
    } else {
      while (k < text.size() && text[k] != ',' && text[k] != '\n' && text[k] != '\r') {
        if (text[k] == '"') return std::nullopt;  // a quote in a plain field
        field += text[k++];
      }
    }
    record.push_back(std::move(field));
    if (k == text.size()) return std::nullopt;  // the last record must end with a line break
    if (text[k] == ',') {
      ++k;
      continue;
    }
    if (text[k] == '\r') {
      if (k + 1 >= text.size() || text[k + 1] != '\n') return std::nullopt;
      ++k;
    }
    if (text[k] != '\n') return std::nullopt;  // a field ended by something else
    ++k;
    records.push_back(std::move(record));
    record.clear();
  }
  return records;
}

// ---------------------------------------------------------------------------------------------
// gnuplot: the one quoting function, through the real gnuplot.

bool have_gnuplot() {
  return fs::exists("/usr/bin/gnuplot") ||
         run_program({"gnuplot", "--version"}, "/", "/dev/null") == 0;
}

TEST(HostileNames, GnuplotQuoteMakesEachNameOneLiteralThatRunsNothing) {
  ASSERT_TRUE(have_gnuplot()) << "install the Debian package 'gnuplot-nox'";
  const fs::path dir = fresh_directory("gnuplot");
  // Each name printed, set as a title, a label and a plot title, and assigned to a variable.
  std::string script = "set terminal dumb\nset output '/dev/null'\n";
  for (const HostileName& name : hostile_names()) {
    const std::string q = gnuplot_quote(name.text);
    script += "print " + q + "\nset title " + q + "\nset label 1 " + q + " at 0, 0\ns = " + q +
              "\nplot x title " + q + "\nprint strlen(s)\n";
  }
  script += "print 'end of script'\n";
  std::ofstream(dir / "quoted.gp", std::ios::binary) << script;
  ASSERT_EQ(run_program({"gnuplot", "quoted.gp"}, dir, dir / "gnuplot.log"), 0)
      << read_file(dir / "gnuplot.log");
  // gnuplot prints to stderr: each name on one line, LF, CR and NUL turned into spaces, then its
  // length.
  std::string expected;
  for (const HostileName& name : hostile_names()) {
    std::string shown = name.text;
    for (char& c : shown) {
      if (c == '\n' || c == '\r' || c == '\0') c = ' ';
    }
    expected += shown + "\n" + std::to_string(shown.size()) + "\n";
  }
  expected += "end of script\n";
  EXPECT_EQ(read_file(dir / "gnuplot.log"), expected);
  EXPECT_EQ(canaries(dir), std::vector<fs::path>{});
  for (const HostileName& name : hostile_names()) {
    const std::string q = gnuplot_quote(name.text);
    EXPECT_EQ(q.find_first_of(std::string("\n\r\0", 3)), std::string::npos) << name.label;
  }
  EXPECT_EQ(gnuplot_quote("it's"), "'it''s'");
  EXPECT_EQ(gnuplot_quote(""), "''");
}

#if PTNSB_HAVE_RENDER
// The figures of a run folder named by each name: gnuplot runs in the figures folder and the
// script names its files by fixed names, so the folder's name is nowhere in it. (A name with '/'
// or NUL cannot name one folder, and 10 kB is beyond NAME_MAX: the quoting test covers those.)
TEST(HostileNames, FiguresOfARunFolderNamedByEachNameRunNothing) {
  ASSERT_TRUE(have_gnuplot()) << "install the Debian package 'gnuplot-nox'";
  const fs::path dir = fresh_directory("figures");
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);  // where a command in the script would run on main
  const std::string csv =
      "t,agent,x,y,u_x,u_y,phat_x,phat_y,formation_error,nearest_distance,conflict\n";
  int drawn = 0;
  for (const HostileName& name : hostile_names()) {
    if (!is_path_component(name.text)) continue;
    const fs::path run = dir / name.text;
    fs::create_directories(run);
    std::string rows = csv;
    for (int k = 0; k <= 20; ++k) {
      const double t = k * 0.05;
      rows += std::to_string(t) + ",0," + std::to_string(t) + ",0,1,0," + std::to_string(t) +
              ",0,0,1,0\n";
      rows += std::to_string(t) + ",1," + std::to_string(t) + ",1,1,0," + std::to_string(t) +
              ",0,0.1,1,0\n";
      rows += std::to_string(t) + ",2," + std::to_string(t) + ",-1,1,0," + std::to_string(t) +
              ",0,0.1,1,0\n";
    }
    std::ofstream(run / "trajectory.csv") << rows;
    try {
      const render::FigureFiles files = render::make_figures(run, {});
      EXPECT_EQ(files.png.size(), 4u) << name.label;
      const std::string script = read_file(files.script);
      EXPECT_EQ(script.find(name.text), std::string::npos)
          << name.label << ": the folder's name is in figures.gp";
      EXPECT_EQ(script.find(dir.string()), std::string::npos)
          << name.label << ": a path is in figures.gp";
      ++drawn;
    } catch (const std::exception& e) {
      ADD_FAILURE() << name.label << ": " << e.what();
    }
  }
  fs::current_path(cwd);
  EXPECT_GE(drawn, 10);
  EXPECT_EQ(canaries(dir), std::vector<fs::path>{});
}
#endif

// ---------------------------------------------------------------------------------------------
// `ptnsb run` end to end: a scene and followers named by each name, into an --out named by it.

TEST(HostileNames, ARunNamedByEachNameRunsNothingAndItsOutputsParse) {
  const fs::path dir = fresh_directory("run");
  int runs = 0;
  for (const HostileName& name : hostile_names()) {
    const fs::path work = dir / std::to_string(runs++);
    fs::create_directories(work);
    std::ofstream(work / "scene.yaml", std::ios::binary) << scene_named(name.text);
    // --out is taken as given: the name itself where it can name a folder.
    const std::string out = is_path_component(name.text) ? name.text : "out";
    const bool figures = PTNSB_HAVE_RENDER && have_gnuplot();
    const int status = run_program({PTNSB_BINARY, "run", "scene.yaml", "--out", out, "--no-video",
                                    figures ? "--figures" : "--no-figures", "--quiet"},
                                   work, work / "ptnsb.log");
    EXPECT_EQ(status, 0) << name.label << ": " << read_file(work / "ptnsb.log");
    EXPECT_EQ(canaries(work), std::vector<fs::path>{}) << name.label;
    const fs::path run = work / out;
    // summary.json: JSON, with the name as it was.
    try {
      const nlohmann::json summary = nlohmann::json::parse(read_file(run / "summary.json"));
      EXPECT_EQ(summary.at("scene").get<std::string>(), name.text) << name.label;
      EXPECT_EQ(summary.at("status").get<std::string>(), "completed") << name.label;
    } catch (const std::exception& e) {
      ADD_FAILURE() << name.label << ": summary.json: " << e.what();
    }
    // scene.yaml: reads back to the same scene.
    try {
      const Model again = load_scene_file(run / "scene.yaml");
      EXPECT_EQ(again.name, name.text) << name.label;
      ASSERT_EQ(again.follower_count(), 2) << name.label;
      EXPECT_EQ(again.followers[0].name, name.text + "1") << name.label;
      EXPECT_EQ(again.followers[1].name, name.text + "2") << name.label;
    } catch (const std::exception& e) {
      ADD_FAILURE() << name.label << ": scene.yaml: " << e.what();
    }
    // trajectory.csv, contacts.csv and followers.csv: RFC 4180.
    for (const char* file : {"trajectory.csv", "contacts.csv", "followers.csv"}) {
      EXPECT_TRUE(parse_csv(read_file(run / file)).has_value()) << name.label << ": " << file;
    }
    // followers.csv carries the names: each one back in its row's name column.
    if (const auto followers = parse_csv(read_file(run / "followers.csv"))) {
      ASSERT_EQ(followers->size(), 3u) << name.label;
      EXPECT_EQ(followers->at(1).at(1), name.text + "1") << name.label;
      EXPECT_EQ(followers->at(2).at(1), name.text + "2") << name.label;
      EXPECT_EQ(followers->at(2).size(), 10u) << name.label;
    }
    // viewer.html: the data element holds no '<' (no name can close it or open a comment) and
    // parses back to the names (tests/viewer/viewer_test.py loads such a page in a browser).
    const std::string page = read_file(run / "viewer.html");
    const std::string open = "<script type=\"application/json\" id=\"ptnsb-data\">";
    const std::size_t begin = page.find(open);
    const std::size_t end = page.find("</script>", begin);
    ASSERT_NE(begin, std::string::npos) << name.label << ": viewer.html has no data element";
    ASSERT_NE(end, std::string::npos) << name.label << ": viewer.html's data element is not closed";
    const std::string data = page.substr(begin + open.size(), end - begin - open.size());
    EXPECT_EQ(data.find('<'), std::string::npos) << name.label << ": '<' in viewer.html's data";
    EXPECT_EQ(data.find("\xE2\x80\xA8"), std::string::npos) << name.label << ": raw U+2028";
    try {
      const nlohmann::json viewer = nlohmann::json::parse(data);
      EXPECT_EQ(viewer.at("title").get<std::string>(), well_formed_utf8(name.text)) << name.label;
      EXPECT_EQ(viewer.at("names").at(0).get<std::string>(), well_formed_utf8(name.text + "1"))
          << name.label;
    } catch (const std::exception& e) {
      ADD_FAILURE() << name.label << ": viewer.html's data: " << e.what();
    }
  }
}

// contacts.csv carries the followers' names: each name in both name columns.
TEST(HostileNames, ContactsCsvOfFollowersNamedByEachNameIsRfc4180) {
  const fs::path dir = fresh_directory("contacts");
  for (const HostileName& name : hostile_names()) {
    const Model model = load_scene_text(scene_named(name.text), "hostile.yaml");
    const ContactEvent contacts[] = {{3, 0.003, 0, 1, -1, {0.25, 0.5}}};
    write_contacts_csv(dir / "contacts.csv", model, contacts);
    const auto records = parse_csv(read_file(dir / "contacts.csv"));
    ASSERT_TRUE(records.has_value()) << name.label;
    ASSERT_EQ(records->size(), 2u) << name.label;
    ASSERT_EQ((*records)[1].size(), 8u) << name.label;
    EXPECT_EQ((*records)[1][4], name.text + "1") << name.label;
    EXPECT_EQ((*records)[1][5], name.text + "2") << name.label;
  }
}

}  // namespace
}  // namespace ptnsb::testing
