#include "ptnsb/scene/scene.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <unordered_map>

#include "procedural_reader.hpp"
#include "ptnsb/base/atomic_file.hpp"
#include "ptnsb/base/number_format.hpp"
#include "ptnsb/base/suggest.hpp"
#include "ptnsb/base/text_file.hpp"
#include "ptnsb/model/compile.hpp"
#include "ptnsb/model/parameter_table.hpp"
#include "sensing_reader.hpp"
#include "yaml_reader.hpp"

namespace ptnsb {

SceneError::SceneError(std::string file, int line, int column, std::string path,
                       std::string message, Kind kind)
    : std::runtime_error([&] {
        std::string where = file;
        if (line > 0) where += ":" + std::to_string(line) + ":" + std::to_string(column);
        return where + ": " + (path.empty() ? "" : path + ": ") + message;
      }()),
      file_(std::move(file)),
      path_(std::move(path)),
      message_(std::move(message)),
      line_(line),
      column_(column),
      kind_(kind) {}

namespace {

using scene_reading::child;
using scene_reading::describe;
using scene_reading::item;
using scene_reading::Reader;

constexpr std::string_view kLeaderName = "L";
// Key path -> the node it was read from, for the errors compile() reports by path.
using NodeIndex = std::unordered_map<std::string, YAML::Node>;
constexpr std::string_view kTopLevelKeys[] = {
    "name",  "description", "time",      "parameters", "leader",  "disturbance", "followers",
    "graph", "generate",    "obstacles", "offsets",    "network", "sensing",     "actuation"};
// The name a run folder gives the copy of a leader's recorded path (leader.path.file).
constexpr std::string_view kLeaderPathCopy = "leader-path.csv";
// The largest leader path file read: the scene's own limit.
constexpr std::uintmax_t kMaxPathFileBytes = kMaxSceneBytes;

// Values are read for their type here; compile() checks their bounds (and the loader points at
// the node compile() names).
void read_time(const Reader& r, const YAML::Node& node, ModelDef& m) {
  const std::string path = "time";
  r.check_keys(node, path, {"t0", "dt", "duration"});
  m.params.t0 = r.number_or(node, path, "t0", 0.0);
  m.dt = r.number(r.required(node, path, "dt"), child(path, "dt"));
  m.duration = r.number(r.required(node, path, "duration"), child(path, "duration"));
}

void read_parameters(const Reader& r, const YAML::Node& node, Parameters& p) {
  const std::string path = "parameters";
  std::vector<std::string_view> keys;
  for (const ParameterSpec& spec : parameter_table()) keys.push_back(spec.name);
  r.check_keys(node, path, keys);
  for (const ParameterSpec& spec : parameter_table()) {
    const YAML::Node value = node[std::string(spec.name)];
    if (!value.IsDefined()) continue;
    const std::string key = child(path, std::string(spec.name));
    std::visit(
        [&](auto member) {
          using Value = std::remove_reference_t<decltype(p.*member)>;
          if constexpr (std::is_same_v<Value, double>) {
            p.*member = r.number(value, key);
          } else if constexpr (std::is_same_v<Value, bool>) {
            p.*member = r.boolean(value, key);
          } else if (!parse_name<Value>(enum_names(Value{}), r.text(value, key), &(p.*member))) {
            r.fail(
                value, key,
                "expected " + name_list<Value>(enum_names(Value{})) + ", got " + describe(value));
          }
        },
        spec.member);
  }
}

// The file a scene's `file:` names: a shipped scene's from the files shipped beside it (compiled
// in, as the scenes are), else relative to the scene file's folder (absolute as written).
std::string read_scene_data(const Reader& r, const YAML::Node& node, const std::string& path,
                            const std::string& file, std::string* shown) {
  const std::string& source = r.file();
  if (source.starts_with("<built-in ")) {
    for (const EmbeddedSceneFile& data : embedded_scene_files()) {
      if (data.name == file) {
        *shown = "<built-in " + file + ">";
        return std::string(data.text);
      }
    }
    r.fail(node, path, "no file '" + file + "' is shipped beside the scenes");
  }
  const std::filesystem::path resolved = std::filesystem::path(file).is_absolute()
                                             ? std::filesystem::path(file)
                                             : std::filesystem::path(source).parent_path() / file;
  *shown = resolved.string();
  try {
    return read_text_file(resolved, kMaxPathFileBytes, "leader path file");
  } catch (const TextFileError& e) {
    r.fail(node, path, e.what());
  }
}

// A number of a path file as std::from_chars reads it (no spaces, no '+').
bool parse_field(std::string_view text, double& value) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size();
}

// How a recorded path is read between its samples: `interpolate`, linear by default.
PathInterpolation read_interpolation(const Reader& r, const YAML::Node& node,
                                     const std::string& path) {
  const YAML::Node i = node["interpolate"];
  if (!i.IsDefined()) return PathInterpolation::linear;
  const std::string name = r.text(i, child(path, "interpolate"));
  if (name == "cubic") return PathInterpolation::cubic;
  if (name != "linear") {
    r.fail(i, child(path, "interpolate"), "expected linear or cubic, got " + describe(i));
  }
  return PathInterpolation::linear;
}

// `leader.path.samples`: the samples in the scene itself, [[t, x, y], ...] (what Python's
// arrays become), each located in the scene file when it is refused.
std::shared_ptr<const RecordedPath> read_inline_path(const Reader& r, const YAML::Node& node,
                                                     const std::string& path,
                                                     PathInterpolation how) {
  const YAML::Node samples = node["samples"];
  const std::string sp = child(path, "samples");
  if (!samples.IsSequence() || samples.size() < 2) {
    r.fail(samples, sp, "expected at least 2 samples [[t, x, y], ...], got " + describe(samples));
  }
  std::vector<double> times;
  std::vector<Vec2> points;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const YAML::Node sample = samples[k];
    const std::string p = item(sp, k);
    if (!sample.IsSequence() || sample.size() != 3) {
      r.fail(sample, p, "expected a sample [t, x, y], got " + describe(sample));
    }
    const double t = r.number(sample[0], item(p, 0));
    if (!times.empty() && !(t > times.back())) {
      r.fail(sample[0], item(p, 0),
             "the times must increase, but " + sample[0].Scalar() + " follows " +
                 format_number(times.back()));
    }
    times.push_back(t);
    points.emplace_back(r.number(sample[1], item(p, 1)), r.number(sample[2], item(p, 2)));
  }
  return std::make_shared<const RecordedPath>(std::move(times), std::move(points), how);
}

