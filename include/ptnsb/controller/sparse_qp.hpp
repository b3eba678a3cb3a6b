#pragma once
/// A small convex QP solver for the CBF-QP baseline: the operator-splitting method of OSQP
/// (Stellato, Banjac, Goulart, Bemporad, Boyd, "OSQP: an operator splitting solver for quadratic
/// programs", 2020), ADMM with one sparse LDL^T factorisation of the KKT-reduced matrix
/// P + sigma I + rho A^T A (Eigen's SimplicialLDLT), extended, as conic ADMM solvers are, with
/// disks among the constraint sets:
///
///   minimise 1/2 x^T P x + q^T x   subject to   A x = z,  z in C,
///
/// C the product of intervals [lower_k, upper_k] (one per row) and of disks |(z_k, z_k+1)| <= s
/// over the pairs of rows listed in `disks`. Dual y: the KKT conditions are P x + q + A^T y = 0,
/// A x in C, y in the normal cone of C at A x.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

namespace ptnsb {

/// One disk of C: rows first_row and first_row + 1 of A x lie within `radius` of the origin.
struct QpDisk {
  int first_row = 0;
  double radius = 0;
};

/// The problem. P must be symmetric positive semi-definite (the full matrix, both triangles).
struct QpProblem {
  Eigen::SparseMatrix<double> P;
  Eigen::VectorXd q;
  Eigen::SparseMatrix<double> A;  ///< m x n
  Eigen::VectorXd lower, upper;   ///< m each; +-infinity allowed; ignored on disk rows
  std::vector<QpDisk> disks;      ///< disjoint, in rows of A
};

/// OSQP's settings, with its defaults where they exist.
struct QpSettings {
  double rho = 0.1;     ///< the penalty, adapted (OSQP's rule) every adapt_interval
  double sigma = 1e-6;  ///< the proximal term on x
  double alpha = 1.6;   ///< over-relaxation in (0, 2)
  double eps_abs = 1e-6, eps_rel = 1e-6;
  int max_iterations = 4000;
  int adapt_interval = 25;
};

/// What solve_qp returns.
struct QpResult {
  Eigen::VectorXd x, y, z;
  int iterations = 0;
  bool converged = false;      ///< both residuals within the tolerances
  double primal_residual = 0;  ///< |A x - z|_inf
  double dual_residual = 0;    ///< |P x + q + A^T y|_inf
  int factorisations = 0;
  double rho = 0;  ///< the penalty at the end (a warm start's QpSettings::rho)
};

/// Solves `problem` from x0 (and y0, both may be empty: zero). Throws std::invalid_argument on
/// mismatched sizes and std::runtime_error if the factorisation fails (P not PSD).
QpResult solve_qp(const QpProblem& problem, const QpSettings& settings = {},
                  const Eigen::VectorXd& x0 = {}, const Eigen::VectorXd& y0 = {});

/// The projection onto C of `problem` (intervals and disks).
Eigen::VectorXd project_onto_constraints(const QpProblem& problem, const Eigen::VectorXd& v);

}  // namespace ptnsb
