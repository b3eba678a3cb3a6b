#include <charconv>
#include <string>

#include "commands.hpp"
#include "ptnsb/base/number_format.hpp"
#include "ptnsb/scene/scene.hpp"

namespace ptnsb::app {
namespace {

// Shortest round-trip decimal (the CSV's): std::to_string would print 1e-7 as "0.000000".
std::string exact(double value) {
  return format_number(value);
}

}  // namespace

Model load(const SceneOptions& o) {
  std::vector<Override> overrides;
  for (const std::string& s : o.sets) overrides.push_back(parse_override(s));
  if (o.dt > 0) overrides.push_back({"time.dt", exact(o.dt)});
  if (o.duration > 0) overrides.push_back({"time.duration", exact(o.duration)});
  const std::string name = o.scene.empty() ? std::string(kDefaultScene) : o.scene;
  return load_scene(name, overrides);
}

}  // namespace ptnsb::app
