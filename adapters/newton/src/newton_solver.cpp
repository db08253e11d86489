#include "costate/newton/newton_solver.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <ostream>
#include <sstream>

namespace costate {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

bool EqualsIgnoringCase(const std::string& a, const char* b) {
  size_t i = 0;
  for (; i < a.size() && b[i] != '\0'; ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  }
  return i == a.size() && b[i] == '\0';
}

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Adds the time spent in its scope to *accumulator.
class ScopedTimer {
 public:
  explicit ScopedTimer(double* accumulator) : accumulator_(accumulator), start_(Clock::now()) {}
  ~ScopedTimer() { *accumulator_ += SecondsSince(start_); }

 private:
  double* accumulator_;
  Clock::time_point start_;
};

// ||v|| = sqrt(mean((v_i / w_i)^2)), method.md section 6.
double ScaledNorm(const std::vector<double>& v, const std::vector<double>& w) {
  if (v.empty()) return 0.0;
  double sum = 0.0;
  for (size_t i = 0; i < v.size(); ++i) {
    const double r = v[i] / w[i];
    sum += r * r;
  }
  return std::sqrt(sum / static_cast<double>(v.size()));
}

// ||a - alpha b||
double ScaledNormOfDifference(const std::vector<double>& a, double alpha, const std::vector<double>& b,
                              const std::vector<double>& w) {
  if (a.empty()) return 0.0;
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double r = (a[i] - alpha * b[i]) / w[i];
    sum += r * r;
  }
  return std::sqrt(sum / static_cast<double>(a.size()));
}

