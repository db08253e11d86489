// A segment track (roads/segment_track): the YAML list of straights, arcs and clothoids, built
// into a road.
#include "costate/errors.hpp"
#include "costate/roads/track.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = costate_fuzz::WriteInput(data, size, ".yaml");
  try {
    costate::LoadRoad(path);
  } catch (const costate::InputError& e) {
    costate_fuzz::RequireNamesFile(e, path);
  }
  return 0;
}
