#pragma once
/// The pre-run check as JSON (`ptnsb check --json`) and as text (`ptnsb check`), with the numbers
/// behind every verdict (docs/checks.md).
#include <nlohmann/json.hpp>
#include <string>

#include "ptnsb/checks/assumptions.hpp"

namespace ptnsb {

/// {"verdict", "findings", "assumption1", "lemma1", "leader_input", "disturbance", "gains",
/// "radii", "box2d"}; numbers that could not be computed are null.
nlohmann::json check_report_json(const Model& model, const CheckReport& report);

/// The same as lines of text: the quantities, then one line per finding.
std::string check_report_text(const Model& model, const CheckReport& report);

/// Every row of parameter_table() as {name: value} (numbers, booleans, names; an unlimited limit
/// is null), plus t0: the parameters block of summary.json and of the check report.
nlohmann::json parameters_json(const Parameters& params);

/// [{"severity", "code", "message"}, ...], in the order found.
nlohmann::json findings_json(const std::vector<Finding>& findings);

/// "errors", "warnings", "notes" or "ok": the most severe finding.
std::string_view verdict(const std::vector<Finding>& findings);

}  // namespace ptnsb
