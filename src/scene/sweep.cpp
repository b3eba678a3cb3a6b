#include "ptnsb/scene/sweep.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "ptnsb/base/number_format.hpp"
#include "yaml_reader.hpp"

namespace ptnsb {
namespace {

using scene_reading::child;
using scene_reading::describe;
using scene_reading::Reader;

SweepLocation location(const YAML::Node& node) {
  if (!node.IsDefined() || node.Mark().line < 0) return {};
  return {node.Mark().line + 1, node.Mark().column + 1};
}

// A computed axis value as a short decimal: 12 significant digits absorb the rounding of
// from + k * step (0.30000000000000004 -> 0.3), then the shortest round-trip form.
std::string clean(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.12g", value);
  return format_number(std::strtod(text, nullptr));
}

constexpr long kMaxAxisValues = kMaxSweepRuns;

// The keys a sweep sets, by the scene value they set: `gamma` and `parameters.gamma`, `dt` and
// `time.dt` are one key (canonical_override_key), whether both are axes or one is in set:.
class KeysSet {
 public:
  struct Given {
    std::string key, section;
    int line = 0;
  };
  explicit KeysSet(const Reader& r) : r_(r) {}

  /// The key given before that sets the same value as `key`, or nullptr.
  const Given* find(const std::string& key) const {
    const auto it = given_.find(canonical(key));
    return it == given_.end() ? nullptr : &it->second;
  }
  /// " (both set parameters.gamma)" when the two spellings differ, else "".
  std::string same_value(const std::string& key, const Given& other) const {
    return key == other.key ? "" : " (both set " + canonical(key) + ")";
  }
  /// Records `key` of `section` (set, axes); fails, naming both keys and their lines, if a key
  /// given before sets the same value.
  void add(const std::string& key, const YAML::Node& node, const std::string& section) {
    const std::string path = child(section, key);
    std::string name;
    try {
      name = canonical_override_key({key, ""});
    } catch (const SceneError& e) {
      r_.fail(node, path, e.message());
    }
    if (const Given* other = find(key)) {
      r_.fail(node, path,
              "the same key as " + other->section + "." + other->key + " (line " +
                  std::to_string(other->line) + ")" + same_value(key, *other) + "; give it once");
    }
    given_.emplace(name, Given{key, section, location(node).line});
  }

