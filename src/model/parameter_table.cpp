#include "ptnsb/model/parameter_table.hpp"

#include <cmath>
#include <type_traits>

#include "ptnsb/base/number_format.hpp"

namespace ptnsb {
namespace {

using P = Parameters;

// Defaults are not repeated here: they are Parameters' own initialisers.
constexpr ParameterSpec kTable[] = {
    {"T", &P::T, Bound::positive,
     "prescribed-time unit: observer by t0+T, avoidance by t0+2T, formation by t0+3T", "s"},
    {"h", &P::h, Bound::positive, "exponent of the scale function (3); the paper asks h > 1", "1"},
    {"alpha", &P::alpha, Bound::non_negative, "observer gain (5)", "1"},
    {"c", &P::c, Bound::non_negative, "observer constant gain (5)", "1/s"},
    {"gamma", &P::gamma, Bound::non_negative,
     "observer sign gain (5); must bound every component of u_L", "m/s"},
    {"c_io", &P::c_io, Bound::non_negative, "collision-avoidance constant gain (6)", "1/s"},
    {"k_io", &P::k_io, Bound::non_negative, "collision-avoidance prescribed-time gain (6), > 1",
     "1"},
    {"R", &P::R, Bound::positive, "activation radius of the collision-avoidance behaviour (6)",
     "m"},
    {"k_w", &P::k_w, Bound::non_negative,
     "disturbance-rejection gain of (6) and (7); must bound the norm of w_i", "m/s"},
    {"c_if", &P::c_if, Bound::non_negative, "formation constant gain (7)", "1/s"},
    {"k_if", &P::k_if, Bound::non_negative, "formation prescribed-time gain (7), > 1", "1"},
    {"sign_mode", &P::sign_mode, Bound::any,
     "how sign() is discretized: sign, implicit or boundary_layer (docs/implementation.md)"},
    {"boundary_layer", &P::boundary_layer, Bound::positive,
     "width of sat(x / width) for sign_mode: boundary_layer", "m"},
    {"avoidance", &P::avoidance, Bound::any,
     "false switches (6) off: only for showing that contacts are caught"},
    {"convergence_tolerance", &P::convergence_tolerance, Bound::non_negative,
     "a follower has converged when its formation error is within this; absent or 0: R / 10", "m",
     "R / 10"},
    {"neighbours", &P::neighbours, Bound::any,
     "which followers (6) avoids: nearest (the paper's rule) or all within R (docs/safety.md)"},
    {"safety", &P::safety, Bound::any,
     "the sampled-data safety layer: no pair closer than r_i + r_j + safety_margin after a step"},
    {"safety_margin", &P::safety_margin, Bound::positive,
     "metres beyond r_i + r_j that the safety layer keeps between centres", "m"},
    {"safety_gain", &P::safety_gain, Bound::unit_interval,
     "kappa: the share of a pair's gap to the margin it may close in one step", "1"},
    {"max_speed", &P::max_speed, Bound::positive_or_unlimited,
     "largest commanded speed in m/s (the disturbance adds up to k_w)", "m/s"},
    {"deadlock_window", &P::deadlock_window, Bound::positive,
     "seconds a follower may be held still away from its target before it is deadlocked", "s"},
    {"deadlock_speed", &P::deadlock_speed, Bound::non_negative,
     "m/s of net approach to its target, and of net motion, below which a held follower is stuck",
     "m/s"},
    {"deadlock_turn", &P::deadlock_turn, Bound::non_negative,
     "radians the deadlock rule turns the nominal velocity to the right, for one window", "rad"},
    {"liveness", &P::liveness, Bound::any,
     "while held, (6)'s zone yields and pairs share by priority, blockers moving aside "
     "(docs/liveness.md); false: symmetric shares and the full R"},
    {"yield_time", &P::yield_time, Bound::positive,
     "seconds for (6)'s zone to yield from R to r_i + r_j + safety_margin while held", "s"},
    {"wayfinding", &P::wayfinding, Bound::any,
     "when the segment to its target is blocked by an obstacle, (7) steers along a shortest way "
     "round the obstacles (docs/obstacles.md); false: (7) is the paper's everywhere"},
    {"controller", &P::controller, Bound::any,
     "the law: paper, or the baselines orca or cbf in place of it and the safety layer "
     "(docs/baselines.md)"},
    {"orca_time_horizon", &P::orca_time_horizon, Bound::positive,
     "ORCA's time horizon tau: no collision within tau, for neighbours and obstacles", "s"},
    {"cbf_gamma", &P::cbf_gamma, Bound::positive,
     "the CBF-QP's gain: -grad h . u <= cbf_gamma h^3, h = d_ij^2 - D_ij^2", "1/(m^4 s)"},
    {"robot", &P::robot, Bound::any,
     "what every follower is: point (velocity set directly), unicycle or diff_drive, steered by "
     "the point lookahead ahead of its axle (docs/robots.md); followers[i].robot overrides"},
    {"lookahead", &P::lookahead, Bound::positive,
     "l: how far ahead of the axle the controlled point q_i is, for unicycle and diff_drive", "m"},
    {"wheel_base", &P::wheel_base, Bound::positive, "b: a diff_drive robot's wheel separation",
     "m"},
    {"max_wheel_speed", &P::max_wheel_speed, Bound::positive_or_unlimited,
     "a diff_drive robot's wheel limit: abs(v) + abs(omega) b / 2 <= max_wheel_speed", "m/s"},
};

}  // namespace

std::span<const ParameterSpec> parameter_table() {
  return kTable;
}

const ParameterSpec* find_parameter(std::string_view name) {
  for (const ParameterSpec& spec : kTable) {
    if (spec.name == name) return &spec;
  }
  return nullptr;
}

std::string_view bound_violation(Bound bound, double value) {
  switch (bound) {
    case Bound::any:
      return std::isfinite(value) ? "" : "expected a finite number";
    case Bound::non_negative:
      return std::isfinite(value) && value >= 0 ? "" : "expected a number >= 0";
    case Bound::positive:
      return std::isfinite(value) && value > 0 ? "" : "expected a number > 0";
    case Bound::positive_or_unlimited:
      return value > 0 ? "" : "expected a number > 0 (absent means unlimited)";
    case Bound::unit_interval:
      return value > 0 && value <= 1 ? "" : "expected a number in (0, 1]";
  }
  return "expected a number";
}

std::string parameter_text(const ParameterSpec& spec, const Parameters& params) {
  return std::visit(
      [&](auto member) -> std::string {
        using Value = std::remove_cvref_t<decltype(params.*member)>;
        const Value value = params.*member;
        if constexpr (std::is_same_v<Value, double>) {
          return std::isinf(value) ? "unlimited" : format_number(value);
        } else if constexpr (std::is_same_v<Value, bool>) {
          return value ? "true" : "false";
        } else {
          return std::string(to_name<Value>(enum_names(Value{}), value));
        }
      },
      spec.member);
}

std::string parameter_table_markdown() {
  const Parameters defaults;
  std::string out = "| key | default | unit | accepts | meaning |\n|---|---|---|---|---|\n";
  for (const ParameterSpec& spec : kTable) {
    std::string accepts;
    if (std::holds_alternative<bool Parameters::*>(spec.member)) {
      accepts = "true, false";
    } else if (std::holds_alternative<SignMode Parameters::*>(spec.member)) {
      accepts = name_list<SignMode>(kSignModeNames);
    } else if (std::holds_alternative<NeighbourRule Parameters::*>(spec.member)) {
      accepts = name_list<NeighbourRule>(kNeighbourRuleNames);
    } else if (std::holds_alternative<ControllerKind Parameters::*>(spec.member)) {
      accepts = name_list<ControllerKind>(kControllerKindNames);
    } else if (std::holds_alternative<RobotModel Parameters::*>(spec.member)) {
      accepts = name_list<RobotModel>(kRobotModelNames);
    } else {
      accepts = spec.bound == Bound::any             ? "a finite number"
                : spec.bound == Bound::non_negative  ? ">= 0"
                : spec.bound == Bound::unit_interval ? "in (0, 1]"
                                                     : "> 0";
    }
    const std::string shown_default =
        spec.default_text.empty() ? parameter_text(spec, defaults) : std::string(spec.default_text);
    out += "| `" + std::string(spec.name) + "` | " + shown_default + " | " +
           (spec.unit.empty() ? std::string("-") : std::string(spec.unit)) + " | " + accepts +
           " | " + std::string(spec.doc) + " |\n";
  }
  return out;
}

}  // namespace ptnsb
