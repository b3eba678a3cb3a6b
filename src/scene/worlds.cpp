#include "ptnsb/scene/worlds.hpp"

#include <yaml-cpp/yaml.h>

#include <map>
#include <stdexcept>
#include <string_view>
#include <utility>

namespace ptnsb {
namespace {

// The sections whose `seed` a world's seed sets (docs/scenes.md: generate.seed, network.seed,
// sensing.seed, actuation.seed).
constexpr std::string_view kSeededSections[] = {"generate", "network", "sensing", "actuation"};

// The top-level keys of the scene's YAML text.
std::vector<std::string> top_level_keys(const WorldsDef& def) {
  const std::string text = def.text.empty() ? effective_scene_yaml(def.source, {}) : def.text;
  std::vector<std::string> keys;
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) return keys;  // the loader says what is wrong with it
    for (const auto& item : root) {
      if (item.first.IsScalar()) keys.push_back(item.first.Scalar());
    }
  } catch (const YAML::Exception&) {
    // The loader reports the text's error, with its line, when the world is compiled.
  }
  return keys;
}

// The first component of an override's dotted key path (`network` of `network.seed`).
std::string section_of(const Override& o) {
  const std::string key = canonical_override_key(o);
  return key.substr(0, key.find_first_of(".["));
}

// "world K: " before the loader's file, so that the message names the world and the key path.
SceneError in_world(const SceneError& e, int world) {
  return SceneError("world " + std::to_string(world) + ": " + e.file(), e.line(), e.column(),
                    e.path(), e.message(), e.kind());
}

}  // namespace

std::vector<Override> seed_overrides(const WorldsDef& def, std::span<const Override> overrides,
                                     std::uint64_t seed) {
  const std::vector<std::string> keys = top_level_keys(def);
  std::vector<Override> seeds;
  for (const std::string_view section : kSeededSections) {
    bool present = false;
    for (const std::string& key : keys) present = present || key == section;
    for (const Override& o : overrides) present = present || section_of(o) == section;
    if (present) seeds.push_back({std::string(section) + ".seed", std::to_string(seed)});
  }
  return seeds;
}

std::vector<std::shared_ptr<const Model>> compile_worlds(const WorldsDef& def) {
  if (def.worlds < 1) {
    throw std::invalid_argument("batch: expected worlds >= 1, got " + std::to_string(def.worlds));
  }
  const auto check_length = [&](std::size_t size, const char* what) {
    if (size != 0 && size != static_cast<std::size_t>(def.worlds)) {
      throw std::invalid_argument("batch: expected one entry of " + std::string(what) +
                                  " per world (" + std::to_string(def.worlds) + "), got " +
                                  std::to_string(size));
    }
  };
  check_length(def.world_overrides.size(), "overrides");
  check_length(def.seeds.size(), "seeds");
  std::vector<std::shared_ptr<const Model>> models;
  models.reserve(static_cast<std::size_t>(def.worlds));
  // Worlds with the same overrides share one Model: keyed by their text, in order.
  std::map<std::string, std::shared_ptr<const Model>> compiled;
  for (int w = 0; w < def.worlds; ++w) {
    std::vector<Override> overrides = def.overrides;
    if (!def.world_overrides.empty()) {
      const auto& own = def.world_overrides[static_cast<std::size_t>(w)];
      overrides.insert(overrides.end(), own.begin(), own.end());
    }
    if (!def.seeds.empty()) {
      for (Override& o : seed_overrides(def, overrides, def.seeds[static_cast<std::size_t>(w)])) {
        overrides.push_back(std::move(o));
      }
    }
    std::string key;
    for (const Override& o : overrides) key += o.key + "=" + o.value + "\n";
    auto& model = compiled[key];
    if (!model) {
      try {
        model = std::make_shared<const Model>(
            def.text.empty() ? load_scene(def.source, overrides)
                             : load_scene_text(def.text, def.source, overrides));
      } catch (const SceneError& e) {
        throw in_world(e, w);
      }
    }
    if (w > 0 && model->follower_count() != models.front()->follower_count()) {
      throw SceneError("world " + std::to_string(w), 0, 0, "followers",
                       "has " + std::to_string(model->follower_count()) +
                           " followers and world 0 " +
                           std::to_string(models.front()->follower_count()) +
                           "; a batch's worlds have one follower count (its arrays are (worlds, "
                           "followers, 2))");
    }
    models.push_back(model);
  }
  return models;
}

}  // namespace ptnsb
