// The affine-invariant damped Newton method, costate's default solver (method.md section 6).
//
// This is Deuflhard's error-oriented global Newton method (NLEQ-ERR, "Newton Methods for Nonlinear
// Problems", section 3.3) with the relaxed acceptance test of the paper (seed section 3.3): every
// decision is taken on Newton corrections J^{-1} F measured in a scaled norm of the unknowns, never
// on the residual F itself, so the iterates do not change when F is multiplied by a constant
// non-singular matrix (with the default RelaxationMeasure).
//
//   costate::NewtonOptions options;          // documented defaults below
//   options.log = &std::cout;                // iteration table
//   options.print_level = 1;
//   costate::NewtonSolver solver(options);
//   std::vector<double> z = initial_guess;
//   costate::NewtonSummary summary = solver.Solve(system, &z);
//   std::cout << summary.BriefReport() << "\n";
//   // z holds the last iterate whatever the outcome, so it can always be written out.
//
// A NewtonSolver keeps its linear solver and the symbolic analysis of the Jacobian pattern between
// calls of Solve, so a continuation (continuation.hpp) analyses the pattern once.
#pragma once

#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "costate/newton/linear_solver.hpp"
#include "costate/nonlinear_system.hpp"

namespace costate {

// One list generates the enum, its names and its one-line meaning (the SUNDIALS X-macro habit).
#define COSTATE_NEWTON_STATUS_LIST(X)                                                            \
  X(Converged, "the scaled Newton correction fell below the tolerance with a full step")        \
  X(IterationLimit, "the iteration limit was reached before convergence")                       \
  X(DampingTooSmall, "the damping factor fell below lambda_min: no acceptable step was found") \
  X(SingularJacobian, "the Jacobian is singular at the current iterate")                        \
  X(NonFiniteResidual, "the residual is not finite (or not defined) at the start point")        \
  X(EvaluationFailed, "the system reported an unrecoverable evaluation failure")                \
  X(LinearSolverFailed, "the linear solver failed for a reason other than singularity")         \
  X(InvalidInput, "invalid options, pattern, start point or scaling thresholds")                \
  X(Interrupted, "the iteration callback asked to stop")                                        \
  X(RootRejected, "a root of F = 0 the system rejects (NonlinearSystem::RootDefect)")

enum class NewtonStatus {
#define COSTATE_X(name, meaning) k##name,
  COSTATE_NEWTON_STATUS_LIST(COSTATE_X)
#undef COSTATE_X
};
// "Converged", "IterationLimit", ...
const char* ToString(NewtonStatus status);
// Case-insensitive inverse of ToString; false (and *status untouched) for an unknown name.
bool FromString(const std::string& name, NewtonStatus* status);
// One line saying what the status means.
const char* Describe(NewtonStatus status);

// What decides whether the iterate is still "far" from the solution, where the acceptance test is
// relaxed by NewtonOptions::relaxed_acceptance (the paper's C >> 1: "while the residual is large").
enum class RelaxationMeasure {
  // The residual in Deuflhard's natural level, ||J_k^{-1} F(Z^k)|| = ||dZ^k|| (the default): an
  // affine-invariant estimate of the distance to the solution, so the whole method stays affine
  // invariant.
  kScaledCorrection,
  // The row-scaled residual max_i |F_i| / max_j (|J_ij| w_j) (NewtonSummary::final_scaled_residual).
  // Invariant under row scaling only, not under a general F -> S F. On a fine mesh the rows of J carry
  // 1/h^2 while J^{-1} is O(1), so this measure is tiny even far from the solution (Bratu with
  // 120000 nodes: 1e-7 at a start 393 scaled units away) and the relaxation rarely engages.
  kScaledResidual,
};
const char* ToString(RelaxationMeasure measure);
bool FromString(const std::string& name, RelaxationMeasure* measure);

struct NewtonIterationRecord;

struct NewtonOptions {
  // Convergence: the scaled correction ||dZbar|| after a full step (or ||dZ|| at the start of an
  // iteration) is at most this. The scaled norm is an RMS of relative corrections, so 1e-10 means
  // about ten correct digits in every unknown above its scaling threshold.
  double tolerance = 1e-10;
  // Newton iterations (Jacobian evaluations) before giving up with kIterationLimit.
  int max_iterations = 200;
  // Smallest damping factor tried before giving up with kDampingTooSmall.
  double lambda_min = 1e-8;
  // Damping factor of the very first trial, where no prediction exists yet. 1 suits mildly nonlinear
  // problems and good starts; use 1e-2 for highly nonlinear ones (Deuflhard's advice), the
  // corrected damping then grows it back within one or two trials.
  double initial_damping = 1.0;
  // C of the acceptance test theta <= C (1 - lambda/2) while the iterate is far from the solution
  // (relaxation measure above large_residual_threshold). The paper's remedy for stagnation of the
  // monotonicity test at large residuals; 1 recovers Deuflhard's test everywhere.
  double relaxed_acceptance = 10.0;
  // Above this value of the relaxation measure the acceptance test uses C = relaxed_acceptance,
  // at or below it C = 1. Both measures are relative (dimensionless): 1 means corrections of the
  // size of the unknowns themselves (or of their thresholds, for unknowns near zero).
  double large_residual_threshold = 1.0;
  RelaxationMeasure relaxation_measure = RelaxationMeasure::kScaledCorrection;
  // Safeguard of the relaxed test: at most this many consecutive steps may be accepted only thanks
  // to C > 1 (theta above the strict bound); then C = 1 is enforced until a step passes the strict
  // test. Without it C >> 1 accepts a Newton cycle forever (atan's 2-cycle has theta = 1 and a
  // predicted damping of 1). 0 disables the relaxed test altogether.
  int relaxed_step_limit = 5;
  // Restricted monotonicity test theta <= C (1 - lambda/4) instead of C (1 - lambda/2)
  // (Deuflhard's "restricted" variant; C as above).
  bool restricted = false;
  // After an accepted trial with corrected damping mu' >= 4 lambda, retry once with the larger step
  // min(1, mu') (method.md section 6, step 5). If the retry is rejected the accepted trial is kept.
  bool retry_larger_step = true;
  // The larger-step retry never goes back to a step rejected in the same iteration: it tries the
  // geometric mean of the accepted and the shortest rejected step (a bisection in log lambda, up
  // to three retries). Without it a non-linearity concentrated in a few unknowns (a barrier's
  // saturation at one mesh point) makes every iteration try lambda = 1, fail, accept 0.1 with a
  // large mu' and retry 1 again, so the iterate creeps by 10 % per iteration. (Capping the next
  // iteration's predicted damping the same way was tried and ratchets the damping down.)
  bool bracket_damping = true;
  // On convergence add the last simplified correction dZbar (x* = x + dZbar, as NLEQ-ERR does); it
  // costs one residual evaluation and gains the digits of one more simplified Newton step.
  bool apply_final_correction = true;
  // Near the solution of an ill-conditioned system the corrections are round-off noise: no damping
  // passes the monotonicity test although the iterate is as accurate as the arithmetic allows.
  // When that happens with a Newton correction at most roundoff_factor * tolerance, the solve ends
  // as kConverged and says so in its message; 0 turns this off (such a solve ends kDampingTooSmall).
  double roundoff_factor = 100.0;
  // A rejected trial is followed by lambda = max(min(mu', lambda / 2), min_reduction * lambda): at
  // most this factor shorter (mu' alone can be orders of magnitude too small). 0: Deuflhard's rule.
  double min_reduction = 0.1;
  // The scaling weight of an unknown is at least this fraction of the largest |z| of its group
  // (NonlinearSystem::ScalingGroups: a state or costate over the mesh). Without it a state that
  // crosses zero somewhere is measured there against its absolute threshold, and the monotonicity
  // test is decided by corrections that are tiny for the state as a whole. 0 turns it off.
  double group_scaling = 1e-2;

