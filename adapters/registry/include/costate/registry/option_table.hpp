// A name -> setter table over a backend's typed options struct (the shape of CasADi's option
// tables), so `costate solve --solver-option NAME=VALUE` reaches a typed field.
//
// The struct stays the one source of truth (defaults documented in-class); the table only binds a
// name, a help line and a parser to a field. Unknown names are errors with a "did you mean".
//
//   costate::KinsolOptions options;
//   costate::OptionTable table("kinsol");
//   table.AddDouble("function_tolerance", &options.function_tolerance, "stop when ||fscale F||_inf <= this");
//   table.AddChoice("globalisation", {"linesearch", "none"}, ...);
//   std::string why;
//   if (!table.Set("function_tolerance", "1e-12", &why)) std::cerr << why;
//   // table.Set("fnorm_tol", "1", &why): "unknown option 'fnorm_tol' of solver 'kinsol' (did you mean ...?)"
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace costate {

struct OptionEntry {
  std::string name;
  std::string type;  // "double", "int", "bool", or "one of a|b|c"
  std::string help;
  // Parses and assigns; false with *why (naming the option and the expected type) on a bad value.
  std::function<bool(const std::string& value, std::string* why)> set;
  // The current value, formatted so that set(get()) restores it exactly.
  std::function<std::string()> get;
};

class OptionTable {
 public:
  explicit OptionTable(std::string solver_name = "") : solver_(std::move(solver_name)) {}

  void AddDouble(const std::string& name, double* field, const std::string& help);
  void AddInt(const std::string& name, int* field, const std::string& help);
  // Accepts true/false, 1/0, yes/no, on/off.
  void AddBool(const std::string& name, bool* field, const std::string& help);
  // An enum or a string with a fixed set of values: set_value gets one of choices (exact match
  // after lower-casing), get_value returns the current one.
  void AddChoice(const std::string& name, const std::vector<std::string>& choices,
                 std::function<void(const std::string&)> set_value, std::function<std::string()> get_value,
                 const std::string& help);

  // Sets one option. False with *why:
  //   "unknown option 'max_iter' of solver 'kinsol' (did you mean 'max_iterations'?)"
  //   "unknown option 'zzz' of solver 'kinsol' (known: function_tolerance, ...)"
  //   "option 'max_iterations' of solver 'kinsol' expects an integer, got 'ten'"
  bool Set(const std::string& name, const std::string& value, std::string* why) const;
  // Nullptr when the name is unknown.
  const OptionEntry* Find(const std::string& name) const;
  std::vector<std::string> Names() const;
  const std::vector<OptionEntry>& Entries() const { return entries_; }
  // (name, current value) of every option, in table order: "the options used" of summary.json.
  std::vector<std::pair<std::string, std::string>> Values() const;
  const std::string& SolverName() const { return solver_; }

 private:
  std::string Prefix(const std::string& name) const;
  std::string solver_;
  std::vector<OptionEntry> entries_;
};

// " (did you mean 'a'?)", " (did you mean 'a', 'b' or 'c'?)" for up to max_names candidates close
// in edit distance or containing the name (or contained in it), nearest first; otherwise
// " (known: every candidate)"; "" without candidates.
std::string NearestNames(const std::string& name, const std::vector<std::string>& candidates, int max_names = 3);

// Shortest text that reads back as exactly the same double (%.17g trimmed to the shortest exact form).
std::string FormatExactDouble(double value);

}  // namespace costate
