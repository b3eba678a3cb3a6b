#pragma once
/// The one list of the scene's `parameters:` keys. The loader reads them, compile() checks them,
/// `--set` resolves bare names with it, summary.json and the check report print them, and
/// docs/scenes.md's list is compared against it by a test: adding a gain means adding one row here
/// (and the member in Parameters, whose default-initialiser is the one default).
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include "ptnsb/model/parameters.hpp"

namespace ptnsb {

/// What values a numeric parameter accepts.
enum class Bound {
  any,           ///< every finite number
  non_negative,  ///< finite, >= 0 (a gain: the check says when it violates the paper's bounds)
  positive,      ///< finite, > 0
  positive_or_unlimited,  ///< > 0, or infinite (the default) meaning no limit
  unit_interval,          ///< in (0, 1]
};

/// One row: the key, the member of Parameters it sets, the values it accepts, a doc line and,
/// for numbers, the SI unit ("1" for a pure number).
struct ParameterSpec {
  std::string_view name;
  std::variant<double Parameters::*, bool Parameters::*, SignMode Parameters::*,
               NeighbourRule Parameters::*, ControllerKind Parameters::*, RobotModel Parameters::*>
      member;
  Bound bound = Bound::any;  ///< for numbers only
  std::string_view doc;
  std::string_view unit =
      "";  ///< numbers only: "m", "s", "m/s", "1/s", "rad", "1" or (cbf_gamma) "1/(m^4 s)"
  /// The default as docs/scenes.md shows it, when it is not the member's initialiser itself
  /// ("R / 10"); empty: the initialiser.
  std::string_view default_text = "";
};

/// Every row, in the order docs and outputs list them.
std::span<const ParameterSpec> parameter_table();
/// The row named `name`, or null.
const ParameterSpec* find_parameter(std::string_view name);

/// "" if `value` is within `bound`, else what was expected ("expected a number > 0").
std::string_view bound_violation(Bound bound, double value);

/// The value of `spec` in `params` as text: a shortest round-trip number, true/false, a sign-mode
/// name, or "unlimited" for an infinite limit.
std::string parameter_text(const ParameterSpec& spec, const Parameters& params);

/// The Markdown table docs/scenes.md carries between its parameter-table markers: key, default,
/// unit, accepted values and meaning, one row per parameter.
std::string parameter_table_markdown();

}  // namespace ptnsb
