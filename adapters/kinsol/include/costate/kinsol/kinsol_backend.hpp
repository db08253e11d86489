// SUNDIALS KINSOL (6.4) as a backend: the discretised system (method.md sections 3, 4) as a KINSOL
// problem with a sparse CSC Jacobian (SUNSparseMatrix) and the KLU linear solver.
//
// Guarded traps of this version (docs/architecture.md "Toolchain facts"): KINSOL defaults to modified Newton (a Jacobian
// every 10 iterations) -> KINSetMaxSetupCalls(1), a fresh Jacobian every iteration; its default
// maximum Newton step 1000 ||u0 * u_scale|| is 0 from a zero start -> always set; the strings of
// KINGetReturnFlagName are malloc'ed -> freed. Scaling follows the default solver's scaled norm
// (method.md section 6): u_scale_i = 1 / w_i, w_i = max(threshold_i, |z0_i|); f_scale_i =
// 1 / max_j (|J_ij| w_j) from the first Jacobian (or 1), so ||f_scale F||_inf is the common scaled
// residual at the start.
//
//   costate::KinsolBackend kinsol;                      // or MakeBackend("kinsol")
//   if (!kinsol.Available(&why)) ...                     // built without SUNDIALS
//   kinsol.options().globalisation = costate::KinsolGlobalisation::kNone;
//   costate::SolveResult r = kinsol.Solve(system, &z);  // r.backend_code_name: "KIN_SUCCESS", ...
//
// The header does not include SUNDIALS: this class compiles (and reports itself unavailable,
// kinsol_backend_stub.cpp) when COSTATE_WITH_KINSOL is OFF.
#pragma once

#include <string>

#include "costate/registry/backend.hpp"

namespace costate {

enum class KinsolGlobalisation {
  kLineSearch,  // KIN_LINESEARCH (the default)
  kNone,        // KIN_NONE: full Newton steps
};
enum class KinsolFunctionScaling {
  // f_scale_i = 1 / max_j |J_ij| of the Jacobian at the start (the default). Measured on the
  // example models, it is the only choice with which the line search converged on all of them
  // (tests/adapters): the weighted variant below inherits the threshold weight 1e-6 of costates that
  // start at zero, which overweights the costate rows in KINSOL's merit function ||f_scale F||^2.
  kRowNorms,
  kRows,  // f_scale_i = 1 / max_j (|J_ij| w_j): the common scaled residual at the start
  kOne,   // f_scale = 1
};

struct KinsolOptions {
  // KINSetFuncNormTol: success when ||f_scale F||_inf <= this (with the default row norms: the
  // correction equation i alone asks of its most sensitive unknown, in the unknowns' units).
  double function_tolerance = 1e-13;
  // KINSetScaledStepTol: KINSOL stops (KIN_STEP_LT_STPTOL) when the relative step
  // max_i |du_i| / (|u_i| + w_i) is below this.
  double step_tolerance = 1e-15;
  // KIN_STEP_LT_STPTOL and KIN_LINESEARCH_NONCONV are reported as converged when the final scaled
  // residual (SolveResult::final_scaled_residual) is at most this: the iterate is a root to rounding
  // and only function_tolerance was below the rounding level of ||f_scale F||. Otherwise they are
  // NoProgress (stalled away from a root).
  double accept_residual = 1e-11;
  int max_iterations = 200;  // KINSetNumMaxIters
  // KINSetMaxSetupCalls: 1 is exact Newton (a Jacobian every iteration); KINSOL's own default 10
  // is modified Newton.
  int max_setup_calls = 1;
  // KINSetMaxNewtonStep in the u_scale-scaled 2-norm; 0: 1e30 max(sqrt(n), ||u_scale z0||_2),
  // i.e. no practical limit (KINSOL's default is 0 from a zero start, and a zero costate has the
  // weight of its threshold, so an O(1) first correction is already 1e6 in this norm).
  double max_newton_step = 0.0;
  int max_beta_fails = 10;  // KINSetMaxBetaFails: line-search beta-condition failures
  KinsolGlobalisation globalisation = KinsolGlobalisation::kLineSearch;
  KinsolFunctionScaling function_scaling = KinsolFunctionScaling::kRowNorms;
  // KINSOL's own information output (KINSetPrintLevel 0..3) to stdout; 0 here, the backend's
  // iteration lines go to SetLog's stream.
  int kinsol_print_level = 0;

  bool IsValid(std::string* why) const;
};

// The KINSOL flag of a return value, from our own table of every flag of kinsol.h (6.4):
// "KIN_SUCCESS", "KIN_LINESEARCH_NONCONV", ...; "KIN_UNKNOWN_FLAG" otherwise. Independent of
// SUNDIALS being built in (the backend itself keeps KINGetReturnFlagName's string).
const char* KinsolFlagName(int flag);
// Every flag of kinsol.h 6.4, for tests and documentation.
const std::vector<int>& KinsolFlags();
// Our status for a KINSOL flag before the backend refines it on what the flag alone cannot say:
// KIN_STEP_LT_STPTOL (Converged here) and KIN_LINESEARCH_NONCONV (NoProgress here) become
// Converged or NoProgress by KinsolOptions::accept_residual; KIN_LSETUP_FAIL (LinearSolverFailed
// here) becomes SingularJacobian when KLU says singular, EvaluationFailed when the Jacobian
// callback failed.
SolveStatus KinsolFlagToStatus(int flag);

class KinsolBackend final : public SolverBackend {
 public:
  KinsolBackend();
  ~KinsolBackend() override;

  const char* Name() const override { return "kinsol"; }
  std::string Description() const override;
  bool Available(std::string* reason = nullptr) const override;
  SolveResult DoSolve(NonlinearSystem& system, std::vector<double>* z) override;

  KinsolOptions& options() { return options_; }
  const KinsolOptions& options() const { return options_; }

 protected:
  bool ValidateOptions(std::string* why) const override { return options_.IsValid(why); }

 private:
  KinsolOptions options_;
};

}  // namespace costate
