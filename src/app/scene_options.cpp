#include <string>

#include "commands.hpp"
#include "ptnsb/scene/scene.hpp"

namespace ptnsb::app {

Model load(const SceneOptions& o) {
  std::vector<Override> overrides;
  for (const std::string& s : o.sets) overrides.push_back(parse_override(s));
  if (o.dt > 0) overrides.push_back({"time.dt", std::to_string(o.dt)});
  if (o.duration > 0) overrides.push_back({"time.duration", std::to_string(o.duration)});
  const std::string name = o.scene.empty() ? std::string(kDefaultScene) : o.scene;
  return load_scene(name, overrides);
}

}  // namespace ptnsb::app
