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

std::vector<std::string> override_texts(const SceneOptions& o) {
  if (!o.in_order.empty()) return o.in_order;
  std::vector<std::string> out = o.sets;
  if (o.dt > 0) out.push_back("time.dt=" + exact(o.dt));
  if (o.duration > 0) out.push_back("time.duration=" + exact(o.duration));
  return out;
}

std::vector<Override> overrides(const SceneOptions& o) {
  std::vector<Override> out;
  for (const std::string& s : override_texts(o)) out.push_back(parse_override(s));
  return out;
}

std::string scene_argument(const SceneOptions& o) {
  return o.scene.empty() ? std::string(kDefaultScene) : o.scene;
}

Model load(const SceneOptions& o) {
  return load_scene(scene_argument(o), overrides(o));
}

}  // namespace ptnsb::app
