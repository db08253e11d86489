// The shooting verification of a costate built without SUNDIALS' IDAS (or with
// -DCOSTATE_WITH_IDAS=OFF): it says why it is unavailable (cmake/CostateBackend.cmake's scheme).
#include "costate/errors.hpp"
#include "costate/idas/shooting_verification.hpp"

namespace costate {

bool ShootingAvailable(std::string* reason) {
  if (reason) *reason = COSTATE_IDAS_UNAVAILABLE_REASON;
  return false;
}

ShootingReport ShootingVerification::Run(const Solution&) {
  throw InputError(std::string("this costate was built without the IDAS shooting verification: ") +
                   COSTATE_IDAS_UNAVAILABLE_REASON);
}

}  // namespace costate
