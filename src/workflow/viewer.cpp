#include "workflow/viewer.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include "ptnsb/base/atomic_file.hpp"
#include "ptnsb/base/csv_reader.hpp"
#include "ptnsb/base/csv_schema.hpp"
#include "ptnsb/base/text_file.hpp"
#include "ptnsb/io/summary.hpp"
#include "ptnsb/model/model.hpp"
#include "ptnsb/render/palette.hpp"
#include "ptnsb/scene/scene.hpp"
#include "workflow/json_integer.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace ptnsb::workflow {

// Generated at build time from render/viewer/ (render/viewer/embed_viewer.cmake).
std::string_view embedded_viewer_template();

namespace {

constexpr std::string_view kDataMarker = "@PTNSB_VIEWER_DATA@";
// Contacts drawn at most (contacts.csv has every one; a run with more is already a failure).
constexpr std::size_t kMaxViewerContacts = 10000;
// summary.json is a few kB, plus radii and obstacles for small scenes.
constexpr std::uintmax_t kMaxSummaryBytes = std::uintmax_t{64} << 20;

[[noreturn]] void fail(const fs::path& file, long line, const std::string& what) {
  throw std::runtime_error("viewer: " + file.string() +
                           (line > 0 ? " line " + std::to_string(line) : "") + ": " + what);
}

static_assert(std::endian::native == std::endian::little,
              "the viewer's typed arrays are little-endian, as every browser's");

std::string base64(const void* data, std::size_t size) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const unsigned v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < size) {
    const unsigned v = (p[i] << 16) | (i + 1 < size ? p[i + 1] << 8 : 0);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < size ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}
template <typename T>
std::string base64(const std::vector<T>& values) {
  return base64(values.data(), values.size() * sizeof(T));
}

// The static facts of the run: from scene.yaml when there is one, else from summary.json.
struct RunFacts {
  int followers = 0;
  std::vector<std::string> names;
  std::vector<double> radii;
  std::optional<std::vector<Vec2>> offsets;
  std::optional<std::vector<std::vector<int>>> neighbours;
  std::vector<Obstacle> obstacles;
  /// The scene, when its formation changes shape: the page draws the targets of each frame's
  /// time (frames.offsets), delta_i(t) from it.
  std::shared_ptr<const Model> moving_shape;
  /// With a network (scene.yaml's `network:`): each link's sender and receiver (-1: the leader)
  /// and names as received.csv gives them, in NetworkModel::links order, and the age (s) up to
  /// which a working link's value is fresh: its longest delay plus its sender's broadcast period,
  /// less a step. The page fades a link whose value is older.
  std::vector<std::pair<int, int>> links;
  std::vector<std::pair<std::string, std::string>> link_names;
  std::vector<double> fresh_age;
};

// Bytes one frame of `followers` followers takes in the page.
double bytes_per_frame(int followers, bool robots) {
  return followers *
             (kViewerBytesPerFollowerFrame + (robots ? kViewerBytesPerRobotFollowerFrame : 0.0)) +
         32;
}

// The page holds at least two frames: more followers than that allows cannot make one.
std::string too_many_followers(int followers) {
  return std::to_string(followers) + " followers do not fit in a viewer of at most " +
         std::to_string(static_cast<long>(kMaxViewerBytes / 1e6)) +
         " MB (two frames and the names need more)";
}

