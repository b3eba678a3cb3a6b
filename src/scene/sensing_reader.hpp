#pragma once
// The `sensing:` and `actuation:` sections of a scene file (docs/scenes.md,
// docs/imperfect-information.md), read with the scene loader's Reader: types here, bounds in
// compile() (check_sensing()), whose errors the loader points at through `nodes`.
#include <yaml-cpp/yaml.h>

#include <string>
#include <unordered_map>

#include "ptnsb/model/actuation.hpp"
#include "ptnsb/model/sensing.hpp"
#include "yaml_reader.hpp"

namespace ptnsb::scene_reading {

/// Reads `sensing:` into `sensing` (given = true) and records the node of every key path it read
/// in `nodes`.
void read_sensing(const Reader& r, const YAML::Node& node, Sensing& sensing,
                  std::unordered_map<std::string, YAML::Node>& nodes);

/// Reads `actuation:` into `actuation` (given = true) and records the node of every key path it
/// read in `nodes`.
void read_actuation(const Reader& r, const YAML::Node& node, Actuation& actuation,
                    std::unordered_map<std::string, YAML::Node>& nodes);

}  // namespace ptnsb::scene_reading