// `leader.path`: {file, columns: [t, x, y], interpolate: linear | cubic}, or {samples: [[t, x,
// y], ...], interpolate}. The file is CSV with a header naming its columns; every other line is
// one sample. Times must increase and every value be finite; an error names the path file, the
// line and the column (1-based characters).
std::shared_ptr<const RecordedPath> read_leader_path(const Reader& r, const YAML::Node& node,
                                                     const std::string& path) {
  r.check_keys(node, path, {"file", "columns", "interpolate", "samples"});
  const PathInterpolation how = read_interpolation(r, node, path);
  if (node["samples"].IsDefined() == node["file"].IsDefined()) {
    r.fail(node, path,
           "expected exactly one of 'file' (a CSV file of samples) or 'samples' ([[t, x, y], "
           "...])");
  }
  if (node["samples"].IsDefined()) {
    if (node["columns"].IsDefined()) {
      r.fail(node["columns"], child(path, "columns"), "names a file's columns; 'samples' has none");
    }
    return read_inline_path(r, node, path, how);
  }
  const YAML::Node file_node = node["file"];
  const std::string file = r.nonempty_text(file_node, child(path, "file"));
  std::array<std::string, 3> columns = {"t", "x", "y"};
  if (const YAML::Node c = node["columns"]; c.IsDefined()) {
    if (!c.IsSequence() || c.size() != 3) {
      r.fail(c, child(path, "columns"),
             "expected the names of 3 columns [time, x, y], got " + describe(c));
    }
    for (std::size_t k = 0; k < 3; ++k) {
      columns[k] = r.nonempty_text(c[k], item(child(path, "columns"), k));
    }
  }
  std::string shown;
  const std::string text = read_scene_data(r, file_node, child(path, "file"), file, &shown);
  const auto fail_at = [&](long line, std::size_t column, const std::string& why) {
    throw SceneError(shown, static_cast<int>(line), static_cast<int>(column + 1), "", why);
  };
  std::vector<double> times;
  std::vector<Vec2> points;
  std::array<std::size_t, 3> index{};
  std::size_t field_count = 0;
  long line = 0;
  bool header = true;
  for (std::size_t at = 0; at < text.size();) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    std::string_view row(text.data() + at, end - at);
    at = end + 1;
    ++line;
    if (!row.empty() && row.back() == '\r') row.remove_suffix(1);
    if (line == 1 && row.starts_with("\xEF\xBB\xBF")) row.remove_prefix(3);
    if (row.empty()) continue;  // a blank line (the final newline's)
    // The fields and the column each begins at (numbers need no quoting, and none is unquoted).
    std::vector<std::pair<std::string_view, std::size_t>> fields;
    for (std::size_t from = 0;;) {
      const std::size_t comma = std::min(row.find(',', from), row.size());
      fields.emplace_back(row.substr(from, comma - from), from);
      if (comma == row.size()) break;
      from = comma + 1;
    }
    if (header) {
      header = false;
      field_count = fields.size();
      for (std::size_t k = 0; k < 3; ++k) {
        const auto named = std::find_if(fields.begin(), fields.end(),
                                        [&](const auto& f) { return f.first == columns[k]; });
        if (named == fields.end()) {
          fail_at(line, 0,
                  "the header has no column '" + columns[k] +
                      "' (leader.path.columns names the "
                      "time, x and y columns; the header is '" +
                      std::string(row) + "')");
        }
        index[k] = static_cast<std::size_t>(named - fields.begin());
      }
      continue;
    }
    if (fields.size() != field_count) {
      fail_at(line, 0,
              "expected " + std::to_string(field_count) + " fields as the header has, got " +
                  std::to_string(fields.size()));
    }
    std::array<double, 3> value{};
    for (std::size_t k = 0; k < 3; ++k) {
      const auto& [field, column] = fields[index[k]];
      if (!parse_field(field, value[k])) {
        fail_at(line, column,
                "column '" + columns[k] + "': expected a number, got '" + std::string(field) + "'");
      }
      if (!std::isfinite(value[k])) {
        fail_at(line, column,
                "column '" + columns[k] + "': expected a finite number, got '" +
                    std::string(field) + "'");
      }
    }
    if (!times.empty() && !(value[0] > times.back())) {
      fail_at(line, fields[index[0]].second,
              "column '" + columns[0] + "': the times must increase, but " +
                  std::string(fields[index[0]].first) + " follows " + format_number(times.back()) +
                  " (line " + std::to_string(line - 1) + " or before)");
    }
    times.push_back(value[0]);
    points.emplace_back(value[1], value[2]);
  }
  if (times.size() < 2) {
    fail_at(line, 0,
            "expected a header and at least 2 samples, got " + std::to_string(times.size()) +
                " sample(s)");
  }
  return std::make_shared<const RecordedPath>(std::move(times), std::move(points), how, file);
}

void read_leader(const Reader& r, const YAML::Node& node, ModelDef& m) {
  const std::string path = "leader";
  r.check_keys(node, path, {"start", "input", "path"});
  if (const YAML::Node recorded = node["path"]; recorded.IsDefined()) {
    // The path gives p_L(t0) and u_L: neither may be given besides it.
    for (const char* key : {"start", "input"}) {
      // null says "none" (an override that swaps a leader's formulas for a path sets them so)
      if (node[key].IsDefined() && !node[key].IsNull()) {
        r.fail(node[key], child(path, key),
               std::string("given with leader.path, which gives the leader's ") +
                   (key == std::string("start") ? "start (its position at t0)"
                                                : "input (its derivative)") +
                   "; remove one of them");
      }
    }
    m.leader_path = read_leader_path(r, recorded, child(path, "path"));
    return;
  }
  if (node["start"].IsDefined()) m.leader_start = r.vec2(node["start"], child(path, "start"));
  m.leader_input = r.vector_formula(r.required(node, path, "input"), child(path, "input"));
}

// delta_i: two numbers [x, y] (constant), or two formulas of t and i (a number is a formula too),
// as the leader's input is written.
void read_offset(const Reader& r, const YAML::Node& node, const std::string& path, Follower& f) {
  const auto is_number = [](const YAML::Node& item) {
    double value = 0;
    return item.IsScalar() && YAML::convert<double>::decode(item, value);
  };
  if (!node.IsSequence() || node.size() != 2 || (is_number(node[0]) && is_number(node[1])) ||
      !node[0].IsScalar() || !node[1].IsScalar()) {
    f.offset = r.vec2(node, path);
    return;
  }
  f.offset_formula = r.vector_formula(node, path);
}

