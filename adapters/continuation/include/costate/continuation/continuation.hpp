// Parameter continuation (method.md section 5): a solve as a sequence of phases.
//
// In each phase a set of named parameters (penalty epsilon and tolerance, a weight on time, a grip
// factor) is blended from its start to its end value along s in [0, 1]. Each step is warm-started
// from the last accepted solution. The step in s starts at 0.2, halves when the solve fails (the last
// accepted Z and parameter values are restored), and grows by 1.5 after a quick success (and, when
// asked, halves after a slow one while halving makes the solves quicker). A step below
// the minimum stops with a status naming the phase and the value of s reached.
//
// The driver is generic: it sees two callbacks, one setting a parameter by name and one solving from
// a warm start, so any backend can be driven (NewtonSolveFrom adapts costate's Newton).
//
//   costate::ContinuationPhase phase{"tighten barriers",
//       {{"epsilon", 1e-1, 1e-6, costate::Blend::kGeometric}, {"tolerance", 0.1, 0.01}}};
//   costate::ContinuationCallbacks callbacks;
//   callbacks.set_parameter = [&](const std::string& name, double value, std::string* why) {
//     return problem.SetParameter(name, value, why);
//   };
//   callbacks.solve_from = costate::NewtonSolveFrom(&solver, &system);
//   costate::ContinuationSummary summary = costate::RunContinuation({}, {phase}, callbacks, &z);
//   std::cout << summary.FullReport();
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "costate/newton/newton_solver.hpp"
#include "costate/nonlinear_system.hpp"

namespace costate {

// How a parameter moves from start to end as s goes from 0 to 1.
enum class Blend {
  kLinear,     // start + s (end - start)
  kGeometric,  // start (end / start)^s: equal ratios per unit of s, for positive values spanning
               // decades such as a penalty epsilon (1e-1 to 1e-6 in equal factors, not 99% in one step)
};
const char* ToString(Blend blend);
bool FromString(const std::string& name, Blend* blend);

struct ContinuationParameter {
  std::string name;
  double start = 0.0;
  double end = 0.0;
  Blend blend = Blend::kLinear;
  // The blended value; exactly start at s = 0 and exactly end at s = 1.
  double ValueAt(double s) const;
};

struct ContinuationPhase {
  std::string name;
  std::vector<ContinuationParameter> parameters;
  // First step in s of this phase; 0 takes ContinuationOptions::initial_step. A phase whose
  // difficulty does not grow with its step (a sharpening of barriers, each solve paying the same
  // damped start) is cheapest in one step, falling back to halving when that fails.
  double initial_step = 0.0;
  // Smallest step of this phase before it stops with kStepTooSmall; 0 takes ContinuationOptions::min_step.
  double min_step = 0.0;
};

struct ContinuationOptions {
  double initial_step = 0.2;    // first step in s of every phase (method.md section 5)
  double min_step = 1e-3;       // a failed step below this stops the continuation
  double max_step = 1.0;        // the step never grows beyond this
  double growth_factor = 1.5;   // after a quick success
  double reduction_factor = 0.5;  // after a failure
  // A success with at most this many Newton iterations counts as quick and grows the step.
  int quick_iterations = 5;
  // A success with more than this many Newton iterations shortens the next step by
  // reduction_factor, unless the last such shortening (since the last quick success) did not make
  // the solve quicker; 0 (the default): a slow success keeps the step. 12 takes 14 % off the
  // motorcycle's open laps but costs 25 to 40 % on the restarts of the periodic laps (method.md
  // section 5).
  int slow_iterations = 0;
  // Total number of solves (accepted or not) over all phases before stopping with kStepLimit.
  int max_solves = 1000;
  // Tolerance of the problems on the path (every one but the final problem, see
  // ContinuationCallbacks::before_solve), in the newton backend's measure, the scaled correction:
  // they only carry the solution to the next step, and Newton's last, quadratically converging
  // iterations to 1e-10 are wasted on them (method.md section 5). 0: every problem to the solver's
  // own tolerance. A solver tolerance above it wins.
  double path_tolerance = 1e-4;
  // Solve at s = 0 of the first phase before stepping (the start Z need not solve the start
  // problem). A later phase solves at its s = 0 only when its start values differ from the values
  // left by the previous phase.
  bool solve_at_start = true;
  // 0 silent; 1 one line per step and per phase; nullptr log is silent.
  int print_level = 0;
  std::ostream* log = nullptr;

