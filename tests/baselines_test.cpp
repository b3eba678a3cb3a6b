// The baselines' algorithms on their own (docs/baselines.md): ORCA's half-planes against hand
// computations, its linear program and 3-D fallback, the QP solver against known solutions and its
// KKT conditions, and the CBF-QP's program.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "ptnsb/controller/cbf_qp.hpp"
#include "ptnsb/controller/orca.hpp"
#include "ptnsb/controller/sparse_qp.hpp"
#include "ptnsb/safety/safe_velocity.hpp"
#include "ptnsb/scene/scene.hpp"

namespace ptnsb {
namespace {

constexpr double kTight = 1e-12;

TEST(OrcaHalfPlane, HeadOnIsTheRightLegHandComputed) {
  // A at the origin moving +x at 1, B at (2, 0) moving -x at 1, D = 0.5, tau = 2. The relative
  // velocity (2, 0) points at B: inside VO. w = v - p/tau = (1, 0) has w.p > 0: a leg, the right
  // one (det(p, w) = 0). Its direction is p turned clockwise by asin(D/|p|) = asin(1/4):
  // (sqrt(15)/4, -1/4); the outward normal n = (-1/4, -sqrt(15)/4); u = (v.dir) dir - v =
  // (-1/8, -sqrt(15)/8), |u| = |v| D/|p| = 1/2; v_A + u/2 has n.(v_A + u/2) = -1/4 + 1/4 = 0.
  const HalfPlane h = orca_half_plane(
      {.relative_position = {2, 0}, .relative_velocity = {2, 0}, .combined_radius = 0.5}, {1, 0},
      2.0, 0.01);
  EXPECT_NEAR(h.normal.x(), -0.25, kTight);
  EXPECT_NEAR(h.normal.y(), -std::sqrt(15.0) / 4, kTight);
  EXPECT_NEAR(h.offset, 0.0, kTight);
}

TEST(OrcaHalfPlane, SlowApproachIsTheCutOffDiskHandComputed) {
  // Both still, B at (2, 0), D = 0.5, tau = 2: the cut-off disk has centre (1, 0) and radius
  // 0.25, its closest point to v = 0 is (0.75, 0): u = (0.75, 0), n = (-1, 0), A takes half:
  // v_x <= 0.375.
  const HalfPlane h = orca_half_plane(
      {.relative_position = {2, 0}, .relative_velocity = {0, 0}, .combined_radius = 0.5}, {0, 0},
      2.0, 0.01);
  EXPECT_NEAR(h.normal.x(), -1, kTight);
  EXPECT_NEAR(h.normal.y(), 0, kTight);
  EXPECT_NEAR(h.offset, -0.375, kTight);
}

TEST(OrcaHalfPlane, OverlapSeparatesThePairWithinOneStep) {
  // Centres 0.4 apart with D = 0.5, both still, dt = 0.1: the cut-off is p/dt = (4, 0) with radius
  // D/dt = 5, u = (-1, 0): A moves away at >= 0.5 m/s, B too, so after dt they are 0.5 apart.
  const HalfPlane h = orca_half_plane(
      {.relative_position = {0.4, 0}, .relative_velocity = {0, 0}, .combined_radius = 0.5}, {0, 0},
      2.0, 0.1);
  EXPECT_NEAR(h.normal.x(), -1, kTight);
  EXPECT_NEAR(h.offset, 0.5, kTight);
}

TEST(OrcaHalfPlane, SidesMirrorAndResponsibilityIsShared) {
  // Both sides of a pair: mirrored normals, and the two shares of u add up to the whole change.
  const Vec2 p(1.3, 0.4), va(0.7, 0.1), vb(-0.6, 0.2);
  const double tau = 2, D = 0.3;
  const HalfPlane a = orca_half_plane(
      {.relative_position = p, .relative_velocity = va - vb, .combined_radius = D}, va, tau, 0.01);
  const HalfPlane b = orca_half_plane(
      {.relative_position = -p, .relative_velocity = vb - va, .combined_radius = D}, vb, tau, 0.01);
  EXPECT_NEAR((a.normal + b.normal).norm(), 0, kTight);
  // Taking each velocity to its own boundary gives a relative velocity on VO's boundary: the
  // relative velocity moved by u, |u| = (offset_a - n.va) + (offset_b - (-n).vb).
  const double share_a = a.offset - a.normal.dot(va), share_b = b.offset - b.normal.dot(vb);
  EXPECT_NEAR(share_a, share_b, kTight);
}

TEST(OrcaObstacle, HalfPlaneStopsAtTheSurfaceWithinTau) {
  const HalfPlane far = orca_obstacle_half_plane(1.1, {0, 1}, 0.1, 2.0, 0.01);
  EXPECT_NEAR(far.offset, -0.5, kTight);  // approach at most (1.1 - 0.1) / 2 m/s
  const HalfPlane inside = orca_obstacle_half_plane(0.05, {0, 1}, 0.1, 2.0, 0.01);
  EXPECT_NEAR(inside.offset, 5.0, kTight);  // out within one step
}

TEST(OrcaLinearProgram, ClosestPointInTheDiskAndHalfPlanes) {
  EXPECT_EQ(orca_linear_program({}, 0, {0.3, 0.4}, 2).velocity, Vec2(0.3, 0.4));
  const OrcaSolution capped = orca_linear_program({}, 0, {3, 4}, 2);
  EXPECT_NEAR((capped.velocity - Vec2(1.2, 1.6)).norm(), 0, kTight);
  const HalfPlane corner[] = {{{1, 0}, 1}, {{0, 1}, 1}};
  const OrcaSolution c = orca_linear_program(corner, 0, {0, 0}, 2);
  EXPECT_TRUE(c.feasible);
  EXPECT_NEAR((c.velocity - Vec2(1, 1)).norm(), 0, kTight);
}

TEST(OrcaLinearProgram, MatchesTheSafetyLayersExactSolverOnRandomPrograms) {
  // The same program (closest to the preferred velocity, half-planes, speed disk) solved by the
  // safety layer's independent solver: the answers agree when feasible; when not, both report a
  // least largest violation and ORCA's is not worse.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  int feasible = 0, infeasible = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<HalfPlane> h;
    const int count = 1 + trial % 8;
    for (int k = 0; k < count; ++k) {
      const Vec2 n = Vec2(unit(rng), unit(rng)).normalized();
      h.push_back({n, 1.5 * unit(rng)});
    }
    const Vec2 preferred(2 * unit(rng), 2 * unit(rng));
    const OrcaSolution orca = orca_linear_program(h, 0, preferred, 1.5);
    const SafeVelocity exact = solve_safe_velocity(h, preferred, 1.5);
    ASSERT_EQ(orca.feasible, exact.feasible) << "trial " << trial;
    EXPECT_LE(orca.velocity.norm(), 1.5 * (1 + 1e-9));
    if (exact.feasible) {
      ++feasible;
      EXPECT_NEAR((orca.velocity - exact.velocity).norm(), 0, 1e-7) << "trial " << trial;
    } else {
      ++infeasible;
      double worst = 0;
      for (const HalfPlane& k : h) worst = std::max(worst, k.offset - k.normal.dot(orca.velocity));
      EXPECT_NEAR(worst, orca.violation, 1e-9) << "trial " << trial;
      EXPECT_NEAR(orca.violation, exact.violation, 1e-7) << "trial " << trial;
    }
  }
  EXPECT_GT(feasible, 100);
  EXPECT_GT(infeasible, 100);
}

TEST(OrcaLinearProgram, FallbackMinimisesTheLargestViolationAndKeepsObstaclesHard) {
  // x >= 1 and x <= -1 cannot both hold: the least largest violation is 1, at x = 0.
  const HalfPlane opposed[] = {{{1, 0}, 1}, {{-1, 0}, 1}};
  const OrcaSolution s = orca_linear_program(opposed, 0, {0, 1}, 2);
  EXPECT_FALSE(s.feasible);
  EXPECT_NEAR(s.violation, 1, kTight);
  EXPECT_NEAR(s.velocity.x(), 0, kTight);
  // With x >= 1 an obstacle's (hard), the neighbour's x <= -1 takes all the violation: 2, at x = 1.
  const OrcaSolution hard = orca_linear_program(opposed, 1, {0, 1}, 2);
  EXPECT_FALSE(hard.feasible);
  EXPECT_NEAR(hard.velocity.x(), 1, kTight);
  EXPECT_NEAR(hard.violation, 2, kTight);
}

// The QP solver.

QpProblem separable(const std::vector<double>& target) {
  const auto n = static_cast<Eigen::Index>(target.size());
  QpProblem p;
  p.P.resize(n, n);
  p.P.setIdentity();
  p.P *= 2.0;
  p.q = -2 * Eigen::Map<const Eigen::VectorXd>(target.data(), n);
  return p;
}

TEST(SparseQp, ProjectionOntoAHalfPlaneAndADisk) {
  // min |x - (2, 2)|^2 s.t. x1 + x2 <= 1: (0.5, 0.5); then also |x| <= 0.5: (0.3536, 0.3536).
  QpProblem p = separable({2, 2});
  p.A.resize(1, 2);
  p.A.insert(0, 0) = 1;
  p.A.insert(0, 1) = 1;
  p.lower = Eigen::VectorXd::Constant(1, -kInfinity);
  p.upper = Eigen::VectorXd::Constant(1, 1.0);
  QpSettings tight;
  tight.eps_abs = tight.eps_rel = 1e-10;
  QpResult r = solve_qp(p, tight);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.x[0], 0.5, 1e-8);
  EXPECT_NEAR(r.x[1], 0.5, 1e-8);
  EXPECT_NEAR(r.y[0], 3.0, 1e-7);  // 2 (x - target) + y (1, 1) = 0
  QpProblem d = p;
  d.A.resize(3, 2);
  std::vector<Eigen::Triplet<double>> t = {{0, 0, 1}, {0, 1, 1}, {1, 0, 1}, {2, 1, 1}};
  d.A.setFromTriplets(t.begin(), t.end());
  d.lower = Eigen::VectorXd::Constant(3, -kInfinity);
  d.upper = Eigen::Vector3d(1, kInfinity, kInfinity);
  d.disks = {{1, 0.5}};
  r = solve_qp(d, tight);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.x[0], 0.5 / std::sqrt(2.0), 1e-8);
  EXPECT_NEAR(r.x[1], 0.5 / std::sqrt(2.0), 1e-8);
}