RunFacts run_facts(const fs::path& dir, const json& summary) {
  RunFacts facts;
  const fs::path scene_file = dir / "scene.yaml";
  std::error_code ec;
  if (fs::exists(scene_file, ec)) {
    const Model model = [&] {
      try {
        return load_scene_file(scene_file);
      } catch (const std::exception& e) {
        throw std::runtime_error(std::string("viewer: ") + e.what() +
                                 " (expected the scene.yaml the run wrote)");
      }
    }();
    facts.followers = model.follower_count();
    std::vector<Vec2> offsets;
    std::vector<std::vector<int>> neighbours(model.followers.size());
    for (const Follower& f : model.followers) {
      facts.names.push_back(f.name.empty() ? std::to_string(facts.names.size() + 1) : f.name);
      facts.radii.push_back(f.radius);
      offsets.push_back(f.offset);
    }
    for (const Edge& e : model.graph.edges()) {
      if (e.receiver >= 0 && e.receiver < model.follower_count()) {
        neighbours[static_cast<std::size_t>(e.receiver)].push_back(e.sender);
      }
    }
    facts.offsets = std::move(offsets);
    facts.neighbours = std::move(neighbours);
    facts.obstacles = model.obstacles;
    if (model.network.present) {
      const auto name = [&](int agent) {
        return agent == kLeader ? std::string("L") : model.followers[agent].name;
      };
      for (const NetworkLink& link : model.network.links) {
        facts.links.emplace_back(link.sender == kLeader ? -1 : link.sender, link.receiver);
        facts.link_names.emplace_back(name(link.sender), name(link.receiver));
        const long period = link.sender == kLeader ? 1 : model.network.broadcast_period_steps;
        facts.fresh_age.push_back(static_cast<double>(link.max_delay_steps + period - 1) *
                                  model.dt);
      }
    }
    if (model.offsets_vary()) facts.moving_shape = std::make_shared<const Model>(model);
    return facts;
  }
  // A folder without scene.yaml (Python's ptnsb.run of a scene made from text): what
  // summary.json says.
  const fs::path summary_file = dir / "summary.json";
  try {
    const std::optional<std::int64_t> followers =
        json_integer(summary.at("followers"), 0, INT32_MAX);
    if (!followers) {
      throw std::invalid_argument("followers is not a count: " + summary.at("followers").dump());
    }
    facts.followers = static_cast<int>(*followers);
    // Before a name or radius is made for each: 2e7 or 5e7 followers ran out of memory (bad_alloc
    // under a 1 GiB limit) before the page's size check below refused them.
    if (2 * bytes_per_frame(facts.followers, false) > kMaxViewerBytes) {
      throw std::invalid_argument(too_many_followers(facts.followers));
    }
    facts.radii = read_summary_radii(summary);
    facts.obstacles = read_summary_obstacles(summary);
  } catch (const std::exception& e) {
    fail(summary_file, 0, std::string(e.what()) + " (expected the summary.json of a run)");
  }
  if (facts.followers < 0) fail(summary_file, 0, "followers is negative");
  if (facts.radii.size() != static_cast<std::size_t>(facts.followers)) {
    facts.radii.assign(static_cast<std::size_t>(facts.followers), 0.1);
  }
  for (int i = 0; i < facts.followers; ++i) facts.names.push_back(std::to_string(i + 1));
  return facts;
}

// The frames kept from trajectory.csv: every `stride`-th recorded sample, and the last.
struct Frames {
  long recorded = 0;
  long stride = 1;  // samples between two kept frames (and the last one is kept)
  bool kept(long sample) const { return sample % stride == 0 || sample == recorded - 1; }
  std::vector<double> times, leader;
  std::vector<float> positions, errors, speeds;
  std::vector<std::uint8_t> flags;
  // With the robot columns only (robots that turn): theta_i and the body's axle point p_i, which
  // the page draws the disc about (positions stay q_i, the point the law controls).
  bool robots = false;
  std::vector<float> headings, bodies;
};

// Whether trajectory.csv's header is the one with the robot columns (heading, body_x, body_y),
// which make every frame larger: read before the frames' budget is set. Only the header's bytes
// are read, and only from a regular file (read_frames() refuses any other).
bool has_robot_columns(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return false;
  std::ifstream in(file, std::ios::binary);
  std::string head(csv::kTrajectoryRobotHeader.size() + 2, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(std::max<std::streamsize>(0, in.gcount())));
  const std::string_view rest =
      std::string_view(head).substr(std::min(head.size(), csv::kTrajectoryRobotHeader.size()));
  return std::string_view(head).starts_with(csv::kTrajectoryRobotHeader) &&
         (rest.starts_with('\n') || rest.starts_with("\r\n") || rest.empty());
}

