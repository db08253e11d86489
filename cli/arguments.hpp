// Small helpers for the sub-commands' argument parsing.
#pragma once

#include <cmath>
#include <cstdlib>
#include <string>

#include "costate/errors.hpp"

namespace costate::cli {

// The number in `text`, or an InputError "WHAT: 'TEXT' is not a number" (exit code 2).
inline double ParseNumber(const std::string& text, const std::string& what) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v)) throw InputError(what + ": '" + text + "' is not a number");
  return v;
}

}  // namespace costate::cli
