// The default solver (adapters/newton: the affine-invariant damped Newton, method.md section 6)
// behind the SolverBackend interface. Its options are NewtonOptions, by name.
//
//   costate::NewtonBackend newton;
//   newton.options().tolerance = 1e-12;          // typed
//   newton.SetOption("restricted", "true", &why);  // or by name
//   costate::SolveResult r = newton.Solve(system, &z);
//   const costate::NewtonSummary& s = newton.LastSummary();   // the typed details
#pragma once

#include <memory>

#include "costate/registry/backend.hpp"
#include "costate/newton/newton_solver.hpp"

namespace costate {

class NewtonBackend final : public SolverBackend {
 public:
  NewtonBackend();
  ~NewtonBackend() override;

  const char* Name() const override { return "newton"; }
  std::string Description() const override;
  bool Available(std::string* reason = nullptr) const override;
  SolveResult DoSolve(NonlinearSystem& system, std::vector<double>* z) override;

  // Changes take effect at the next Solve. log and print_level are set by SetLog.
  NewtonOptions& options() { return options_; }
  const NewtonOptions& options() const { return options_; }
  const NewtonSummary& LastSummary() const { return last_; }

  // Maps a NewtonStatus onto the common status (one to one but for DampingTooSmall -> NoProgress).
  static SolveStatus MapStatus(NewtonStatus status);

 protected:
  bool ValidateOptions(std::string* why) const override { return options_.IsValid(why); }

 private:
  NewtonOptions options_;
  NewtonSummary last_;
  // Kept between solves (the KLU analysis of the pattern is reused, e.g. by a continuation).
  std::unique_ptr<NewtonSolver> solver_;
};

}  // namespace costate