 private:
  static std::string canonical(const std::string& key) {
    try {
      return canonical_override_key({key, ""});
    } catch (const SceneError&) {
      return key;
    }
  }
  const Reader& r_;
  std::map<std::string, Given> given_;
};

SweepAxis read_axis(const Reader& r, const std::string& key, const YAML::Node& node,
                    const std::string& path) {
  SweepAxis axis;
  axis.key = key;
  auto add = [&](std::string value, const YAML::Node& at) {
    axis.values.push_back(std::move(value));
    axis.locations.push_back(location(at));
  };
  if (node.IsSequence()) {  // shorthand: `gamma: [3, 6]`
    if (node.size() == 0) r.fail(node, path, "an axis needs at least one value");
    for (std::size_t k = 0; k < node.size(); ++k) {
      add(r.set_value(node[k], path + "[" + std::to_string(k) + "]"), node[k]);
    }
    return axis;
  }
  if (!node.IsMap()) {
    r.fail(node, path,
           "expected {values: [...]}, {from, to, step}, {from, to, count[, log]} or a sequence of "
           "values, got " +
               describe(node));
  }
  r.check_keys(node, path, {"values", "from", "to", "step", "count", "log"});
  if (const YAML::Node values = node["values"]; values.IsDefined()) {
    for (const char* other : {"from", "to", "step", "count", "log"}) {
      if (node[other].IsDefined()) {
        r.fail(node[other], child(path, other), "an axis has either values or a range, not both");
      }
    }
    if (!values.IsSequence() || values.size() == 0) {
      r.fail(values, child(path, "values"),
             "expected a non-empty sequence of values, got " + describe(values));
    }
    for (std::size_t k = 0; k < values.size(); ++k) {
      add(r.set_value(values[k], child(path, "values") + "[" + std::to_string(k) + "]"), values[k]);
    }
    return axis;
  }
  for (const char* needed : {"from", "to"}) {
    if (!node[needed].IsDefined()) {
      r.fail(node, child(path, needed),
             std::string("missing required key '") + needed + "' (or give values: [...])");
    }
  }
  const double from = r.number(node["from"], child(path, "from"));
  const double to = r.number(node["to"], child(path, "to"));
  const bool has_step = node["step"].IsDefined(), has_count = node["count"].IsDefined();
  if (has_step == has_count) {
    r.fail(node, path, "a range needs exactly one of step and count");
  }
  axis.log = node["log"].IsDefined() && r.boolean(node["log"], child(path, "log"));
  if (has_step) {
    if (axis.log) r.fail(node["log"], child(path, "log"), "log spacing needs count, not step");
    const double step = r.number(node["step"], child(path, "step"));
    if (step == 0 || (to - from) * step < 0) {
      r.fail(node["step"], child(path, "step"),
             "the step must be non-zero and go from " + clean(from) + " towards " + clean(to) +
                 ", got " + describe(node["step"]));
    }
    const double n = std::floor((to - from) / step + 1e-9) + 1;
    if (n > static_cast<double>(kMaxAxisValues)) {
      r.fail(node["step"], child(path, "step"),
             "gives " + clean(n) + " values, more than a sweep's " + std::to_string(kMaxSweepRuns) +
                 " runs");
    }
    for (long k = 0; k < static_cast<long>(n); ++k) {
      add(clean(from + static_cast<double>(k) * step), node["step"]);
    }
    return axis;
  }
  const long count = r.integer(node["count"], child(path, "count"), 1, kMaxAxisValues);
  if (axis.log && !(from > 0 && to > 0)) {
    r.fail(node, path, "log spacing needs from and to > 0");
  }
  for (long k = 0; k < count; ++k) {
    const double f = count == 1 ? 0 : static_cast<double>(k) / static_cast<double>(count - 1);
    const double value = axis.log ? from * std::pow(to / from, f) : from + f * (to - from);
    add(clean(k == count - 1 ? to : value), node["count"]);
  }
  return axis;
}

}  // namespace

long SweepSpec::run_count() const {
  long n = repeat;
  for (const SweepAxis& a : axes) n *= static_cast<long>(a.values.size());
  return n;
}

std::vector<std::string> SweepSpec::columns() const {
  std::vector<std::string> out;
  for (const SweepAxis& a : axes) out.push_back(a.key);
  if (!seed_key.empty()) out.push_back(seed_key);
  return out;
}

std::vector<std::string> SweepSpec::run_values(long index) const {
  std::vector<std::string> out(axes.size());
  long rest = index / repeat;
  for (std::size_t k = axes.size(); k-- > 0;) {
    const long n = static_cast<long>(axes[k].values.size());
    out[k] = axes[k].values[static_cast<std::size_t>(rest % n)];
    rest /= n;
  }
  if (!seed_key.empty()) out.push_back(std::to_string(first_seed + index % repeat));
  return out;
}

std::vector<Override> SweepSpec::run_overrides(long index) const {
  std::vector<Override> out = fixed;
  const std::vector<std::string> values = run_values(index);
  const std::vector<std::string> keys = columns();
  for (std::size_t k = 0; k < keys.size(); ++k) out.push_back({keys[k], values[k]});
  return out;
}

SweepSpec parse_sweep_text(std::string_view yaml, const std::string& source,
                           const std::filesystem::path& base_dir) {
  if (yaml.size() > kMaxSceneBytes) {
    throw SceneError(source, 0, 0, "", scene_reading::too_large_message(yaml.size(), "sweep file"));
  }
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::ParserException& error) {
    throw SceneError(source, error.mark.line + 1, error.mark.column + 1, "", error.msg);
  } catch (const YAML::Exception& error) {
    throw SceneError(source, 0, 0, "", "not valid YAML: " + error.msg);
  }
  const Reader r(source);
  if (!root.IsDefined() || root.IsNull()) {
    throw SceneError(source, 1, 1, "",
                     "the sweep file is empty; expected a mapping with scene and axes "
                     "(docs/sweeps.md)");
  }
  r.check_keys(root, "",
               {"name", "description", "scene", "set", "axes", "repeat", "seed", "first_seed",
                "keep", "options"});
  SweepSpec s;
  s.source = source;
  s.name = root["name"].IsDefined() ? r.nonempty_text(root["name"], "name")
                                    : std::filesystem::path(source).stem().string();
  if (root["description"].IsDefined()) r.nonempty_text(root["description"], "description");

