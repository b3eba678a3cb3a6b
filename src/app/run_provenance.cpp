#include "run_provenance.hpp"

#include "ptnsb/base/scene_label.hpp"
#include "ptnsb/scene/scene.hpp"

namespace ptnsb::app {

std::string run_label(const SceneOptions& scene, const Model& model) {
  return scene_label(model.name, override_texts(scene));
}

RunProvenance run_provenance(const RunCommand& c) {
  return {override_texts(c.scene), c.command_line};
}

}  // namespace ptnsb::app