// The lines of trajectory.csv, each checked against the reader's bound as it is counted: a sparse
// 6 GB file (one line of NULs) was read to its end before the reader saw its first line.
long count_lines(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, 0, "cannot open it (expected the trajectory.csv of a run)");
  std::vector<char> buffer(1 << 20);
  long lines = 0;
  std::size_t length = 0;  // of the line being counted
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const std::streamsize got = in.gcount();
    if (got <= 0) break;
    const char* at = buffer.data();
    const char* const end = at + got;
    while (at != end) {
      const auto* newline = static_cast<const char*>(std::memchr(at, '\n', end - at));
      length += static_cast<std::size_t>((newline != nullptr ? newline : end) - at);
      if (length > csv::kMaxTrajectoryLineBytes) {
        fail(file, lines + 1,
             "line is longer than " + std::to_string(csv::kMaxTrajectoryLineBytes) +
                 " bytes; expected the trajectory.csv of a run");
      }
      if (newline == nullptr) break;
      ++lines;
      length = 0;
      at = newline + 1;
    }
  }
  if (length > 0) ++lines;
  return lines;
}

// Samples between two kept frames, so that `recorded` samples fit in `budget_bytes`.
long frame_stride(long recorded, int followers, bool robots, double budget_bytes) {
  const long keep =
      std::max(2L, static_cast<long>(budget_bytes / bytes_per_frame(followers, robots)));
  return std::max(1L, (recorded - 1 + keep - 2) / std::max(1L, keep - 1));
}

// One checked row of trajectory.csv (csv::TrajectoryReader) into the frames.
void add_row(Frames& frames, int agent, const std::vector<double>& v) {
  if (agent == 0) {
    frames.times.push_back(v[0]);
    frames.leader.push_back(v[2]);
    frames.leader.push_back(v[3]);
    return;
  }
  frames.positions.push_back(static_cast<float>(v[2]));
  frames.positions.push_back(static_cast<float>(v[3]));
  frames.speeds.push_back(static_cast<float>(std::hypot(v[4], v[5])));
  frames.errors.push_back(static_cast<float>(v[8]));
  frames.flags.push_back(v[10] != 0 ? 1 : 0);
  if (frames.robots) {
    const std::size_t h = csv::kTrajectoryColumns.size();
    frames.headings.push_back(static_cast<float>(v[h]));
    frames.bodies.push_back(static_cast<float>(v[h + 1]));
    frames.bodies.push_back(static_cast<float>(v[h + 2]));
  }
}

// trajectory.csv, checked by the reader the figures and frames use too (ptnsb/base/csv_reader.hpp),
// every row; only the kept samples are stored.
Frames read_frames(const fs::path& file, int followers, double budget_bytes) {
  try {
    csv::TrajectoryReader reader(file);
    const long agents = followers + 1;
    const long rows = count_lines(file) - 1;
    if (rows < agents || rows % agents != 0) {
      fail(file, 0,
           std::to_string(rows) + " rows, expected a multiple of " + std::to_string(agents) +
               " (the leader and " + std::to_string(followers) + " followers per step)");
    }
    Frames frames;
    frames.recorded = rows / agents;
    frames.robots = reader.robot_columns();
    frames.stride = frame_stride(frames.recorded, followers, frames.robots, budget_bytes);
    std::vector<double> values;
    while (reader.next(values)) {
      if (reader.agent() >= agents) {
        fail(file, reader.line(),
             "agent " + std::to_string(reader.agent()) + ", but the run has " +
                 std::to_string(followers) + " followers");
      }
      const long sample = reader.steps() - 1;
      if (frames.kept(sample)) add_row(frames, reader.agent(), values);
    }
    if (reader.agent_count() != agents) {
      fail(file, 0,
           std::to_string(reader.agent_count()) + " agents per step, expected " +
               std::to_string(agents) + " (the leader and the run's followers)");
    }
    return frames;
  } catch (const csv::CsvError& e) {
    throw std::runtime_error("viewer: " + std::string(e.what()));
  }
}

json contacts_json(const fs::path& file) {
  json list = json::array();
  std::vector<csv::ContactRow> rows;
  try {
    rows = csv::read_contacts_csv(file, kMaxViewerContacts);
  } catch (const csv::CsvError& e) {
    throw std::runtime_error("viewer: " + std::string(e.what()));
  }
  for (const csv::ContactRow& c : rows) {
    // A follower's contact with a static obstacle names "obstacle:k" as agent_b (docs/outputs.md):
    // the page draws and counts it apart from the contacts between followers.
    list.push_back({{"t", c.t},
                    {"a", c.name_a},
                    {"b", c.name_b},
                    {"x", c.x},
                    {"y", c.y},
                    {"obstacle", c.agent_b.starts_with("obstacle:")}});
  }
  std::stable_sort(list.begin(), list.end(), [](const json& p, const json& q) {
    return p.at("t").get<double>() < q.at("t").get<double>();
  });
  return list;
}

}  // namespace