  // Linear algebra (method.md section 4). Ignored when a LinearSolver is given to NewtonSolver.
  LinearSolverType linear_solver = LinearSolverType::kKlu;
  LinearSolverOptions linear_solver_options;

  // A root of F is reported as converged only if the system accepts it (NonlinearSystem::
  // RootDefect: the minimum principle), else kRootRejected. NewtonBackend turns it off because
  // SolverBackend::Solve makes the same check for every backend.
  bool check_root = true;

  // 0: silent; 1: one line per iteration and a final line; 2: also one line per trial point.
  int print_level = 0;
  // Where the iteration table goes; nullptr is silent whatever print_level says.
  std::ostream* log = nullptr;
  // Keep a copy of every iterate Z^0, Z^1, ... in NewtonSummary::iterates (tests, debugging).
  bool record_iterates = false;
  // Called after every accepted step that does not end the solve (so a converged run is never
  // reported as interrupted); returning false stops with kInterrupted (e.g. a Ctrl-C flag).
  // An exception thrown by the callback also stops with kInterrupted and its message.
  std::function<bool(const NewtonIterationRecord&)> iteration_callback;

  // False, with *why naming the option and its value, when an option is out of range.
  bool IsValid(std::string* why) const;
};

// One accepted Newton step k: Z^{k+1} = Z^k + damping * dZ^k.
struct NewtonIterationRecord {
  int iteration = 0;                   // k, from 0
  double scaled_residual = 0.0;        // of Z^k (see NewtonSummary::final_scaled_residual)
  double correction = 0.0;             // ||dZ^k||, dZ^k = -J_k^{-1} F(Z^k)
  double simplified_correction = 0.0;  // ||dZbar^{k+1}||, dZbar = -J_k^{-1} F(Z^{k+1}); NaN if not computed
  double damping = 0.0;                // accepted lambda_k
  double predicted_damping = 0.0;      // lambda before any trial (initial_damping at k = 0)
  double corrected_damping = 0.0;      // mu' of the accepted trial; NaN if not computed
  double contraction = 0.0;            // theta_k = ||dZbar|| / ||dZ||; NaN if not computed
  double acceptance_factor = 1.0;      // C used in the acceptance test
  bool relaxed = false;                // accepted only thanks to C > 1 (theta above the strict bound)
  int trials = 0;                      // trial points evaluated in this iteration
  double time = 0.0;                   // seconds since Solve started, at the end of this step
};

struct NewtonTimings {
  double evaluation = 0.0;     // residuals and Jacobians (seconds)
  double analysis = 0.0;       // symbolic analysis of the pattern (0 when reused)
  double factorisation = 0.0;
  double solve = 0.0;          // forward/back substitutions
  double total = 0.0;
};

struct NewtonSummary {
  NewtonStatus status = NewtonStatus::kInvalidInput;
  // Why it stopped. Singular Jacobian: names the unknown of the singular column
  // (NonlinearSystem::UnknownName); non-finite residual: the system's message or the equation name.
  std::string message;

