// The KINSOL backend when SUNDIALS is not built in (COSTATE_WITH_KINSOL=OFF or not found): it is
// listed, reports why it is unavailable, and Solve returns SolveStatus::kUnavailable.
#include "costate/kinsol/kinsol_backend.hpp"

#include <limits>

#ifndef COSTATE_KINSOL_UNAVAILABLE_REASON
#define COSTATE_KINSOL_UNAVAILABLE_REASON "costate was built without KINSOL"
#endif

namespace costate {

bool KinsolBackend::Available(std::string* reason) const {
  if (reason) *reason = COSTATE_KINSOL_UNAVAILABLE_REASON;
  return false;
}

// Not reached through SolverBackend::Solve, whose prologue reports an unavailable backend first;
// it must exist (DoSolve is pure virtual) and gives the same answer.
SolveResult KinsolBackend::DoSolve(NonlinearSystem&, std::vector<double>*) {
  SolveResult result;
  result.backend = Name();
  result.status = SolveStatus::kUnavailable;
  result.message = std::string("solver 'kinsol' is unavailable: ") + COSTATE_KINSOL_UNAVAILABLE_REASON;
  result.final_scaled_residual = result.initial_scaled_residual = std::numeric_limits<double>::quiet_NaN();
  return result;
}

}  // namespace costate
