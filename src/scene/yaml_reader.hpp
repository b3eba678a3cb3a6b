#pragma once
// How the scene loader and the sweep-file reader read YAML: typed reads that fail with the file,
// line, column and key path of the node (SceneError), and unknown or repeated keys as errors.
// Internal to the scene layer (src/scene/), the only layer that sees yaml-cpp.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ptnsb/base/suggest.hpp"
#include "ptnsb/base/text_file.hpp"
#include "ptnsb/base/utf8.hpp"
#include "ptnsb/geometry/vec2.hpp"
#include "ptnsb/model/expression.hpp"
#include "ptnsb/scene/scene.hpp"

namespace ptnsb::scene_reading {

/// The message for a YAML file of `bytes` bytes, over kMaxSceneBytes.
inline std::string too_large_message(std::uintmax_t bytes, const std::string& what) {
  return std::string(what == "scene file" ? "the scene" : "the " + what) + " is " +
         std::to_string(bytes) + " bytes, more than the " + std::to_string(kMaxSceneBytes) +
         " (16 MiB) the loader reads" +
         (what == "scene file" ? "; generate large swarms with `generate:` (docs/scenes.md, "
                                 "\"Procedural scenes\")"
                               : "");
}

/// The text of a YAML file (`what`: "scene file", "sweep file"), at most kMaxSceneBytes, without
/// a UTF-8 byte-order mark (YAML allows one, as some editors write it, and positions stay
/// right). Read by read_text_file (base/text_file.hpp): a regular file only, its size checked
/// before it is read, so `/dev/zero`, a FIFO or a 40 GiB file is refused unread. Throws
/// SceneError for those, a directory, and a file that cannot be opened or read.
inline std::string read_yaml_file(const std::filesystem::path& path, const std::string& what) {
  std::string content;
  try {
    content = read_text_file(path, kMaxSceneBytes, what);
  } catch (const TextFileError& e) {
    if (e.kind() == TextFileError::Kind::too_large) {
      throw SceneError(path.string(), 0, 0, "", too_large_message(e.size(), what));
    }
    const bool not_regular = e.kind() == TextFileError::Kind::not_regular;
    throw SceneError(path.string(), 0, 0, "", e.reason() + (not_regular ? " (.yaml)" : ""));
  }
  if (content.starts_with("\xEF\xBB\xBF")) content.erase(0, 3);
  return content;
}

inline std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return "'" + excerpt(node.Scalar()) + "'";  // at most 200 characters of someone's text
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Map:
      return "a mapping";
    default:
      return "nothing";
  }
}

