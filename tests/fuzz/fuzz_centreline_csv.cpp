// A track centre-line CSV (roads/centreline_fit): x, y and the two widths, fitted to a road.
#include "costate/errors.hpp"
#include "costate/roads/centreline_fit.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = costate_fuzz::WriteInput(data, size, ".csv");
  try {
    costate::LoadCentrelineCsv(path);
  } catch (const costate::InputError& e) {
    costate_fuzz::RequireNamesFile(e, path);
  }
  return 0;
}
