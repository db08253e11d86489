// What a run reports (the content of summary.json, written by Summary::ToJson in one place):
// the status and why, the objective and its parts, the boundary parameters, the constants and the
// sensitivities dJ/dc, the mesh, every continuation step, the start used, the minimum principle,
// the last backend solve with its options, timings and peak memory.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "costate/registry/backend.hpp"
#include "costate/discretisation.hpp"
#include "costate/continuation/continuation.hpp"

namespace costate {

// The outcome of a run. Converged means the necessary conditions hold to the backend's tolerance
// and the controls minimise H on every interval; every other outcome has its own value.
enum class RunStatus {
  kConverged,
  kNotConverged,               // the backend or the continuation stopped short (message says why)
  kMinimumPrincipleViolated,   // a root whose controls do not minimise H on some interval
  kNotASolution,               // a root the system refuses for another reason (a barrier crossed)
  kInterrupted,                // RunOptions::interrupt was set
  kTimeLimitReached,           // RunOptions::time_limit passed
};
// "converged", "not converged", "minimum principle violated", "not a solution", "interrupted",
// "time limit reached" (the strings of summary.json's "status").
const char* ToString(RunStatus status);

struct Summary {
  RunStatus status = RunStatus::kNotConverged;
  std::string message;  // "converged", or why not

  struct ModelInfo {
    std::string name, file, hash, plugin;
  } model;

  bool objective_ok = false;  // false: objective_error says why it could not be evaluated
  ObjectiveValue objective;
  std::string objective_error;
  std::string independent;          // the independent variable's name
  bool free_final = false;          // the domain's end is an unknown ...
  double final_value = 0.0;         // ... with this value
  std::vector<std::pair<std::string, double>> parameters;   // boundary parameters
  std::vector<std::pair<std::string, double>> constants;    // the values of the last solve
  std::vector<std::pair<std::string, double>> sensitivity;  // dJ/dc at a converged run, else empty

  int intervals = 0;
  int unknowns = 0;
  int jacobian_nonzeros = 0;

  std::vector<std::string> continuation_phase_names;  // of the last attempt, by index
  std::vector<ContinuationStep> continuation_steps;   // of the last attempt
  int total_iterations = 0;                           // of every attempt

  std::string start_requested;  // "auto", "guess", "direct", or RunOptions::guess_origin ("file", ...)
  std::string start_used;       // "guess", "file", "direct", "guess (least-squares costates)", ...
  std::vector<std::string> start_notes;

  bool has_controls = false;
  MinimumPrincipleCheck minimum_principle;
  std::string controls_error;  // the controls of the last iterate could not be solved (NaN in the solution)

  SolveResult last_solve;  // the backend's last solve
  std::vector<std::pair<std::string, std::string>> solver_options;

  struct Timings {
    double setup = 0, generate = 0, compile = 0, solve = 0;
    double evaluation = 0, solver = 0, factorisation = 0, linear_solve = 0;
  } timings;
  double peak_memory_mb = 0.0;  // of this process (a compiler runs as a child and is not counted)

  bool Converged() const { return status == RunStatus::kConverged; }
  // The object summary.json holds (docs/architecture.md lists its fields).
  std::string ToJson() const;
};

}  // namespace costate
