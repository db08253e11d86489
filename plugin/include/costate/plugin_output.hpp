// The check after every call of a plugin evaluator, shared by the collocation (Discretisation),
// the IDAS shooting and the Ipopt transcription: the ABI's convention (abi.h: 0 ok, >0 recoverable,
// <0 unrecoverable) with a non-finite output counted as recoverable, and a message naming the
// entry and the point.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "costate/abi.h"
#include "costate/nonlinear_system.hpp"

namespace costate {

// The first non-finite entry of v[0..n), or -1.
inline int FirstNonFinite(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return i;
  return -1;
}

// A number in a message: six significant digits (or `digits`).
inline std::string ShortNumber(double v, int digits = 6) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

inline EvalStatus EvalFailure(int code, std::string message) {
  EvalStatus st;
  st.code = code;
  st.message = std::move(message);
  return st;
}

// `name_of(entry)` returns the entry's name and an optional detail ("eval_dg_du, d/d u"), `where()`
// the point (" on interval 3 (t = 0.15)"); both are called only on failure, so the hot path
// formats no strings.
template <class NameOf, class Where>
EvalStatus CheckPluginOutput(int rc, const double* out, int count, const char* fn, const NameOf& name_of, const Where& where) {
  const int bad = FirstNonFinite(out, count);
  if (rc == 0 && bad < 0) return {};
  if (rc < 0) return EvalFailure(rc, std::string(fn) + " failed with code " + std::to_string(rc) + where() + " (unrecoverable)");
  if (bad >= 0) {
    const std::pair<std::string, std::string> name = name_of(bad);
    return EvalFailure(rc > 0 ? rc : COSTATE_NONFINITE,
                       "non-finite value in " + name.first + where() + (name.second.empty() ? "" : " (" + name.second + ")"));
  }
  return EvalFailure(rc, std::string(fn) + " reported a recoverable failure (code " + std::to_string(rc) + ")" + where());
}

}  // namespace costate
