// Small helpers for the sub-commands' argument parsing.
#pragma once

#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>

#include <filesystem>
#include <iostream>
#include <memory>

#include "costate/errors.hpp"
#include "costate/run/output.hpp"
#include "costate/symbolic/generator.hpp"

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

// --model, --data, --interpolation and --cache of the commands that load a solved folder (verify
// --shooting, --direct): true when `arg` is one of them (its value read by `value()`).
template <class Value>
bool ParseLoadOption(const std::string& arg, const Value& value, LoadOptions* load) {
  if (arg == "--model") {
    load->model_file = value();
  } else if (arg == "--data") {
    load->data.push_back(ParseDataSource(value()));
  } else if (arg == "--interpolation") {
    load->interpolation = value();
  } else if (arg == "--cache") {
    load->build.cache_dir = value();
  } else {
    return false;
  }
  return true;
}

// LoadOutput, with a failure printed ("costate verify: ...", or the model file's own error) and
// nullptr returned.
inline std::unique_ptr<SolvedOutput> LoadOrReport(const std::string& folder, const LoadOptions& load) {
  try {
    return std::make_unique<SolvedOutput>(LoadOutput(folder, load));
  } catch (const symbolic::ModelError& e) {
    std::cerr << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "costate verify: " << e.what() << "\n";
  }
  return nullptr;
}

}  // namespace costate::cli