  const YAML::Node scene = root["scene"];
  if (!scene.IsDefined()) r.fail(root, "scene", "missing required key 'scene'");
  const std::string scene_text = r.nonempty_text(scene, "scene");
  s.scene_location = location(scene);
  std::error_code ec;
  const std::filesystem::path scene_path = base_dir / scene_text;
  if (std::filesystem::is_regular_file(scene_path, ec)) {
    s.scene = std::filesystem::absolute(scene_path, ec).lexically_normal().string();
  } else {
    if (const EmbeddedScene* shipped = find_embedded_scene(scene_text)) {
      s.scene = std::string(shipped->name);
    } else {
      r.fail(scene, "scene",
             "no such scene file (relative to the sweep file: " + scene_path.string() + "), and " +
                 unknown_scene_message(scene_text));
    }
  }

  // Every key of set:, axes: and seed: by the value it sets (canonical_override_key): `gamma`
  // and `parameters.gamma` are one key, and given twice would make runs that differ only in
  // their labels.
  KeysSet keys(r);
  if (const YAML::Node set = root["set"]; set.IsDefined()) {
    if (!set.IsMap()) r.fail(set, "set", "expected a mapping of key: value, got " + describe(set));
    for (auto it = set.begin(); it != set.end(); ++it) {
      const std::string key = r.plain_key(it->first, "set");
      keys.add(key, it->first, "set");
      s.fixed.push_back({key, r.set_value(it->second, child("set", key))});
      s.fixed_locations.push_back(location(it->second));
    }
  }

  const YAML::Node axes = root["axes"];
  if (axes.IsDefined()) {
    if (!axes.IsMap() || axes.size() == 0) {
      r.fail(axes, "axes",
             "expected a mapping of `--set` keys to their values, got " + describe(axes));
    }
    long runs = 1;
    for (auto it = axes.begin(); it != axes.end(); ++it) {
      const std::string key = r.plain_key(it->first, "axes");
      keys.add(key, it->first, "axes");
      s.axes.push_back(read_axis(r, key, it->second, child("axes", key)));
      runs *= static_cast<long>(s.axes.back().values.size());
      if (runs > kMaxSweepRuns) {
        r.fail(it->first, child("axes", key),
               "the axes give more than " + std::to_string(kMaxSweepRuns) + " runs");
      }
    }
  }

