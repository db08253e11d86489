#include "costate/newton/newton_backend.hpp"

#include <chrono>
#include <cmath>

namespace costate {

NewtonBackend::NewtonBackend() {
  table_ = OptionTable("newton");
  NewtonOptions& o = options_;
  // The fields of NewtonOptions (newton_solver.hpp documents each default), by name.
  table_.AddDouble("tolerance", &o.tolerance, "converged when the scaled Newton correction is at most this");
  table_.AddInt("max_iterations", &o.max_iterations, "Newton iterations (Jacobian evaluations) before giving up");
  table_.AddDouble("lambda_min", &o.lambda_min, "smallest damping factor tried");
  table_.AddDouble("initial_damping", &o.initial_damping, "damping of the first trial (1e-2 for highly nonlinear problems)");
  table_.AddDouble("relaxed_acceptance", &o.relaxed_acceptance, "C of the acceptance test while far from the solution");
  table_.AddDouble("large_residual_threshold", &o.large_residual_threshold,
                   "above this relaxation measure the relaxed test applies");
  table_.AddChoice(
      "relaxation_measure", {"ScaledCorrection", "ScaledResidual"},
      [&o](const std::string& v) { FromString(v, &o.relaxation_measure); },
      [&o] { return std::string(ToString(o.relaxation_measure)); }, "what decides whether the iterate is far");
  table_.AddInt("relaxed_step_limit", &o.relaxed_step_limit, "consecutive steps accepted only thanks to C > 1");
  table_.AddBool("restricted", &o.restricted, "restricted monotonicity test theta <= C (1 - lambda/4)");
  table_.AddBool("retry_larger_step", &o.retry_larger_step, "retry once with a larger predicted step");
  table_.AddBool("bracket_damping", &o.bracket_damping,
                 "the larger-step retry bisects (in log lambda) between the accepted and the rejected step, up to 3 times");
  table_.AddBool("apply_final_correction", &o.apply_final_correction, "add the last simplified correction");
  table_.AddDouble("min_reduction", &o.min_reduction,
                   "a rejected trial shortens the step by at most this factor (0: min(mu', lambda/2))");
  table_.AddDouble("group_scaling", &o.group_scaling,
                   "scaling weights at least this fraction of the largest |z| of the unknown's state over the mesh");
  table_.AddDouble("roundoff_factor", &o.roundoff_factor,
                   "converged when no step passes but the correction is within this factor of the tolerance (round-off)");
  table_.AddChoice(
      "linear_solver", {"klu", "umfpack"}, [&o](const std::string& v) { FromString(v, &o.linear_solver); },
      [&o] { return std::string(ToString(o.linear_solver)); }, "sparse LU of the Newton matrix (method.md section 4)");
  table_.AddDouble("pivot_tolerance", &o.linear_solver_options.pivot_tolerance, "partial pivoting threshold of the LU");
  table_.AddChoice(
      "ordering", {"colamd", "amd"},
      [&o](const std::string& v) {
        o.linear_solver_options.ordering =
            v == "amd" ? LinearSolverOptions::Ordering::kAmd : LinearSolverOptions::Ordering::kColamd;
      },
      [&o] { return std::string(o.linear_solver_options.ordering == LinearSolverOptions::Ordering::kAmd ? "amd" : "colamd"); },
      "klu's fill-reducing column ordering (colamd: also for periodic laps; amd: KLU's own default)");
}

NewtonBackend::~NewtonBackend() = default;

std::string NewtonBackend::Description() const {
  return "affine-invariant damped Newton (NLEQ-ERR with the paper's relaxed test), KLU or UMFPACK";
}

bool NewtonBackend::Available(std::string* reason) const {
  if (reason) reason->clear();
  return true;
}

SolveStatus NewtonBackend::MapStatus(NewtonStatus status) {
  switch (status) {
    case NewtonStatus::kConverged: return SolveStatus::kConverged;
    case NewtonStatus::kIterationLimit: return SolveStatus::kIterationLimit;
    case NewtonStatus::kDampingTooSmall: return SolveStatus::kNoProgress;
    case NewtonStatus::kSingularJacobian: return SolveStatus::kSingularJacobian;
    case NewtonStatus::kNonFiniteResidual: return SolveStatus::kNonFiniteResidual;
    case NewtonStatus::kEvaluationFailed: return SolveStatus::kEvaluationFailed;
    case NewtonStatus::kLinearSolverFailed: return SolveStatus::kLinearSolverFailed;
    case NewtonStatus::kInvalidInput: return SolveStatus::kInvalidInput;
    case NewtonStatus::kInterrupted: return SolveStatus::kInterrupted;
    case NewtonStatus::kRootRejected: return SolveStatus::kRootRejected;
  }
  return SolveStatus::kInternalError;
}

SolveResult NewtonBackend::DoSolve(NonlinearSystem& system, std::vector<double>* z) {
  const auto start = std::chrono::steady_clock::now();
  SolveResult result;
  result.backend = Name();
  NewtonOptions options = options_;
  options.log = log_;
  options.print_level = log_ ? print_level_ : 0;
  options.check_root = false;  // SolverBackend::Solve checks the root once, for every backend
  try {
    if (!solver_) solver_ = std::make_unique<NewtonSolver>(options);
    else solver_->set_options(options);  // keeps the analysis unless the linear solver type changed
    last_ = solver_->Solve(system, z);
  } catch (const std::exception& e) {  // NewtonSolver turns outcomes into statuses; this is memory
    result.status = SolveStatus::kInternalError;
    result.message = e.what();
    return result;
  }
  result.status = MapStatus(last_.status);
  result.message = last_.message;
  result.backend_code = static_cast<int>(last_.status);
  result.backend_code_name = ToString(last_.status);
  result.iterations = last_.iterations;
  result.residual_evaluations = last_.residual_evaluations;
  result.jacobian_evaluations = last_.jacobian_evaluations;
  result.initial_scaled_residual = last_.initial_scaled_residual;
  // Measured like every other backend's (at the returned z, weights max(threshold, |z|)); the
  // Newton summary's own value is kept as a detail.
  result.final_scaled_residual = ScaledResidualAt(system, z->data());
  result.timings.evaluation = last_.timings.evaluation;
  result.details = {{"final_scaled_correction", last_.final_scaled_correction},
                    {"newton_final_scaled_residual", last_.final_scaled_residual},
                    {"rejected_trials", static_cast<double>(last_.rejected_trials)},
                    {"factorisation_seconds", last_.timings.factorisation},
                    {"linear_solve_seconds", last_.timings.solve}};
  result.report = last_.FullReport();
  result.timings.total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.timings.solver = std::max(0.0, result.timings.total - result.timings.evaluation);
  return result;
}

}  // namespace costate
