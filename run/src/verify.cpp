// CheckDirect (verify.hpp): the direct transcription against a solved folder.
#include "costate/run/verify.hpp"

#include <cstdio>

#include "costate/errors.hpp"

namespace costate {

DirectCheck CheckDirect(const SolvedOutput& solved, const DirectCheckOptions& check_options) {
  std::string why;
  if (!IpoptAvailable(&why)) throw InputError(why + " (the direct transcription needs Ipopt: coinor-libipopt-dev)");
  DirectOptions options = check_options.ipopt;
  if (check_options.from_solution) {
    // From the solve's optimum: a small initial barrier parameter and a short push from the bounds,
    // so that Ipopt polishes that point rather than re-solving from the barrier's centre (which, on
    // a non-convex lap, can end at a neighbouring local optimum and prove nothing).
    options.ipopt_numeric_options.push_back({"mu_init", 1e-8});
    options.ipopt_numeric_options.push_back({"bound_push", 1e-10});
    options.ipopt_numeric_options.push_back({"bound_frac", 1e-10});
    options.ipopt_string_options.push_back({"warm_start_init_point", "yes"});
  }
  if (!options.IsValid(&why)) throw InputError(why);

  const Problem& problem = solved.model.GetProblem();
  const Mesh mesh(solved.solution.nodes);
  Discretisation disc(problem, mesh, solved.tables);
  disc.SetConstants(solved.constants);
  const std::vector<double> z = disc.UnknownsFrom(solved.solution);
  DirectTranscription nlp(problem, mesh, solved.tables, solved.constants, options.control_bounds, options.bound_margin);
  std::vector<double> w_start;
  if (check_options.from_solution) w_start = nlp.StartFromSolution(solved.solution);

  DirectCheck check;
  check.direct = SolveDirect(nlp, options, w_start);
  if (!check.direct.z.empty()) {
    try {
      check.comparison = CompareWithIndirect(check.direct, disc, z.data());
      check.compared = true;
    } catch (const std::exception& e) {
      check.compare_error = e.what();
    }
  }
  const bool converged = check.direct.Converged();
  check.objective_ok = check.compared && check.comparison.relative_objective_gap <= check_options.threshold;
  check.costates_ok = check.compared && check.comparison.max_scaled_costate_error <= check_options.costate_threshold;
  check.passed = converged && check.objective_ok && check.costates_ok;
  if (!converged) {
    check.verdict = "Ipopt did not converge: " + check.direct.message;
  } else if (!check.compared) {
    check.verdict = "cannot compare: " + check.compare_error;
  } else {
    char line[256];
    std::snprintf(line, sizeof line, "%s: relative objective gap %.3e %s %.3g, costates %.3e %s %.3g",
                  check.passed ? "passed" : "failed", check.comparison.relative_objective_gap,
                  check.objective_ok ? "<=" : ">", check_options.threshold, check.comparison.max_scaled_costate_error,
                  check.costates_ok ? "<=" : ">", check_options.costate_threshold);
    check.verdict = line;
  }
  return check;
}

}  // namespace costate