bool AllFinite(const std::vector<double>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

std::string FormatDouble(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

// Names from the system, shielded: a naming callback must not turn a report into a crash.
std::string SafeUnknownName(const NonlinearSystem& system, int i) {
  try {
    return system.UnknownName(i);
  } catch (...) {
    return "unknown " + std::to_string(i);
  }
}
std::string SafeEquationName(const NonlinearSystem& system, int i) {
  try {
    return system.EquationName(i);
  } catch (...) {
    return "equation " + std::to_string(i);
  }
}

enum class Evaluation { kOk, kRecoverable, kFatal };

// F(z) into f. Non-finite values the system did not flag count as recoverable failures and are named.
Evaluation EvaluateResidual(NonlinearSystem& system, const std::vector<double>& z, std::vector<double>* f,
                            std::string* message) {
  EvalStatus status;
  try {
    status = system.Residual(z.data(), f->data());
  } catch (const std::exception& e) {
    *message = std::string("NonlinearSystem::Residual threw: ") + e.what();
    return Evaluation::kFatal;
  } catch (...) {
    *message = "NonlinearSystem::Residual threw an unknown exception";
    return Evaluation::kFatal;
  }
  if (status.code < 0) {
    *message = status.message.empty() ? "residual evaluation failed (code " + std::to_string(status.code) + ")"
                                      : status.message;
    return Evaluation::kFatal;
  }
  if (status.code > 0) {
    *message = status.message.empty() ? "residual evaluation failed (code " + std::to_string(status.code) + ")"
                                      : status.message;
    return Evaluation::kRecoverable;
  }
  for (size_t i = 0; i < f->size(); ++i) {
    if (!std::isfinite((*f)[i])) {
      *message = "residual of " + SafeEquationName(system, static_cast<int>(i)) + " (row " +
                 std::to_string(i) + ") is " + FormatDouble((*f)[i]);
      return Evaluation::kRecoverable;
    }
  }
  return Evaluation::kOk;
}

Evaluation EvaluateJacobian(NonlinearSystem& system, const SparsePattern& pattern,
                            const std::vector<double>& z, std::vector<double>* values, std::string* message) {
  EvalStatus status;
  try {
    status = system.Jacobian(z.data(), values->data());
  } catch (const std::exception& e) {
    *message = std::string("NonlinearSystem::Jacobian threw: ") + e.what();
    return Evaluation::kFatal;
  } catch (...) {
    *message = "NonlinearSystem::Jacobian threw an unknown exception";
    return Evaluation::kFatal;
  }
  if (status.code != 0) {
    *message = status.message.empty() ? "Jacobian evaluation failed (code " + std::to_string(status.code) + ")"
                                      : status.message;
    return status.code < 0 ? Evaluation::kFatal : Evaluation::kRecoverable;
  }
  for (int j = 0; j < pattern.cols; ++j) {
    for (int p = pattern.col_ptr[j]; p < pattern.col_ptr[j + 1]; ++p) {
      if (!std::isfinite((*values)[p])) {
        const int i = pattern.row_index[p];
        *message = "Jacobian entry d(" + SafeEquationName(system, i) + ")/d(" + SafeUnknownName(system, j) +
                   ") is " + FormatDouble((*values)[p]);
        return Evaluation::kRecoverable;
      }
    }
  }
  return Evaluation::kOk;
}

// max_i |F_i| / max_j (|J_ij| w_j): see NewtonSummary::final_scaled_residual.
double ScaledResidual(const std::vector<double>& f, const std::vector<double>& row_scale) {
  double worst = 0.0;
  for (size_t i = 0; i < f.size(); ++i) {
    const double s = row_scale[i] > 0.0 ? row_scale[i] : 1.0;
    worst = std::max(worst, std::fabs(f[i]) / s);
  }
  return worst;
}

void ComputeRowScale(const SparsePattern& pattern, const std::vector<double>& values,
                     const std::vector<double>& w, std::vector<double>* row_scale) {
  std::fill(row_scale->begin(), row_scale->end(), 0.0);
  for (int j = 0; j < pattern.cols; ++j) {
    for (int p = pattern.col_ptr[j]; p < pattern.col_ptr[j + 1]; ++p) {
      double& s = (*row_scale)[pattern.row_index[p]];
      s = std::max(s, std::fabs(values[p]) * w[j]);
    }
  }
}

bool SamePattern(const SparsePattern& a, const SparsePattern& b) {
  return a.rows == b.rows && a.cols == b.cols && a.col_ptr == b.col_ptr && a.row_index == b.row_index;
}

void PrintHeader(std::ostream& out) {
  out << "iter    residual  correction  simplified    damping  contraction  trials     time[s]\n";
}

void PrintRow(std::ostream& out, const NewtonIterationRecord& r) {
  char line[160];
  std::snprintf(line, sizeof line, "%4d  %10.3e  %10.3e  %10.3e  %9.3e  %11.3e  %6d  %10.3e\n", r.iteration,
                r.scaled_residual, r.correction, r.simplified_correction, r.damping, r.contraction, r.trials,
                r.time);
  out << line;
}

void PrintTrial(std::ostream& out, double lambda, double theta, double bound, double mu_prime,
                const char* verdict, const std::string& where = "") {
  char line[160];
  std::snprintf(line, sizeof line, "      trial lambda %9.3e  theta %10.3e  bound %10.3e  mu' %10.3e  %s",
                lambda, theta, bound, mu_prime, verdict);
  out << line << (where.empty() ? "" : "  (" + where + ")") << "\n";
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Enums

const char* ToString(NewtonStatus status) {
  switch (status) {
#define COSTATE_X(name, meaning) \
  case NewtonStatus::k##name:    \
    return #name;
    COSTATE_NEWTON_STATUS_LIST(COSTATE_X)
#undef COSTATE_X
  }
  return "Unknown";
}

const char* Describe(NewtonStatus status) {
  switch (status) {
#define COSTATE_X(name, meaning) \
  case NewtonStatus::k##name:    \
    return meaning;
    COSTATE_NEWTON_STATUS_LIST(COSTATE_X)
#undef COSTATE_X
  }
  return "unknown status";
}

bool FromString(const std::string& name, NewtonStatus* status) {
#define COSTATE_X(value, meaning)        \
  if (EqualsIgnoringCase(name, #value)) { \
    *status = NewtonStatus::k##value;    \
    return true;                         \
  }
  COSTATE_NEWTON_STATUS_LIST(COSTATE_X)
#undef COSTATE_X
  return false;
}

const char* ToString(RelaxationMeasure measure) {
  switch (measure) {
    case RelaxationMeasure::kScaledResidual: return "ScaledResidual";
    case RelaxationMeasure::kScaledCorrection: return "ScaledCorrection";
  }
  return "Unknown";
}

bool FromString(const std::string& name, RelaxationMeasure* measure) {
  for (RelaxationMeasure m : {RelaxationMeasure::kScaledCorrection, RelaxationMeasure::kScaledResidual}) {
    if (EqualsIgnoringCase(name, ToString(m))) {
      *measure = m;
      return true;
    }
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// Options

bool NewtonOptions::IsValid(std::string* why) const {
  std::ostringstream out;
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) {
    out << "NewtonOptions::tolerance must be positive, got " << tolerance;
  } else if (max_iterations < 1) {
    out << "NewtonOptions::max_iterations must be at least 1, got " << max_iterations;
  } else if (!(min_reduction >= 0.0 && min_reduction < 0.5)) {
    out << "NewtonOptions::min_reduction must be in [0, 0.5), got " << min_reduction;
  } else if (!(group_scaling >= 0.0 && group_scaling <= 1.0)) {
    out << "NewtonOptions::group_scaling must be in [0, 1], got " << group_scaling;
  } else if (!(roundoff_factor >= 0.0)) {
    out << "NewtonOptions::roundoff_factor must be non-negative, got " << roundoff_factor;
  } else if (!(lambda_min > 0.0 && lambda_min <= 1.0)) {
    out << "NewtonOptions::lambda_min must be in (0, 1], got " << lambda_min;
  } else if (!(initial_damping >= lambda_min && initial_damping <= 1.0)) {
    out << "NewtonOptions::initial_damping must be in [lambda_min, 1], got " << initial_damping;
  } else if (!(relaxed_acceptance >= 1.0) || !std::isfinite(relaxed_acceptance)) {
    out << "NewtonOptions::relaxed_acceptance must be at least 1, got " << relaxed_acceptance;
  } else if (!(large_residual_threshold >= 0.0)) {
    out << "NewtonOptions::large_residual_threshold must be non-negative, got " << large_residual_threshold;
  } else if (relaxed_step_limit < 0) {
    out << "NewtonOptions::relaxed_step_limit must be non-negative, got " << relaxed_step_limit;
  } else if (print_level < 0 || print_level > 2) {
    out << "NewtonOptions::print_level must be 0, 1 or 2, got " << print_level;
  } else {
    std::string inner;
    if (linear_solver_options.IsValid(&inner)) return true;
    out << inner;
  }
  if (why) *why = out.str();
  return false;
}

// ---------------------------------------------------------------------------------------------
// Summary

std::string NewtonSummary::BriefReport() const {
  char line[256];
  std::snprintf(line, sizeof line,
                "Newton: %s after %d iterations (%d Jacobians, %d residuals), correction %.3e, "
                "residual %.3e, %.3g s",
                ToString(status), iterations, jacobian_evaluations, residual_evaluations,
                final_scaled_correction, final_scaled_residual, timings.total);
  std::string brief(line);
  if (status != NewtonStatus::kConverged && !message.empty()) brief += ": " + message;
  return brief;
}

std::string NewtonSummary::FullReport() const {
  std::ostringstream out;
  char line[256];
  out << "costate affine-invariant Newton (method.md section 6)\n";
  std::snprintf(line, sizeof line, "  unknowns %d, Jacobian entries %d, linear solver %s\n", size, nnz,
                linear_solver.c_str());
  out << line;
  std::snprintf(line, sizeof line, "  status %s: %s\n", ToString(status), Describe(status));
  out << line;
  if (!message.empty()) out << "  message: " << message << "\n";
  std::snprintf(line, sizeof line,
                "  iterations %d, Jacobian evaluations %d, residual evaluations %d, rejected trials %d, "
                "larger-step retries %d\n",
                iterations, jacobian_evaluations, residual_evaluations, rejected_trials, larger_step_retries);
  out << line;
  std::snprintf(line, sizeof line, "  scaled residual %.3e -> %.3e, final scaled correction %.3e\n",
                initial_scaled_residual, final_scaled_residual, final_scaled_correction);
  out << line;
  std::snprintf(line, sizeof line,
                "  time %.3g s: evaluation %.3g, analysis %.3g, factorisation %.3g, solve %.3g\n", timings.total,
                timings.evaluation, timings.analysis, timings.factorisation, timings.solve);
  out << line;
  const LinearSolverStatistics& ls = linear_solver_statistics;
  std::snprintf(line, sizeof line,
                "  linear solver: %d analyses, %d full factorisations, %d refactorisations, %d fallbacks, "
                "%d solves, last rcond %.3e\n",
                ls.analyses, ls.factorisations, ls.refactorisations, ls.refactor_fallbacks, ls.solves,
                ls.last_rcond);
  out << line;
  if (!history.empty()) {
    PrintHeader(out);
    for (const NewtonIterationRecord& r : history) PrintRow(out, r);
  }
  return out.str();
}

// ---------------------------------------------------------------------------------------------
// Solver

NewtonSolver::NewtonSolver(const NewtonOptions& options) : options_(options) {}

NewtonSolver::NewtonSolver(const NewtonOptions& options, std::unique_ptr<LinearSolver> linear_solver)
    : options_(options), linear_solver_(std::move(linear_solver)), linear_solver_given_(linear_solver_ != nullptr) {}

NewtonSolver::~NewtonSolver() = default;

void NewtonSolver::set_options(const NewtonOptions& options) {
  const bool rebuild = !linear_solver_given_ && (options.linear_solver != options_.linear_solver);
  // Pivoting options are read when the solver is built: rebuild on any change of them as well.
  const LinearSolverOptions& a = options.linear_solver_options;
  const LinearSolverOptions& b = options_.linear_solver_options;
  const bool changed = a.reuse_pivot_order != b.reuse_pivot_order ||
                       a.refactor_quality_ratio != b.refactor_quality_ratio ||
                       a.pivot_tolerance != b.pivot_tolerance || a.singular_rcond != b.singular_rcond ||
                       a.ordering != b.ordering;
  options_ = options;
  if (!linear_solver_given_ && (rebuild || changed)) {
    linear_solver_.reset();
    analysed_ = false;
  }
}

NewtonSummary NewtonSolver::Solve(NonlinearSystem& system, std::vector<double>* z) {
  if (z->empty()) z->assign(static_cast<size_t>(std::max(0, system.Size())), 0.0);
  if (static_cast<int>(z->size()) != system.Size()) {
    NewtonSummary summary;
    summary.status = NewtonStatus::kInvalidInput;
    summary.message = "start vector has " + std::to_string(z->size()) + " entries, the system " +
                      std::to_string(system.Size()) + " unknowns";
    return summary;
  }
  return Solve(system, z->data());
}

// One Solve: the workspace (iterates, corrections, weights, the summary it fills) and the steps of
// an iteration (method.md section 6): the Jacobian and its factorisation, the Newton correction,
// the predicted damping, the search for a damping that passes the monotonicity test, and the
// acceptance. A step that ends the solve returns false after Finish (Stop: the iterate written back first).
class NewtonSolver::Run {
 public:
  Run(NewtonSolver& solver, NonlinearSystem& system, double* z_out)
      : solver_(solver), opt(solver.options_), system(system), z_out(z_out), start(Clock::now()),
        log(opt.print_level > 0 ? opt.log : nullptr) {
    summary.initial_scaled_residual = kNaN;
    summary.final_scaled_residual = kNaN;
    summary.final_scaled_correction = kNaN;
  }

  NewtonSummary Solve() {
    if (!Setup() || !EvaluateStart()) return summary;
    for (int k = 0; k < opt.max_iterations; ++k) {
      NewtonIterationRecord record;
      record.iteration = k;
      if (!FactoriseJacobian(k, &record) || !NewtonCorrection(k, &record)) return summary;
      if (norm_dz <= opt.tolerance) return ConvergedAtStart(&record);
      if (!PredictDamping(k, &record) || !SearchDamping(k, &record)) return summary;
      Accept(&record);
      // ---- Step 6: converged after a full step with a small simplified correction.
      if (lambda == 1.0 && norm_dzbar <= opt.tolerance) return ConvergedAfterStep();
      if (!AskCallback(k, record)) return summary;
    }
    WriteBack();
    Finish(NewtonStatus::kIterationLimit,
           "no convergence in " + std::to_string(opt.max_iterations) + " iterations (scaled correction " +
               FormatDouble(summary.final_scaled_correction) + ", tolerance " + FormatDouble(opt.tolerance) + ")");
    return summary;
  }

 private:
  void WriteBack() { std::copy(z.begin(), z.end(), z_out); }

  // Ends the solve with `status`; a root of F is not yet an optimum: the system may reject it
  // (the minimum principle). Always returns false.
  bool Finish(NewtonStatus status, std::string message) {
    if (status == NewtonStatus::kConverged && opt.check_root) {
      std::string defect;
      try {
        defect = system.RootDefect(z_out);
      } catch (const std::exception& e) {
        defect = std::string("the root could not be checked: ") + e.what();
      }
      if (!defect.empty()) {
        status = NewtonStatus::kRootRejected;
        message = defect;
      }
    }
    summary.status = status;
    summary.message = std::move(message);
    if (solver_.linear_solver_) {
      const LinearSolverStatistics& now = solver_.linear_solver_->statistics();
      LinearSolverStatistics& s = summary.linear_solver_statistics;
      s.analyses = now.analyses - statistics_before.analyses;
      s.factorisations = now.factorisations - statistics_before.factorisations;
      s.refactorisations = now.refactorisations - statistics_before.refactorisations;
      s.refactor_fallbacks = now.refactor_fallbacks - statistics_before.refactor_fallbacks;
      s.solves = now.solves - statistics_before.solves;
      s.last_rcond = now.last_rcond;
    }
    summary.timings.total = SecondsSince(start);
    if (log) *log << summary.BriefReport() << "\n";
    return false;
  }
  bool Stop(NewtonStatus status, std::string message) {
    WriteBack();
    return Finish(status, std::move(message));
  }

  // ---- Setup: everything that can be wrong before the first iteration is kInvalidInput.
  bool Setup() {
    std::string why;
    if (!opt.IsValid(&why)) return Finish(NewtonStatus::kInvalidInput, why);
    n = system.Size();
    pattern = &system.JacobianPattern();
    summary.size = n;
    summary.nnz = pattern->nnz();
    if (n < 0 || pattern->rows != n || pattern->cols != n) {
      return Finish(NewtonStatus::kInvalidInput, "Jacobian pattern is " + std::to_string(pattern->rows) + " x " +
                                                     std::to_string(pattern->cols) + " for " + std::to_string(n) +
                                                     " unknowns");
    }
    if (!CheckSquarePattern(*pattern, &why)) return Finish(NewtonStatus::kInvalidInput, "Jacobian " + why);

    threshold.assign(n, 0.0);
    system.ScalingThresholds(threshold.data());
    group.assign(n, 0);
    system.ScalingGroups(group.data());
    int groups = 0;
    for (int i = 0; i < n; ++i) {
      if (group[i] < 0 || group[i] >= n)
        return Finish(NewtonStatus::kInvalidInput, "scaling group of " + SafeUnknownName(system, i) + " is " +
                                                       std::to_string(group[i]) + ", not in [0, " + std::to_string(n) + ")");
      groups = std::max(groups, group[i] + 1);
    }
    group_max.assign(groups, 0.0);
    for (int i = 0; i < n; ++i) {
      if (!(threshold[i] > 0.0) || !std::isfinite(threshold[i])) {
        return Finish(NewtonStatus::kInvalidInput, "scaling threshold of " + SafeUnknownName(system, i) +
                                                       " must be positive and finite, got " + FormatDouble(threshold[i]));
      }
    }
    z.assign(z_out, z_out + n);
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(z[i]))
        return Finish(NewtonStatus::kInvalidInput, "start value of " + SafeUnknownName(system, i) + " is " + FormatDouble(z[i]));
    }

    if (!solver_.linear_solver_) {
      solver_.linear_solver_ = MakeLinearSolver(opt.linear_solver, opt.linear_solver_options);
      solver_.analysed_ = false;
    }
    linear = solver_.linear_solver_.get();
    summary.linear_solver = linear->Name();
    statistics_before = linear->statistics();
    if (!solver_.analysed_ || !SamePattern(solver_.analysed_pattern_, *pattern)) {
      ScopedTimer timer(&summary.timings.analysis);
      solver_.analysed_ = false;
      if (linear->Analyse(*pattern) != LinearSolverStatus::kOk)
        return Finish(NewtonStatus::kLinearSolverFailed, "analysis of the Jacobian pattern failed: " + linear->message());
      solver_.analysed_pattern_ = *pattern;
      solver_.analysed_ = true;
    }
    f.resize(n);
    f_trial.resize(n);
    values.resize(pattern->nnz());
    row_scale.assign(n, 0.0);
    for (std::vector<double>* v : {&weight, &dz, &dzbar, &z_trial, &dz_previous, &dzbar_previous, &z_saved, &f_saved, &dzbar_saved})
      v->resize(n);
    z_previous = z;
    return true;
  }

  // ---- Start point.
  bool EvaluateStart() {
    if (!EvaluateAt(z, &f)) {
      return Finish(evaluation == Evaluation::kRecoverable ? NewtonStatus::kNonFiniteResidual : NewtonStatus::kEvaluationFailed,
                    "residual at the start point: " + message);
    }
    if (opt.record_iterates) summary.iterates.push_back(z);
    if (log) PrintHeader(*log);
    return true;
  }

  // F at `at` into *out; false (evaluation and message set) when it cannot be evaluated.
  bool EvaluateAt(const std::vector<double>& at, std::vector<double>* out) {
    ScopedTimer timer(&summary.timings.evaluation);
    evaluation = EvaluateResidual(system, at, out, &message);
    ++summary.residual_evaluations;
    return evaluation == Evaluation::kOk;
  }

  // Solves J_k x = -rhs into x (copying rhs). False with a message on failure.
  bool SolveCorrection(const std::vector<double>& rhs, std::vector<double>* x) {
    ScopedTimer timer(&summary.timings.solve);
    for (int i = 0; i < n; ++i) (*x)[i] = -rhs[i];
    return linear->Solve(x->data()) == LinearSolverStatus::kOk;
  }

  // ---- The Jacobian J_k, factorised once for the Newton and all simplified corrections.
  bool FactoriseJacobian(int k, NewtonIterationRecord* record) {
    // Scaling weights w_i = max(threshold_i, (|z_i^k| + |z_i^{k-1}|) / 2): the norm follows the size
    // of the unknowns, so "1e-10" is relative wherever an unknown is above its threshold (and see
    // the group scaling below, once dZ is known).
    for (int i = 0; i < n; ++i) weight[i] = std::max(threshold[i], 0.5 * (std::fabs(z[i]) + std::fabs(z_previous[i])));
    {
      ScopedTimer timer(&summary.timings.evaluation);
      evaluation = EvaluateJacobian(system, *pattern, z, &values, &message);
      ++summary.jacobian_evaluations;
    }
    if (evaluation != Evaluation::kOk)
      return Stop(NewtonStatus::kEvaluationFailed, "Jacobian at iteration " + std::to_string(k) + ": " + message);
    LinearSolverStatus factor_status;
    {
      ScopedTimer timer(&summary.timings.factorisation);
      factor_status = linear->Factorise(values.data());
    }
    if (factor_status == LinearSolverStatus::kSingular) return StopSingular(k);
    if (factor_status != LinearSolverStatus::kOk)
      return Stop(NewtonStatus::kLinearSolverFailed, "factorisation at iteration " + std::to_string(k) + ": " + linear->message());
    ComputeRowScale(*pattern, values, weight, &row_scale);
    record->scaled_residual = ScaledResidual(f, row_scale);
    if (k == 0) summary.initial_scaled_residual = record->scaled_residual;
    summary.final_scaled_residual = record->scaled_residual;
    return true;
  }

  bool StopSingular(int k) {
    const int column = linear->singular_column();
    std::string what = column >= 0 && column < n
                           ? "no pivot for " + SafeUnknownName(system, column) + " (column " + std::to_string(column) + ")"
                           : linear->message();
    return Stop(NewtonStatus::kSingularJacobian, "Jacobian is singular at iteration " + std::to_string(k) + ": " + what);
  }

  // ---- Step 1: the Newton correction dZ = -J_k^{-1} F(Z^k) and its scaled norm.
  bool NewtonCorrection(int k, NewtonIterationRecord* record) {
    if (!SolveCorrection(f, &dz)) {
      // KLU may pivot afresh in this first solve after a refactorisation (klu_solver.hpp).
      if (linear->status() == LinearSolverStatus::kSingular) return StopSingular(k);
      return Stop(NewtonStatus::kLinearSolverFailed, "solve at iteration " + std::to_string(k) + ": " + linear->message());
    }
    if (!AllFinite(dz)) {
      // Only a (numerically) singular matrix produces this from finite data.
      return Stop(NewtonStatus::kSingularJacobian, "Newton correction at iteration " + std::to_string(k) +
                                                       " is not finite (Jacobian numerically singular, rcond " +
                                                       FormatDouble(linear->statistics().last_rcond) + ")");
    }
    // Group scaling: w_i >= group_scaling * the largest |z| or |z + dZ| of its group, so a zero
    // crossing is measured against its state's size; a group still zero (the costates of a first
    // guess) has no size of its own yet, and the Newton iterate z + dZ says what it is about to be.
    if (opt.group_scaling > 0.0) {
      std::fill(group_max.begin(), group_max.end(), 0.0);
      for (int i = 0; i < n; ++i)
        group_max[group[i]] = std::max({group_max[group[i]], std::fabs(z[i]), std::fabs(z[i] + dz[i])});
      for (int i = 0; i < n; ++i) weight[i] = std::max(weight[i], opt.group_scaling * group_max[group[i]]);
    }
    norm_dz = ScaledNorm(dz, weight);
    record->correction = norm_dz;
    summary.final_scaled_correction = norm_dz;
    return true;
  }

  // Converged at the start of the iteration: Z^k + dZ is within the tolerance.
  NewtonSummary ConvergedAtStart(NewtonIterationRecord* record) {
    for (int i = 0; i < n; ++i) z_trial[i] = z[i] + dz[i];
    if (EvaluateAt(z_trial, &f_trial)) {
      z.swap(z_trial);
      f.swap(f_trial);
      summary.final_scaled_residual = ScaledResidual(f, row_scale);
      ++summary.iterations;
    }
    record->damping = 1.0;
    record->predicted_damping = 1.0;
    record->simplified_correction = kNaN;
    record->corrected_damping = kNaN;
    record->contraction = kNaN;
    record->trials = 0;
    record->time = SecondsSince(start);
    summary.history.push_back(*record);
    if (opt.record_iterates) summary.iterates.push_back(z);
    if (log) PrintRow(*log, *record);
    Stop(NewtonStatus::kConverged, "");
    return summary;
  }

  // At the round-off level the corrections are noise: no damping passes the monotonicity test,
  // yet the iterate is as accurate as the arithmetic allows.
  bool AtRoundoffLevel() const { return norm_dz <= opt.roundoff_factor * opt.tolerance; }
  bool FinishAtRoundoffLevel(int k) {
    return Stop(NewtonStatus::kConverged, "the correction " + FormatDouble(norm_dz) + " stagnates at the round-off level (tolerance " +
                                              FormatDouble(opt.tolerance) + ", accepted below " + FormatDouble(opt.roundoff_factor) +
                                              " times it) at iteration " + std::to_string(k));
  }

  // ---- Step 2: the predicted damping from the previous step (Deuflhard's a-priori estimate), and
  // the acceptance factor of the monotonicity test.
  bool PredictDamping(int k, NewtonIterationRecord* record) {
    lambda = opt.initial_damping;
    if (have_previous) {
      const double numerator = ScaledNorm(dz_previous, weight) * ScaledNorm(dzbar_previous, weight);
      const double denominator = ScaledNormOfDifference(dzbar_previous, 1.0, dz, weight) * norm_dz;
      const double mu = denominator > 0.0 ? numerator / denominator * lambda_previous : kInf;
      lambda = std::min(1.0, mu);
    }
    record->predicted_damping = lambda;
    if (!(lambda >= opt.lambda_min)) {
      if (AtRoundoffLevel()) return FinishAtRoundoffLevel(k);
      return Stop(NewtonStatus::kDampingTooSmall,
                  "predicted damping factor " + FormatDouble(lambda) + " below lambda_min " + FormatDouble(opt.lambda_min) +
                      " at iteration " + std::to_string(k) +
                      " (the problem is too nonlinear from this point: try continuation or a better start)");
    }
    // Relaxed acceptance far from the solution (the paper's C >> 1), Deuflhard's C = 1 near it.
    const double measure = opt.relaxation_measure == RelaxationMeasure::kScaledResidual ? record->scaled_residual : norm_dz;
    acceptance = measure > opt.large_residual_threshold && consecutive_relaxed < opt.relaxed_step_limit ? opt.relaxed_acceptance : 1.0;
    record->acceptance_factor = acceptance;
    return true;
  }

  // Returns false when lambda cannot be reduced any further.
  bool Reduce(double proposal) {
    if (lambda <= opt.lambda_min) return false;
    lambda = std::max(opt.lambda_min, proposal);  // one last trial exactly at lambda_min
    return true;
  }

  // The accepted trial of an iteration is kept aside while a larger step is retried.
  struct SavedTrial {
    bool have = false;
    double lambda = 0.0, theta = 0.0, mu_prime = 0.0, norm_dzbar = 0.0;
  };
  void Save(SavedTrial* saved) {
    z_saved.swap(z_trial);
    f_saved.swap(f_trial);
    dzbar_saved.swap(dzbar);
    *saved = {true, lambda, theta, mu_prime, norm_dzbar};
  }
  void Restore(const SavedTrial& saved) {
    z_trial.swap(z_saved);
    f_trial.swap(f_saved);
    dzbar.swap(dzbar_saved);
    lambda = saved.lambda;
    theta = saved.theta;
    mu_prime = saved.mu_prime;
    norm_dzbar = saved.norm_dzbar;
  }

  // ---- Steps 3-5: trial points Z^k + lambda dZ until one passes the monotonicity test
  // theta = ||dZbar|| / ||dZ|| <= acceptance (1 - lambda / 2), with a larger step retried after an
  // accepted one when the corrected damping mu' promises it.
  bool SearchDamping(int k, NewtonIterationRecord* record) {
    SavedTrial saved;
    int retries = 0;
    double rejected = kInf;  // the shortest step rejected in this iteration
    theta = kNaN;
    mu_prime = kNaN;
    norm_dzbar = kNaN;
    int trials = 0;
    while (true) {
      ++trials;
      for (int i = 0; i < n; ++i) z_trial[i] = z[i] + lambda * dz[i];
      if (!EvaluateAt(z_trial, &f_trial)) {
        if (evaluation == Evaluation::kFatal)
          return Stop(NewtonStatus::kEvaluationFailed, "residual at a trial point of iteration " + std::to_string(k) + ": " + message);
        // Outside the domain of the model (a NaN, a barrier crossed): a shorter step may be inside.
        ++summary.rejected_trials;
        rejected = std::min(rejected, lambda);
        if (log && opt.print_level >= 2) PrintTrial(*log, lambda, kNaN, kNaN, kNaN, ("not evaluable: " + message).c_str());
        if (saved.have) {
          Restore(saved);
          break;
        }
        if (!Reduce(0.5 * lambda)) {
          return Stop(NewtonStatus::kDampingTooSmall, "damping factor reached lambda_min " + FormatDouble(opt.lambda_min) +
                                                          " at iteration " + std::to_string(k) +
                                                          "; the last trial point could not be evaluated: " + message);
        }
        continue;
      }

      // Simplified correction with the same factorisation: dZbar = -J_k^{-1} F(trial).
      if (!SolveCorrection(f_trial, &dzbar))
        return Stop(NewtonStatus::kLinearSolverFailed, "solve at iteration " + std::to_string(k) + ": " + linear->message());
      norm_dzbar = ScaledNorm(dzbar, weight);
      theta = norm_dzbar / norm_dz;
      // Corrected (a-posteriori) damping mu' = (1/2) ||dZ|| lambda^2 / ||dZbar - (1 - lambda) dZ||.
      const double deviation = ScaledNormOfDifference(dzbar, 1.0 - lambda, dz, weight);
      mu_prime = deviation > 0.0 ? 0.5 * norm_dz * lambda * lambda / deviation : kInf;
      const double bound = acceptance * (opt.restricted ? 1.0 - 0.25 * lambda : 1.0 - 0.5 * lambda);

      if (theta <= bound) {
        // The larger step min(1, mu'), but never one already rejected in this iteration: between
        // the two, the geometric mean (a bisection in log lambda; up to max_retries times).
        const double larger = opt.bracket_damping && rejected < kInf ? std::min({1.0, mu_prime, std::sqrt(lambda * rejected)})
                                                                     : std::min(1.0, mu_prime);
        const int max_retries = opt.bracket_damping ? 3 : 1;
        if (opt.retry_larger_step && retries < max_retries && lambda < 1.0 && mu_prime >= 4.0 * lambda &&
            (!opt.bracket_damping || larger >= 2.0 * lambda)) {
          if (log && opt.print_level >= 2) PrintTrial(*log, lambda, theta, bound, mu_prime, "accepted, retry larger");
          Save(&saved);  // keep this trial and try the larger step
          ++retries;
          ++summary.larger_step_retries;
          lambda = larger;
          continue;
        }
        if (log && opt.print_level >= 2) PrintTrial(*log, lambda, theta, bound, mu_prime, "accepted");
        break;
      }
      ++summary.rejected_trials;
      rejected = std::min(rejected, lambda);
      if (log && opt.print_level >= 2) PrintRejected(bound);
      if (saved.have) {
        Restore(saved);
        break;
      }
      // A NaN mu' (from an overflowing correction) must not jump straight to lambda_min, and nor
      // may a mu' far below lambda: one strongly non-linear component (a barrier's tan) makes the
      // a-posteriori estimate tiny although a step a tenth as long passes the test.
      if (!Reduce(std::isnan(mu_prime) ? 0.5 * lambda : std::max(std::min(mu_prime, 0.5 * lambda), opt.min_reduction * lambda))) {
        if (AtRoundoffLevel()) return FinishAtRoundoffLevel(k);
        return Stop(NewtonStatus::kDampingTooSmall,
                    "damping factor reached lambda_min " + FormatDouble(opt.lambda_min) + " at iteration " + std::to_string(k) +
                        " without passing the monotonicity test (contraction " + FormatDouble(theta) +
                        "); the problem may have no solution near this start");
      }
    }
    record->trials = trials;
    return true;
  }

  // The trace of a rejected trial: where it is least linear, the largest scaled
  // |dZbar - (1 - lambda) dZ| (mu's deviation).
  void PrintRejected(double bound) {
    int worst = 0;
    double worst_deviation = -1.0;
    for (int i = 0; i < n; ++i) {
      const double d = std::fabs(dzbar[i] - (1.0 - lambda) * dz[i]) / weight[i];
      if (d > worst_deviation) {
        worst_deviation = d;
        worst = i;
      }
    }
    PrintTrial(*log, lambda, theta, bound, mu_prime, "rejected",
               "least linear at " + SafeUnknownName(system, worst) + ": scaled deviation " + FormatDouble(worst_deviation) +
                   ", scaled correction " + FormatDouble(dz[worst] / weight[worst]));
  }

  // ---- Accept Z^{k+1}.
  void Accept(NewtonIterationRecord* record) {
    z_previous.swap(z);
    z.swap(z_trial);
    f.swap(f_trial);
    dz_previous.swap(dz);
    dzbar_previous = dzbar;
    lambda_previous = lambda;
    have_previous = true;
    ++summary.iterations;
    summary.final_scaled_correction = norm_dzbar;
    summary.final_scaled_residual = ScaledResidual(f, row_scale);

    const double strict_bound = opt.restricted ? 1.0 - 0.25 * lambda : 1.0 - 0.5 * lambda;
    record->relaxed = theta > strict_bound;
    consecutive_relaxed = record->relaxed ? consecutive_relaxed + 1 : 0;
    record->damping = lambda;
    record->contraction = theta;
    record->corrected_damping = mu_prime;
    record->simplified_correction = norm_dzbar;
    record->time = SecondsSince(start);
    summary.history.push_back(*record);
    if (opt.record_iterates) summary.iterates.push_back(z);
    if (log) PrintRow(*log, *record);
  }

  NewtonSummary ConvergedAfterStep() {
    if (opt.apply_final_correction) {
      for (int i = 0; i < n; ++i) z_trial[i] = z[i] + dzbar[i];
      if (EvaluateAt(z_trial, &f_trial)) {
        z.swap(z_trial);
        f.swap(f_trial);
        summary.final_scaled_residual = ScaledResidual(f, row_scale);
        if (opt.record_iterates) summary.iterates.back() = z;
      }
    }
    Stop(NewtonStatus::kConverged, "");
    return summary;
  }

  // NewtonOptions::iteration_callback: false (after Finish) when it asks to stop or throws.
  bool AskCallback(int k, const NewtonIterationRecord& record) {
    if (!opt.iteration_callback) return true;
    bool keep_going = true;
    std::string stop_reason = "stopped by the iteration callback after iteration " + std::to_string(k);
    try {
      keep_going = opt.iteration_callback(record);
    } catch (const std::exception& e) {
      keep_going = false;
      stop_reason = std::string("the iteration callback threw: ") + e.what();
    } catch (...) {
      keep_going = false;
      stop_reason = "the iteration callback threw an unknown exception";
    }
    return keep_going || Stop(NewtonStatus::kInterrupted, stop_reason);
  }

  NewtonSolver& solver_;
  const NewtonOptions& opt;
  NonlinearSystem& system;
  double* z_out;
  const Clock::time_point start;
  std::ostream* log;
  NewtonSummary summary;
  LinearSolverStatistics statistics_before;
  LinearSolver* linear = nullptr;
  const SparsePattern* pattern = nullptr;
  int n = 0;

  std::vector<double> threshold, group_max;
  std::vector<int> group;
  std::vector<double> z, f, f_trial, values, row_scale, weight, dz, dzbar, z_trial, z_previous, dz_previous, dzbar_previous;
  std::vector<double> z_saved, f_saved, dzbar_saved;
  std::string message;
  Evaluation evaluation = Evaluation::kOk;

  // The current iteration: ||dZ||, the damping and its test, and the previous step's for the
  // prediction.
  double norm_dz = 0.0, lambda = 1.0, acceptance = 1.0, theta = kNaN, mu_prime = kNaN, norm_dzbar = kNaN;
  bool have_previous = false;
  double lambda_previous = 1.0;
  int consecutive_relaxed = 0;  // steps in a row accepted only by the relaxed test
};

NewtonSummary NewtonSolver::Solve(NonlinearSystem& system, double* z_out) { return Run(*this, system, z_out).Solve(); }

NewtonSummary SolveNewton(const NewtonOptions& options, NonlinearSystem& system, std::vector<double>* z) {
  NewtonSolver solver(options);
  return solver.Solve(system, z);
}

}  // namespace costate