TEST(SparseQp, RandomProgramsMeetTheKktConditions) {
  // Random sparse programs with intervals and disks: stationarity P x + q + A^T y = 0, x
  // feasible, y in the normal cone (y_k >= 0 at an upper bound, <= 0 at a lower one, 0 strictly
  // inside; a disk's y along its point, 0 strictly inside).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1, 1);
  QpSettings tight;
  tight.eps_abs = tight.eps_rel = 1e-9;
  tight.max_iterations = 100000;
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 2 * (2 + trial % 5), rows = n / 2 + 3;
    std::vector<double> target;
    for (int k = 0; k < n; ++k) target.push_back(3 * unit(rng));
    QpProblem p = separable(target);
    std::vector<Eigen::Triplet<double>> t;
    for (int k = 0; k < rows; ++k) {
      for (int c = 0; c < 3; ++c) t.emplace_back(k, static_cast<int>(rng() % n), unit(rng));
    }
    for (int k = 0; k < n; ++k) t.emplace_back(rows + k, k, 1.0);
    p.A.resize(rows + n, n);
    p.A.setFromTriplets(t.begin(), t.end());
    p.lower = Eigen::VectorXd::Constant(rows + n, -kInfinity);
    p.upper = Eigen::VectorXd::Constant(rows + n, kInfinity);
    for (int k = 0; k < rows; ++k) p.upper[k] = 0.5 * unit(rng) + 0.6;  // x = 0 is feasible
    for (int b = 0; b < n / 2; ++b) p.disks.push_back({rows + 2 * b, 1.0});
    const QpResult r = solve_qp(p, tight);
    ASSERT_TRUE(r.converged) << "trial " << trial;
    const Eigen::VectorXd Ax = p.A * r.x;
    EXPECT_LT((p.P * r.x + p.q + p.A.transpose() * r.y).lpNorm<Eigen::Infinity>(), 1e-7);
    for (int k = 0; k < rows; ++k) {
      EXPECT_LE(Ax[k], p.upper[k] + 1e-7) << "trial " << trial << " row " << k;
      EXPECT_GE(r.y[k], -1e-7);
      EXPECT_LT(std::abs(r.y[k] * (Ax[k] - p.upper[k])), 1e-6);  // complementarity
    }
    for (const QpDisk& disk : p.disks) {
      const Eigen::Vector2d z = Ax.segment<2>(disk.first_row);
      const Eigen::Vector2d y = r.y.segment<2>(disk.first_row);
      EXPECT_LE(z.norm(), disk.radius + 1e-7);
      if (z.norm() < disk.radius - 1e-6) {
        EXPECT_LT(y.norm(), 1e-6);
      } else {
        EXPECT_GT(y.dot(z), -1e-7);  // y = lambda z, lambda >= 0
        EXPECT_LT(std::abs(y.x() * z.y() - y.y() * z.x()), 1e-6);
      }
    }
  }
}

