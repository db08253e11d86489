// Ceres Solver (2.1) as a backend: F(Z) = 0 as the least-squares problem min 1/2 ||S F(Z)||^2
// (S the row scaling, 1/max_j |J_ij| of the Jacobian at the start by default).
//
// Structure (method.md section 4): one parameter block per node y_k and one for rho; one residual
// block per mesh interval (the 2n rows of Psi_k, touching y_k and y_{k+1}) and one for the
// boundary rows (touching y_0, y_N, rho). Analytic Jacobians: the system's sparse Jacobian is
// computed once per evaluation point (a ceres::EvaluationCallback keyed on the parameter values)
// and each block copies its rows. Levenberg-Marquardt with SPARSE_NORMAL_CHOLESKY on SuiteSparse.
//
// A least-squares solver may stop at a minimum of ||F|| that is not a root: a run Ceres calls
// CONVERGENCE is reported as SolveStatus::kLocalMinimum unless the final cost is at most
// max_final_cost_ratio times the initial cost (or a residual test below passed).
// Non-finite residuals make the cost function return false (Ceres shrinks the step), never crash.
//
// The header does not include Ceres (glog's CHECK collides with Catch2's): tests include this one.
//
//   costate::CeresBackend ceres;
//   ceres.options().max_iterations = 100;
//   costate::SolveResult r = ceres.Solve(system, &z);   // r.backend_code_name: "CONVERGENCE", ...
//   r.Detail("final_cost");
#pragma once

#include <string>

#include "costate/registry/backend.hpp"

namespace costate {

struct CeresOptions {
  int max_iterations = 200;  // Solver::Options::max_num_iterations
  // Solver::Options tolerances; tight defaults because the target is a root, not a fit: with
  // Ceres' defaults (1e-6, 1e-10, 1e-8) the run stops many digits short of Newton's answer.
  double function_tolerance = 1e-14;
  double gradient_tolerance = 1e-16;
  double parameter_tolerance = 1e-14;
  // Root test added to Ceres' own: stop (USER_SUCCESS) once ||S F||_2 <= this at an accepted
  // iterate; 0 disables it.
  double residual_tolerance = 1e-15;
  // CONVERGENCE counts as a root only when final_cost <= max_final_cost_ratio * initial_cost, the
  // root test above passed, or the final scaled residual (SolveResult::final_scaled_residual) is at
  // most accept_residual (a start that already was a root); otherwise SolveStatus::kLocalMinimum.
  double max_final_cost_ratio = 1e-16;
  double accept_residual = 1e-11;
  // Row scaling S of the residual from the Jacobian at the start: "row_norms" S_i = 1 / max_j |J_ij|
  // (the default, as KINSOL's function_scaling), "rows" S_i = 1 / max_j (|J_ij| w_j), or "one".
  std::string row_scaling = "row_norms";
  // "sparse_normal_cholesky" (SuiteSparse) or "dense_qr" (small systems, tests).
  std::string linear_solver = "sparse_normal_cholesky";
  // "levenberg_marquardt" or "dogleg".
  std::string trust_region_strategy = "levenberg_marquardt";
  double initial_trust_region_radius = 1e4;
  bool jacobi_scaling = true;  // Ceres' column scaling
  // Solver::Options::use_nonmonotonic_steps: accept steps that raise the cost for a while (helps in
  // the curved valleys of ||F||^2 that a monotone trust region crawls along). On by default: from
  // the guess of bryson_denham the monotone run crawls 3000 steps, the nonmonotone one takes 18.
  bool nonmonotonic_steps = true;
  // One residual block per equation and one parameter block per unknown, instead of the interval
  // structure (what a system other than a Discretisation gets anyway).
  bool scalar_blocks = false;

  bool IsValid(std::string* why) const;
};

// "CONVERGENCE", "NO_CONVERGENCE", "FAILURE", "USER_SUCCESS", "USER_FAILURE" for the values of
// ceres::TerminationType (0..4), "UNKNOWN" otherwise; and our status before the cost check.
const char* CeresTerminationName(int termination_type);
SolveStatus CeresTerminationToStatus(int termination_type);

class CeresBackend final : public SolverBackend {
 public:
  CeresBackend();
  ~CeresBackend() override;

  const char* Name() const override { return "ceres"; }
  std::string Description() const override;
  bool Available(std::string* reason = nullptr) const override;
  SolveResult DoSolve(NonlinearSystem& system, std::vector<double>* z) override;

  CeresOptions& options() { return options_; }
  const CeresOptions& options() const { return options_; }

 protected:
  bool ValidateOptions(std::string* why) const override { return options_.IsValid(why); }

 private:
  CeresOptions options_;
};

}  // namespace costate
