// summary.json read back by `costate solve --guess` and `costate verify` (run/output.hpp):
// the JSON parser and the boundary parameters, model file and constants taken from it.
#include "costate/errors.hpp"
#include "fuzz_support.hpp"
#include "costate/run/json_reader.hpp"
#include "costate/run/output.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const costate::Json summary = costate::JsonParser(text, "summary.json").Parse();
    costate::ParametersFromSummary(summary, {"theta_f", "x_final"});
    std::string hash;
    costate::ModelFileFromSummary(summary, "out/summary.json", "", &hash);
  } catch (const costate::InputError& e) {
    costate_fuzz::RequireNamesFile(e, "summary.json");
  }
  return 0;
}