// The CBF-QP.

Model two_followers_head_on() {
  return load_scene_text(R"(
name: head-on
time: {dt: 0.01, duration: 1}
parameters: {controller: cbf, max_speed: 2, safety_margin: 0.01}
leader: {start: [0, 0], input: ["0", "0"]}
followers:
  - {start: [-0.2, 0], offset: [1, 0], radius: 0.095}
  - {start: [0.2, 0], offset: [-1, 0], radius: 0.095}
graph: {edges: [[L, "1"], [L, "2"]]}
)",
                         "head-on.yaml");
}

TEST(CbfQp, RangeIsWhereTheConditionCanFirstBind) {
  const double gamma = 100, D = 0.21, S = 2;
  const double d = cbf_range(gamma, D, S, 2);
  const double h = d * d - D * D;
  EXPECT_NEAR(gamma * h * h * h, 4 * S * d, 1e-9);
  EXPECT_GT(cbf_range(gamma, 2 * D, S, 2), d);  // grows with D
}

TEST(CbfQp, HeadOnPairMeetsTheConditionHandComputed) {
  // p1 = (-0.2, 0), p2 = (0.2, 0), D = 0.2: h = 0.16 - 0.04 = 0.12, gamma h^3 = 0.1728; the
  // condition -2 (p1 - p2) . (u1 - u2) = 0.8 (u1x - u2x) <= 0.1728; nominal u1 = (2, 0),
  // u2 = (-2, 0) (each towards its target at the speed bound), so the QP splits the cut evenly:
  // u1x = -u2x = 0.108.
  const Model model = two_followers_head_on();
  State state = State::initial(model);
  const std::vector<Vec2> nominal = {{2, 0}, {-2, 0}};
  NeighbourGrid grid;
  grid.build(state.position, model.params.R);
  const CbfProgram program = cbf_program(model, state, grid, nominal, 2);
  ASSERT_EQ(program.rows.size(), 1u);
  EXPECT_NEAR(program.qp.upper[0], 100 * std::pow(0.12, 3), 1e-12);
  QpSettings tight;
  tight.eps_abs = tight.eps_rel = 1e-10;
  const QpResult r = solve_qp(program.qp, tight);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.x[0], 0.108, 1e-8);
  EXPECT_NEAR(r.x[1], 0, 1e-8);
  EXPECT_NEAR(r.x[2], -0.108, 1e-8);
  // KKT: 2 (u - u_nom) + y * grad = 0 with y = 2 (2 - 0.108) / 0.8.
  EXPECT_NEAR(r.y[0], 2 * (2 - 0.108) / 0.8, 1e-6);
}