// `offsets:`, the schedule of shapes: [{t, shape: [[x, y], ...], over}, ...] (docs/scenes.md).
// compile() checks the times, the blends and the sizes; `nodes` lets the loader point at them.
void read_offset_schedule(const Reader& r, const YAML::Node& node, ModelDef& m, NodeIndex& nodes) {
  const std::string path = "offsets";
  if (!node.IsSequence() || node.size() == 0) {
    r.fail(node, path,
           "expected a non-empty sequence of shapes [{t: 0, shape: [[x, y], ...]}, {t: 8, over: "
           "2, shape: ...}], got " +
               describe(node));
  }
  for (std::size_t k = 0; k < node.size(); ++k) {
    const YAML::Node entry = node[k];
    const std::string p = item(path, k);
    r.check_keys(entry, p, {"t", "shape", "over"});
    nodes[p] = entry;
    ShapeKey key;
    const YAML::Node t = r.required(entry, p, "t");
    key.time = r.number(t, child(p, "t"));
    nodes[child(p, "t")] = t;
    if (const YAML::Node over = entry["over"]; over.IsDefined()) {
      key.over = r.number(over, child(p, "over"));
      nodes[child(p, "over")] = over;
    }
    const YAML::Node shape = r.required(entry, p, "shape");
    const std::string sp = child(p, "shape");
    nodes[sp] = shape;
    if (!shape.IsSequence()) {
      r.fail(
          shape, sp,
          "expected a sequence of offsets [[x, y], ...], one per follower, got " + describe(shape));
    }
    for (std::size_t i = 0; i < shape.size(); ++i) {
      key.shape.push_back(r.vec2(shape[i], item(sp, i)));
      nodes[item(sp, i)] = shape[i];
    }
    m.offset_schedule.keys.push_back(std::move(key));
  }
}

// A follower's own robot keys (docs/robots.md); the absent ones take the parameters'.
void read_robot(const Reader& r, const YAML::Node& entry, const std::string& p, RobotDef& def) {
  if (const YAML::Node node = entry["robot"]; node.IsDefined()) {
    RobotModel model{};
    if (!parse_name<RobotModel>(kRobotModelNames, r.text(node, child(p, "robot")), &model)) {
      r.fail(node, child(p, "robot"),
             "expected " + name_list<RobotModel>(kRobotModelNames) + ", got " + describe(node));
    }
    def.model = model;
  }
  for (auto [key, field] : {std::pair{"lookahead", &def.lookahead},
                            {"heading", &def.heading},
                            {"wheel_base", &def.wheel_base},
                            {"max_wheel_speed", &def.max_wheel_speed}}) {
    if (entry[key].IsDefined()) *field = r.number(entry[key], child(p, key));
  }
}

// Returns, per follower, the YAML node of its entry (for later error positions). With
// `starts_generated` (generate.starts) the starts come from there, and a listed start is an error.
std::vector<YAML::Node> read_followers(const Reader& r, const YAML::Node& node, ModelDef& m,
                                       bool starts_generated, bool offsets_scheduled) {
  const std::string path = "followers";
  if (!node.IsSequence() || node.size() == 0) {
    r.fail(node, path, "expected a non-empty sequence of followers, got " + describe(node));
  }
  std::vector<YAML::Node> entries;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node entry = node[i];
    const std::string p = item(path, i);
    r.check_keys(entry, p,
                 {"name", "start", "offset", "radius", "initial_estimate", "disturbance", "robot",
                  "lookahead", "heading", "wheel_base", "max_wheel_speed"});
    Follower f;
    f.name =
        entry["name"].IsDefined() ? r.text(entry["name"], child(p, "name")) : std::to_string(i + 1);
    if (f.name == kLeaderName) {
      r.fail(entry["name"], child(p, "name"), "the name 'L' is reserved for the leader");
    }
    if (!starts_generated) {
      f.start = r.vec2(r.required(entry, p, "start"), child(p, "start"));
    } else if (entry["start"].IsDefined()) {
      r.fail(entry["start"], child(p, "start"),
             "given twice: here and by generate.starts; remove one of them");
    }
    if (!offsets_scheduled) {
      read_offset(r, r.required(entry, p, "offset"), child(p, "offset"), f);
    } else if (entry["offset"].IsDefined()) {
      r.fail(entry["offset"], child(p, "offset"),
             "given twice: here and by offsets (the schedule of shapes); remove one of them");
    }
    if (entry["radius"].IsDefined()) f.radius = r.number(entry["radius"], child(p, "radius"));
    if (entry["initial_estimate"].IsDefined()) {
      f.initial_estimate = r.vec2(entry["initial_estimate"], child(p, "initial_estimate"));
    }
    if (entry["disturbance"].IsDefined()) {
      f.disturbance = r.vector_formula(entry["disturbance"], child(p, "disturbance"));
    }
    read_robot(r, entry, p, f.robot_def);
    m.followers.push_back(std::move(f));
    entries.push_back(entry);
  }
  return entries;
}

int follower_by_name(const Reader& r, const ModelDef& m, const YAML::Node& node,
                     const std::string& path) {
  const std::string name = r.text(node, path);
  if (name == kLeaderName) return kLeader;
  for (int i = 0; i < static_cast<int>(m.followers.size()); ++i) {
    if (m.followers[i].name == name) return i;
  }
  r.fail(node, path,
         "unknown follower '" + name + "' (followers are named by their 'name', " +
             "1-based position by default; the leader is 'L')");
}

