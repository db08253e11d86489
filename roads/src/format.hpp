// Numbers in the messages of roads/: `digits` significant digits in the shortest form (the default
// floating-point format of an ostream). Internal to roads/src.
#pragma once

#include <sstream>
#include <string>

namespace costate::roads_detail {

inline std::string Significant(double v, int digits) {
  std::ostringstream o;
  o.precision(digits);
  o << v;
  return o.str();
}

}  // namespace costate::roads_detail
