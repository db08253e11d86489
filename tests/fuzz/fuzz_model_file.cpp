// The model file (symbolic/): the settings reader that `costate solve` runs first, then the full
// reader with its expression parser, and the derivation of the necessary conditions.
#include "costate/symbolic/generator.hpp"
#include "costate/symbolic/ocp.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = costate_fuzz::WriteInput(data, size, ".yaml");
  try {
    costate::symbolic::ReadSettings(path);
    costate::symbolic::Ocp ocp = costate::symbolic::ParseModel(path);
    costate::symbolic::DeriveConditions(ocp);
  } catch (const costate::symbolic::ModelError& e) {
    costate_fuzz::RequireNamesFile(e, path);
  }
  return 0;
}