// `obstacles:`, a sequence of {type: circle, center, radius}, {type: segment, from, to} and
// {type: polygon, points}. Types are checked here; compile() checks the geometry (convexity,
// degeneracy, starts inside) and names the element, and `nodes` lets the loader point at it.
void read_obstacles(const Reader& r, const YAML::Node& node, ModelDef& m, NodeIndex& nodes) {
  const std::string path = "obstacles";
  if (!node.IsSequence()) {
    r.fail(node, path, "expected a sequence of obstacles, got " + describe(node));
  }
  for (std::size_t k = 0; k < node.size(); ++k) {
    const YAML::Node entry = node[k];
    const std::string p = item(path, k);
    r.expect_map(entry, p);
    nodes[p] = entry;
    const YAML::Node type_node = r.required(entry, p, "type");
    const std::string type = r.text(type_node, child(p, "type"));
    if (type == "circle") {
      r.check_keys(entry, p, {"type", "center", "radius"});
      const YAML::Node center = r.required(entry, p, "center");
      const YAML::Node radius = r.required(entry, p, "radius");
      m.obstacles.push_back(Obstacle::circle(r.vec2(center, child(p, "center")),
                                             r.number(radius, child(p, "radius"))));
      nodes[child(p, "center")] = center;
      nodes[child(p, "radius")] = radius;
    } else if (type == "segment") {
      r.check_keys(entry, p, {"type", "from", "to"});
      const YAML::Node from = r.required(entry, p, "from");
      const YAML::Node to = r.required(entry, p, "to");
      m.obstacles.push_back(
          Obstacle::segment(r.vec2(from, child(p, "from")), r.vec2(to, child(p, "to"))));
      nodes[child(p, "from")] = from;
      nodes[child(p, "to")] = to;
    } else if (type == "polygon") {
      r.check_keys(entry, p, {"type", "points"});
      const YAML::Node points = r.required(entry, p, "points");
      const std::string pp = child(p, "points");
      if (!points.IsSequence()) {
        r.fail(points, pp, "expected a sequence of points [[x, y], ...], got " + describe(points));
      }
      std::vector<Vec2> vertices;
      for (std::size_t j = 0; j < points.size(); ++j) {
        vertices.push_back(r.vec2(points[j], item(pp, j)));
        nodes[item(pp, j)] = points[j];
      }
      nodes[pp] = points;
      m.obstacles.push_back(Obstacle::polygon(std::move(vertices)));
    } else {
      r.fail(type_node, child(p, "type"),
             "expected circle, segment or polygon, got " + describe(type_node));
    }
  }
}

// A message's delay: seconds, or {uniform: [a, b]} (docs/imperfect-information.md).
MessageDelay read_message_delay(const Reader& r, const YAML::Node& node, const std::string& path) {
  if (node.IsMap()) {
    r.check_keys(node, path, {"uniform"});
    const YAML::Node bounds = r.required(node, path, "uniform");
    const std::string p = child(path, "uniform");
    if (!bounds.IsSequence() || bounds.size() != 2) {
      r.fail(bounds, p, "expected [a, b], the range in seconds, got " + describe(bounds));
    }
    const MessageDelay delay{r.number(bounds[0], item(p, 0)), r.number(bounds[1], item(p, 1))};
    if (!(delay.min <= delay.max)) {
      r.fail(bounds, p, "expected [a, b] with a <= b, got " + r.set_value(bounds, p));
    }
    return delay;
  }
  if (!node.IsScalar()) {
    r.fail(node, path, "expected a delay in seconds or {uniform: [a, b]}, got " + describe(node));
  }
  const double seconds = r.number(node, path);
  return {seconds, seconds};
}

// A message's loss: a probability, or {gilbert_elliott: {p_good_to_bad, p_bad_to_good,
// loss_good, loss_bad}}.
MessageLoss read_message_loss(const Reader& r, const YAML::Node& node, const std::string& path) {
  MessageLoss loss;
  if (node.IsMap()) {
    r.check_keys(node, path, {"gilbert_elliott"});
    const YAML::Node chain = r.required(node, path, "gilbert_elliott");
    const std::string p = child(path, "gilbert_elliott");
    r.expect_map(chain, p);
    r.check_keys(chain, p, {"p_good_to_bad", "p_bad_to_good", "loss_good", "loss_bad"});
    loss.kind = MessageLoss::Kind::gilbert_elliott;
    loss.p_good_to_bad = r.number(r.required(chain, p, "p_good_to_bad"), child(p, "p_good_to_bad"));
    loss.p_bad_to_good = r.number(r.required(chain, p, "p_bad_to_good"), child(p, "p_bad_to_good"));
    loss.loss_good = r.number_or(chain, p, "loss_good", 0.0);
    loss.loss_bad = r.number_or(chain, p, "loss_bad", 1.0);
    return loss;
  }
  if (!node.IsScalar()) {
    r.fail(node, path,
           "expected a loss probability or {gilbert_elliott: {p_good_to_bad, p_bad_to_good, "
           "loss_good, loss_bad}}, got " +
               describe(node));
  }
  loss.kind = MessageLoss::Kind::bernoulli;
  loss.probability = r.number(node, path);
  return loss;
}

// `network:`, what the graph's messages go through; compile() checks the bounds and the edges.
void read_network(const Reader& r, const YAML::Node& node, ModelDef& m, NodeIndex& nodes) {
  const std::string path = "network";
  r.expect_map(node, path);
  r.check_keys(node, path,
               {"delay", "loss", "rate", "trigger", "range", "line_of_sight", "edges", "seed"});
  NetworkDef def;
  for (auto it = node.begin(); it != node.end(); ++it)
    nodes[child(path, it->first.Scalar())] = it->second;
  if (node["delay"].IsDefined())
    def.delay = read_message_delay(r, node["delay"], child(path, "delay"));
  if (node["loss"].IsDefined()) def.loss = read_message_loss(r, node["loss"], child(path, "loss"));
  def.rate = r.number_or(node, path, "rate", kInfinity);
  def.trigger = r.number_or(node, path, "trigger", 0.0);
  def.range = r.number_or(node, path, "range", kInfinity);
  if (node["line_of_sight"].IsDefined()) {
    def.line_of_sight = r.boolean(node["line_of_sight"], child(path, "line_of_sight"));
  }
  if (node["seed"].IsDefined()) {
    def.seed = static_cast<std::uint64_t>(
        r.integer(node["seed"], child(path, "seed"), 0, std::numeric_limits<long>::max()));
  }
  if (const YAML::Node edges = node["edges"]; edges.IsDefined()) {
    const std::string lp = child(path, "edges");
    if (!edges.IsSequence()) {
      r.fail(edges, lp, "expected a sequence of {from, to, delay, loss}, got " + describe(edges));
    }
    for (std::size_t k = 0; k < edges.size(); ++k) {
      const YAML::Node e = edges[k];
      const std::string ep = item(lp, k);
      r.expect_map(e, ep);
      r.check_keys(e, ep, {"from", "to", "delay", "loss"});
      nodes[ep] = e;
      LinkOverride o;
      o.sender = follower_by_name(r, m, r.required(e, ep, "from"), child(ep, "from"));
      o.receiver = follower_by_name(r, m, r.required(e, ep, "to"), child(ep, "to"));
      if (e["delay"].IsDefined()) o.delay = read_message_delay(r, e["delay"], child(ep, "delay"));
      if (e["loss"].IsDefined()) o.loss = read_message_loss(r, e["loss"], child(ep, "loss"));
      if (!o.delay && !o.loss)
        r.fail(e, ep, "expected a delay or a loss for this edge, got neither");
      for (const char* key : {"delay", "loss"}) {
        if (e[key].IsDefined()) nodes[child(ep, key)] = e[key];
      }
      def.edges.push_back(o);
    }
  }
  m.network = std::move(def);
}