std::string_view viewer_template() {
  return embedded_viewer_template();
}

std::string escape_json_for_script(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '<') {
      out += "\\u003c";
    } else if (c == '>') {
      out += "\\u003e";
    } else if (c == '&') {
      out += "\\u0026";
    } else if (c == '\xe2' && i + 2 < text.size() && text[i + 1] == '\x80' &&
               (text[i + 2] == '\xa8' || text[i + 2] == '\xa9')) {
      out += text[i + 2] == '\xa8' ? "\\u2028" : "\\u2029";
      i += 2;
    } else {
      out += c;
    }
  }
  return out;
}

namespace {

json read_summary(const fs::path& summary_file) {
  json summary;
  try {
    summary = json::parse(read_text_file(summary_file, kMaxSummaryBytes, "summary.json"));
  } catch (const TextFileError& e) {
    throw std::runtime_error(std::string("viewer: ") + e.what() +
                             (e.kind() == TextFileError::Kind::not_found
                                  ? " (expected the summary.json of a run)"
                                  : ""));
  } catch (const json::exception& e) {
    fail(summary_file, 0, std::string("not JSON: ") + e.what());
  }
  if (!summary.is_object()) fail(summary_file, 0, "expected a JSON object (the summary of a run)");
  return summary;
}

// "#rrggbb" of a colour of the frames' palette.
std::string hex_colour(const render::Colour& c) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out = "#";
  for (const std::uint8_t v : {c.r, c.g, c.b}) {
    out += kDigits[v >> 4];
    out += kDigits[v & 15];
  }
  return out;
}

// The frames' and the video's follower colours (ptnsb/render/palette.hpp), so that the page
// colours every follower as they do: the palette up to its size, the colour map beyond.
json palette_json() {
  json palette = json::array(), map = json::array();
  for (const render::Colour& c : render::kFollowerPalette) palette.push_back(hex_colour(c));
  for (const render::Colour& c : render::kFollowerColourMap) map.push_back(hex_colour(c));
  return {{"palette", palette}, {"colour_map", map}};
}

// summary.json's deadlocks name the follower; the page draws by index. In time order.
json deadlocks_json(const json& summary, const RunFacts& facts) {
  std::map<std::string, int> index;
  for (int i = 0; i < facts.followers; ++i)
    index.emplace(facts.names[static_cast<std::size_t>(i)], i);
  json deadlocks = json::array();
  if (summary.contains("deadlocks") && summary["deadlocks"].is_array()) {
    for (const json& d : summary["deadlocks"]) {
      if (!d.is_object() || !d.contains("follower") || !d.contains("t") || !d["t"].is_number())
        continue;
      const json& who = d["follower"];
      const auto found = who.is_string() ? index.find(who.get<std::string>()) : index.end();
      if (found == index.end()) continue;
      deadlocks.push_back({{"follower", found->second}, {"t", d["t"].get<double>()}});
    }
  }
  std::stable_sort(deadlocks.begin(), deadlocks.end(), [](const json& p, const json& q) {
    return p.at("t").get<double>() < q.at("t").get<double>();
  });
  return deadlocks;
}

