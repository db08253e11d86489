// Small helpers for the sub-commands' argument parsing.
#pragma once

#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>

#include <filesystem>

#include "costate/errors.hpp"
#include "costate/run/run.hpp"

namespace costate::cli {

// The number in `text`, or an InputError "WHAT: 'TEXT' is not a number" (exit code 2).
inline double ParseNumber(const std::string& text, const std::string& what) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v)) throw InputError(what + ": '" + text + "' is not a number");
  return v;
}

// NAME=VALUE split at the first '=', both parts non-empty; nothing otherwise.
inline std::optional<std::pair<std::string, std::string>> SplitNameValue(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) return std::nullopt;
  return std::make_pair(text.substr(0, eq), text.substr(eq + 1));
}

// NAME=VALUE given to `option`, or an InputError "OPTION expects NAME=VALUE, got 'TEXT'".
inline std::pair<std::string, std::string> SplitAssignment(const std::string& text, const std::string& option) {
  if (auto split = SplitNameValue(text)) return *split;
  throw InputError(option + " expects NAME=VALUE, got '" + text + "'");
}

// --data NAME=FILE, or an existing folder (solve, verify and direct). Throws InputError
// "--data expects NAME=FILE or a folder, got '...'".
inline DataSource ParseDataSource(const std::string& text) {
  std::error_code error;
  if (!text.empty() && std::filesystem::is_directory(text, error)) return {"", text};
  const auto split = SplitNameValue(text);
  if (!split) throw InputError("--data expects NAME=FILE or a folder, got '" + text + "'");
  return {split->first, split->second};
}

}  // namespace costate::cli
