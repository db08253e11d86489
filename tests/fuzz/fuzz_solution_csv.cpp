// A solution.csv read back by `costate solve --guess` and `costate verify` (plugin/solution), for
// the hand-written Dadebo fixture model, then turned into the unknowns of a mesh.
#include "costate/discretisation.hpp"
#include "costate/errors.hpp"
#include "costate/solution.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const costate::Problem problem = costate::Problem::Load(COSTATE_FUZZ_FIXTURE);
  const std::string path = costate_fuzz::WriteInput(data, size, ".csv");
  costate::Solution solution;
  try {
    solution = costate::Solution::ReadCsv(path, problem);
  } catch (const costate::InputError& e) {
    costate_fuzz::RequireNamesFile(e, path);
    return 0;
  }
  try {  // a solution read whole, onto another mesh
    costate::Discretisation disc(problem, costate::Mesh::Uniform(8, 0.0, 1.0));
    disc.UnknownsFrom(solution);
  } catch (const costate::InputError&) {
  } catch (const costate::EvalError&) {
  }
  return 0;
}
