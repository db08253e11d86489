// The Ceres backend when Ceres is not built in (COSTATE_WITH_CERES=OFF or not found): it is listed,
// reports why it is unavailable, and Solve returns SolveStatus::kUnavailable.
#include <limits>

#include "costate/ceres/ceres_backend.hpp"

#ifndef COSTATE_CERES_UNAVAILABLE_REASON
#define COSTATE_CERES_UNAVAILABLE_REASON "costate was built without Ceres"
#endif

namespace costate {

bool CeresBackend::Available(std::string* reason) const {
  if (reason) *reason = COSTATE_CERES_UNAVAILABLE_REASON;
  return false;
}

// Not reached through SolverBackend::Solve, whose prologue reports an unavailable backend first;
// it must exist (DoSolve is pure virtual) and gives the same answer.
SolveResult CeresBackend::DoSolve(NonlinearSystem&, std::vector<double>*) {
  SolveResult result;
  result.backend = Name();
  result.status = SolveStatus::kUnavailable;
  result.message = std::string("solver 'ceres' is unavailable: ") + COSTATE_CERES_UNAVAILABLE_REASON;
  result.final_scaled_residual = result.initial_scaled_residual = std::numeric_limits<double>::quiet_NaN();
  return result;
}

}  // namespace costate
