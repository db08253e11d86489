// The interface every solver backend implements (the shape of Drake's SolverInterface):
// a name, whether it is built in (and why not), typed options reachable by name, and
// Solve(NonlinearSystem, z) -> SolveResult, a common status beside the backend's own code.
//
//   std::string why;
//   std::unique_ptr<costate::SolverBackend> backend = costate::MakeBackend("kinsol", &why);  // registry.hpp
//   if (!backend) { std::cerr << why; return; }             // unknown name, with "did you mean"
//   if (!backend->Available(&why)) { std::cerr << why; return; }   // not built into this copy
//   if (!backend->SetOption("max_iterations", "50", &why)) std::cerr << why;
//   costate::SolveResult result = backend->Solve(discretisation, &z);
//   std::cout << result.BriefReport() << "\n";   // "kinsol: Converged (KIN_SUCCESS) in 6 iterations ..."
//
// Backends see only the NonlinearSystem (method.md sections 3 and 4); every one of them measures
// its result with the same scaled residual (ScaledResidualAt below), so results compare.
#pragma once

#include <iosfwd>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "costate/registry/option_table.hpp"
#include "costate/nonlinear_system.hpp"

namespace costate {

// One list generates the enum, its names and its meaning (the SUNDIALS X-macro habit). It extends
// NewtonStatus (adapters/newton) with outcomes other backends have.
#define COSTATE_SOLVE_STATUS_LIST(X)                                                                   \
  X(Converged, "a root was found to the backend's tolerance")                                         \
  X(IterationLimit, "the iteration limit was reached before convergence")                             \
  X(NoProgress, "the globalisation found no acceptable step (damping, line search or step tolerance)")\
  X(Diverging, "the iterates diverge (repeated maximum-length steps)")                                \
  X(LocalMinimum, "the least-squares backend stopped at a minimum of |F| that is not a root")         \
  X(SingularJacobian, "the Jacobian is singular at the current iterate")                              \
  X(NonFiniteResidual, "the residual is not finite (or not defined) at the start point")              \
  X(EvaluationFailed, "the system reported an evaluation failure the backend could not recover from") \
  X(LinearSolverFailed, "the linear solver failed for a reason other than singularity")               \
  X(InvalidInput, "invalid options, start point or scaling thresholds")                               \
  X(Interrupted, "the solve was asked to stop")                                                       \
  X(RootRejected, "a root of F = 0 that is no solution: H not minimal, or outside a barrier's domain") \
  X(Unavailable, "the backend is not built into this copy of costate")                                \
  X(InternalError, "the backend failed internally (memory, an unexpected return code)")

enum class SolveStatus {
#define COSTATE_X(name, meaning) k##name,
  COSTATE_SOLVE_STATUS_LIST(COSTATE_X)
#undef COSTATE_X
};
const char* ToString(SolveStatus status);                   // "Converged", ...
bool FromString(const std::string& name, SolveStatus* status);  // case-insensitive
const char* Describe(SolveStatus status);

struct SolveTimings {
  double total = 0.0;       // seconds in Solve
  double evaluation = 0.0;  // in NonlinearSystem::Residual and Jacobian
  double solver = 0.0;      // total - evaluation: linear algebra and the backend's own work
};

struct SolveResult {
  SolveStatus status = SolveStatus::kInvalidInput;
  std::string message;  // why it stopped, in the backend's and the system's words

  std::string backend;            // "newton", "kinsol", "ceres"
  int backend_code = 0;           // the backend's own code: NewtonStatus, KINSOL flag, ceres::TerminationType
  std::string backend_code_name;  // "Converged", "KIN_LINESEARCH_NONCONV", "NO_CONVERGENCE"

  int iterations = 0;  // Newton steps (newton, kinsol) or trust-region steps, accepted or not (ceres)
  int residual_evaluations = 0;
  int jacobian_evaluations = 0;
  // max_i |F_i(z)| / max_j (|J_ij| w_j), w_j = max(threshold_j, |z_j|) (ScaledResidualAt); NaN when
  // it could not be evaluated.
  double initial_scaled_residual = 0.0;
  double final_scaled_residual = 0.0;
  SolveTimings timings;
  // The backend's own figures by name, e.g. ceres "initial_cost", "final_cost"; kinsol "fnorm",
  // "backtracks"; newton "final_scaled_correction".
  std::vector<std::pair<std::string, double>> details;
  std::string report;  // the backend's own full report (several lines)

