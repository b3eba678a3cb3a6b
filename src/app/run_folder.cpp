#include "run_folder.hpp"

#include <exception>

#include "ptnsb/base/scene_label.hpp"
#include "ptnsb/base/version.hpp"
#include "ptnsb/scene/scene.hpp"

namespace ptnsb::app {

std::string write_scene_yaml(const RunCommand& c, const std::filesystem::path& out) {
  const std::vector<std::string> given = override_texts(c.scene);
  std::string header = "The effective scene of a run of " + version_line() + ": " +
                       scene_argument(c.scene) +
                       (given.empty() ? std::string(" as it is") : " with --set " + given[0]);
  for (std::size_t k = 1; k < given.size(); ++k) header += ", --set " + given[k];
  header += ".\n`ptnsb run scene.yaml` runs it again; its comments are not kept.";
  try {
    write_effective_scene(out / "scene.yaml", scene_argument(c.scene), overrides(c.scene), header);
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

std::string run_label(const SceneOptions& scene, const Model& model) {
  return scene_label(model.name, override_texts(scene));
}

RunProvenance run_provenance(const RunCommand& c) {
  return {override_texts(c.scene), c.command_line};
}

}  // namespace ptnsb::app