// The page's data without its frames: the run's facts, contacts, deadlocks and summary.
json static_data(const fs::path& dir, const json& summary, const RunFacts& facts,
                 std::string_view label) {
  double R = 0, t0 = 0, T = 1;
  try {
    const json& p = summary.at("parameters");
    R = p.at("R").get<double>();
    t0 = p.at("t0").get<double>();
    T = p.at("T").get<double>();
  } catch (const std::exception& e) {
    fail(dir / "summary.json", 0, std::string(e.what()) + ": expected parameters.R, t0 and T");
  }
  json data;
  data["format"] = 1;
  std::string title(label);
  if (title.empty())
    title = summary.value("scene_label", summary.value("scene", std::string("run")));
  data["title"] = title;
  data["followers"] = facts.followers;
  data["names"] = facts.names;
  data["radii"] = facts.radii;
  data["R"] = R;
  data["t0"] = t0;
  data["T"] = T;
  if (facts.offsets) {
    json offsets = json::array();
    for (const Vec2& d : *facts.offsets) offsets.push_back({d.x(), d.y()});
    data["offsets"] = offsets;
  } else {
    data["offsets"] = nullptr;
  }
  data["neighbours"] = facts.neighbours ? json(*facts.neighbours) : json(nullptr);
  json obstacles = json::array();
  for (const Obstacle& o : facts.obstacles) obstacles.push_back(obstacle_json(o));
  data["obstacles"] = obstacles;
  data["contacts"] = contacts_json(dir / "contacts.csv");
  data["deadlocks"] = deadlocks_json(summary, facts);
  data["colours"] = palette_json();
  json brief = json::object();
  for (const char* key :
       {"status", "contacts", "obstacle_contacts", "min_distance", "min_clearance",
        "time_to_formation", "formation_error_final", "formation_error_at_prescribed_time",
        "deadlock_events", "safety_active_fraction", "saturated_fraction", "collision_free"}) {
    if (summary.contains(key)) brief[key] = summary[key];
  }
  data["summary"] = brief;
  return data;
}

// The view's bounds: every kept position (with its radius), the leader, targets, obstacles.
json view_bounds(const Frames& frames, const RunFacts& facts) {
  double lo_x = INFINITY, lo_y = INFINITY, hi_x = -INFINITY, hi_y = -INFINITY;
  auto add = [&](double x, double y, double r) {
    lo_x = std::min(lo_x, x - r);
    lo_y = std::min(lo_y, y - r);
    hi_x = std::max(hi_x, x + r);
    hi_y = std::max(hi_y, y + r);
  };
  const auto n = static_cast<std::size_t>(facts.followers);
  for (std::size_t k = 0; k < frames.times.size(); ++k) {
    add(frames.leader[2 * k], frames.leader[2 * k + 1], 0);
    for (std::size_t i = 0; i < n; ++i) {
      add(frames.positions[2 * (k * n + i)], frames.positions[2 * (k * n + i) + 1], facts.radii[i]);
      if (frames.robots)  // the disc is drawn about the body, up to l_i behind q_i
        add(frames.bodies[2 * (k * n + i)], frames.bodies[2 * (k * n + i) + 1], facts.radii[i]);
    }
  }
  for (const Obstacle& o : facts.obstacles) {
    const Box box = bounding_box(o);
    add(box.min.x(), box.min.y(), 0);
    add(box.max.x(), box.max.y(), 0);
  }
  return {lo_x, lo_y, hi_x, hi_y};
}

json frames_json(const Frames& frames) {
  json out = {{"count", static_cast<long>(frames.times.size())},
              {"times", base64(frames.times)},
              {"leader", base64(frames.leader)},
              {"positions", base64(frames.positions)},
              {"errors", base64(frames.errors)},
              {"speeds", base64(frames.speeds)},
              {"flags", base64(frames.flags)}};
  // Only with robots that turn, so that a page of point robots is the same bytes as before.
  if (frames.robots) {
    out["headings"] = base64(frames.headings);
    out["bodies"] = base64(frames.bodies);
  }
  return out;
}

// The template with `data` in place of its marker.
std::string page_with(const json& data) {
  const std::string payload =
      escape_json_for_script(data.dump(-1, ' ', false, json::error_handler_t::replace));
  const std::string_view page = viewer_template();
  const std::size_t marker = page.find(kDataMarker);
  if (marker == std::string_view::npos)
    throw std::logic_error("viewer: the template has no data marker");
  std::string html;
  html.reserve(page.size() + payload.size());
  html.append(page.substr(0, marker));
  html.append(payload);
  html.append(page.substr(marker + kDataMarker.size()));
  return html;
}

}  // namespace

