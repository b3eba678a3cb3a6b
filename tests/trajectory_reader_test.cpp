// One definition of a valid trajectory.csv (ptnsb/base/csv_reader.hpp): the figures' and frames'
// reader (render::read_trajectory_csv) and the viewer's (workflow::write_viewer) accept and refuse
// the same crafted files.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "ptnsb/base/csv_reader.hpp"
#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/runner/record.hpp"
#include "test_support.hpp"
#include "workflow/viewer.hpp"

#if PTNSB_HAVE_RENDER
#include "ptnsb/render/render_error.hpp"
#include "ptnsb/render/trajectory_table.hpp"
#endif

namespace ptnsb {
namespace {

namespace fs = std::filesystem;

// `text` with its `n`-th line (0: the header) replaced by `line`.
std::string with_line(const std::string& text, int n, const std::string& line) {
  std::size_t begin = 0;
  for (int k = 0; k < n; ++k) begin = text.find('\n', begin) + 1;
  const std::size_t end = text.find('\n', begin);
  return text.substr(0, begin) + line + text.substr(end);
}

std::string line_of(const std::string& text, int n) {
  std::size_t begin = 0;
  for (int k = 0; k < n; ++k) begin = text.find('\n', begin) + 1;
  return text.substr(begin, text.find('\n', begin) - begin);
}

std::string crlf(const std::string& text) {
  std::string out;
  for (const char c : text) out += c == '\n' ? std::string("\r\n") : std::string(1, c);
  return out;
}

bool viewer_accepts(const fs::path& dir) {
  try {
    workflow::write_viewer(dir);
    return true;
  } catch (const std::runtime_error&) {
    return false;
  }
}

#if PTNSB_HAVE_RENDER
bool figures_accept(const fs::path& dir) {
  try {
    render::read_trajectory_csv(dir / "trajectory.csv");
    return true;
  } catch (const render::RenderError&) {
    return false;
  }
}
#endif

TEST(TrajectoryReader, TheFiguresAndTheViewerAgreeOnWhatIsValid) {
  const fs::path dir = testing::fresh_directory("trajectory_reader");
  const Model model = testing::scene("paper-corrected", {{"duration", "0.05"}});
  RecordOptions options;
  options.out = dir;
  ASSERT_EQ(record_run(model, check_scene(model), options).end.status, RunStatus::completed);
  const std::string good = testing::read_file(dir / "trajectory.csv");
  const std::string row = line_of(good, 7);                    // step 1, follower 1
  const std::size_t comma = row.find(',', row.find(',') + 1);  // after t and agent
  struct Case {
    const char* what;
    std::string text;
    bool valid;
  };
  const Case cases[] = {
      {"as written", good, true},
      {"CRLF line ends", crlf(good), true},
      {"a leading '+'", with_line(good, 7, row.substr(0, comma + 1) + "+" + row.substr(comma + 1)),
       false},
      {"an inf nearest_distance (a lone follower's)",
       with_line(good, 7,
                 row.substr(0, row.rfind(',', row.rfind(',') - 1) + 1) + "inf" +
                     row.substr(row.rfind(','))),
       true},
      {"a nan time", with_line(good, 7, "nan" + row.substr(row.find(','))), false},
      {"an inf agent",
       with_line(good, 7, row.substr(0, row.find(',') + 1) + "inf" + row.substr(comma)), false},
      {"a blank line", with_line(good, 7, "\n" + row), false},
      {"a blank line at the end", good + "\n", false},
      {"a space before a number",
       with_line(good, 7, row.substr(0, comma + 1) + " " + row.substr(comma + 1)), false},
      {"the last row missing", good.substr(0, good.rfind('\n', good.size() - 2) + 1), false},
      {"a row of another step's time", with_line(good, 7, "9" + row), false},
      {"no rows", line_of(good, 0) + "\n", false},
  };
  for (const Case& c : cases) {
    std::ofstream(dir / "trajectory.csv", std::ios::binary | std::ios::trunc) << c.text;
    bool reader_accepts = true;
    try {
      csv::TrajectoryReader reader(dir / "trajectory.csv");
      std::vector<double> values;
      while (reader.next(values)) {
      }
    } catch (const csv::CsvError&) {
      reader_accepts = false;
    }
    EXPECT_EQ(reader_accepts, c.valid) << c.what;
    EXPECT_EQ(viewer_accepts(dir), c.valid) << c.what << " (the viewer)";
#if PTNSB_HAVE_RENDER
    EXPECT_EQ(figures_accept(dir), c.valid) << c.what << " (the figures and frames)";
#endif
  }
}

// contacts.csv has one reader too, with the same rules: the viewer and `ptnsb render` call it.
TEST(TrajectoryReader, ContactsFollowTheSameRules) {
  const fs::path dir = testing::fresh_directory("contacts_reader");
  const std::string header = "step,t,agent_a,agent_b,name_a,name_b,x,y\n";
  const std::string row = "12,0.012,1,2,\"a,b\",c,0.5,-1\n";
  struct Case {
    const char* what;
    std::string text;
    bool valid;
  };
  const Case cases[] = {
      {"as written", header + row + row, true},
      {"a leading '+'", header + "12,+0.012,1,2,a,c,0.5,-1\n", false},
      {"a nan", header + "12,0.012,1,2,a,c,nan,-1\n", false},
      {"a blank line", header + row + "\n" + row, false},
      {"an open quote", header + "12,0.012,1,2,\"a,c,0.5,-1\n", false},
  };
  for (const Case& c : cases) {
    std::ofstream(dir / "contacts.csv", std::ios::binary | std::ios::trunc) << c.text;
    bool accepted = true;
    try {
      const std::vector<csv::ContactRow> rows = csv::read_contacts_csv(dir / "contacts.csv", 100);
      if (c.valid) {
        ASSERT_EQ(rows.size(), 2u) << c.what;
        EXPECT_EQ(rows[0].name_a, "a,b");
      }
    } catch (const csv::CsvError&) {
      accepted = false;
    }
    EXPECT_EQ(accepted, c.valid) << c.what;
  }
}

}  // namespace
}  // namespace ptnsb
