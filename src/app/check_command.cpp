// `ptnsb check`: the scene against the paper's assumptions, in words or as JSON.
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "ptnsb/checks/assumptions.hpp"

namespace ptnsb::app {

int check(const CheckCommand& c) {
  const Model model = load(c.scene);
  const std::vector<Finding> findings = check_model(model);
  bool error = false;
  for (const Finding& f : findings) error = error || f.severity == Severity::error;
  if (c.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const Finding& f : findings) {
      j.push_back({{"severity", to_string(f.severity)}, {"code", f.code}, {"message", f.message}});
    }
    std::cout << j.dump(2) << "\n";
  } else {
    for (const Finding& f : findings)
      std::cout << to_string(f.severity) << ": " << f.message << "\n";
    if (findings.empty()) std::cout << "ok: no findings\n";
  }
  return error ? 2 : 0;
}

}  // namespace ptnsb::app