ViewerResult write_viewer(const fs::path& dir, std::string_view label) {
  const json summary = read_summary(dir / "summary.json");
  const RunFacts facts = run_facts(dir, summary);
  json data = static_data(dir, summary, facts, label);
  // The static part's size, then as many frames as fit under the limit.
  const std::string static_part = data.dump(-1, ' ', false, json::error_handler_t::replace);
  const double budget = kMaxViewerBytes - kViewerFixedBytes -
                        static_cast<double>(static_part.size()) -
                        static_cast<double>(viewer_template().size());
  // A formation that changes shape adds its targets to every frame: 8 bytes per follower, in
  // base64.
  double per_frame = bytes_per_frame(facts.followers, has_robot_columns(dir / "trajectory.csv")) +
                     (facts.moving_shape ? 8.0 * 4 / 3 * facts.followers : 0.0) +
                     4.0 * 4 / 3 * static_cast<double>(facts.links.size());  // received.csv's ages
  // ways.csv's corners, at most as many per frame as its rows per recorded step on average: the
  // recorded steps counted from trajectory.csv's size at 170 bytes a row, fewer than there are.
  const fs::path ways = dir / "ways.csv";
  std::error_code ways_ec;
  const bool has_ways = fs::is_regular_file(ways, ways_ec);
  double ways_per_frame = 0;
  if (has_ways) {
    const double recorded_at_least =
        std::max(1.0, static_cast<double>(fs::file_size(dir / "trajectory.csv", ways_ec)) /
                          (170.0 * (facts.followers + 1)));
    // A row of about 30 bytes becomes 12 binary ones, 16 in base64.
    ways_per_frame = static_cast<double>(fs::file_size(ways, ways_ec)) / recorded_at_least * 0.6;
  }
  per_frame += ways_per_frame;
  if (budget < 2 * per_frame) {
    throw std::runtime_error("viewer: " + too_many_followers(facts.followers));
  }
  const Frames frames = read_frames(dir / "trajectory.csv", facts.followers, budget);
  const long kept = static_cast<long>(frames.times.size());
  data["recorded_samples"] = frames.recorded;
  data["decimated"] = kept < frames.recorded;
  data["limit_bytes"] = kMaxViewerBytes;
  data["bounds"] = view_bounds(frames, facts);
  data["frames"] = frames_json(frames);
  if (facts.moving_shape) {
    // delta_i at every kept frame's time, F x N x 2, as positions are.
    std::vector<float> offsets;
    offsets.reserve(frames.times.size() * static_cast<std::size_t>(facts.followers) * 2);
    for (double t : frames.times) {
      for (int i = 0; i < facts.followers; ++i) {
        const Vec2 d = facts.moving_shape->offset_at(i, t);
        offsets.push_back(static_cast<float>(d.x()));
        offsets.push_back(static_cast<float>(d.y()));
      }
    }
    data["frames"]["offsets"] = base64(offsets);
  }
  if (!facts.links.empty()) {
    data["links"] = {{"ends", facts.links}, {"fresh_age", facts.fresh_age}};
    // Each kept frame's ages, F x links, when the run recorded them (an older folder has none:
    // the page then draws every link as it is without ages).
    const fs::path received = dir / "received.csv";
    std::error_code ec;
    if (fs::exists(received, ec)) {
      std::vector<float> ages;
      try {
        ages = csv::read_received_csv(received, facts.link_names, frames.recorded,
                                      [&](long sample) { return frames.kept(sample); });
      } catch (const csv::CsvError& e) {
        throw std::runtime_error("viewer: " + std::string(e.what()));
      }
      data["frames"]["ages"] = base64(ages);
    }
  }
  if (has_ways) {
    // The corners ahead of each follower on a way, per kept frame: the selected one's are drawn.
    csv::WaysFrames corners;
    try {
      corners = csv::read_ways_csv(ways, facts.followers, frames.times);
    } catch (const csv::CsvError& e) {
      throw std::runtime_error("viewer: " + std::string(e.what()));
    }
    data["frames"]["ways"] = {{"starts", base64(corners.starts)},
                              {"agents", base64(corners.agents)},
                              {"points", base64(corners.points)}};
  }
  const std::string html = page_with(data);
  ViewerResult result;
  result.file = dir / "viewer.html";
  result.recorded_samples = frames.recorded;
  result.frames = kept;
  result.bytes = static_cast<double>(html.size());
  write_file_atomically(result.file, html);
  return result;
}

}  // namespace ptnsb::workflow