// Records, for every explicit edge, the nodes of its sender, receiver and weight, so that the edge
// errors compile() reports (graph.edges[k].to, ...) point at the file.
void read_graph(const Reader& r, const YAML::Node& node, ModelDef& m, NodeIndex& nodes) {
  const std::string path = "graph";
  r.check_keys(node, path, {"type", "edges"});
  std::vector<Edge> edges;
  const YAML::Node type = node["type"];
  const YAML::Node list = node["edges"];
  if (type.IsDefined() == list.IsDefined()) {
    r.fail(node, path, "expected exactly one of 'type' (chain) or 'edges'");
  }
  if (type.IsDefined()) {
    const std::string t = r.text(type, child(path, "type"));
    if (t != "chain") r.fail(type, child(path, "type"), "expected 'chain', got " + describe(type));
    // L -> 1 -> 2 -> ... -> N, in follower order.
    for (int i = 0; i < static_cast<int>(m.followers.size()); ++i) {
      edges.push_back({i - 1, i, 1.0});
    }
  } else {
    const std::string lp = child(path, "edges");
    if (!list.IsSequence()) r.fail(list, lp, "expected a sequence of edges, got " + describe(list));
    for (std::size_t k = 0; k < list.size(); ++k) {
      const YAML::Node e = list[k];
      const std::string ep = item(lp, k);
      Edge edge;
      // A default YAML::Node is a defined null: start from undefined so "no weight" is visible.
      YAML::Node from, to, weight(YAML::NodeType::Undefined);
      if (e.IsSequence() && (e.size() == 2 || e.size() == 3)) {
        from = e[0];
        to = e[1];
        if (e.size() == 3) weight = e[2];
      } else if (e.IsMap()) {
        r.check_keys(e, ep, {"from", "to", "weight"});
        from = r.required(e, ep, "from");
        to = r.required(e, ep, "to");
        // A missing key of a const map is an invalid node, which yaml-cpp refuses to assign.
        if (e["weight"].IsDefined()) weight = e["weight"];
      } else {
        r.fail(e, ep,
               "expected [sender, receiver], [sender, receiver, weight] or "
               "{from, to, weight}, got " +
                   describe(e));
      }
      edge.sender = follower_by_name(r, m, from, ep + ".from");
      edge.receiver = follower_by_name(r, m, to, ep + ".to");
      if (weight.IsDefined()) edge.weight = r.number(weight, ep + ".weight");
      nodes[ep] = e;
      nodes[ep + ".from"] = from;
      nodes[ep + ".to"] = to;
      if (weight.IsDefined()) nodes[ep + ".weight"] = weight;
      edges.push_back(edge);
    }
  }
  m.edges = std::move(edges);
}

// The YAML node of a key path compile() names: the exact node if the loader recorded it, else a
// follower's own entry, else the nearest recorded ancestor, else the top of the file.
YAML::Node locate(const YAML::Node& root, const NodeIndex& nodes,
                  const std::vector<YAML::Node>& follower_entries, std::string path) {
  const std::string_view followers = "followers[";
  for (;;) {
    if (auto it = nodes.find(path); it != nodes.end()) return it->second;
    if (path.starts_with(followers)) {
      const std::size_t close = path.find(']');
      const std::size_t i = std::stoul(path.substr(followers.size(), close - followers.size()));
      if (i < follower_entries.size()) {
        const YAML::Node entry = follower_entries[i];
        if (close + 2 < path.size() && entry.IsMap()) {
          std::string key = path.substr(close + 2);
          key = key.substr(0, key.find_first_of(".["));
          if (entry[key].IsDefined()) return entry[key];
        }
        return entry;
      }
    }
    const std::size_t cut = path.find_last_of(".[");
    if (cut == std::string::npos || cut == 0) break;
    path.resize(cut);
  }
  for (const char* top : {"time", "parameters", "leader", "disturbance", "graph", "obstacles",
                          "offsets", "network", "sensing", "actuation"}) {
    if (path == top && root[top].IsDefined()) return root[top];
  }
  return root;
}

// One component of an override's key: a mapping key and the indices after it, each a position
// in a sequence or every position ([*], nullopt): `followers[2]` is {"followers", {2}}.
struct KeyStep {
  std::string key;
  std::vector<std::optional<std::size_t>> indices;
};

std::string override_source(const Override& o) {
  return "--set " + o.key + "=" + o.value;
}

std::string index_text(const std::optional<std::size_t>& index) {
  return index ? "[" + std::to_string(*index) + "]" : "[*]";
}

// Reads "name[2][*]" into a KeyStep.
KeyStep parse_step(const std::string& part, const Override& o) {
  KeyStep step;
  const std::size_t open = part.find('[');
  step.key = part.substr(0, open);
  const auto bad = [&](const std::string& why) -> SceneError {
    return SceneError(override_source(o), 0, 0, o.key, why, SceneError::Kind::key);
  };
  if (step.key.empty()) {
    throw bad(
        "empty key component; expected a dotted path such as parameters.gamma or "
        "followers[0].radius");
  }
  for (std::size_t at = open; at != std::string::npos && at < part.size();) {
    const std::size_t close = part.find(']', at);
    if (part[at] != '[' || close == std::string::npos) {
      throw bad("expected an index [N] or [*] after '" + step.key + "', got '" + part.substr(at) +
                "'");
    }
    const std::string inside = part.substr(at + 1, close - at - 1);
    if (inside == "*") {
      step.indices.emplace_back(std::nullopt);
    } else {
      std::size_t value = 0;
      const auto [end, error] =
          std::from_chars(inside.data(), inside.data() + inside.size(), value);
      if (inside.empty() || error != std::errc() || end != inside.data() + inside.size()) {
        throw bad("expected an index [N] (0, 1, ...) or [*] (every item) after '" + step.key +
                  "', got '[" + inside + "]'");
      }
      step.indices.emplace_back(value);
    }
    at = close + 1;
  }
  return step;
}

// The components of an override's key, bare names completed (gamma -> parameters.gamma).
std::vector<KeyStep> override_steps(const Override& o) {
  std::vector<std::string> parts;
  std::stringstream ss(o.key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) {
      throw SceneError(override_source(o), 0, 0, o.key,
                       "empty key component; expected a dotted path such as parameters.gamma");
    }
    parts.push_back(part);
  }
  if (parts.empty() || o.key.ends_with('.')) {
    throw SceneError(override_source(o), 0, 0, o.key,
                     parts.empty() ? "expected key=value"
                                   : "empty key component; expected a dotted path such as "
                                     "parameters.gamma");
  }
  std::vector<KeyStep> steps;
  for (const std::string& part : parts) steps.push_back(parse_step(part, o));
  if (steps.size() == 1 && steps[0].indices.empty()) {
    static const std::set<std::string> time_keys = {"t0", "dt", "duration"};
    const bool top_level = std::find(std::begin(kTopLevelKeys), std::end(kTopLevelKeys),
                                     steps[0].key) != std::end(kTopLevelKeys);
    if (!top_level) {
      steps.insert(steps.begin(),
                   KeyStep{time_keys.count(steps[0].key) ? "time" : "parameters", {}});
    }
  }
  return steps;
}

