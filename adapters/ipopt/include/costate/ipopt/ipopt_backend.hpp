// The direct transcription (Ipopt, MUMPS) as a solver backend: `costate solve --solver ipopt`.
//
// It solves the NLP of direct_transcription.hpp on the Discretisation's mesh and constants and
// returns Z = (x, lambda, rho) with the costates recovered from the NLP's multipliers, so every
// output of a solve (solution.csv, objective, sensitivities) exists as for the indirect backends.
// "Converged" means Ipopt converged (Solve_Succeeded): Z is then the direct solution, not a root of
// the indirect system; its scaled indirect residual (final_scaled_residual) is the O(h^2)
// difference between the two discretisations, and the detail "direct_objective" is the NLP's.
//
//   costate::IpoptBackend ipopt;                              // or MakeBackend("ipopt")
//   if (!ipopt.Available(&why)) ...                           // built without Ipopt
//   ipopt.SetOption("hessian_approximation", "limited-memory", &why);
//   costate::SolveResult r = ipopt.Solve(discretisation, &z);  // r.backend_code_name: "Solve_Succeeded", ...
//
// Needs the system to be a costate::Discretisation (the NLP is built from its Problem, Mesh and
// constants and data tables).
#pragma once

#include <string>

#include "costate/registry/backend.hpp"
#include "costate/ipopt/direct_transcription.hpp"

namespace costate {

class IpoptBackend final : public SolverBackend {
 public:
  IpoptBackend();
  ~IpoptBackend() override;

  const char* Name() const override { return "ipopt"; }
  std::string Description() const override;
  bool Available(std::string* reason = nullptr) const override;
  SolveResult DoSolve(NonlinearSystem& system, std::vector<double>* z) override;

  DirectOptions& options() { return options_; }
  const DirectOptions& options() const { return options_; }
  // The last direct result (NLP variables, multipliers, solution).
  const DirectResult& LastResult() const { return last_; }

 protected:
  bool ValidateOptions(std::string* why) const override { return options_.IsValid(why); }

 private:
  DirectOptions options_;
  DirectResult last_;
};

}  // namespace costate
