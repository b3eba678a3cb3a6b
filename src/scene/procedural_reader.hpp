#pragma once
// The `generate:` section of a scene file (docs/scenes.md, "Procedural scenes"), read with the
// scene loader's own Reader so every error names file:line:column and the key path, and unknown
// keys are errors. A template on the Reader (defined in scene.cpp) so the loader keeps one Reader.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <optional>
#include <string>

#include "ptnsb/model/compile.hpp"
#include "ptnsb/scene/procedural.hpp"

namespace ptnsb::procedural {

/// What `generate:` asks for: followers, graph, or both.
struct GenerateSpec {
  std::uint64_t seed = 1;
  std::optional<FollowerPattern> followers;
  std::optional<GraphPattern> graph;
  std::optional<StartPattern> starts;  ///< generate.starts: starts for explicitly listed followers
  std::optional<ObstaclePattern> obstacles;  ///< generate.obstacles
  std::uint64_t obstacle_seed = 1;           ///< generate.obstacles.seed, else generate.seed
};

template <class Reader>
long integer(const Reader& r, const YAML::Node& node, const std::string& path, long lo, long hi) {
  return r.integer(node, path, lo, hi);
}

template <class Reader>
OffsetPattern read_offsets(const Reader& r, const YAML::Node& node, const std::string& path) {
  r.check_keys(node, path, {"shape", "spacing", "columns"});
  OffsetPattern o;
  const std::string shape = r.text(r.required(node, path, "shape"), path + ".shape");
  if (shape == "grid") {
    o.shape = OffsetPattern::Shape::grid;
  } else if (shape == "circle") {
    o.shape = OffsetPattern::Shape::circle;
  } else if (shape == "rings") {
    o.shape = OffsetPattern::Shape::rings;
  } else if (shape == "antipodal") {
    o.shape = OffsetPattern::Shape::antipodal;
  } else if (shape == "permutation") {
    o.shape = OffsetPattern::Shape::permutation;
  } else if (shape == "crossing") {
    o.shape = OffsetPattern::Shape::crossing;
  } else {
    r.fail(node["shape"], path + ".shape",
           "expected grid, circle, rings, antipodal, permutation or crossing, got '" + shape + "'");
  }
  if (o.derived_from_starts()) {
    if (node["spacing"].IsDefined()) {
      r.fail(node["spacing"], path + ".spacing",
             shape + " offsets have no spacing: their targets come from the starts");
    }
  } else {
    o.spacing = r.positive(r.required(node, path, "spacing"), path + ".spacing");
  }
  if (node["columns"].IsDefined()) {
    if (o.shape != OffsetPattern::Shape::grid) {
      r.fail(node["columns"], path + ".columns", "only a grid has columns");
    }
    o.columns = static_cast<int>(integer(r, node["columns"], path + ".columns", 1, 100000000));
  }
  return o;
}

template <class Reader>
StartPattern read_starts(const Reader& r, const YAML::Node& node, const std::string& path) {
  StartPattern s;
  if (!node.IsMap()) r.fail(node, path, "expected a mapping with 'shape'");
  const std::string shape = r.text(r.required(node, path, "shape"), path + ".shape");
  if (shape == "jittered_grid") {
    r.check_keys(node, path, {"shape", "center", "spacing", "jitter", "columns"});
    s.shape = StartPattern::Shape::jittered_grid;
    s.spacing = r.positive(r.required(node, path, "spacing"), path + ".spacing");
    s.jitter = r.number_or(node, path, "jitter", 0.0);
    if (s.jitter < 0) r.fail(node["jitter"], path + ".jitter", "expected a number >= 0");
    if (node["columns"].IsDefined()) {
      s.columns = static_cast<int>(integer(r, node["columns"], path + ".columns", 1, 100000000));
    }
  } else if (shape == "jittered_offsets") {
    r.check_keys(node, path, {"shape", "center", "jitter"});
    s.shape = StartPattern::Shape::jittered_offsets;
    s.jitter = r.number(r.required(node, path, "jitter"), path + ".jitter");
    if (s.jitter < 0) r.fail(node["jitter"], path + ".jitter", "expected a number >= 0");
  } else if (shape == "random_box") {
    r.check_keys(node, path, {"shape", "center", "size", "min_spacing"});
    s.shape = StartPattern::Shape::random_box;
    s.size = r.vec2(r.required(node, path, "size"), path + ".size");
    if (!(s.size.x() > 0 && s.size.y() > 0)) {
      r.fail(node["size"], path + ".size", "expected a width and a height > 0");
    }
    s.min_spacing = r.positive(r.required(node, path, "min_spacing"), path + ".min_spacing");
  } else if (shape == "circle") {
    r.check_keys(node, path, {"shape", "center", "radius"});
    s.shape = StartPattern::Shape::circle;
    s.circle_radius = r.positive(r.required(node, path, "radius"), path + ".radius");
  } else if (shape == "squads") {
    r.check_keys(node, path, {"shape", "center", "spacing", "distance", "columns"});
    s.shape = StartPattern::Shape::squads;
    s.spacing = r.positive(r.required(node, path, "spacing"), path + ".spacing");
    if (node["distance"].IsDefined()) {
      s.distance = r.positive(node["distance"], path + ".distance");
    }
    if (node["columns"].IsDefined()) {
      s.columns = static_cast<int>(integer(r, node["columns"], path + ".columns", 1, 100000000));
    }
  } else {
    r.fail(node["shape"], path + ".shape",
           "expected jittered_grid, jittered_offsets, random_box, circle or squads, got '" + shape +
               "'");
  }
  if (node["center"].IsDefined()) s.center = r.vec2(node["center"], path + ".center");
  return s;
}

template <class Reader>
FollowerPattern read_follower_pattern(const Reader& r, const YAML::Node& node,
                                      const std::string& path) {
  r.check_keys(node, path, {"count", "radius", "offsets", "starts"});
  FollowerPattern f;
  f.count = static_cast<int>(
      integer(r, r.required(node, path, "count"), path + ".count", 1, kMaxGeneratedFollowers));
  if (const YAML::Node radius = node["radius"]; radius.IsDefined() && radius.IsSequence()) {
    // [smallest, largest]: a seeded uniform radius per follower.
    if (radius.size() != 2) {
      r.fail(radius, path + ".radius",
             "expected a radius or a range [smallest, largest] of 2 numbers");
    }
    f.radius = r.positive(radius[0], path + ".radius[0]");
    f.radius_max = r.positive(radius[1], path + ".radius[1]");
    if (f.radius_max < f.radius) {
      r.fail(radius, path + ".radius",
             "the range is inverted: expected [smallest, largest] with smallest <= largest");
    }
  } else if (radius.IsDefined()) {
    f.radius = r.positive(radius, path + ".radius");
  }
  f.offsets = read_offsets(r, r.required(node, path, "offsets"), path + ".offsets");
  f.starts = read_starts(r, r.required(node, path, "starts"), path + ".starts");
  return f;
}

template <class Reader>
GraphPattern read_graph_pattern(const Reader& r, const YAML::Node& node, const std::string& path) {
  r.check_keys(node, path, {"type", "k", "radius"});
  GraphPattern g;
  const std::string type = r.text(r.required(node, path, "type"), path + ".type");
  if (type == "chain") {
    g.type = GraphPattern::Type::chain;
  } else if (type == "k_ary_tree") {
    g.type = GraphPattern::Type::k_ary_tree;
    g.k = static_cast<int>(integer(r, r.required(node, path, "k"), path + ".k", 1, 1000000));
  } else if (type == "random_tree") {
    g.type = GraphPattern::Type::random_tree;
  } else if (type == "star") {
    g.type = GraphPattern::Type::star;
  } else if (type == "neighbours") {
    g.type = GraphPattern::Type::neighbours;
    g.radius = r.positive(r.required(node, path, "radius"), path + ".radius");
  } else {
    r.fail(node["type"], path + ".type",
           "expected chain, k_ary_tree, random_tree, star or neighbours, got '" + type + "'");
  }
  if (g.type != GraphPattern::Type::k_ary_tree && node["k"].IsDefined()) {
    r.fail(node["k"], path + ".k", "only a k_ary_tree has k");
  }
  if (g.type != GraphPattern::Type::neighbours && node["radius"].IsDefined()) {
    r.fail(node["radius"], path + ".radius", "only a neighbours graph has a radius");
  }
  return g;
}

template <class Reader>
ObstaclePattern read_obstacle_pattern(const Reader& r, const YAML::Node& node,
                                      const std::string& path, std::uint64_t* seed) {
  if (!node.IsMap()) r.fail(node, path, "expected a mapping with 'shape'");
  const std::string shape = r.text(r.required(node, path, "shape"), path + ".shape");
  if (shape != "pillars") {
    r.fail(node["shape"], path + ".shape", "expected pillars, got '" + shape + "'");
  }
  r.check_keys(node, path,
               {"shape", "count", "radius", "box", "center", "min_gap", "clearance", "seed"});
  ObstaclePattern o;
  o.count = static_cast<int>(integer(r, r.required(node, path, "count"), path + ".count", 1,
                                     static_cast<long>(kMaxObstacles)));
  o.radius = r.positive(r.required(node, path, "radius"), path + ".radius");
  o.size = r.vec2(r.required(node, path, "box"), path + ".box");
  if (!(o.size.x() > 0 && o.size.y() > 0)) {
    r.fail(node["box"], path + ".box", "expected a width and a height > 0");
  }
  if (node["center"].IsDefined()) o.center = r.vec2(node["center"], path + ".center");
  o.min_gap = r.number_or(node, path, "min_gap", o.min_gap);
  if (o.min_gap < 0) r.fail(node["min_gap"], path + ".min_gap", "expected a number >= 0");
  o.clearance = r.number_or(node, path, "clearance", o.clearance);
  if (o.clearance < 0) r.fail(node["clearance"], path + ".clearance", "expected a number >= 0");
  if (node["seed"].IsDefined()) {
    *seed =
        static_cast<std::uint64_t>(integer(r, node["seed"], path + ".seed", 0, 9007199254740992L));
  }
  return o;
}

/// Reads `generate:`; `root` is the scene, checked so that followers and the graph are each given
/// exactly once (explicitly or generated).
template <class Reader>
GenerateSpec read_generate(const Reader& r, const YAML::Node& node, const YAML::Node& root) {
  const std::string path = "generate";
  r.check_keys(node, path, {"seed", "followers", "graph", "starts", "obstacles"});
  GenerateSpec spec;
  if (node["seed"].IsDefined()) {
    spec.seed = static_cast<std::uint64_t>(
        integer(r, node["seed"], path + ".seed", 0, 9007199254740992L));  // 2^53: exact in YAML
  }
  spec.obstacle_seed = spec.seed;
  if (node["obstacles"].IsDefined()) {
    spec.obstacles =
        read_obstacle_pattern(r, node["obstacles"], path + ".obstacles", &spec.obstacle_seed);
  }
  if (node["followers"].IsDefined()) {
    if (root["followers"].IsDefined()) {
      r.fail(root["followers"], "followers", "given twice: explicitly and in generate.followers");
    }
    spec.followers = read_follower_pattern(r, node["followers"], path + ".followers");
  }
  if (node["graph"].IsDefined()) {
    if (root["graph"].IsDefined()) {
      r.fail(root["graph"], "graph", "given twice: explicitly and in generate.graph");
    }
    spec.graph = read_graph_pattern(r, node["graph"], path + ".graph");
  }
  if (node["starts"].IsDefined()) {
    if (spec.followers) {
      r.fail(node["starts"], path + ".starts",
             "only for explicitly listed followers; generated followers take theirs from "
             "generate.followers.starts");
    }
    spec.starts = read_starts(r, node["starts"], path + ".starts");
    if (spec.starts->shape == StartPattern::Shape::jittered_offsets) {
      r.fail(node["starts"]["shape"], path + ".starts.shape",
             "jittered_offsets needs generated offsets; for listed followers use random_box, "
             "jittered_grid, circle or squads");
    }
  }
  if (!spec.followers && !spec.graph && !spec.starts && !spec.obstacles) {
    r.fail(node, path, "expected at least one of 'followers', 'graph', 'starts' and 'obstacles'");
  }
  return spec;
}

/// The node a PatternError's key names below `base` (the nearest defined one on the way).
inline YAML::Node pattern_node(const YAML::Node& base, const std::string& key) {
  const std::size_t dot = key.find('.');
  const YAML::Node next = base[key.substr(0, dot)];
  if (!next.IsDefined()) return base;
  return dot == std::string::npos ? next : pattern_node(next, key.substr(dot + 1));
}

/// Fills m.followers from spec.followers around m.leader_start; returns, per follower, the node
/// errors about it point at.
template <class Reader>
std::vector<YAML::Node> generate_followers(const Reader& r, const YAML::Node& node,
                                           const GenerateSpec& spec, ModelDef& m) {
  const YAML::Node at = node["followers"]["starts"];
  try {
    m.followers = ptnsb::generate_followers(*spec.followers, spec.seed, m.leader_start);
  } catch (const PatternError& error) {
    r.fail(pattern_node(node["followers"], error.key()), "generate.followers." + error.key(),
           error.what());
  }
  return std::vector<YAML::Node>(m.followers.size(), at);
}

/// Replaces the starts of the explicitly listed followers in m by spec.starts (their radii kept).
template <class Reader>
void generate_listed_starts(const Reader& r, const YAML::Node& node, const GenerateSpec& spec,
                            ModelDef& m) {
  std::vector<double> radii;
  radii.reserve(m.followers.size());
  for (const Follower& f : m.followers) radii.push_back(f.radius);
  try {
    const std::vector<Vec2> starts = generate_starts(*spec.starts, radii, spec.seed);
    for (std::size_t i = 0; i < starts.size(); ++i) m.followers[i].start = starts[i];
  } catch (const PatternError& error) {
    r.fail(pattern_node(node, error.key()), "generate." + error.key(), error.what());
  }
}

/// Appends spec.obstacles' pillars to m.obstacles, clear of the followers' starts.
template <class Reader>
void generate_obstacles(const Reader& r, const YAML::Node& node, const GenerateSpec& spec,
                        ModelDef& m) {
  try {
    const std::vector<Obstacle> pillars =
        ptnsb::generate_obstacles(*spec.obstacles, m.followers, spec.obstacle_seed);
    m.obstacles.insert(m.obstacles.end(), pillars.begin(), pillars.end());
  } catch (const PatternError& error) {
    r.fail(pattern_node(node["obstacles"], error.key()), "generate.obstacles." + error.key(),
           error.what());
  }
}

/// Fills m.graph from spec.graph over the followers already in m.
template <class Reader>
void generate_graph(const Reader& r, const YAML::Node& node, const GenerateSpec& spec,
                    ModelDef& m) {
  try {
    std::vector<Vec2> offsets;
    offsets.reserve(m.followers.size());
    for (const Follower& f : m.followers) offsets.push_back(f.offset);
    m.edges = generate_edges(*spec.graph, static_cast<int>(m.followers.size()), spec.seed, offsets);
  } catch (const PatternError& error) {
    r.fail(node["graph"], "generate.graph", error.what());
  }
}

}  // namespace ptnsb::procedural
