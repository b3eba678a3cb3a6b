#pragma once
// What the checks of assumptions.cpp and obstacle_checks.cpp share: numbers in messages, adding
// findings, and what the run does about a zone that closes a way.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "ptnsb/checks/assumptions.hpp"

namespace ptnsb::detail {

inline std::string fmt(double x) {
  if (std::isnan(x)) return "NaN";
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

// A callable add(severity, code, message) that appends one finding to `report`.
inline auto finding_adder(CheckReport& report) {
  return [&report](Severity s, std::string code, std::string message) {
    report.findings.push_back({s, std::move(code), std::move(message)});
  };
}

// One finding per item for the first few of `items`, then one "and N more WHAT" finding.
template <class Item, class Describe, class Add>
void add_listed(const std::vector<Item>& items, Severity severity, const std::string& code,
                Describe&& describe, const std::string& what, Add&& add) {
  constexpr std::size_t kListed = 5;
  for (std::size_t k = 0; k < std::min(kListed, items.size()); ++k) {
    add(severity, code, describe(items[k]));
  }
  if (items.size() > kListed) {
    add(severity, code,
        "and " + std::to_string(items.size() - kListed) + " more " + what +
            " (ptnsb check --json lists them all)");
  }
}

// True when the run's liveness rule lets (6)'s zone yield: the safety layer on (not only a speed
// limit) and `liveness` not switched off (docs/liveness.md).
inline bool zone_yields(const Parameters& p) {
  return p.safety && p.liveness;
}

// What the run will do about a gap or a pair of targets that R closes (docs/liveness.md): the
// safety layer's liveness rule lets the zone yield while a follower is held; with the layer off,
// or the rule, nothing does.
inline std::string what_the_run_does(const Model& m) {
  if (zone_yields(m.params)) {
    return "with the safety layer on, the liveness rule lets the zone yield toward r_ij + "
           "safety_margin while a follower is held there";
  }
  return std::string(m.params.safety ? "with liveness: false" : "with the safety layer off") +
         " nothing lets the zone yield: a follower held there stays, and the formation does not "
         "form";
}

}  // namespace ptnsb::detail