  int size = 0;                 // unknowns
  int nnz = 0;                  // Jacobian entries
  int iterations = 0;           // accepted Newton steps
  int jacobian_evaluations = 0;
  int residual_evaluations = 0;
  int rejected_trials = 0;      // trials that failed the acceptance test or could not be evaluated
  int larger_step_retries = 0;

  // Last scaled correction computed: ||dZbar|| on convergence after a full step, otherwise the
  // ||dZ|| of the last iteration (NaN when no correction was computed).
  double final_scaled_correction = 0.0;
  // Scaled residual: max_i |F_i(Z)| / max_j (|J_ij| w_j), with J the last Jacobian evaluated and w
  // the scaling weights of the norm. Each ratio is the correction equation i alone would ask of its
  // most sensitive unknown, relative to that unknown's scale. NaN when no Jacobian was evaluated.
  double initial_scaled_residual = 0.0;
  double final_scaled_residual = 0.0;

  std::string linear_solver;                 // name of the solver used
  LinearSolverStatistics linear_solver_statistics;  // of this Solve only
  NewtonTimings timings;
  std::vector<NewtonIterationRecord> history;
  std::vector<std::vector<double>> iterates;  // Z^0, Z^1, ... when options.record_iterates

  bool Converged() const { return status == NewtonStatus::kConverged; }
  // One line: status, iterations, final correction and residual, time.
  std::string BriefReport() const;
  // Several lines: sizes, counters, norms, timings, linear solver statistics, message.
  std::string FullReport() const;
};

class NewtonSolver {
 public:
  explicit NewtonSolver(const NewtonOptions& options = {});
  // Uses the given linear solver instead of options.linear_solver (e.g. a structured block solver).
  NewtonSolver(const NewtonOptions& options, std::unique_ptr<LinearSolver> linear_solver);
  ~NewtonSolver();
  NewtonSolver(const NewtonSolver&) = delete;
  NewtonSolver& operator=(const NewtonSolver&) = delete;

  // Solves system(z) = 0 from *z (resized to system.Size() when empty, then filled with zeros).
  // Never throws for a solver outcome; *z always holds the last accepted iterate on return.
  NewtonSummary Solve(NonlinearSystem& system, std::vector<double>* z);
  // Same, with z of length system.Size().
  NewtonSummary Solve(NonlinearSystem& system, double* z);

  const NewtonOptions& options() const { return options_; }
  // Changing linear_solver (the type) recreates the linear solver unless one was given.
  void set_options(const NewtonOptions& options);
  LinearSolver* linear_solver() { return linear_solver_.get(); }

 private:
  // One Solve (newton_solver.cpp): its workspace and the steps of an iteration.
  class Run;
  NewtonOptions options_;
  std::unique_ptr<LinearSolver> linear_solver_;
  bool linear_solver_given_ = false;
  SparsePattern analysed_pattern_;  // pattern the linear solver was last analysed with
  bool analysed_ = false;
};

// Convenience: a one-off solve with a fresh NewtonSolver.
NewtonSummary SolveNewton(const NewtonOptions& options, NonlinearSystem& system,
                          std::vector<double>* z);

}  // namespace costate
