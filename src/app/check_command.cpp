// `ptnsb check`: the scene against the paper's assumptions, in words or as JSON.
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/io/check_report.hpp"
#include "ptnsb/scene/scene.hpp"

namespace ptnsb::app {

int check(const CheckCommand& c) {
  std::optional<Model> loaded;
  try {
    loaded.emplace(load(c.scene));
  } catch (const SceneError& e) {
    if (!c.json) throw;
    // A scene that cannot be read is still answered in JSON, on stdout, so that a script reads
    // one format: {"error": {"message", "file", "line", "column", "path"}} (docs/outputs.md).
    std::cout << scene_error_json(e).dump(2) << "\n";
    return 2;
  }
  const Model& model = *loaded;
  const CheckReport report = check_scene(model);
  if (c.json) {
    std::cout << check_report_json(model, report).dump(2) << "\n";
  } else {
    std::cout << check_report_text(model, report);
  }
  return verdict(report.findings) == "errors" ? 2 : 0;
}

nlohmann::json scene_error_json(const SceneError& e) {
  using nlohmann::json;
  // 0 means unknown in SceneError (e.g. a --set override): null here.
  auto known = [](int n) { return n > 0 ? json(n) : json(nullptr); };
  return {{"error",
           {{"message", e.what()},
            {"reason", e.message()},
            {"file", e.file()},
            {"line", known(e.line())},
            {"column", known(e.column())},
            {"path", e.path()}}}};
}

}  // namespace ptnsb::app
