// `check_model`: the verdict on the shipped scenes, and every check shown able to fail.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/io/check_report.hpp"
#include "test_support.hpp"

namespace ptnsb {
namespace {

std::vector<std::string> codes(const std::vector<Finding>& findings, Severity severity) {
  std::vector<std::string> out;
  for (const Finding& f : findings) {
    if (f.severity == severity) out.push_back(f.code);
  }
  return out;
}

TEST(Check, PaperSceneFlagsGammaOnly) {
  const CheckReport report = check_scene(testing::scene("paper"));
  EXPECT_EQ(codes(report.findings, Severity::warning),
            std::vector<std::string>{"gamma_below_leader_input"});
  EXPECT_TRUE(codes(report.findings, Severity::error).empty());
  EXPECT_EQ(verdict(report.findings), "warnings");
  EXPECT_DOUBLE_EQ(report.bounds.leader_input_x, 5);  // 5 sin(pi t / 3) reaches 5 at t = 1.5
  EXPECT_DOUBLE_EQ(report.bounds.leader_input_y, 5);  // 5 cos(pi t / 3) at t = 0
}

TEST(Check, CorrectedSceneIsClean) {
  const CheckReport report = check_scene(testing::scene("paper-corrected"));
  EXPECT_TRUE(codes(report.findings, Severity::warning).empty());
  EXPECT_TRUE(codes(report.findings, Severity::error).empty());
  // p1 and p2 start exactly R apart (docs/paper-reading.md, section 2): a note, not a violation.
  EXPECT_EQ(codes(report.findings, Severity::note), std::vector<std::string>{"starts_in_zone"});
}

TEST(Check, Lemma1OfTheChainIsReportedInJson) {
  const Model m = testing::scene("paper-corrected");
  const nlohmann::json j = check_report_json(m, check_scene(m));
  // Chain L -> 1 -> 2 -> 3 -> 4: H^T is upper bidiagonal with 1 on the diagonal, -1 above, so
  // (H^T)^-1 1 = (4, 3, 2, 1).
  EXPECT_EQ(j["lemma1"]["p_diagonal"], nlohmann::json({4.0, 3.0, 2.0, 1.0}));
  EXPECT_EQ(j["lemma1"]["q_eigenvalues"].size(), 4u);
  EXPECT_GT(j["lemma1"]["lambda_min_q"].get<double>(), 0);
  EXPECT_NEAR(j["lemma1"]["alpha_bound_paper"].get<double>(),
              4 / j["lemma1"]["lambda_max_q"].get<double>(), 1e-12);
  EXPECT_NEAR(j["lemma1"]["alpha_bound_usual"].get<double>(),
              4 / j["lemma1"]["lambda_min_q"].get<double>(), 1e-12);
  EXPECT_EQ(j["leader_input"]["sup_abs_x"], 5.0);
  EXPECT_EQ(j["leader_input"]["gamma"], 6.0);
  EXPECT_EQ(j["disturbance"]["sup_norm"], 1.0);
  EXPECT_EQ(j["verdict"], "notes");
  EXPECT_EQ(j["assumption1"]["holds"], true);
}

struct Violation {
  std::vector<Override> overrides;
  std::string code;
  Severity severity;
};

// Each check fires on a scene made to break it, and only then (the corrected scene is clean).
TEST(Check, EveryCheckCanFail) {
  const std::vector<Violation> cases = {
      {{{"graph.edges", "[[L, \"1\"], [\"1\", \"2\"], [\"4\", \"3\"], [\"3\", \"4\"]]"}},
       "assumption1_unreachable",
       Severity::warning},
      {{{"alpha", "0.3"}}, "alpha_below_paper_bound", Severity::warning},
      {{{"alpha", "1"}}, "alpha_below_usual_bound", Severity::warning},
      {{{"alpha", "0"}}, "alpha_not_positive", Severity::warning},
      {{{"gamma", "4.9"}}, "gamma_below_leader_input", Severity::warning},
      {{{"k_w", "0.9"}}, "k_w_below_disturbance", Severity::warning},
      {{{"h", "1"}}, "h_not_above_1", Severity::warning},
      {{{"k_io", "1"}}, "k_io_not_above_1", Severity::warning},
      {{{"k_if", "0.5"}}, "k_if_not_above_1", Severity::warning},
      {{{"c", "0"}}, "c_not_positive", Severity::warning},
      {{{"c_io", "0"}}, "c_io_not_positive", Severity::warning},
      {{{"c_if", "0"}}, "c_if_not_positive", Severity::warning},
      {{{"R", "0.2"}}, "R_not_above_rij", Severity::error},
      {{{"R", "1.5"}}, "R_not_below_offsets", Severity::warning},
      {{{"dt", "0.15"}}, "dt_exceeds_box2d_translation", Severity::warning},
      {{{"disturbance", "[\"sin(t)\", \"1/(t-2)\"]"}}, "formula_not_finite", Severity::error},
      {{{"leader.start", "[0, 1e300]"}}, "coordinate_too_large", Severity::error},
      {{{"max_speed", "0.3"}}, "speed_limit_misses_prescribed_time", Severity::warning},
      {{{"max_speed", "4.9"}}, "leader_faster_than_speed_limit", Severity::warning},
  };
  for (const Violation& v : cases) {
    const std::vector<Finding> findings =
        check_model(testing::scene("paper-corrected", v.overrides));
    const auto found = std::find_if(findings.begin(), findings.end(),
                                    [&](const Finding& f) { return f.code == v.code; });
    ASSERT_NE(found, findings.end()) << v.code;
    EXPECT_EQ(found->severity, v.severity) << v.code;
    EXPECT_FALSE(found->message.empty());
  }
}

// Targets closer than R: the offsets (+-1, 0), (0, +-1) are sqrt(2) apart four times and 2 apart
// twice, so R = 1.5 puts four pairs in each other's zone. The finding names the closest pair,
// counts them all, and says what the run will do: the liveness rule with the safety layer on,
// nothing with it off.
TEST(Check, TargetsCloserThanRAreCountedAndTheRunSaysWhatItDoes) {
  const CheckReport off = check_scene(testing::scene("paper-corrected", {{"R", "1.5"}}));
  EXPECT_EQ(off.offset_pairs_within_zone, 4);
  EXPECT_NEAR(off.min_offset_distance, std::sqrt(2.0), 1e-12);
  const auto message = [](const CheckReport& r) {
    for (const Finding& f : r.findings) {
      if (f.code == "R_not_below_offsets") return f.message;
    }
    return std::string("no R_not_below_offsets finding");
  };
  EXPECT_NE(message(off).find("4 pair(s) of targets within R in all"), std::string::npos)
      << message(off);
  EXPECT_NE(message(off).find("with the safety layer off nothing lets the zone yield"),
            std::string::npos)
      << message(off);
  const CheckReport on =
      check_scene(testing::scene("paper-corrected", {{"R", "1.5"}, {"safety", "true"}}));
  EXPECT_NE(message(on).find("the liveness rule lets the zone yield"), std::string::npos)
      << message(on);
  EXPECT_EQ(check_scene(testing::scene("paper-corrected", {{"R", "2.5"}})).offset_pairs_within_zone,
            6);
  EXPECT_EQ(check_scene(testing::scene("paper-corrected")).offset_pairs_within_zone, 0);
  const Model m = testing::scene("paper-corrected", {{"R", "1.5"}});
  EXPECT_EQ(check_report_json(m, off)["avoidance_zone"]["offset_pairs_within_radius"], 4);
}

// Under max_speed the command is saturated before Box2D moves the body: dt = 0.15 that would ask
// for more than 2 m in the first step without a limit is fine at 5 m/s (0.75 m per step).
TEST(Check, TheSpeedLimitBoundsTheFirstStepsMove) {
  auto has_translation_warning = [](std::vector<Override> overrides) {
    const std::vector<Finding> findings =
        check_model(testing::scene("paper-corrected", std::move(overrides)));
    return std::any_of(findings.begin(), findings.end(),
                       [](const Finding& f) { return f.code == "dt_exceeds_box2d_translation"; });
  };
  EXPECT_TRUE(has_translation_warning({{"dt", "0.15"}}));
  EXPECT_FALSE(has_translation_warning({{"dt", "0.15"}, {"max_speed", "5"}}));
  EXPECT_TRUE(has_translation_warning({{"dt", "0.15"}, {"max_speed", "14"}}));
}

// The run fuzzer's findings: values the loader accepts but that carry a command beyond float's
// range (a leader input of 4.4e54 m/s gave NaN positions on step 2). Each bound at it and past it.
TEST(Check, RadiiSpeedsAndDtStayWithinWhatBox2DCanRepresent) {
  const std::string one = R"(time: {dt: 0.01, duration: 0.02}
parameters: {gamma: 1, k_w: 1}
leader: {input: ["0", "0"]}
followers:
  - {start: [0, 0], offset: [1, 0], radius: 0.1}
graph: {type: chain}
)";
  auto errors = [&](std::vector<Override> overrides) {
    return codes(check_model(load_scene_text(one, "one.yaml", overrides)), Severity::error);
  };
  using Codes = std::vector<std::string>;
  EXPECT_EQ(errors({{"followers", "[{start: [0, 0], offset: [1, 0], radius: 1e6}]"}}), Codes{});
  EXPECT_EQ(errors({{"followers", "[{start: [0, 0], offset: [1, 0], radius: 1.000001e6}]"}}),
            Codes{"radius_too_large"});
  for (const char* key : {"gamma", "k_w"}) {
    EXPECT_EQ(errors({{key, "1e6"}}), Codes{}) << key;
    EXPECT_EQ(errors({{key, "1.000001e6"}}), Codes{"speed_too_large"}) << key;
  }
  EXPECT_EQ(errors({{"leader.input", "[\"1e6\", \"-1e6\"]"}, {"gamma", "1e6"}}), Codes{});
  EXPECT_EQ(errors({{"leader.input", "[\"0\", \"-1.000001e6\"]"}, {"gamma", "1e6"}}),
            Codes{"speed_too_large"});
  EXPECT_EQ(errors({{"disturbance", "[\"0.6e6\", \"0.8e6\"]"}, {"k_w", "1e6"}}), Codes{});
  EXPECT_EQ(errors({{"disturbance", "[\"0.6e6\", \"0.8000001e6\"]"}, {"k_w", "1e6"}}),
            Codes{"speed_too_large"});
  EXPECT_EQ(errors({{"dt", "1e-9"}, {"duration", "1e-8"}}), Codes{});
  EXPECT_EQ(errors({{"dt", "0.999e-9"}, {"duration", "1e-8"}}), Codes{"dt_out_of_range"});
  EXPECT_EQ(errors({{"dt", "1e6"}, {"duration", "1e7"}}), Codes{});
  EXPECT_EQ(errors({{"dt", "1.000001e6"}, {"duration", "1e7"}}), Codes{"dt_out_of_range"});
}

TEST(Check, NonFiniteFormulaIsNamedWithItsTimeAndFollower) {
  const std::vector<Finding> findings = check_model(
      testing::scene("paper-corrected", {{"disturbance", "[\"sin(t)\", \"sqrt(2.5-i)\"]"}}));
  ASSERT_FALSE(findings.empty());
  EXPECT_EQ(findings[0].code, "formula_not_finite");
  EXPECT_EQ(findings[0].message,
            "disturbance[1] 'sqrt(2.5-i)' gives NaN at t = 0 (step 0, follower '3'): expected a "
            "finite value at every sample time");
}

}  // namespace
}  // namespace ptnsb

namespace ptnsb {
namespace {

// The README shows `ptnsb check paper`; it must be what the program prints.
TEST(Check, ReadmeShowsTheRealOutputForThePaperScene) {
  std::ifstream in(PTNSB_SOURCE_DIR "/README.md");
  std::stringstream readme;
  readme << in.rdbuf();
  const Model m = load_scene("paper");
  EXPECT_NE(readme.str().find(check_report_text(m, check_scene(m))), std::string::npos);
}

}  // namespace
}  // namespace ptnsb
