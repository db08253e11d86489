// KINSOL (SUNDIALS 6.4) behind SolverBackend: exact Newton with a line search on the discretised
// necessary conditions (method.md sections 3, 4), KLU on the CSC Jacobian pattern.
#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <ostream>
#include <sstream>

#include "costate/kinsol/kinsol_backend.hpp"

namespace costate {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Format(double v, const char* format = "%.3e") {
  char buf[40];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// What the C callbacks share. Nothing in here may throw out of a callback.
struct CallbackData {
  NonlinearSystem* system = nullptr;
  const SparsePattern* pattern = nullptr;
  std::vector<double> values;      // Jacobian values in pattern order
  std::vector<double> fscale;      // for the iteration lines
  double evaluation_seconds = 0.0;
  int residual_evaluations = 0;
  int jacobian_evaluations = 0;
  // The last evaluation failure reported by the system (recoverable or not).
  EvalStatus last_failure;
  bool jacobian_failed = false;
  std::string errors;  // KINSOL's error messages (KINSetErrHandlerFn), one per line
  std::ostream* log = nullptr;
  int print_level = 0;
  Clock::time_point start;
};

// KINSysFn: 0 ok, >0 recoverable (KINSOL reduces the step and retries), <0 unrecoverable.
int ResidualCallback(N_Vector u, N_Vector fval, void* user_data) noexcept {
  auto* d = static_cast<CallbackData*>(user_data);
  try {
    const auto t0 = Clock::now();
    EvalStatus st = SafeResidual(*d->system, N_VGetArrayPointer(u), N_VGetArrayPointer(fval));
    d->evaluation_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    ++d->residual_evaluations;
    if (st.ok()) return 0;
    d->last_failure = st;
    return st.recoverable() ? 1 : -1;
  } catch (...) {
    return -1;
  }
}

// KINLsJacFn. KINLS zeroes the matrix (pattern included) before each call, so the pattern is
// written every time.
int JacobianCallback(N_Vector u, N_Vector fu, SUNMatrix J, void* user_data, N_Vector, N_Vector) noexcept {
  auto* d = static_cast<CallbackData*>(user_data);
  try {
    const auto t0 = Clock::now();
    EvalStatus st = SafeJacobian(*d->system, N_VGetArrayPointer(u), d->values.data());
    d->evaluation_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    if (!st.ok()) {
      d->last_failure = st;
      d->jacobian_failed = true;
      return st.recoverable() ? 1 : -1;
    }
    const SparsePattern& p = *d->pattern;
    sunindextype* col_ptr = SM_INDEXPTRS_S(J);
    sunindextype* rows = SM_INDEXVALS_S(J);
    double* data = SM_DATA_S(J);
    for (int j = 0; j <= p.cols; ++j) col_ptr[j] = static_cast<sunindextype>(p.col_ptr[j]);
    for (int e = 0; e < p.nnz(); ++e) {
      rows[e] = static_cast<sunindextype>(p.row_index[e]);
      data[e] = d->values[e];
    }
    if (d->log && d->print_level >= 1) {
      // One line per Newton iteration: the Jacobian is evaluated once per iteration (exact Newton).
      const double* f = N_VGetArrayPointer(fu);
      double fmax = 0.0;
      for (int i = 0; i < p.rows; ++i) fmax = std::max(fmax, std::fabs(f[i]) * d->fscale[i]);
      *d->log << "kinsol " << Format(d->jacobian_evaluations, "%5.0f") << "  ||fscale F||_inf " << Format(fmax)
              << "  residual evaluations " << d->residual_evaluations << "  "
              << Format(std::chrono::duration<double>(Clock::now() - d->start).count(), "%.3f") << " s\n";
    }
    ++d->jacobian_evaluations;
    return 0;
  } catch (...) {
    d->jacobian_failed = true;
    return -1;
  }
}

void ErrorHandler(int error_code, const char* module, const char* function, char* msg, void* user_data) noexcept {
  auto* d = static_cast<CallbackData*>(user_data);
  try {
    if (!d->errors.empty()) d->errors += "; ";
    d->errors += std::string(function ? function : "") + ": " + (msg ? msg : "") + " (" + KinsolFlagName(error_code) + ")";
    (void)module;
  } catch (...) {
  }
}

void InfoHandler(const char* module, const char* function, char* msg, void* user_data) noexcept {
  auto* d = static_cast<CallbackData*>(user_data);
  try {
    if (d->log) *d->log << "  [" << (module ? module : "") << " " << (function ? function : "") << "] " << (msg ? msg : "") << "\n";
  } catch (...) {
  }
}

// Owns every SUNDIALS object of one solve.
struct KinsolObjects {
  SUNContext context = nullptr;
  N_Vector u = nullptr, u_scale = nullptr, f_scale = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  void* memory = nullptr;
  ~KinsolObjects() {
    if (memory) KINFree(&memory);
    if (linear_solver) SUNLinSolFree(linear_solver);
    if (matrix) SUNMatDestroy(matrix);
    if (u) N_VDestroy(u);
    if (u_scale) N_VDestroy(u_scale);
    if (f_scale) N_VDestroy(f_scale);
    if (context) SUNContext_Free(&context);
  }
};

// KINSOL's own name of a flag. KINGetReturnFlagName (its string is malloc'ed: freed here) says
// "NONE" for flags it does not know (6.4 misses KIN_REPTD_SYSFUNC_ERR, KIN_FIRST_SYSFUNC_ERR and
// others); our table of kinsol.h fills those in.
std::string FlagName(int flag) {
  char* name = KINGetReturnFlagName(flag);
  std::string s = name ? name : "";
  std::free(name);
  if (s.empty() || s == "NONE") s = KinsolFlagName(flag);
  return s;
}

// The KINSOL objects for a solve from *z (which KINSOL iterates in directly), scaled by 1/w and
// data->fscale, and the options set; kConverged when all went well, else the status and *why.
SolveStatus CreateKinsol(const KinsolOptions& options, CallbackData* data, std::vector<double>* z, const std::vector<double>& w,
                         KinsolObjects* objects, double* max_step_out, std::string* why) {
  KinsolObjects& k = *objects;
  const int n = static_cast<int>(z->size());
  const SparsePattern& pattern = *data->pattern;
  auto check = [&](int flag, const char* call) -> bool {
    if (flag >= 0) return true;
    *why = std::string(call) + " failed with " + FlagName(flag) + (data->errors.empty() ? "" : ": " + data->errors);
    return false;
  };
  auto fail = [&](SolveStatus status, const char* message) {
    *why = message;
    return status;
  };
  if (SUNContext_Create(nullptr, &k.context) != 0 || !k.context) return fail(SolveStatus::kInternalError, "SUNContext_Create failed");
  k.u = N_VMake_Serial(n, z->data(), k.context);  // KINSOL iterates in *z directly
  k.u_scale = N_VNew_Serial(n, k.context);
  k.f_scale = N_VNew_Serial(n, k.context);
  k.matrix = SUNSparseMatrix(n, n, pattern.nnz(), CSC_MAT, k.context);
  if (!k.u || !k.u_scale || !k.f_scale || !k.matrix) return fail(SolveStatus::kInternalError, "out of memory for KINSOL vectors");
  k.linear_solver = SUNLinSol_KLU(k.u, k.matrix, k.context);
  k.memory = KINCreate(k.context);
  if (!k.linear_solver || !k.memory) return fail(SolveStatus::kInternalError, "SUNLinSol_KLU or KINCreate failed");
  double* us = N_VGetArrayPointer(k.u_scale);
  double* fs = N_VGetArrayPointer(k.f_scale);
  double scaled_start = 0.0;
  for (int i = 0; i < n; ++i) {
    us[i] = 1.0 / w[i];
    fs[i] = data->fscale[i];
    scaled_start += ((*z)[i] * us[i]) * ((*z)[i] * us[i]);
  }
  // KINSOL's default maximum step, 1000 ||u_scale u0||_2, is 0 from a zero start (docs/architecture.md "Toolchain facts").
  // Even a "large" multiple of sqrt(n) is too small here: a costate that starts at 0 has the
  // weight of its threshold (1e-6), so a first correction of O(1) is 1e6 in the scaled norm. The
  // line search is the globalisation, so the default is no practical limit.
  const double max_step = options.max_newton_step > 0.0
                              ? options.max_newton_step
                              : 1e30 * std::max(std::sqrt(static_cast<double>(n)), std::sqrt(scaled_start));
  *max_step_out = max_step;
  void* mem = k.memory;
  const bool ok = check(KINSetErrHandlerFn(mem, ErrorHandler, data), "KINSetErrHandlerFn") &&
                  check(KINSetInfoHandlerFn(mem, InfoHandler, data), "KINSetInfoHandlerFn") &&
                  check(KINInit(mem, ResidualCallback, k.u), "KINInit") &&
                  check(KINSetUserData(mem, data), "KINSetUserData") &&
                  check(KINSetLinearSolver(mem, k.linear_solver, k.matrix), "KINSetLinearSolver") &&
                  check(KINSetJacFn(mem, JacobianCallback), "KINSetJacFn") &&
                  // Exact Newton: a fresh Jacobian every iteration (KINSOL's default is 10).
                  check(KINSetMaxSetupCalls(mem, options.max_setup_calls), "KINSetMaxSetupCalls") &&
                  check(KINSetNumMaxIters(mem, options.max_iterations), "KINSetNumMaxIters") &&
                  check(KINSetFuncNormTol(mem, options.function_tolerance), "KINSetFuncNormTol") &&
                  check(KINSetScaledStepTol(mem, options.step_tolerance), "KINSetScaledStepTol") &&
                  check(KINSetMaxNewtonStep(mem, max_step), "KINSetMaxNewtonStep") &&
                  check(KINSetMaxBetaFails(mem, options.max_beta_fails), "KINSetMaxBetaFails") &&
                  check(KINSetPrintLevel(mem, options.kinsol_print_level), "KINSetPrintLevel");
  return ok ? SolveStatus::kConverged : SolveStatus::kInvalidInput;
}

// Our status and message for KINSOL's flag (KinsolFlagToStatus), refined where the flag alone does
// not decide: a stalled line search at a root, a singular Jacobian and its column, a callback failure.
std::pair<SolveStatus, std::string> Explain(int flag, const KinsolOptions& options, const CallbackData& data, const KinsolObjects& k,
                                            long last_linear_flag, const NonlinearSystem& system, double final_scaled_residual) {
  const int n = system.Size();
  SolveStatus status = KinsolFlagToStatus(flag);
  std::string message = FlagName(flag) + ": ";
  switch (flag) {
    case KIN_SUCCESS: message += "||fscale F||_inf <= " + Format(options.function_tolerance); break;
    case KIN_INITIAL_GUESS_OK: message += "the start point already satisfies the tolerance"; break;
    case KIN_STEP_LT_STPTOL:
    case KIN_WARNING:
    case KIN_LINESEARCH_NONCONV: {
      const char* what = flag == KIN_LINESEARCH_NONCONV ? "the line search found no sufficiently distinct iterate"
                                                        : "the scaled step fell below step_tolerance";
      if (final_scaled_residual <= options.accept_residual) {
        status = SolveStatus::kConverged;
        message += std::string(what) + " at a root: scaled residual " + Format(final_scaled_residual) +
                   " <= accept_residual (function_tolerance is below the rounding level)";
      } else {
        status = SolveStatus::kNoProgress;
        message += std::string(what) + " with the scaled residual at " + Format(final_scaled_residual) +
                   " (stalled)";
      }
      break;
    }
    case KIN_LSETUP_FAIL: {
      if (data.jacobian_failed) {
        status = SolveStatus::kEvaluationFailed;
        message += "the Jacobian could not be evaluated: " + data.last_failure.message;
        break;
      }
      const sun_klu_common* common = SUNLinSol_KLUGetCommon(k.linear_solver);
      if (common && common->status == KLU_SINGULAR) {
        status = SolveStatus::kSingularJacobian;
        const long column = static_cast<long>(common->singular_col);
        message += "KLU found the Jacobian singular";
        if (column >= 0 && column < n) message += ": no pivot for " + system.UnknownName(static_cast<int>(column)) +
                                                  " (column " + std::to_string(column) + ")";
        break;
      }
      message += "the linear solver setup failed (flag " + std::to_string(last_linear_flag) + ")";
      break;
    }
    case KIN_SYSFUNC_FAIL:
    case KIN_FIRST_SYSFUNC_ERR:
    case KIN_REPTD_SYSFUNC_ERR:
      message += data.last_failure.message.empty() ? data.errors : data.last_failure.message;
      break;
    default:
      message += data.errors.empty() ? std::string(Describe(status)) : data.errors;
      break;
  }
  return {status, message};
}

}  // namespace

bool KinsolBackend::Available(std::string* reason) const {
  if (reason) reason->clear();
  return true;
}

SolveResult KinsolBackend::DoSolve(NonlinearSystem& system, std::vector<double>* z) {
  const auto start = Clock::now();
  SolveResult result;
  result.backend = Name();
  result.initial_scaled_residual = result.final_scaled_residual = kNaN;
  auto finish = [&](SolveStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.timings.total = std::chrono::duration<double>(Clock::now() - start).count();
    result.timings.solver = std::max(0.0, result.timings.total - result.timings.evaluation);
    return result;
  };
  std::string why;
  const int n = system.Size();
  const SparsePattern& pattern = system.JacobianPattern();

  CallbackData data;
  data.system = &system;
  data.pattern = &pattern;
  data.values.assign(pattern.nnz(), 0.0);
  data.log = log_;
  data.print_level = print_level_;
  data.start = start;

  // Scaling (method.md section 6): w_i = max(threshold_i, |z0_i|), u_scale = 1/w; f_scale from the
  // row norms of the column-scaled Jacobian at the start, so ||f_scale F||_inf is the common
  // scaled residual there.
  std::vector<double> w;
  if (!ScalingWeights(system, z->data(), &w, &why)) return finish(SolveStatus::kInvalidInput, why);
  std::vector<double> f0(n);
  {
    const auto t0 = Clock::now();
    EvalStatus st = SafeResidual(system, z->data(), f0.data());
    if (st.ok()) st = SafeJacobian(system, z->data(), data.values.data());
    result.timings.evaluation += std::chrono::duration<double>(Clock::now() - t0).count();
    result.residual_evaluations = 1;
    result.jacobian_evaluations = 1;
    if (!st.ok())
      return finish(st.recoverable() ? SolveStatus::kNonFiniteResidual : SolveStatus::kEvaluationFailed,
                    "at the start point: " + st.message);
  }
  std::vector<double> row_scale;
  RowScales(pattern, data.values.data(), w, &row_scale);
  data.fscale.assign(n, 1.0);
  double initial = 0.0;
  for (int i = 0; i < n; ++i) {
    const double s = row_scale[i] > 0.0 ? row_scale[i] : 1.0;
    initial = std::max(initial, std::fabs(f0[i]) / s);
    if (options_.function_scaling == KinsolFunctionScaling::kRows) data.fscale[i] = 1.0 / s;

  }
  result.initial_scaled_residual = initial;
  if (options_.function_scaling == KinsolFunctionScaling::kRowNorms) {
    std::vector<double> unit(n, 1.0), norms;
    RowScales(pattern, data.values.data(), unit, &norms);
    for (int i = 0; i < n; ++i) data.fscale[i] = norms[i] > 0.0 ? 1.0 / norms[i] : 1.0;
  }

  KinsolObjects k;
  double max_step = 0.0;
  if (const SolveStatus st = CreateKinsol(options_, &data, z, w, &k, &max_step, &why); st != SolveStatus::kConverged)
    return finish(st, why);
  void* mem = k.memory;

  const int strategy = options_.globalisation == KinsolGlobalisation::kNone ? KIN_NONE : KIN_LINESEARCH;
  int flag = KIN_MEM_NULL;
  try {
    flag = KINSol(mem, k.u, strategy, k.u_scale, k.f_scale);
  } catch (...) {  // the callbacks never throw; this guards SUNDIALS' C++-unaware code paths
    flag = KIN_SYSFUNC_FAIL;
    data.last_failure = {-1, "an exception escaped KINSol"};
  }
  result.timings.evaluation += data.evaluation_seconds;

  long iterations = 0, function_evaluations = 0, backtracks = 0, beta_fails = 0, jacobian_evaluations = 0;
  double fnorm = kNaN, step_length = kNaN;
  KINGetNumNonlinSolvIters(mem, &iterations);
  KINGetNumFuncEvals(mem, &function_evaluations);
  KINGetNumBacktrackOps(mem, &backtracks);
  KINGetNumBetaCondFails(mem, &beta_fails);
  KINGetFuncNorm(mem, &fnorm);
  KINGetStepLength(mem, &step_length);
  KINGetNumJacEvals(mem, &jacobian_evaluations);
  long last_linear_flag = 0;
  KINGetLastLinFlag(mem, &last_linear_flag);

  result.backend_code = flag;
  result.backend_code_name = FlagName(flag);
  result.iterations = static_cast<int>(iterations);
  result.residual_evaluations += static_cast<int>(function_evaluations);
  result.jacobian_evaluations += static_cast<int>(jacobian_evaluations);
  std::string residual_why;
  result.final_scaled_residual = ScaledResidualAt(system, z->data(), &residual_why);
  result.details = {{"fnorm", fnorm},
                    {"step_length", step_length},
                    {"backtracks", static_cast<double>(backtracks)},
                    {"beta_condition_failures", static_cast<double>(beta_fails)},
                    {"max_newton_step", max_step},
                    {"last_linear_solver_flag", static_cast<double>(last_linear_flag)}};
  std::ostringstream report;
  report << "KINSOL " << result.backend_code_name << " (" << flag << "): " << iterations << " iterations, "
         << function_evaluations << " residual and " << jacobian_evaluations << " Jacobian evaluations, " << backtracks
         << " backtracks, " << beta_fails << " beta-condition failures\n"
         << "  ||fscale F||_2 " << Format(fnorm) << ", last scaled step " << Format(step_length) << ", max Newton step "
         << Format(max_step) << "\n"
         << "  strategy " << (strategy == KIN_NONE ? "KIN_NONE" : "KIN_LINESEARCH") << ", max setup calls "
         << options_.max_setup_calls << ", function scaling "
         << (options_.function_scaling == KinsolFunctionScaling::kRows       ? "rows"
             : options_.function_scaling == KinsolFunctionScaling::kRowNorms ? "row_norms" : "one")
         << "\n";
  if (!data.errors.empty()) report << "  KINSOL errors: " << data.errors << "\n";
  result.report = report.str();

  // Our status (KinsolFlagToStatus), refined where KINSOL's flag alone does not decide.
  const auto [status, message] = Explain(flag, options_, data, k, last_linear_flag, system, result.final_scaled_residual);
  if (print_level_ >= 1 && log_)
    *log_ << "kinsol: " << ToString(status) << " (" << result.backend_code_name << ") after " << iterations
          << " iterations, scaled residual " << Format(result.final_scaled_residual) << "\n";
  return finish(status, message);
}

}  // namespace costate