// Sets parent[key] = value. A mapping given where the scene has a mapping merges into it key by
// key, recursively: `--set 'parameters={gamma: 7}'` changes gamma and keeps safety, max_speed
// and the rest (replacing the whole mapping dropped them without a word). Any other value
// (a scalar, a sequence, a mapping where the scene has none) replaces what was there, with a copy
// of its own (a followers[*] override sets every follower to its own copy). Appends the path of
// every key it set to `set`. `Key` is a mapping key (std::string) or a sequence position.
template <class Key>
void merge_override(YAML::Node parent, const Key& key, const YAML::Node& value,
                    const std::string& path, const Override& o, std::vector<std::string>& set) {
  YAML::Node existing = parent[key];
  if (value.IsMap() && existing.IsDefined() && existing.IsMap()) {
    std::set<std::string> seen;
    for (auto it = value.begin(); it != value.end(); ++it) {
      if (!it->first.IsScalar()) {
        throw SceneError(
            override_source(o), 0, 0, path,
            "expected a mapping with plain keys, got a key that is " + describe(it->first));
      }
      const std::string& k = it->first.Scalar();
      if (!seen.insert(k).second) {
        throw SceneError(override_source(o), 0, 0, child(path, k), "key given twice");
      }
      merge_override(existing, k, it->second, child(path, k), o, set);
    }
    if (value.size() == 0) set.push_back(path);
    return;
  }
  parent[key] = YAML::Clone(value);
  set.push_back(path);
}

// The keys of a mapping node, for a did-you-mean.
std::vector<std::string> map_keys(const YAML::Node& node) {
  std::vector<std::string> keys;
  if (!node.IsMap()) return keys;
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (it->first.IsScalar()) keys.push_back(it->first.Scalar());
  }
  return keys;
}

// Applies steps[k..] of `o` below `node` (whose path is `path`): walks (creating mappings) down
// the keys, into the items the indices name, and assigns or merges the value at the end.
void apply_steps(YAML::Node node, const std::vector<KeyStep>& steps, std::size_t k,
                 const std::string& path, const YAML::Node& value, const Override& o,
                 std::vector<std::string>& set) {
  const KeyStep& step = steps[k];
  const std::string here = child(path, step.key);
  const bool last = k + 1 == steps.size();
  if (node.IsDefined() && !node.IsMap() && !node.IsNull()) {
    const std::string hint =
        node.IsSequence() ? "; index it as " + path + "[N] (from 0) or " + path + "[*] (every item)"
                          : "; expected a mapping";
    throw SceneError(override_source(o), 0, 0, path,
                     "cannot set a key inside " + describe(node) + hint);
  }
  if (step.indices.empty()) {
    if (last) {
      merge_override(node, step.key, value, here, o, set);
    } else {
      apply_steps(node[step.key], steps, k + 1, here, value, o, set);
    }
    return;
  }
  // Indices name items the scene has: the sequence must be there.
  YAML::Node items = node[step.key];
  if (!items.IsDefined() || !items.IsSequence()) {
    std::string why = "is " + describe(items) + ", not a sequence to index";
    if (!items.IsDefined()) {
      const std::vector<std::string> keys = map_keys(node);
      const std::vector<std::string_view> names(keys.begin(), keys.end());
      const std::string near = closest_name(step.key, names);
      why = "is not in the scene, so it has no items to index";
      if (!near.empty()) why += "; did you mean '" + near + "'?";
      if (step.key == "followers" && node["generate"].IsDefined()) {
        why += " (the followers are generated: set generate.followers instead)";
      }
    }
    throw SceneError(override_source(o), 0, 0, here, why, SceneError::Kind::key);
  }
  // Every item the indices select, one index level after another.
  std::vector<std::pair<YAML::Node, std::string>> parents;  // (sequence, its path) per item
  std::vector<std::size_t> positions;
  std::vector<std::pair<YAML::Node, std::string>> current = {{items, here}};
  for (std::size_t d = 0; d < step.indices.size(); ++d) {
    std::vector<std::pair<YAML::Node, std::string>> next;
    parents.clear();
    positions.clear();
    for (auto& [sequence, sequence_path] : current) {
      if (!sequence.IsSequence()) {
        throw SceneError(override_source(o), 0, 0, sequence_path,
                         "is " + describe(sequence) + ", not a sequence to index",
                         SceneError::Kind::key);
      }
      const std::size_t size = sequence.size();
      const std::optional<std::size_t>& index = step.indices[d];
      if (index && *index >= size) {
        throw SceneError(override_source(o), 0, 0, sequence_path + index_text(index),
                         "index beyond the sequence: " + sequence_path + " has " +
                             std::to_string(size) + " item(s), " + sequence_path + "[0] to " +
                             sequence_path + "[" + std::to_string(size - 1) + "]",
                         SceneError::Kind::key);
      }
      for (std::size_t i = index ? *index : 0; i < (index ? *index + 1 : size); ++i) {
        next.emplace_back(sequence[i], item(sequence_path, i));
        parents.emplace_back(sequence, sequence_path);
        positions.push_back(i);
      }
    }
    current = std::move(next);
  }
  for (std::size_t n = 0; n < current.size(); ++n) {
    if (last) {
      merge_override(parents[n].first, positions[n], value, current[n].second, o, set);
    } else {
      apply_steps(current[n].first, steps, k + 1, current[n].second, value, o, set);
    }
  }
}

// Applies `o` to the tree and returns the paths it set (bare names completed; every key of a
// merged mapping; every item of a [*]).
std::vector<std::string> apply_override(YAML::Node& root, const Override& o) {
  const std::vector<KeyStep> steps = override_steps(o);
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception&) {
    value = YAML::Node(o.value);
  }
  std::vector<std::string> set;
  apply_steps(root, steps, 0, "", value, o, set);
  return set;
}