  bool IsValid(std::string* why) const;
  // Sets the step-control option `name` (initial_step, min_step, max_step, growth_factor,
  // reduction_factor, quick_iterations, slow_iterations, max_solves, path_tolerance); false with *why for an
  // unknown name, a non-integer count or a value IsValid refuses (the options are then unchanged).
  bool Set(const std::string& name, double value, std::string* why);
};

// What a solve reports back to the driver; backend independent.
struct SolveOutcome {
  bool converged = false;
  int iterations = 0;
  std::string message;  // why it failed (empty on success)
};

struct ContinuationCallbacks {
  // Sets one parameter of the problem; false with *why filled when the name is unknown or the value
  // is rejected. Must not throw (an exception is caught and reported as a rejection).
  std::function<bool(const std::string& name, double value, std::string* why)> set_parameter;
  // Solves from the warm start *z, leaving its last iterate there (the driver restores the last
  // accepted solution itself on failure). Must not throw (an exception counts as a failed solve).
  std::function<SolveOutcome(std::vector<double>* z)> solve_from;
  // Optional: called before every solve, with true for a problem on the path (every solve but those
  // at s = 1 of the last phase) and false for the final problem. A caller may solve the path's
  // problems to ContinuationOptions::path_tolerance only (the Run does, for the newton backend).
  std::function<void(bool on_path)> before_solve;
};

// Adapts a NewtonSolver to ContinuationCallbacks::solve_from. When last_summary is given it receives
// the NewtonSummary of every solve, for reports. solver, system and last_summary must outlive the
// returned function.
std::function<SolveOutcome(std::vector<double>* z)> NewtonSolveFrom(NewtonSolver* solver, NonlinearSystem* system,
                                                                    NewtonSummary* last_summary = nullptr);

enum class ContinuationStatus {
  kCompleted,          // every phase reached s = 1
  kStepTooSmall,       // a solve failed with a step below min_step
  kStartFailed,        // the solve at s = 0 of a phase failed
  kSolveLimit,         // max_solves reached
  kParameterRejected,  // set_parameter refused a name or a value
  kInvalidInput,       // options or phases are invalid (geometric blend through zero, no callbacks, ...)
};
const char* ToString(ContinuationStatus status);
bool FromString(const std::string& name, ContinuationStatus* status);

struct ContinuationStep {
  int phase = 0;        // index into the phases
  double s = 0.0;       // target value of s of this solve
  double step = 0.0;    // s - (last accepted s); 0 for a solve at the start of a phase
  bool converged = false;
  int iterations = 0;
  std::string message;  // of the solve, when it failed
};

struct ContinuationPhaseReport {
  std::string name;
  double s_reached = 0.0;  // last accepted s
  bool completed = false;
  int accepted_steps = 0;
  int rejected_steps = 0;
  int newton_iterations = 0;  // over all solves of the phase, accepted or not
};

struct ContinuationSummary {
  ContinuationStatus status = ContinuationStatus::kInvalidInput;
  std::string message;
  std::vector<ContinuationPhaseReport> phases;  // the phases entered, in order
  std::vector<ContinuationStep> steps;          // every solve, in order
  int total_iterations = 0;
  int solves = 0;

  bool Completed() const { return status == ContinuationStatus::kCompleted; }
  std::string BriefReport() const;
  // Per phase: steps, rejections, iterations; then every step.
  std::string FullReport() const;
};

// Runs the phases from *z. On return *z holds the last accepted solution, and the parameters are
// set to the values that solution belongs to (also on failure).
ContinuationSummary RunContinuation(const ContinuationOptions& options, const std::vector<ContinuationPhase>& phases,
                                    const ContinuationCallbacks& callbacks, std::vector<double>* z);

}  // namespace costate
