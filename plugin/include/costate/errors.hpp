// Exception types of the plugin layer.
//
// Contract violations and setup failures throw (the library never calls exit or abort); evaluation failures inside a solve are values (EvalStatus, nonlinear_system.hpp).
//
//   try { auto plugin = costate::Plugin::Load("dadebo.so"); }
//   catch (const costate::PluginError& e) { std::cerr << e.what(); }  // names the file
#pragma once

#include <stdexcept>
#include <string>

namespace costate {

// A plugin that cannot be used: missing file, dlopen failure, wrong ABI, stale hash, malformed table.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad user input: a mesh specification, a data or solution file (messages name file:line), an
// unknown constant or data name (with a "did you mean" suggestion).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An evaluation failed where a value, not a status, is returned (e.g. InitialGuess()); carries the
// same code and message as the EvalStatus it was made from.
class EvalError : public std::runtime_error {
 public:
  EvalError(int code, const std::string& message) : std::runtime_error(message), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

}  // namespace costate