// yaml-cpp's messages for the commonest hand-editing slips, made to say what to do.
std::string parser_message(const std::string& msg) {
  if (msg == "illegal map value") {
    return "illegal map value (a ':' where YAML does not expect one: check the indentation, or "
           "quote a value that contains ': ')";
  }
  if (msg == "end of map not found") {
    return "end of map not found (a '{' without its '}', or a key indented differently from the "
           "keys before it)";
  }
  if (msg == "end of sequence not found") {
    return "end of sequence not found (a '[' without its ']', or a '- ' item indented "
           "differently from the items before it)";
  }
  if (msg == "illegal flow end") {
    return "illegal flow end (a ']' or '}' that does not match the bracket it closes)";
  }
  return msg;
}

// Problems yaml-cpp reports badly or not at all: tabs used for indentation (YAML forbids them;
// yaml-cpp says "illegal map value" somewhere later), NUL bytes, and flow nesting deep enough to
// reach yaml-cpp's recursion guard (which reports "bad file" at the end of the input).
constexpr int kMaxFlowDepth = 64;

void check_text(std::string_view text, const std::string& source) {
  int line = 1, column = 1, depth = 0;
  bool indentation = true, comment = false;
  char quote = 0;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (c == '\0') {
      throw SceneError(source, line, column, "", "NUL byte: a scene file is UTF-8 text");
    }
    if (c == '\t' && indentation) {
      throw SceneError(source, line, column, "",
                       "tab character in indentation: YAML indents with spaces only");
    }
    if (c == '\n') {
      ++line;
      column = 1;
      indentation = true;
      comment = false;
      continue;
    }
    if (c != ' ' && c != '\t') indentation = false;
    if (!comment) {
      if (quote != 0) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '#' && (k == 0 || text[k - 1] == ' ' || text[k - 1] == '\t')) {
        comment = true;
      } else if (c == '[' || c == '{') {
        if (++depth > kMaxFlowDepth) {
          throw SceneError(source, line, column, "",
                           "nesting deeper than " + std::to_string(kMaxFlowDepth) +
                               " levels of [ ] and { }; a scene nests at most 4");
        }
      } else if (c == ']' || c == '}') {
        depth = std::max(0, depth - 1);
      }
    }
    ++column;
  }
}

void check_size(std::uintmax_t bytes, const std::string& source) {
  if (bytes <= kMaxSceneBytes) return;
  throw SceneError(source, 0, 0, "", scene_reading::too_large_message(bytes, "scene file"));
}

}  // namespace

std::string canonical_override_key(const Override& o) {
  std::string key;
  for (const KeyStep& step : override_steps(o)) {
    key += (key.empty() ? "" : ".") + step.key;
    for (const auto& index : step.indices) key += index_text(index);
  }
  return key;
}

Override parse_override(std::string_view text) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw SceneError("--set", 0, 0, std::string(text), "expected key=value, e.g. gamma=6");
  }
  return {std::string(text.substr(0, eq)), std::string(text.substr(eq + 1))};
}

Model load_scene_text(std::string_view yaml, const std::string& source,
                      std::span<const Override> overrides) {
  check_size(yaml.size(), source);
  check_text(yaml, source);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::DeepRecursion& error) {
    // yaml-cpp stops at 2000 levels (its guard against stack overflow) and says "bad file".
    throw SceneError(source, error.mark.line + 1, error.mark.column + 1, "",
                     "nesting too deep for the YAML parser; a scene nests at most 4 levels of "
                     "mappings and sequences");
  } catch (const YAML::ParserException& error) {
    throw SceneError(source, error.mark.line + 1, error.mark.column + 1, "",
                     parser_message(error.msg));
  } catch (const YAML::Exception& error) {
    throw SceneError(source, 0, 0, "", "not valid YAML: " + error.msg);
  }
  if (root.IsNull() || !root.IsDefined()) {
    throw SceneError(source, 1, 1, "",
                     "the scene is empty; expected a mapping with at least time, leader, "
                     "followers and graph (`ptnsb scene paper` prints a complete one)");
  }
  if (!root.IsMap()) {
    Reader(source).fail(root, "",
                        "expected a mapping at the top of the scene, got " + describe(root));
  }
  std::vector<std::pair<std::string, std::string>> applied;
  for (const Override& o : overrides) {
    for (std::string& path : apply_override(root, o)) {
      applied.emplace_back(std::move(path), o.key + "=" + o.value);
    }
  }
  const Reader r(source, applied);

  r.check_keys(root, "", kTopLevelKeys);
  ModelDef m;
  NodeIndex nodes;
  m.source = source;
  m.name = root["name"].IsDefined() ? r.text(root["name"], "name") : source;
  if (root["description"].IsDefined()) r.text(root["description"], "description");
  const YAML::Node time = r.required(root, "", "time");
  read_time(r, time, m);
  for (const char* key : {"t0", "dt", "duration"}) {
    if (time[key].IsDefined()) nodes[std::string("time.") + key] = time[key];
  }
  if (const YAML::Node parameters = root["parameters"]; parameters.IsDefined()) {
    read_parameters(r, parameters, m.params);
    for (const ParameterSpec& spec : parameter_table()) {
      const std::string key(spec.name);
      if (parameters[key].IsDefined()) nodes["parameters." + key] = parameters[key];
    }
  }
  read_leader(r, r.required(root, "", "leader"), m);
  if (root["disturbance"].IsDefined()) {
    m.disturbance = r.vector_formula(root["disturbance"], "disturbance");
  }
  if (root["obstacles"].IsDefined()) read_obstacles(r, root["obstacles"], m, nodes);
  if (root["sensing"].IsDefined())
    scene_reading::read_sensing(r, root["sensing"], m.sensing, nodes);
  if (root["actuation"].IsDefined())
    scene_reading::read_actuation(r, root["actuation"], m.actuation, nodes);
  // Followers and graph: explicit, or generated (src/scene/procedural_reader.hpp).
  const YAML::Node generate = root["generate"];
  const procedural::GenerateSpec spec = generate.IsDefined()
                                            ? procedural::read_generate(r, generate, root)
                                            : procedural::GenerateSpec{};
  const std::vector<YAML::Node> entries =
      spec.followers ? procedural::generate_followers(r, generate, spec, m)
                     : read_followers(r, r.required(root, "", "followers"), m,
                                      spec.starts.has_value(), root["offsets"].IsDefined());
  if (const YAML::Node schedule = root["offsets"]; schedule.IsDefined()) {
    if (spec.followers) {
      r.fail(schedule, "offsets",
             "given with generated followers, whose offsets generate.followers.offsets gives; "
             "a schedule of shapes needs listed followers");
    }
    read_offset_schedule(r, schedule, m, nodes);
  }
  if (spec.starts) procedural::generate_listed_starts(r, generate, spec, m);
  if (spec.obstacles) procedural::generate_obstacles(r, generate, spec, m);
  try {
    check_unique_names(m.followers);  // before the graph refers to followers by name
    if (spec.graph) {
      procedural::generate_graph(r, generate, spec, m);
    } else {
      read_graph(r, r.required(root, "", "graph"), m, nodes);
    }
    // After the followers are named: its edges name them.
    if (root["network"].IsDefined()) read_network(r, root["network"], m, nodes);
    return compile(std::move(m));
  } catch (const ModelError& error) {
    // compile() names the element; point at it in the file (or at the --set that made it).
    const YAML::Node node = locate(root, nodes, entries, error.path());
    r.fail(node, error.path(),
           error.got().empty() ? error.expected() : error.expected() + ", got " + describe(node));
  }
}

