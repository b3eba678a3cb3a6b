#include "ptnsb/controller/cbf_qp.hpp"

#include <algorithm>
#include <cmath>

#include "base/thread_pool.hpp"
#include "ptnsb/controller/observer.hpp"

namespace ptnsb {

double cbf_range(double gamma, double D, double speed_bound, int movers) {
  // f(d) = gamma (d^2 - D^2)^3 - 2 movers S d is negative at D and has one root beyond it.
  const auto f = [&](double d) {
    const double h = d * d - D * D;
    return gamma * h * h * h - 2.0 * movers * speed_bound * d;
  };
  double lo = D, hi = std::max(2 * D, D + 1e-3);
  while (f(hi) <= 0 && hi < 1e6) hi *= 2;
  for (int k = 0; k < 200 && hi - lo > 1e-12 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0 ? hi : lo) = mid;
  }
  return hi;
}

CbfProgram cbf_program(const Model& model, const State& state, const NeighbourGrid& grid,
                       std::span<const Vec2> nominal, double speed_bound) {
  const Parameters& p = model.params;
  const int n = model.follower_count();
  const double gamma = p.cbf_gamma;
  const double pair_range =
      cbf_range(gamma, 2 * model.max_radius() + p.safety_margin, speed_bound, 2);
  const double obstacle_range =
      cbf_range(gamma, model.max_radius() + kPolygonSkin + p.safety_margin, speed_bound, 1);
  CbfProgram out;
  struct Entry {
    int row, i, j;  // j < 0: an obstacle row of follower i
    Vec2 gradient;  // -2 (p_i - p_j) for u_i (and its negative for u_j), or -2 d n
    double bound;   // gamma h^3
  };
  std::vector<Entry> entries;
  std::vector<int> slot(static_cast<std::size_t>(n), -1);
  auto take = [&](int i) {
    if (slot[i] < 0) {
      slot[i] = static_cast<int>(out.followers.size());
      out.followers.push_back(i);
    }
    return slot[i];
  };
  std::vector<std::pair<int, double>> near;
  for (int i = 0; i < n; ++i) {
    const Vec2& p_i = state.position[i];
    const double r_i = model.followers[i].extent();
    if (n > 1) {
      near.clear();
      grid.for_each_within(i, pair_range, [&](int j, double d) {
        if (j > i) near.emplace_back(j, d);
      });
      std::sort(near.begin(), near.end());  // by j: the rows' order does not depend on the grid's
      for (const auto& [j, d] : near) {
        const double D = r_i + model.followers[j].extent() + p.safety_margin;
        if (cbf_range(gamma, D, speed_bound, 2) < d) continue;
        const Vec2 e = p_i - state.position[j];
        const double h = e.squaredNorm() - D * D;
        take(i);
        take(j);
        entries.push_back({static_cast<int>(out.rows.size()), i, j, -2 * e, gamma * h * h * h});
        out.rows.push_back({i, j, -1});
      }
    }
    if (model.has_obstacles()) {
      model.obstacle_index.for_each_surface_near(
          model.obstacles, p_i, obstacle_range,
          [&](int k, ObstacleShape shape, const SurfacePoint& sp) {
            if (!(sp.distance <= obstacle_range)) return;
            const double D = obstacle_contact_distance(shape, r_i) + p.safety_margin;
            const double h = sp.distance * sp.distance - D * D;
            take(i);
            entries.push_back({static_cast<int>(out.rows.size()), i, -1,
                               -2 * sp.distance * sp.normal, gamma * h * h * h});
            out.rows.push_back({i, -1, k});
          });
    }
  }
  const auto variables = static_cast<Eigen::Index>(2 * out.followers.size());
  const auto barrier_rows = static_cast<Eigen::Index>(out.rows.size());
  const Eigen::Index rows = barrier_rows + variables;
  QpProblem& qp = out.qp;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(entries.size() * 4 + static_cast<std::size_t>(variables));
  qp.lower = Eigen::VectorXd::Constant(rows, -kInfinity);
  qp.upper = Eigen::VectorXd::Constant(rows, kInfinity);
  for (const Entry& e : entries) {
    const int a = slot[e.i];
    triplets.emplace_back(e.row, 2 * a, e.gradient.x());
    triplets.emplace_back(e.row, 2 * a + 1, e.gradient.y());
    if (e.j >= 0) {
      const int b = slot[e.j];
      triplets.emplace_back(e.row, 2 * b, -e.gradient.x());
      triplets.emplace_back(e.row, 2 * b + 1, -e.gradient.y());
    }
    qp.upper[e.row] = e.bound;
  }
  for (Eigen::Index k = 0; k < variables; ++k) triplets.emplace_back(barrier_rows + k, k, 1.0);
  for (Eigen::Index a = 0; a < variables / 2; ++a) {
    qp.disks.push_back({static_cast<int>(barrier_rows + 2 * a), speed_bound});
  }
  // Row keys: (i, j) for a pair, (i, N + k) for obstacle k, (i, N + K + c) for i's disk rows.
  const auto key = [&](int i, std::size_t c) {
    return (static_cast<std::uint64_t>(i) << 32) | static_cast<std::uint64_t>(c);
  };
  const std::size_t disk_base = static_cast<std::size_t>(n) + model.obstacles.size();
  out.keys.reserve(static_cast<std::size_t>(rows));
  for (const CbfProgram::Row& row : out.rows) {
    out.keys.push_back(key(row.i, row.j >= 0 ? static_cast<std::size_t>(row.j)
                                             : static_cast<std::size_t>(n + row.obstacle)));
  }
  for (int i : out.followers) {
    out.keys.push_back(key(i, disk_base));
    out.keys.push_back(key(i, disk_base + 1));
  }
  qp.A.resize(rows, variables);
  qp.A.setFromTriplets(triplets.begin(), triplets.end());
  qp.P.resize(variables, variables);
  qp.P.setIdentity();
  qp.P *= 2.0;  // sum |u_i - u_nom,i|^2 = 1/2 u^T (2 I) u - 2 u_nom^T u + const
  qp.q.resize(variables);
  for (std::size_t a = 0; a < out.followers.size(); ++a) {
    const Vec2& u = nominal[out.followers[a]];
    qp.q[static_cast<Eigen::Index>(2 * a)] = -2 * u.x();
    qp.q[static_cast<Eigen::Index>(2 * a + 1)] = -2 * u.y();
  }
  return out;
}