inline std::string child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
inline std::string item(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

/// Reads typed values out of a YAML tree, failing with file, line, column and key path.
class Reader {
 public:
  /// `overrides` are the --set overrides already applied to the tree, as (dotted path, "k=v"):
  /// an error at or below an overridden key, or at a key an override created, names the override
  /// instead of a position in the file.
  explicit Reader(std::string file, std::vector<std::pair<std::string, std::string>> overrides = {})
      : file_(std::move(file)), overrides_(std::move(overrides)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path,
                         const std::string& message, int extra_columns = 0) const {
    raise(node, path, message, extra_columns, SceneError::Kind::value);
  }
  /// fail() for a key that is unknown or missing (SceneError::Kind::key).
  [[noreturn]] void fail_key(const YAML::Node& node, const std::string& path,
                             const std::string& message) const {
    raise(node, path, message, 0, SceneError::Kind::key);
  }

  void expect_map(const YAML::Node& node, const std::string& path) const {
    if (!node.IsMap()) fail(node, path, "expected a mapping, got " + describe(node));
  }

  /// Fails on keys outside `allowed` and on repeated keys.
  void check_keys(const YAML::Node& map, const std::string& path,
                  std::initializer_list<std::string_view> allowed) const {
    check_keys(map, path, std::span<const std::string_view>(allowed.begin(), allowed.size()));
  }
  void check_keys(const YAML::Node& map, const std::string& path,
                  std::span<const std::string_view> allowed) const {
    expect_map(map, path);
    std::set<std::string> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string key = plain_key(it->first, path);
      bool known = false;
      for (std::string_view a : allowed) known = known || key == a;
      if (!known) {
        std::string list;
        for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail_key(it->first, child(path, key),
                 "unknown key; " + did_you_mean(key, allowed) + "expected one of: " + list);
      }
      if (!seen.insert(key).second) fail(it->first, child(path, key), "key given twice");
    }
  }

  YAML::Node required(const YAML::Node& map, const std::string& path,
                      const std::string& key) const {
    const YAML::Node value = map[key];
    if (!value.IsDefined()) fail_key(map, child(path, key), "missing required key '" + key + "'");
    return value;
  }

  double number(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(node, path, "expected a number, got " + describe(node));
    double value = 0;
    if (!YAML::convert<double>::decode(node, value)) {
      fail(node, path, "expected a number, got " + describe(node));
    }
    if (!std::isfinite(value)) fail(node, path, "expected a finite number, got " + describe(node));
    return value;
  }

  double number_or(const YAML::Node& map, const std::string& path, const std::string& key,
                   double fallback) const {
    const YAML::Node value = map[key];
    return value.IsDefined() ? number(value, child(path, key)) : fallback;
  }

  double positive(const YAML::Node& node, const std::string& path) const {
    const double value = number(node, path);
    if (!(value > 0)) fail(node, path, "expected a number > 0, got " + describe(node));
    return value;
  }

  bool boolean(const YAML::Node& node, const std::string& path) const {
    bool value = false;
    if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value)) {
      fail(node, path, "expected true or false, got " + describe(node));
    }
    return value;
  }

  std::string text(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(node, path, "expected a string, got " + describe(node));
    return node.Scalar();
  }

  Vec2 vec2(const YAML::Node& node, const std::string& path) const {
    if (!node.IsSequence() || node.size() != 2) {
      fail(node, path, "expected a sequence of 2 numbers [x, y], got " + describe(node));
    }
    return Vec2(number(node[0], item(path, 0)), number(node[1], item(path, 1)));
  }

  std::shared_ptr<const Expression> formula(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(node, path, "expected a formula of t, got " + describe(node));
    try {
      return std::make_shared<const Expression>(node.Scalar());
    } catch (const ExpressionError& error) {
      // A quoted scalar's text starts one column after its mark.
      const int quote = node.Tag() == "!" ? 1 : 0;
      fail(node, path, "in formula '" + excerpt(node.Scalar()) + "': " + excerpt(error.message),
           quote + std::clamp(error.position, 0, static_cast<int>(node.Scalar().size())));
    }
  }

  VectorExpression vector_formula(const YAML::Node& node, const std::string& path) const {
    if (!node.IsSequence() || node.size() != 2) {
      fail(node, path, "expected a sequence of 2 formulas [x(t), y(t)], got " + describe(node));
    }
    return {formula(node[0], item(path, 0)), formula(node[1], item(path, 1))};
  }

  /// A mapping's key: a non-empty scalar.
  std::string plain_key(const YAML::Node& key, const std::string& path) const {
    if (!key.IsScalar() || key.Scalar().empty()) fail(key, path, "expected a plain key");
    return key.Scalar();
  }

  long integer(const YAML::Node& node, const std::string& path, long lo, long hi) const {
    const double value = number(node, path);
    if (value != std::floor(value) || value < static_cast<double>(lo) ||
        value > static_cast<double>(hi)) {
      fail(node, path,
           "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
               describe(node));
    }
    return static_cast<long>(value);
  }

  std::string nonempty_text(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar() || node.Scalar().empty()) {
      fail(node, path, "expected a string, got " + describe(node));
    }
    return node.Scalar();
  }

  /// A value as `--set key=value` takes it: a scalar as written, or a flat sequence of scalars as
  /// "[a, b]" (e.g. a radius range or a formula pair).
  std::string set_value(const YAML::Node& node, const std::string& path) const {
    if (node.IsScalar()) return node.Scalar();
    if (node.IsSequence()) {
      std::string out = "[";
      for (std::size_t k = 0; k < node.size(); ++k) {
        if (!node[k].IsScalar()) {
          fail(node[k], item(path, k),
               "expected a scalar inside a value's sequence, got " + describe(node[k]));
        }
        const bool quote = node[k].Tag() == "!";  // a quoted scalar stays quoted
        out += (k ? ", " : "") + (quote ? "\"" + node[k].Scalar() + "\"" : node[k].Scalar());
      }
      return out + "]";
    }
    fail(node, path, "expected a value (a scalar or a sequence of scalars), got " + describe(node));
  }

  const std::string& file() const { return file_; }

 private:
  [[noreturn]] void raise(const YAML::Node& node, const std::string& path,
                          const std::string& message, int extra_columns,
                          SceneError::Kind kind) const {
    const YAML::Mark mark = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
    for (const auto& [key, text] : overrides_) {
      const bool below = path == key || path.starts_with(key + ".") || path.starts_with(key + "[");
      const bool created = mark.line < 0 && key.starts_with(path + ".");
      if (below || created) throw SceneError("--set " + text, 0, 0, path, message, kind);
    }
    if (mark.line < 0) throw SceneError(file_, 0, 0, path, message, kind);
    throw SceneError(file_, mark.line + 1, mark.column + 1 + extra_columns, path, message, kind);
  }

  std::string file_;
  std::vector<std::pair<std::string, std::string>> overrides_;
};

}  // namespace ptnsb::scene_reading