  bool Converged() const { return status == SolveStatus::kConverged; }
  // "kinsol: Converged (KIN_SUCCESS), 6 iterations, scaled residual 3.1e-15, 0.012 s"
  std::string BriefReport() const;
  // Nan when no detail of that name exists.
  double Detail(const std::string& name) const;
};

class SolverBackend {
 public:
  virtual ~SolverBackend();
  SolverBackend(const SolverBackend&) = delete;
  SolverBackend& operator=(const SolverBackend&) = delete;

  virtual const char* Name() const = 0;
  virtual std::string Description() const = 0;
  // False with *reason when the backend was not built (CMake option off or library not found).
  virtual bool Available(std::string* reason = nullptr) const = 0;

  // The name -> setter table over the backend's typed options (an unavailable backend still has
  // its table, so options are validated the same way everywhere).
  const OptionTable& Options() const { return table_; }
  // Sets one option by name; false with *why for an unknown name (with "did you mean"), a value that
  // does not parse, or one the typed struct's IsValid rejects (the old value is then kept).
  bool SetOption(const std::string& name, const std::string& value, std::string* why);
  std::vector<std::pair<std::string, std::string>> OptionValues() const { return table_.Values(); }

  // Where the backend writes its progress; nullptr (the default) is silent. print_level 0: nothing,
  // 1: one line per iteration where the backend allows it and a final line.
  void SetLog(std::ostream* log, int print_level) {
    log_ = log;
    print_level_ = print_level;
  }

  // Solves system(z) = 0 from *z (length system.Size(); an empty vector is filled with zeros) and
  // leaves the last iterate there whatever the outcome. Never throws for a solver outcome. A root
  // the system rejects (NonlinearSystem::RootDefect: the minimum principle, a barrier crossed) is
  // reported as RootRejected, never as Converged, whichever backend found it.
  SolveResult Solve(NonlinearSystem& system, std::vector<double>* z);

 protected:
  SolverBackend() = default;
  // The backend's own solve, called by Solve only when the backend is available, its options are
  // valid and the start is a finite vector of system.Size() values for a square system (Solve's
  // shared prologue); Solve then sets backend, timings.total and timings.solver and checks the root.
  virtual SolveResult DoSolve(NonlinearSystem& system, std::vector<double>* z) = 0;
  // False with *why when the typed options are out of range (the struct's IsValid).
  virtual bool ValidateOptions(std::string* why) const = 0;
  OptionTable table_;
  std::ostream* log_ = nullptr;
  int print_level_ = 0;
};

// ---- helpers shared by the backends (method.md section 6: the scaled norm) ----

// w_i = max(threshold_i, |z_i|): the weights of the scaled norm at one point; false with *why
// when a threshold is not positive and finite.
bool ScalingWeights(const NonlinearSystem& system, const double* z, std::vector<double>* w, std::string* why);
// row_scale_i = max_j |J_ij| w_j, in pattern order of values.
void RowScales(const SparsePattern& pattern, const double* values, const std::vector<double>& w,
               std::vector<double>* row_scale);
// max_i |F_i(z)| / row_scale_i (a zero row scale counts as 1): the relative correction equation i
// alone asks of its most sensitive unknown. Evaluates F and J at z; NaN (and *why) when either
// fails. Catches exceptions of the system.
double ScaledResidualAt(NonlinearSystem& system, const double* z, std::string* why = nullptr);

// Calls system.Residual / Jacobian, turning an exception into an unrecoverable status and a
// non-finite output into a recoverable one that names the equation (or entry).
EvalStatus SafeResidual(NonlinearSystem& system, const double* z, double* f);
EvalStatus SafeJacobian(NonlinearSystem& system, const double* z, double* values);

}  // namespace costate
