#include "ptnsb/controller/sparse_qp.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ptnsb {
namespace {

double inf_norm(const Eigen::VectorXd& v) {
  return v.size() == 0 ? 0.0 : v.lpNorm<Eigen::Infinity>();
}

}  // namespace

Eigen::VectorXd project_onto_constraints(const QpProblem& problem, const Eigen::VectorXd& v) {
  Eigen::VectorXd out = v.cwiseMax(problem.lower).cwiseMin(problem.upper);
  for (const QpDisk& disk : problem.disks) {
    const Eigen::Vector2d w(v[disk.first_row], v[disk.first_row + 1]);
    const double norm = w.norm();
    const Eigen::Vector2d projected =
        norm > disk.radius ? Eigen::Vector2d(w * (disk.radius / norm)) : w;
    out[disk.first_row] = projected.x();
    out[disk.first_row + 1] = projected.y();
  }
  return out;
}

QpResult solve_qp(const QpProblem& problem, const QpSettings& settings, const Eigen::VectorXd& x0,
                  const Eigen::VectorXd& y0) {
  const Eigen::Index n = problem.q.size(), m = problem.A.rows();
  if (problem.P.rows() != n || problem.P.cols() != n || problem.A.cols() != n ||
      problem.lower.size() != m || problem.upper.size() != m ||
      (x0.size() != 0 && x0.size() != n) || (y0.size() != 0 && y0.size() != m)) {
    throw std::invalid_argument(
        "solve_qp: expected P n x n, q n, A m x n, lower and upper m, x0 n "
        "and y0 m (or empty), with n = " +
        std::to_string(n) + ", m = " + std::to_string(m));
  }
  for (const QpDisk& disk : problem.disks) {
    if (disk.first_row < 0 || disk.first_row + 1 >= m) {
      throw std::invalid_argument("solve_qp: a disk's rows " + std::to_string(disk.first_row) +
                                  ", +1 are outside A's " + std::to_string(m) + " rows");
    }
  }
  QpResult r;
  r.x = x0.size() == n ? x0 : Eigen::VectorXd::Zero(n);
  r.y = y0.size() == m ? y0 : Eigen::VectorXd::Zero(m);
  r.z = project_onto_constraints(problem, problem.A * r.x);

  const Eigen::SparseMatrix<double> At = problem.A.transpose();
  const Eigen::SparseMatrix<double> AtA = At * problem.A;
  Eigen::SparseMatrix<double> identity(n, n);
  identity.setIdentity();
  double rho = settings.rho;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  auto factorise = [&] {
    const Eigen::SparseMatrix<double> K = problem.P + settings.sigma * identity + rho * AtA;
    if (r.factorisations == 0) ldlt.analyzePattern(K);
    ldlt.factorize(K);
    if (ldlt.info() != Eigen::Success) {
      throw std::runtime_error(
          "solve_qp: the LDL^T factorisation failed (is P positive "
          "semi-definite?)");
    }
    ++r.factorisations;
  };
  factorise();

  const double alpha = settings.alpha;
  Eigen::VectorXd x_tilde(n), z_tilde(m), z_previous(m), Ax(m), Px(n), Aty(n);
  for (r.iterations = 1; r.iterations <= settings.max_iterations; ++r.iterations) {
    // OSQP's Algorithm 1: the x-update by the reduced KKT system, z by projection, y by ascent.
    x_tilde = ldlt.solve(settings.sigma * r.x - problem.q + At * (rho * r.z - r.y));
    z_tilde = problem.A * x_tilde;
    r.x = alpha * x_tilde + (1 - alpha) * r.x;
    z_previous = r.z;
    const Eigen::VectorXd relaxed = alpha * z_tilde + (1 - alpha) * z_previous;
    r.z = project_onto_constraints(problem, relaxed + r.y / rho);
    r.y += rho * (relaxed - r.z);

    const bool check = r.iterations % 5 == 0 || r.iterations == settings.max_iterations;
    if (!check) continue;
    Ax = problem.A * r.x;
    Px = problem.P * r.x;
    Aty = At * r.y;
    r.primal_residual = inf_norm(Ax - r.z);
    r.dual_residual = inf_norm(Px + problem.q + Aty);
    const double primal_scale = std::max(inf_norm(Ax), inf_norm(r.z));
    const double dual_scale = std::max({inf_norm(Px), inf_norm(Aty), inf_norm(problem.q)});
    if (r.primal_residual <= settings.eps_abs + settings.eps_rel * primal_scale &&
        r.dual_residual <= settings.eps_abs + settings.eps_rel * dual_scale) {
      r.converged = true;
      r.rho = rho;
      return r;
    }
    if (settings.adapt_interval > 0 && r.iterations % settings.adapt_interval == 0) {
      // OSQP's rule: rho times the square root of the ratio of the scaled residuals, applied when
      // it changes rho by more than 5 times.
      const double ratio =
          std::sqrt((r.primal_residual / std::max(primal_scale, 1e-30)) /
                    std::max(r.dual_residual / std::max(dual_scale, 1e-30), 1e-30));
      const double next = std::clamp(rho * ratio, 1e-6, 1e6);
      if (next > 5 * rho || next < rho / 5) {
        rho = next;
        factorise();
      }
    }
  }
  r.iterations = settings.max_iterations;
  r.rho = rho;
  return r;
}

}  // namespace ptnsb
