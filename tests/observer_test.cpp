// The observer (5) alone, without Box2D: the estimate error at t0 + T is O(dt).
#include <gtest/gtest.h>

#include "ptnsb/controller/observer.hpp"
#include "ptnsb/controller/reference.hpp"
#include "test_support.hpp"

namespace ptnsb {
namespace {

// Runs only the observer to t0 + T and returns max_i |phat_i - p_L| there; with `until` > T, the
// largest error over [T, until].
double observer_error_at_T(const Model& model, double until = 0) {
  std::vector<Vec2> estimates, next(model.follower_count());
  for (const Follower& f : model.followers) estimates.push_back(f.initial_estimate);
  Vec2 leader = model.leader_start;
  const long steps = std::lround(model.params.T / model.dt);
  const long last = std::max(steps, std::lround(until / model.dt));
  double worst = 0;
  for (long k = 0; k < last; ++k) {
    if (k >= steps) {
      for (const Vec2& e : estimates) worst = std::max(worst, (e - leader).norm());
    }
    const double t = model.time_at(k);
    for (int i = 0; i < model.follower_count(); ++i) {
      next[i] = reference::observer_step(model, estimates, leader, i, t);
    }
    estimates.swap(next);
    leader += model.dt * Vec2((*model.leader_input.x)(t), (*model.leader_input.y)(t));
  }
  for (const Vec2& e : estimates) worst = std::max(worst, (e - leader).norm());
  return worst;
}

struct LeaderCase {
  const char* name;
  std::vector<Override> overrides;
};

void PrintTo(const LeaderCase& c, std::ostream* os) {
  *os << c.name;
}

class ObserverBand : public ::testing::TestWithParam<LeaderCase> {};

TEST_P(ObserverBand, ErrorAtTShrinksWithDt) {
  double previous = 0;
  for (double dt : {1e-3, 5e-4, 2.5e-4, 1.25e-4}) {
    std::vector<Override> o = GetParam().overrides;
    o.push_back({"time.dt", std::to_string(dt)});
    const double error = observer_error_at_T(testing::scene("paper-corrected", o));
    ASSERT_TRUE(std::isfinite(error));
    // Within a band proportional to dt: the sign() term moves an estimate by dt gamma per step.
    EXPECT_LT(error, 60 * dt) << "dt = " << dt;
    if (previous > 0) {
      EXPECT_LT(error, 0.75 * previous) << "dt = " << dt;
    }
    previous = error;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Leaders, ObserverBand,
    ::testing::Values(LeaderCase{"static",
                                 {{"leader.input", "[\"0\", \"0\"]"}, {"leader.start", "[3, -2]"}}},
                      LeaderCase{"moving", {}},
                      LeaderCase{"moving_implicit_sign", {{"sign_mode", "implicit"}}}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(Observer, StaticLeaderWithImplicitSignIsExactAtT) {
  const Model model = testing::scene(
      "paper-corrected",
      {{"leader.input", "[\"0\", \"0\"]"}, {"leader.start", "[3, -2]"}, {"sign_mode", "implicit"}});
  EXPECT_LT(observer_error_at_T(model), 1e-9);
}

TEST(Observer, GammaBelowTheLeaderInputLeavesAnError) {
  // The paper's gamma = 3 < 5: once a component of u_L exceeds 3 the estimates fall behind.
  EXPECT_GT(observer_error_at_T(testing::scene("paper"), 3.0), 0.1);
  EXPECT_LT(observer_error_at_T(testing::scene("paper-corrected"), 3.0), 0.06);
}

}  // namespace
}  // namespace ptnsb
