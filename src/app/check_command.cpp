// `ptnsb check`: the scene against the paper's assumptions, in words or as JSON.
#include <iostream>

#include "commands.hpp"
#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/io/check_report.hpp"

namespace ptnsb::app {

int check(const CheckCommand& c) {
  const Model model = load(c.scene);
  const CheckReport report = check_scene(model);
  if (c.json) {
    std::cout << check_report_json(model, report).dump(2) << "\n";
  } else {
    std::cout << check_report_text(model, report);
  }
  return verdict(report.findings) == "errors" ? 2 : 0;
}

}  // namespace ptnsb::app