void cbf_commands(const Model& model, const State& state, const Vec2& leader_input,
                  ControllerWorkspace& workspace, std::span<FollowerCommand> out,
                  CbfWarmStart* warm) {
  const Parameters& p = model.params;
  const int n = model.follower_count();
  const double speed = baseline_speed_bound(model);
  const double gain = baseline_formation_gain(model, state);
  const double decay = observer_unit_decay(p, state.time, model.dt);
  if (n > 1) workspace.grid.build(state.position, p.R);
  const NeighbourGrid& grid = workspace.grid;
  std::vector<Vec2> nominal(static_cast<std::size_t>(n));
  auto block = [&](std::int64_t begin, std::int64_t end) {
    for (auto i = static_cast<int>(begin); i < static_cast<int>(end); ++i) {
      out[i] = FollowerCommand{};
      observe_for_baseline(model, state, grid, decay, i, out[i]);
      nominal[i] = preferred_velocity(model, state, leader_input, i, gain, speed);
      out[i].formation = nominal[i];
      out[i].input = nominal[i];
    }
  };
  for_each_follower(workspace.pool.get(), n, block);
  const CbfProgram program = cbf_program(model, state, grid, nominal, speed);
  if (warm != nullptr && warm->cbf_input.size() != static_cast<std::size_t>(n)) {
    warm->cbf_input = nominal;
  }
  if (program.followers.empty()) {
    if (warm != nullptr) {
      warm->cbf_duals.clear();
      warm->cbf_input = nominal;
    }
    return;
  }
  Eigen::VectorXd start(program.qp.q.size());
  Eigen::VectorXd duals = Eigen::VectorXd::Zero(program.qp.A.rows());
  for (std::size_t a = 0; a < program.followers.size(); ++a) {
    const int i = program.followers[a];
    start.segment<2>(static_cast<Eigen::Index>(2 * a)) =
        warm != nullptr ? warm->cbf_input[i] : nominal[i];
  }
  if (warm != nullptr) {
    const auto& last = warm->cbf_duals;
    for (std::size_t k = 0; k < program.keys.size(); ++k) {
      const auto it = std::lower_bound(
          last.begin(), last.end(), std::pair<std::uint64_t, double>(program.keys[k], -kInfinity));
      if (it != last.end() && it->first == program.keys[k])
        duals[static_cast<Eigen::Index>(k)] = it->second;
    }
  }
  QpSettings settings;
  if (warm != nullptr && warm->cbf_rho > 0) settings.rho = warm->cbf_rho;
  const QpResult result = solve_qp(program.qp, settings, start, duals);
  if (warm != nullptr) {
    warm->cbf_duals.clear();
    warm->cbf_rho = result.rho;
    for (std::size_t k = 0; k < program.keys.size(); ++k) {
      warm->cbf_duals.emplace_back(program.keys[k], result.y[static_cast<Eigen::Index>(k)]);
    }
    std::sort(warm->cbf_duals.begin(), warm->cbf_duals.end());
    warm->cbf_input = nominal;
    for (std::size_t a = 0; a < program.followers.size(); ++a) {
      warm->cbf_input[program.followers[a]] = result.x.segment<2>(static_cast<Eigen::Index>(2 * a));
    }
  }
  const auto barrier_rows = static_cast<Eigen::Index>(program.rows.size());
  const Eigen::VectorXd Ax = program.qp.A.topRows(barrier_rows) * result.x;
  double violation = 0;
  for (Eigen::Index k = 0; k < barrier_rows; ++k) {
    violation = std::max(violation, Ax[k] - program.qp.upper[k]);
  }
  for (std::size_t a = 0; a < program.followers.size(); ++a) {
    FollowerCommand& cmd = out[program.followers[a]];
    Vec2 u = result.x.segment<2>(static_cast<Eigen::Index>(2 * a));
    if (u.norm() > speed) u *= speed / u.norm();  // the solver's tolerance, not a real excess
    cmd.input = u;
    cmd.avoidance = u - cmd.formation;
    cmd.safety_changed = cmd.avoidance.norm() > 1e-9 * speed;
    cmd.safety_infeasible = !result.converged;
    cmd.safety_violation = result.converged ? 0.0 : violation;
  }
}

void CbfQpController::compute(const Model& model, const State& state,
                              ControllerWorkspace& workspace, std::span<FollowerCommand> out) {
  cbf_commands(model, state, state.leader_input, workspace, out, &warm_);
}

}  // namespace ptnsb
