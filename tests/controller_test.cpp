// Scale functions (3), sampled gains, and the behaviours (6)-(8).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "ptnsb/controller/behaviours.hpp"
#include "ptnsb/controller/reference.hpp"
#include "ptnsb/controller/scale.hpp"
#include "ptnsb/controller/switching.hpp"

namespace ptnsb {
namespace {

TEST(Scale, EtaAndMuFollowTheirDefinitions) {
  Parameters p;  // t0 = 0, T = 1, h = 2
  for (int l = 1; l <= 3; ++l) {
    const double tau = p.prescribed_time(l);
    EXPECT_DOUBLE_EQ(reference::eta(p, l, p.t0), 1.0);
    EXPECT_DOUBLE_EQ(reference::eta(p, l, tau), 1.0);
    EXPECT_DOUBLE_EQ(reference::eta(p, l, tau + 5), 1.0);
    EXPECT_DOUBLE_EQ(reference::mu(p, l, tau), 0.0);
    EXPECT_GT(reference::eta(p, l, tau - 1e-6), 1e10);  // unbounded near the prescribed time
    for (double t : {0.0, 0.3 * tau, 0.9 * tau}) {
      EXPECT_DOUBLE_EQ(reference::mu(p, l, t), p.h / (tau - t));
      // mu = eta'/eta, by central differences
      const double step = 1e-6;
      const double derivative =
          (reference::eta(p, l, t + step) - reference::eta(p, l, t - step)) / (2 * step);
      EXPECT_NEAR(derivative / reference::eta(p, l, t), reference::mu(p, l, t),
                  1e-5 * reference::mu(p, l, t));
    }
  }
}

// Integrates e' = -(c + k mu_l) e over [t, t + dt] with many RK4 substeps.
double reference_decay(const Parameters& p, const PrescribedGain& g, double t, double dt) {
  const int n = 20000;
  const double h = dt / n;
  double e = 1;
  auto f = [&](double s, double x) { return -(g.c + g.k * reference::mu(p, g.l, s)) * x; };
  for (int k = 0; k < n; ++k) {
    const double s = t + k * h;
    const double k1 = f(s, e), k2 = f(s + h / 2, e + h / 2 * k1), k3 = f(s + h / 2, e + h / 2 * k2),
                 k4 = f(s + h, e + h * k3);
    e += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return e;
}

TEST(SampledGain, GivesTheExactDecayOverAStep) {
  Parameters p;
  const PrescribedGain g{4.2, 3, 2};  // the formation gain psi of (7) before a conflict
  for (double t : {0.0, 0.5, 1.5, 1.9}) {
    const double dt = 0.05;
    EXPECT_NEAR(g.decay(p, t, dt), reference_decay(p, g, t, dt), 1e-8) << "t = " << t;
  }
  EXPECT_EQ(g.decay(p, 1.95, 0.05), 0.0);  // the step that reaches t0 + 2T ends at zero
  EXPECT_EQ(g.decay(p, 1.97, 0.05), 0.0);  // also when it straddles it
  EXPECT_NEAR(g.decay(p, 2.0, 0.05), std::exp(-4.2 * 0.05), 1e-15);  // mu_2 = 0 afterwards
}

TEST(SampledGain, StaysBelowOneOverDtForEveryDt) {
  Parameters p;
  for (double dt : {1e-2, 1e-3, 1e-4, 1e-5}) {
    for (const PrescribedGain& g : {PrescribedGain{1.8, 2.5, 2}, PrescribedGain{4.2, 3, 3},
                                    PrescribedGain{13 * 1.3, 13, 1}}) {
      double worst = 0;
      const long steps = std::lround(4.0 / dt);
      for (long k = 0; k < steps; k += std::max(1L, steps / 20000)) {
        const double gain = g.sampled(p, static_cast<double>(k) * dt, dt);
        ASSERT_TRUE(std::isfinite(gain));
        ASSERT_GE(gain, 0.0);
        worst = std::max(worst, gain * dt);
      }
      // including the last steps before each tau, where mu is largest
      for (int l = 1; l <= 3; ++l) {
        for (int k = 1; k <= 50; ++k) {
          const double t = p.prescribed_time(l) - k * dt;
          worst = std::max(worst, g.sampled(p, t, dt) * dt);
        }
      }
      EXPECT_LE(worst, 1.0 + 1e-12) << "dt = " << dt;
    }
  }
}

TEST(SampledGain, ExplicitEulerOnMuDivergesWhereTheSampledGainDoesNot) {
  // The reason for the sampled gain: e+ = (1 - dt (c + k mu(t))) e explodes near tau.
  Parameters p;
  const PrescribedGain g{13 * 1.3, 13, 1};
  const double dt = 1e-3;
  double worst_euler = 0, worst_sampled = 0, sampled = 1;
  for (long k = 0; k < 1000; ++k) {
    const double t = static_cast<double>(k) * dt;
    worst_euler = std::max(worst_euler, std::abs(1 - dt * (g.c + g.k * reference::mu(p, 1, t))));
    const double factor = 1 - dt * g.sampled(p, t, dt);
    worst_sampled = std::max(worst_sampled, std::abs(factor));
    sampled *= factor;
  }
  EXPECT_GT(worst_euler, 10.0);  // one step amplifies the error more than tenfold
  EXPECT_LE(worst_sampled, 1.0);
  EXPECT_EQ(sampled, 0.0);  // and the sampled gain reaches zero at t0 + T
}

TEST(Avoidance, JacobianMatchesFiniteDifferences) {
  const double R = 0.5, r = 0.2;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> distance(r + 0.02, R - 0.01), angle(0, 2 * M_PI);
  const Vec2 other(0.3, -0.1);
  for (int k = 0; k < 200; ++k) {
    const double d = distance(rng), a = angle(rng);
    const Vec2 p = other + d * Vec2(std::cos(a), std::sin(a));
    const Eigen::RowVector2d J = reference::avoidance_jacobian(p, other, r, R);
    const double h = 1e-7 * (d - r);
    for (int c = 0; c < 2; ++c) {
      Vec2 plus = p, minus = p;
      plus[c] += h;
      minus[c] -= h;
      const double fd = (reference::avoidance_function((plus - other).norm(), r, R) -
                         reference::avoidance_function((minus - other).norm(), r, R)) /
                        (2 * h);
      EXPECT_NEAR(J[c], fd, 1e-5 * std::max(1.0, std::abs(fd))) << "d = " << d;
    }
  }
  EXPECT_EQ(reference::avoidance_jacobian(Vec2(1, 0), Vec2(0, 0), r, R).norm(),
            0.0);  // outside the zone
}

TEST(Avoidance, ProjectorIsTheNullSpaceOfTheJacobian) {
  Parameters p;
  const double r = 0.2;
  const Vec2 other(0, 0);
  for (double d : {0.21, 0.3, 0.45, 0.5}) {
    const Vec2 pos = d * Vec2(0.6, 0.8);
    const Eigen::RowVector2d J = reference::avoidance_jacobian(pos, other, r, p.R);
    const AvoidanceVelocity v = avoidance_velocity(
        p, {.distance = d, .direction = pos / d, .contact_distance = r, .gain = 3.0, .dt = 1e-3});
    EXPECT_TRUE(v.conflict);
    EXPECT_LT((J * v.projector).norm(), 1e-12 * J.norm()) << "d = " << d;
    // J (I - J^+ J) = 0 also with the paper's own J^+ = J^T (J J^T)^-1
    const Eigen::Vector2d J_pinv = J.transpose() / J.squaredNorm();
    EXPECT_LT((J * (Mat2::Identity() - J_pinv * J)).norm(), 1e-12 * J.norm());
  }
}

TEST(Avoidance, OverflowFreeFormEqualsThePaperFormula) {
  Parameters p;
  const double r = 0.2, gain = 2.7, dt = 1e-3;
  const Vec2 other(0, 0);
  for (double d : {0.25, 0.3, 0.4, 0.49}) {
    const Vec2 pos = d * Vec2(1, 0);
    const Eigen::RowVector2d J = reference::avoidance_jacobian(pos, other, r, p.R);
    const double f_tilde = p.R - reference::avoidance_function(d, r, p.R);
    const Eigen::Vector2d J_pinv = J.transpose() / J.squaredNorm();
    const double sign = static_cast<double>((f_tilde > 0) - (f_tilde < 0));
    const Vec2 paper = J_pinv * gain * f_tilde + p.k_w * sign * J.transpose() / J.norm();
    const Vec2 ours =
        avoidance_velocity(
            p, {.distance = d, .direction = pos / d, .contact_distance = r, .gain = gain, .dt = dt})
            .velocity;
    EXPECT_NEAR((paper - ours).norm(), 0.0, 1e-10 * paper.norm()) << "d = " << d;
    EXPECT_GT(ours.x(), 0.0);  // pushes away from the neighbour
  }
}

TEST(Avoidance, ComposedInputIsFiniteEverywhere) {
  for (SignMode mode : {SignMode::sign, SignMode::implicit, SignMode::boundary_layer}) {
    Parameters p;
    p.sign_mode = mode;
    const double r = 0.2;
    const Vec2 formation(3.0, -1.0);
    for (double d : {0.0, 1e-9, 0.1, 0.2 - 1e-15, 0.2, std::nextafter(0.2, 1.0), 0.2 + 1e-12,
                     0.2 + 1e-6, 0.2001, 0.35, 0.5, 0.5 + 1e-12, 2.0}) {
      const Vec2 direction = d > 0 ? Vec2(0.6, 0.8) : Vec2(1, 0);
      for (double gain : {1.8, 1e3, 1e9}) {
        const AvoidanceVelocity v = avoidance_velocity(p, {.distance = d,
                                                           .direction = direction,
                                                           .contact_distance = r,
                                                           .gain = gain,
                                                           .dt = 1e-3});
        const Vec2 u = compose(v, formation);
        EXPECT_TRUE(u.allFinite()) << "d = " << d << " gain = " << gain;
        EXPECT_EQ(v.contact, d <= r) << "d = " << d;
        EXPECT_EQ(v.conflict, d <= p.R) << "d = " << d;
      }
    }
  }
}

TEST(Switching, ModesBehaveAsDocumented) {
  EXPECT_EQ(switching(SignMode::sign, 0.3, 0.0, 1.0, 0.1), 1.0);
  EXPECT_EQ(switching(SignMode::sign, -2.0, 0.0, 1.0, 0.1), -1.0);
  EXPECT_EQ(switching(SignMode::sign, 0.0, 5.0, 1.0, 0.1), 0.0);
  // implicit: lands on zero when the step can reach it
  EXPECT_DOUBLE_EQ(switching(SignMode::implicit, 1.0, 0.02, 0.04, 0.1), 0.5);
  EXPECT_EQ(switching(SignMode::implicit, 1.0, 0.2, 0.04, 0.1), 1.0);
  EXPECT_DOUBLE_EQ(switching(SignMode::boundary_layer, 0.05, 9.0, 1.0, 0.1), 0.5);
  EXPECT_EQ(switching(SignMode::boundary_layer, -5.0, 9.0, 1.0, 0.1), -1.0);
}

TEST(Switching, TheBranchFreeClampIsStdClampBitForBit) {
  // unit_clamp() replaces std::clamp(v, -1, 1) in (5)-(7): the same bits for every value, the
  // signed zeros, the bounds and their neighbours, the infinities and NaN included.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> values = {0.0,
                                -0.0,
                                1.0,
                                -1.0,
                                inf,
                                -inf,
                                0.5,
                                -0.5,
                                1e300,
                                -1e-300,
                                std::nextafter(1.0, 2.0),
                                std::nextafter(1.0, 0.0),
                                std::nextafter(-1.0, -2.0),
                                std::nextafter(-1.0, 0.0)};
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> spread(-3, 3);
  for (int k = 0; k < 1000; ++k) values.push_back(spread(random));
  // Read at run time: the compiler folds a constant NaN through _mm_max_sd by its own rule.
  volatile double stored_nan = std::numeric_limits<double>::quiet_NaN();
  const double nan = stored_nan;
  values.push_back(nan);
  values.push_back(-nan);
  const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  for (const double v : values) {
    EXPECT_EQ(bits(unit_clamp(v)), bits(std::clamp(v, -1.0, 1.0))) << v;
  }
}

TEST(Formation, DriveTheErrorByTheSampledGain) {
  // With J_io = 0 and no disturbance, one step of (7) multiplies the error by 1 - dt psi, up to the
  // k_w sign term.
  Parameters p;
  p.sign_mode = SignMode::implicit;
  const double dt = 1e-3, gain = PrescribedGain{p.c_if, p.k_if, 2}.sampled(p, 0.5, dt);
  const Vec2 error(0.4, -0.7), rate(1.0, 2.0);
  const Vec2 v = formation_velocity(p, error, rate, gain, dt);
  // next error = error + dt * rate - dt * v  (target moves by dt * rate, the follower by dt * v)
  const Vec2 next = error + dt * rate - dt * v;
  const Vec2 expected = (1 - dt * gain) * error - dt * p.k_w * Vec2(1, -1);
  EXPECT_NEAR((next - expected).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace ptnsb
