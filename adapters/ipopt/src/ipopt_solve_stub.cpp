// SolveDirect when costate is built without Ipopt (COSTATE_WITH_IPOPT=OFF or pkg-config ipopt
// not found): the NLP still evaluates (direct_transcription.cpp), solving reports Unavailable.
#include "costate/ipopt/direct_transcription.hpp"

#ifndef COSTATE_IPOPT_UNAVAILABLE_REASON
#define COSTATE_IPOPT_UNAVAILABLE_REASON "costate was built without Ipopt"
#endif

namespace costate {

bool IpoptAvailable(std::string* reason) {
  if (reason) *reason = COSTATE_IPOPT_UNAVAILABLE_REASON;
  return false;
}

DirectResult SolveDirect(DirectTranscription&, const DirectOptions&, std::vector<double>, std::ostream*) {
  DirectResult result;
  result.status = SolveStatus::kUnavailable;
  result.ipopt_status_name = "none";
  result.message = std::string("the direct transcription is unavailable: ") + COSTATE_IPOPT_UNAVAILABLE_REASON;
  return result;
}

}  // namespace costate
