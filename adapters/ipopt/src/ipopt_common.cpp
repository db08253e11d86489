// Options, Ipopt status names and the status map, reports and DirectGuess: compiled whether Ipopt
// is built in or not (ipopt_solve.cpp or ipopt_solve_stub.cpp supplies SolveDirect).
#include <cmath>
#include <cstdio>

#include "costate/registry/option_table.hpp"
#include "costate/ipopt/direct_transcription.hpp"

namespace costate {

// Every ApplicationReturnStatus of Ipopt 3.11 (IpReturnCodes_inc.h) with our status.
#define COSTATE_IPOPT_STATUS_LIST(X)                                                        \
  X(Solve_Succeeded, 0, kConverged)                                                        \
  X(Solved_To_Acceptable_Level, 1, kNoProgress) /* tol not reached: stalled at acceptable */ \
  X(Infeasible_Problem_Detected, 2, kLocalMinimum) /* a minimum of the infeasibility */    \
  X(Search_Direction_Becomes_Too_Small, 3, kNoProgress)                                    \
  X(Diverging_Iterates, 4, kDiverging)                                                     \
  X(User_Requested_Stop, 5, kInterrupted)                                                  \
  X(Feasible_Point_Found, 6, kNoProgress)                                                  \
  X(Maximum_Iterations_Exceeded, -1, kIterationLimit)                                      \
  X(Restoration_Failed, -2, kNoProgress)                                                   \
  X(Error_In_Step_Computation, -3, kLinearSolverFailed)                                    \
  X(Maximum_CpuTime_Exceeded, -4, kIterationLimit)                                         \
  X(Not_Enough_Degrees_Of_Freedom, -10, kInvalidInput)                                     \
  X(Invalid_Problem_Definition, -11, kInvalidInput)                                        \
  X(Invalid_Option, -12, kInvalidInput)                                                    \
  X(Invalid_Number_Detected, -13, kEvaluationFailed)                                       \
  X(Unrecoverable_Exception, -100, kInternalError)                                         \
  X(NonIpopt_Exception_Thrown, -101, kEvaluationFailed)                                    \
  X(Insufficient_Memory, -102, kInternalError)                                             \
  X(Internal_Error, -199, kInternalError)

const char* IpoptStatusName(int status) {
  switch (status) {
#define COSTATE_X(name, value, ours) \
  case value: return #name;
    COSTATE_IPOPT_STATUS_LIST(COSTATE_X)
#undef COSTATE_X
  }
  return "Unknown_Ipopt_Status";
}

SolveStatus IpoptStatusToSolveStatus(int status) {
  switch (status) {
#define COSTATE_X(name, value, ours) \
  case value: return SolveStatus::ours;
    COSTATE_IPOPT_STATUS_LIST(COSTATE_X)
#undef COSTATE_X
  }
  return SolveStatus::kInternalError;
}

const std::vector<int>& IpoptStatuses() {
  static const std::vector<int> all = {
#define COSTATE_X(name, value, ours) value,
      COSTATE_IPOPT_STATUS_LIST(COSTATE_X)
#undef COSTATE_X
  };
  return all;
}

bool ValidLinearSolver(const std::string& name, std::string* why) {
  auto fail = [why](const std::string& text) {
    if (why) *why = text;
    return false;
  };
  if (name == "mumps") return true;
  // Ipopt 3.11 calls exit(1) on these when HSL's MA77/MA86/MA97 are missing: never pass them on.
  if (name == "ma77" || name == "ma86" || name == "ma97")
    return fail("linear solver '" + name + "' is not available: this Ipopt (3.11, Debian) is built with MUMPS only, "
                "and it would end the process on '" + name + "'; use linear_solver=mumps");
  if (name == "ma27" || name == "ma57" || name == "pardiso" || name == "wsmp" || name == "custom")
    return fail("linear solver '" + name + "' is not available: this Ipopt (3.11, Debian) is built with MUMPS only; "
                "use linear_solver=mumps");
  return fail("unknown linear solver '" + name + "'" +
              NearestNames(name, {"mumps", "ma27", "ma57", "ma77", "ma86", "ma97", "pardiso", "wsmp"}, 3) +
              "; this Ipopt has mumps only");
}

bool DirectOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& text) {
    if (why) *why = text;
    return false;
  };
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) return fail("tolerance must be positive");
  if (!(acceptable_tolerance > 0.0) || !std::isfinite(acceptable_tolerance)) return fail("acceptable_tolerance must be positive");
  if (max_iterations < 0) return fail("max_iterations must be non-negative, got " + std::to_string(max_iterations));
  if (print_level < 0 || print_level > 12) return fail("print_level must be 0..12, got " + std::to_string(print_level));
  if (!(bound_margin >= 0.0 && bound_margin < 0.5)) return fail("bound_margin must be in [0, 0.5)");
  if (mu_strategy != "monotone" && mu_strategy != "adaptive")
    return fail("mu_strategy must be monotone or adaptive, got '" + mu_strategy + "'");
  if (!ValidLinearSolver(linear_solver, why)) return false;
  for (const auto& o : ipopt_string_options) {
    if (o.first == "linear_solver" && !ValidLinearSolver(o.second, why)) return false;
    if (o.first == "option_file_name")
      return fail("option_file_name cannot be set: costate never reads an Ipopt option file (./ipopt.opt included)");
  }
  return true;
}

std::string DirectResult::BriefReport() const {
  char line[320];
  std::snprintf(line, sizeof line, "ipopt: %s (%s), %d iterations, objective %.12g, violation %.2e, %.3g s", ToString(status),
                ipopt_status_name.c_str(), iterations, objective, constraint_violation, seconds);
  std::string s = line;
  if (!Converged() && !message.empty()) s += ": " + message;
  return s;
}

Solution DirectGuess(const Problem& problem, const Mesh& coarse_mesh, const DirectOptions& options,
                     const DirectTranscription::DataTables& data, const std::vector<double>& constants,
                     DirectResult* result, std::ostream* log) {
  DirectTranscription nlp(problem, coarse_mesh, data, constants, options.control_bounds, options.bound_margin);
  DirectResult r = SolveDirect(nlp, options, {}, log);
  Solution s = r.solution;
  if (s.nodes.empty()) {
    // No iterate came back (invalid options, Ipopt unavailable): the model's guess, zero costates.
    std::vector<double> w;
    if (nlp.StartFromGuess(&w).ok()) {
      std::vector<double> mu(nlp.NumConstraints(), 0.0);
      nlp.MakeSolution(w.data(), mu.data(), &s);
    }
  }
  if (result) *result = std::move(r);
  return s;
}

}  // namespace costate
