// Options, flag names and the flag -> status map of the KINSOL backend: compiled whether SUNDIALS
// is built in or not (kinsol_backend.cpp or kinsol_backend_stub.cpp supplies Solve).
#include <cmath>

#include "costate/kinsol/kinsol_backend.hpp"

namespace costate {

// Every return flag of kinsol.h (SUNDIALS 6.4) with our status (X-macro: one list, two uses).
#define COSTATE_KINSOL_FLAG_LIST(X)                                      \
  X(KIN_SUCCESS, 0, kConverged)                                         \
  X(KIN_INITIAL_GUESS_OK, 1, kConverged)                                \
  X(KIN_STEP_LT_STPTOL, 2, kConverged) /* refined on the residual */    \
  X(KIN_WARNING, 99, kConverged)       /* refined on the residual */    \
  X(KIN_MEM_NULL, -1, kInternalError)                                   \
  X(KIN_ILL_INPUT, -2, kInvalidInput)                                   \
  X(KIN_NO_MALLOC, -3, kInternalError)                                  \
  X(KIN_MEM_FAIL, -4, kInternalError)                                   \
  X(KIN_LINESEARCH_NONCONV, -5, kNoProgress) /* refined on the residual */ \
  X(KIN_MAXITER_REACHED, -6, kIterationLimit)                           \
  X(KIN_MXNEWT_5X_EXCEEDED, -7, kDiverging)                             \
  X(KIN_LINESEARCH_BCFAIL, -8, kNoProgress)                             \
  X(KIN_LINSOLV_NO_RECOVERY, -9, kLinearSolverFailed)                   \
  X(KIN_LINIT_FAIL, -10, kLinearSolverFailed)                           \
  X(KIN_LSETUP_FAIL, -11, kLinearSolverFailed) /* refined: singular? */ \
  X(KIN_LSOLVE_FAIL, -12, kLinearSolverFailed)                          \
  X(KIN_SYSFUNC_FAIL, -13, kEvaluationFailed)                           \
  X(KIN_FIRST_SYSFUNC_ERR, -14, kNonFiniteResidual)                     \
  X(KIN_REPTD_SYSFUNC_ERR, -15, kEvaluationFailed)                      \
  X(KIN_VECTOROP_ERR, -16, kInternalError)                              \
  X(KIN_CONTEXT_ERR, -17, kInternalError)

const char* KinsolFlagName(int flag) {
  switch (flag) {
#define COSTATE_X(name, value, status) \
  case value: return #name;
    COSTATE_KINSOL_FLAG_LIST(COSTATE_X)
#undef COSTATE_X
  }
  return "KIN_UNKNOWN_FLAG";
}

const std::vector<int>& KinsolFlags() {
  static const std::vector<int> flags = {
#define COSTATE_X(name, value, status) value,
      COSTATE_KINSOL_FLAG_LIST(COSTATE_X)
#undef COSTATE_X
  };
  return flags;
}

SolveStatus KinsolFlagToStatus(int flag) {
  switch (flag) {
#define COSTATE_X(name, value, status) \
  case value: return SolveStatus::status;
    COSTATE_KINSOL_FLAG_LIST(COSTATE_X)
#undef COSTATE_X
  }
  return SolveStatus::kInternalError;
}

bool KinsolOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& text) {
    if (why) *why = text;
    return false;
  };
  if (!(function_tolerance > 0.0) || !std::isfinite(function_tolerance))
    return fail("function_tolerance must be positive, got " + std::to_string(function_tolerance));
  if (!(step_tolerance > 0.0) || !std::isfinite(step_tolerance))
    return fail("step_tolerance must be positive, got " + std::to_string(step_tolerance));
  if (!(accept_residual >= 0.0)) return fail("accept_residual must be non-negative");
  if (max_iterations < 1) return fail("max_iterations must be at least 1, got " + std::to_string(max_iterations));
  if (max_setup_calls < 1) return fail("max_setup_calls must be at least 1, got " + std::to_string(max_setup_calls));
  if (!(max_newton_step >= 0.0) || !std::isfinite(max_newton_step))
    return fail("max_newton_step must be non-negative (0: automatic)");
  if (max_beta_fails < 1) return fail("max_beta_fails must be at least 1");
  if (kinsol_print_level < 0 || kinsol_print_level > 3) return fail("kinsol_print_level must be 0..3");
  return true;
}

KinsolBackend::KinsolBackend() {
  table_ = OptionTable("kinsol");
  KinsolOptions& o = options_;
  table_.AddDouble("function_tolerance", &o.function_tolerance, "KINSetFuncNormTol: success when ||fscale F||_inf <= this");
  table_.AddDouble("step_tolerance", &o.step_tolerance, "KINSetScaledStepTol: stop when the relative step is below this");
  table_.AddDouble("accept_residual", &o.accept_residual,
                   "KIN_STEP_LT_STPTOL or KIN_LINESEARCH_NONCONV count as converged at a scaled residual <= this");
  table_.AddInt("max_iterations", &o.max_iterations, "KINSetNumMaxIters");
  table_.AddInt("max_setup_calls", &o.max_setup_calls, "KINSetMaxSetupCalls: 1 = exact Newton, 10 = KINSOL's modified Newton");
  table_.AddDouble("max_newton_step", &o.max_newton_step, "KINSetMaxNewtonStep (scaled 2-norm); 0 = automatic, no practical limit");
  table_.AddInt("max_beta_fails", &o.max_beta_fails, "KINSetMaxBetaFails");
  table_.AddChoice(
      "globalisation", {"linesearch", "none"},
      [&o](const std::string& v) { o.globalisation = v == "none" ? KinsolGlobalisation::kNone : KinsolGlobalisation::kLineSearch; },
      [&o] { return std::string(o.globalisation == KinsolGlobalisation::kNone ? "none" : "linesearch"); },
      "KIN_LINESEARCH or KIN_NONE (full Newton steps)");
  table_.AddChoice(
      "function_scaling", {"row_norms", "rows", "one"},
      [&o](const std::string& v) {
        o.function_scaling = v == "one" ? KinsolFunctionScaling::kOne
                             : v == "row_norms" ? KinsolFunctionScaling::kRowNorms : KinsolFunctionScaling::kRows;
      },
      [&o] {
        return std::string(o.function_scaling == KinsolFunctionScaling::kOne        ? "one"
                           : o.function_scaling == KinsolFunctionScaling::kRowNorms ? "row_norms" : "rows");
      },
      "fscale: 1 / row norms of the first Jacobian, the same weighted by the scaling weights, or 1");
  table_.AddInt("kinsol_print_level", &o.kinsol_print_level, "KINSetPrintLevel 0..3 (KINSOL's own output, stdout)");
}

KinsolBackend::~KinsolBackend() = default;

std::string KinsolBackend::Description() const {
  return "SUNDIALS KINSOL: exact Newton with line search, sparse KLU";
}

}  // namespace costate