namespace {

// The text of a scene file, checked for type and size before it is read.
std::string read_scene_file(const std::filesystem::path& path) {
  return scene_reading::read_yaml_file(path, "scene file");
}

// Resolves SCENE as load_scene does: an existing file, else a built-in name. Sets the text and
// the source that names it in errors.
// A directory of a shipped scene's name is not taken for the scene: `ptnsb run doorway --out
// doorway` creates one before its scene.yaml re-reads the scene.
void resolve_scene(const std::string& name_or_path, std::string& text, std::string& source) {
  std::error_code ec;
  const bool shipped_directory = std::filesystem::is_directory(name_or_path, ec) &&
                                 find_embedded_scene(name_or_path) != nullptr;
  if (std::filesystem::exists(name_or_path, ec) && !shipped_directory) {
    text = read_scene_file(name_or_path);
    source = name_or_path;
    return;
  }
  if (const EmbeddedScene* scene = find_embedded_scene(name_or_path)) {
    text = std::string(scene->yaml);
    source = "<built-in " + std::string(scene->name) + ">";
    return;
  }
  throw SceneError(name_or_path, 0, 0, "",
                   "no such scene file, and " + unknown_scene_message(name_or_path),
                   SceneError::Kind::key);
}

}  // namespace

const EmbeddedScene* find_embedded_scene(std::string_view name) {
  if (name.size() > 5 && name.ends_with(".yaml")) name.remove_suffix(5);
  for (const EmbeddedScene& scene : embedded_scenes()) {
    if (scene.name == name) return &scene;
  }
  return nullptr;
}

std::string unknown_scene_message(std::string_view name) {
  if (name.size() > 5 && name.ends_with(".yaml")) name.remove_suffix(5);
  std::vector<std::string_view> names;
  std::string known;
  for (const EmbeddedScene& scene : embedded_scenes()) {
    names.push_back(scene.name);
    known += (known.empty() ? "" : ", ") + std::string(scene.name);
  }
  // A path (`scenes/doorway.yaml` from outside the checkout) is judged by its file's stem.
  if (const std::size_t slash = name.find_last_of('/'); slash != std::string_view::npos) {
    name.remove_prefix(slash + 1);
  }
  const std::string near =
      find_embedded_scene(name) != nullptr ? std::string(name) : closest_name(name, names);
  return "not a shipped scene" + (near.empty() ? " " : "; did you mean '" + near + "'? ") +
         "(shipped: " + known + "; `ptnsb scene --list` describes them)";
}

Model load_scene_file(const std::filesystem::path& path, std::span<const Override> overrides) {
  return load_scene_text(read_scene_file(path), path.string(), overrides);
}

namespace {

// The scene's tree after the overrides, its name filled in, and the header: what
// effective_scene_yaml emits. Sets `source` to what names the scene in errors.
YAML::Node effective_tree(const std::string& name_or_path, std::span<const Override> overrides,
                          std::string& source) {
  std::string text;
  resolve_scene(name_or_path, text, source);
  // The caller has compiled this scene with these overrides (a run does, before it writes
  // anything), so the tree parses and the overrides apply; they are not compiled again, which
  // would generate a large swarm twice. Errors would still be SceneErrors, as the loader's.
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw SceneError(source, 0, 0, "", "not valid YAML: " + error.msg);
  }
  if (!root.IsMap()) throw SceneError(source, 0, 0, "", "expected a mapping at the top");
  for (const Override& o : overrides) apply_override(root, o);
  if (!root["name"].IsDefined()) root["name"] = source;  // the name load_scene_text gives it
  return root;
}

std::string emit_with_header(const YAML::Node& root, std::string_view header) {
  YAML::Emitter out;
  out << root;
  std::string yaml;
  std::size_t at = 0;
  while (at < header.size()) {
    const std::size_t end = std::min(header.find('\n', at), header.size());
    yaml += "# " + std::string(header.substr(at, end - at)) + "\n";
    at = end + 1;
  }
  return yaml + out.c_str() + "\n";
}

}  // namespace

std::string effective_scene_yaml(const std::string& name_or_path,
                                 std::span<const Override> overrides, std::string_view header) {
  std::string source;
  return emit_with_header(effective_tree(name_or_path, overrides, source), header);
}

void write_effective_scene(const std::filesystem::path& path, const std::string& name_or_path,
                           std::span<const Override> overrides, std::string_view header) {
  std::string source;
  YAML::Node root = effective_tree(name_or_path, overrides, source);
  const YAML::Node leader = root["leader"];
  const YAML::Node recorded = leader.IsMap() ? leader["path"] : YAML::Node();
  if (recorded.IsDefined() && recorded.IsMap() && recorded["file"].IsDefined() &&
      recorded["file"].IsScalar()) {
    // The recorded path goes with the run: read as the loader read it (bounded, or the shipped
    // copy), written beside scene.yaml, which names the copy from then on.
    YAML::Node file = root["leader"]["path"]["file"];
    const Reader r(source);
    std::string shown;
    const std::string text = read_scene_data(r, file, "leader.path.file", file.Scalar(), &shown);
    write_file_atomically(path.parent_path() / kLeaderPathCopy, text);
    root["leader"]["path"]["file"] = std::string(kLeaderPathCopy);
  }
  write_file_atomically(path, emit_with_header(root, header));
}

std::string scene_description(std::string_view yaml) {
  try {
    const YAML::Node root = YAML::Load(std::string(yaml));
    if (root.IsMap() && root["description"].IsScalar()) return root["description"].Scalar();
  } catch (const YAML::Exception&) {
  }
  return {};
}

Model load_scene(const std::string& name_or_path, std::span<const Override> overrides) {
  std::string text, source;
  resolve_scene(name_or_path, text, source);
  return load_scene_text(text, source, overrides);
}

}  // namespace ptnsb
