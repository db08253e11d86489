// The direct check of a solved folder (method.md section 7): Ipopt's direct transcription on the
// run's mesh and constants, from the run's states and controls (or the model's guess), compared
// with the indirect solution: the objective gap and the costates against the multipliers. For a
// constant mass matrix A both methods are the same discrete scheme and agree to the solvers'
// tolerances; with a state-dependent A the costates differ by O(h^2), the objectives by O(h^4).
//
//   costate::SolvedOutput solved = costate::LoadOutput("out/p");
//   costate::DirectCheck check = costate::CheckDirect(solved, {});
//   std::cout << check.verdict << "\n";   // "passed: relative objective gap 1.2e-12 <= 1e-06, ..."
#pragma once

#include <string>

#include "costate/ipopt/direct_transcription.hpp"
#include "costate/run/output.hpp"

namespace costate {

struct DirectCheckOptions {
  DirectOptions ipopt;
  bool from_solution = true;        // false: Ipopt starts from the model's guess
  double threshold = 1e-6;          // relative objective gap
  double costate_threshold = 1e-3;  // largest costate difference relative to the costate's size
};

struct DirectCheck {
  DirectResult direct;
  bool compared = false;  // false: compare_error says why
  DirectComparison comparison;
  std::string compare_error;
  bool objective_ok = false, costates_ok = false;
  bool passed = false;  // Ipopt converged and both differences are below their thresholds
  std::string verdict;  // one line
};

// Throws InputError when Ipopt is not built in or the options are invalid, and for a solution
// that does not fit the model.
DirectCheck CheckDirect(const SolvedOutput& solved, const DirectCheckOptions& options);

}  // namespace costate
