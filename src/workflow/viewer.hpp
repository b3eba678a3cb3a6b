#pragma once
/// viewer.html: a run folder replayed in a browser, from its files alone (docs/outputs.md).
///
/// One self-contained HTML file (the template render/viewer/viewer.html.in with viewer.js inlined,
/// embedded into the program at build time): the run's data as JSON inside it, nothing fetched,
/// so it opens from file://. Written by `ptnsb run`, Python's `ptnsb.run(out=...)` and `ptnsb
/// render DIR --viewer`. The folder may come from someone else: every text from it (names, the
/// label) is escaped so that it cannot close the <script> it sits in.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "ptnsb/base/csv_reader.hpp"

namespace ptnsb::workflow {

/// The file's size limit: frames are dropped evenly in time (every k-th recorded sample, and
/// always the last) until the page fits. 16 MB keeps about 70 frames of 10 000 followers, every
/// sample of the paper's scene (6001 x 4 followers: 0.5 MB).
inline constexpr double kMaxViewerBytes = 16e6;

/// Followers a viewer may hold: their names, offsets and two frames fit in the limit (about 85
/// bytes each at 100 000 followers, measured on swarm-100k's scene).
inline constexpr int kMaxViewerFollowers = 100000;

/// Bytes of one follower in one frame (x, y, formation error and speed as float32, a flag byte),
/// in base64, and of the page without frames: what the disk estimate and the decimation use.
inline constexpr double kViewerBytesPerFollowerFrame = 17.0 * 4 / 3;
/// What a follower adds to a frame when trajectory.csv has the robot columns (robots that turn,
/// docs/robots.md): its heading and body position as float32, in base64.
inline constexpr double kViewerBytesPerRobotFollowerFrame = 12.0 * 4 / 3;
inline constexpr double kViewerFixedBytes = 64e3;

/// How the page was made, for the caller's message.
struct ViewerResult {
  std::filesystem::path file;  ///< DIR/viewer.html
  long recorded_samples = 0;   ///< steps in trajectory.csv
  long frames = 0;             ///< frames kept in the page
  double bytes = 0;            ///< its size
};

/// Writes DIR/viewer.html atomically from DIR/trajectory.csv and DIR/summary.json (both needed),
/// DIR/scene.yaml (names, offsets, the graph; without it followers are named by number and
/// targets and neighbours are not shown) and DIR/contacts.csv (optional). `label` names the run
/// in the page ("" takes summary.json's scene_label). Throws std::runtime_error naming the file
/// that is missing or malformed and what was expected.
ViewerResult write_viewer(const std::filesystem::path& dir, std::string_view label = {});

/// contacts.csv is read by the reader trajectory.csv has (ptnsb/base/csv_reader.hpp).
using csv::ContactRow;
using csv::read_contacts_csv;

/// The template with the code inlined and the data's marker (for tests).
std::string_view viewer_template();

/// `json` made safe inside <script type="application/json">: '<', '>', '&' and U+2028/U+2029
/// written as \u escapes (they can only occur inside JSON strings), so no text from the run
/// folder can close the element or start a comment.
std::string escape_json_for_script(std::string_view json);

}  // namespace ptnsb::workflow