TEST(CbfQp, CommandsStayInTheDiskAndMeetEveryCondition) {
  // A jittered block of 25 followers all heading to the centre: every condition within range holds
  // at the commands, to the solver's tolerance, and no command leaves the disk.
  std::string followers;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  for (int k = 0; k < 25; ++k) {
    const double x = 0.5 * (k % 5) - 1 + jitter(rng), y = 0.5 * (k / 5) - 1 + jitter(rng);
    followers += "  - {start: [" + std::to_string(x) + ", " + std::to_string(y) + "], offset: [" +
                 std::to_string(-x) + ", " + std::to_string(-y) + "]}\n";
  }
  const Model model = load_scene_text(
      "name: block\ntime: {dt: 0.01, duration: 1}\nparameters: {controller: cbf, max_speed: 2}\n"
      "leader: {start: [0, 0], input: [\"0\", \"0\"]}\nfollowers:\n" +
          followers + "generate:\n  graph: {type: star}\n",
      "block.yaml");
  const State state = State::initial(model);
  ControllerWorkspace workspace;
  std::vector<FollowerCommand> out(25);
  cbf_commands(model, state, Vec2::Zero(), workspace, out);
  const double D = 0.2 + model.params.safety_margin;
  int bound = 0;
  for (int i = 0; i < 25; ++i) {
    EXPECT_FALSE(out[i].safety_infeasible);
    EXPECT_LE(out[i].input.norm(), 2.0);
    for (int j = i + 1; j < 25; ++j) {
      const Vec2 e = state.position[i] - state.position[j];
      const double h = e.squaredNorm() - D * D;
      const double lhs = -2 * e.dot(out[i].input - out[j].input);
      EXPECT_LE(lhs, 100 * h * h * h + 1e-5) << i << ", " << j;
      if (lhs > 100 * h * h * h - 1e-4) ++bound;
    }
  }
  EXPECT_GT(bound, 0);  // the test is not vacuous: some condition binds
}

}  // namespace
}  // namespace ptnsb
