#pragma once
/// The paper's assumptions and parameter bounds, checked against a compiled model before a run.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "ptnsb/model/model.hpp"

namespace ptnsb {

enum class Severity {
  error,    ///< the run cannot be meaningful (refused)
  warning,  ///< outside the paper's assumptions: the theorem does not apply (run, but recorded)
  note,     ///< worth knowing, e.g. followers that start inside each other's zone
};
std::string_view to_string(Severity severity);

struct Finding {
  Severity severity = Severity::warning;
  std::string code;     ///< stable identifier, e.g. "gamma_below_leader_input"
  std::string message;  ///< one sentence that says what was found and what was expected
};

/// Lemma 1 for H = L + B: P = diag((H^T)^-1 1), Q = P H + H^T P, and the observer gain bounds.
struct Lemma1 {
  bool computed = false;  ///< false when H is singular (Assumption 1 fails) or N is too large
  std::string why_not;    ///< reason when not computed
  Eigen::VectorXd p;      ///< diagonal of P
  double lambda_max_P = 0, lambda_min_Q = 0, lambda_max_Q = 0;
  bool Q_positive_definite = false;
  double alpha_bound_paper = 0;  ///< lambda_max(P)/lambda_max(Q), as printed
  double alpha_bound_usual = 0;  ///< lambda_max(P)/lambda_min(Q), the usual form
};
/// Dense computation: done for N <= max_followers only.
Lemma1 compute_lemma1(const Model& model, int max_followers = 2000);

/// Sampled suprema over the run's sample times t0 + k dt (at most `max_samples` of them).
struct SampledBounds {
  double leader_input_x = 0, leader_input_y = 0;  ///< sup |u_L,x|, sup |u_L,y|
  double leader_speed = 0;                        ///< sup |u_L| (sigma_2)
  double disturbance = 0;                         ///< sup_i |w_i| (sigma_1)
  bool finite = true;                             ///< false if a formula gave NaN or infinity
};
SampledBounds sample_bounds(const Model& model, long max_samples = 200000);

/// Every check of the parameters against the paper's assumptions (see docs/checks.md).
std::vector<Finding> check_model(const Model& model);

}  // namespace ptnsb