  if (const YAML::Node repeat = root["repeat"]; repeat.IsDefined()) {
    s.repeat = r.integer(repeat, "repeat", 1, kMaxSweepRuns);
  }
  if (const YAML::Node seed = root["seed"]; seed.IsDefined()) {
    s.seed_key = r.nonempty_text(seed, "seed");
    s.seed_location = location(seed);
    if (const KeysSet::Given* other = keys.find(s.seed_key)) {
      r.fail(seed, "seed",
             "'" + s.seed_key + "' is also " + other->section + "." + other->key + " (line " +
                 std::to_string(other->line) + ")" + keys.same_value(s.seed_key, *other));
    }
  } else if (s.repeat > 1) {
    r.fail(root["repeat"], "repeat",
           "repeat needs a seed key to vary (e.g. seed: generate.seed), or every repeat would "
           "be the same run");
  }
  if (const YAML::Node first = root["first_seed"]; first.IsDefined()) {
    if (s.seed_key.empty()) r.fail(first, "first_seed", "first_seed needs a seed key");
    s.first_seed = r.integer(first, "first_seed", 0, 1L << 53);
  }
  if (s.axes.empty() && s.repeat == 1 && s.seed_key.empty()) {
    r.fail(root, "axes", "missing required key 'axes' (or repeat with a seed)");
  }
  if (s.run_count() > kMaxSweepRuns) {
    r.fail(root["repeat"], "repeat",
           "the sweep has " + std::to_string(s.run_count()) + " runs, more than " +
               std::to_string(kMaxSweepRuns));
  }

  if (const YAML::Node keep = root["keep"]; keep.IsDefined()) {
    r.check_keys(keep, "keep", {"summary", "trajectory", "figures", "video"});
    if (keep["summary"].IsDefined() && !r.boolean(keep["summary"], "keep.summary")) {
      r.fail(keep["summary"], "keep.summary", "every run keeps its summary.json");
    }
    if (keep["trajectory"].IsDefined()) {
      s.keep_trajectory = r.boolean(keep["trajectory"], "keep.trajectory");
    }
    if (keep["figures"].IsDefined()) s.keep_figures = r.boolean(keep["figures"], "keep.figures");
    if (keep["video"].IsDefined()) s.keep_video = r.boolean(keep["video"], "keep.video");
    if (s.keep_figures && !s.keep_trajectory) {
      r.fail(keep["figures"], "keep.figures", "figures are drawn from the trajectory: keep it too");
    }
  }
  if (const YAML::Node options = root["options"]; options.IsDefined()) {
    if (!options.IsSequence()) {
      r.fail(options, "options",
             "expected a sequence of ptnsb run flags, got " + describe(options));
    }
    for (std::size_t k = 0; k < options.size(); ++k) {
      const std::string path = "options[" + std::to_string(k) + "]";
      const std::string flag = r.nonempty_text(options[k], path);
      const bool known = flag == "--fail-on-contact" || flag == "--strict" ||
                         flag.starts_with("--every=") || flag.starts_with("--threads=");
      if (!known) {
        r.fail(options[k], path,
               "expected --fail-on-contact, --strict, --every=K or --threads=N, got '" + flag +
                   "' (outputs are chosen with keep:, the directory by the sweep)");
      }
      s.run_options.push_back(flag);
    }
  }
  return s;
}

SweepSpec load_sweep_file(const std::filesystem::path& path) {
  const std::string content = scene_reading::read_yaml_file(path, "sweep file");
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::absolute(path, ec).parent_path();
  return parse_sweep_text(content, path.string(), dir);
}

void validate_sweep(const SweepSpec& s) {
  auto attempt = [&](std::vector<Override> overrides, SweepLocation at, const std::string& path) {
    try {
      load_scene(s.scene, overrides);
    } catch (const SceneError& e) {
      throw SceneError(s.source, at.line, at.column, path,
                       "the scene '" + s.scene + "' does not load with it: " + e.what());
    }
  };
  attempt(s.fixed, s.scene_location, "set");
  for (const SweepAxis& axis : s.axes) {
    for (std::size_t k = 0; k < axis.values.size(); ++k) {
      std::vector<Override> overrides = s.fixed;
      overrides.push_back({axis.key, axis.values[k]});
      attempt(overrides, axis.locations[k],
              "axes." + axis.key + " (" + axis.key + "=" + axis.values[k] + ")");
    }
  }
  if (!s.seed_key.empty()) {
    std::vector<Override> overrides = s.fixed;
    overrides.push_back({s.seed_key, std::to_string(s.first_seed)});
    attempt(overrides, s.seed_location, "seed");
  }
}

}  // namespace ptnsb
