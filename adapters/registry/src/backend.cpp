#include "costate/registry/backend.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <exception>
#include <ostream>
#include <cstdio>
#include <limits>

namespace costate {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string SafeName(const NonlinearSystem& system, int i, bool equation) {
  try {
    return equation ? system.EquationName(i) : system.UnknownName(i);
  } catch (...) {
    return (equation ? "equation " : "unknown ") + std::to_string(i);
  }
}

std::string Format(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

const char* ToString(SolveStatus status) {
  switch (status) {
#define COSTATE_X(name, meaning) \
  case SolveStatus::k##name: return #name;
    COSTATE_SOLVE_STATUS_LIST(COSTATE_X)
#undef COSTATE_X
  }
  return "Unknown";
}

const char* Describe(SolveStatus status) {
  switch (status) {
#define COSTATE_X(name, meaning) \
  case SolveStatus::k##name: return meaning;
    COSTATE_SOLVE_STATUS_LIST(COSTATE_X)
#undef COSTATE_X
  }
  return "unknown status";
}

bool FromString(const std::string& name, SolveStatus* status) {
  const std::string lower = Lower(name);
#define COSTATE_X(n, meaning)          \
  if (lower == Lower(#n)) {            \
    *status = SolveStatus::k##n;       \
    return true;                       \
  }
  COSTATE_SOLVE_STATUS_LIST(COSTATE_X)
#undef COSTATE_X
  return false;
}

std::string SolveResult::BriefReport() const {
  std::string s = backend + ": " + ToString(status);
  if (!backend_code_name.empty() && backend_code_name != ToString(status)) s += " (" + backend_code_name + ")";
  s += ", " + std::to_string(iterations) + " iterations, scaled residual " + Format(final_scaled_residual) + ", " +
       Format(timings.total) + " s";
  if (!Converged() && !message.empty()) s += ": " + message;
  return s;
}

double SolveResult::Detail(const std::string& name) const {
  for (const auto& [key, value] : details)
    if (key == name) return value;
  return kNaN;
}

SolverBackend::~SolverBackend() = default;

SolveResult SolverBackend::Solve(NonlinearSystem& system, std::vector<double>* z) {
  const auto start = std::chrono::steady_clock::now();
  SolveResult result;
  result.initial_scaled_residual = result.final_scaled_residual = std::numeric_limits<double>::quiet_NaN();
  std::string why;
  auto refuse = [&](SolveStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    if (log_ && print_level_ > 0) *log_ << Name() << ": " << result.message << "\n";
  };
  // The prologue every backend shares: built in, valid options, a square system, a finite start of
  // its size (an empty start is all zeros).
  const int n = system.Size();
  const SparsePattern& pattern = system.JacobianPattern();
  if (!Available(&why)) {
    refuse(SolveStatus::kUnavailable, "solver '" + std::string(Name()) + "' is unavailable: " + why);
  } else if (!ValidateOptions(&why)) {
    refuse(SolveStatus::kInvalidInput, "invalid option of solver '" + std::string(Name()) + "': " + why);
  } else if (n <= 0 || pattern.rows != n || pattern.cols != n || static_cast<int>(pattern.col_ptr.size()) != n + 1) {
    refuse(SolveStatus::kInvalidInput, "the system is empty or its Jacobian pattern (" + std::to_string(pattern.rows) + " x " +
                                           std::to_string(pattern.cols) + ") is not square of its " + std::to_string(n) +
                                           " unknowns");
  } else {
    if (z->empty()) z->assign(n, 0.0);
    int bad = -1;
    for (int i = 0; i < static_cast<int>(z->size()) && bad < 0; ++i)
      if (!std::isfinite((*z)[i])) bad = i;
    if (static_cast<int>(z->size()) != n)
      refuse(SolveStatus::kInvalidInput, "start vector has " + std::to_string(z->size()) + " entries, the system " + std::to_string(n));
    else if (bad >= 0)
      refuse(SolveStatus::kInvalidInput, "start value of " + SafeName(system, bad, false) + " is not finite");
    else
      result = DoSolve(system, z);
  }
  // The epilogue: one clock for every backend, and a root the system rejects is no solution.
  result.backend = Name();
  result.timings.total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.timings.solver = std::max(0.0, result.timings.total - result.timings.evaluation);
  if (!result.Converged()) return result;
  std::string defect;
  try {
    defect = system.RootDefect(z->data());
  } catch (const std::exception& e) {
    defect = std::string("the root could not be checked: ") + e.what();
  }
  if (defect.empty()) return result;
  result.status = SolveStatus::kRootRejected;
  result.message = defect;
  if (log_ && print_level_ > 0) *log_ << Name() << ": " << defect << "\n";
  return result;
}

bool SolverBackend::SetOption(const std::string& name, const std::string& value, std::string* why) {
  const OptionEntry* entry = table_.Find(name);
  if (!entry) return table_.Set(name, value, why);  // the "unknown option" message
  const std::string old_value = entry->get();
  if (!entry->set(value, why)) return false;
  std::string invalid;
  if (!ValidateOptions(&invalid)) {
    entry->set(old_value, nullptr);
    if (why) *why = "option '" + name + "' of solver '" + Name() + "': " + invalid;
    return false;
  }
  return true;
}

bool ScalingWeights(const NonlinearSystem& system, const double* z, std::vector<double>* w, std::string* why) {
  const int n = system.Size();
  std::vector<double> threshold(n, 0.0);
  system.ScalingThresholds(threshold.data());
  w->assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    if (!(threshold[i] > 0.0) || !std::isfinite(threshold[i])) {
      if (why) *why = "scaling threshold of " + SafeName(system, i, false) + " must be positive and finite";
      return false;
    }
    (*w)[i] = std::max(threshold[i], std::fabs(z[i]));
  }
  return true;
}

void RowScales(const SparsePattern& pattern, const double* values, const std::vector<double>& w,
               std::vector<double>* row_scale) {
  row_scale->assign(pattern.rows, 0.0);
  for (int j = 0; j < pattern.cols; ++j)
    for (int p = pattern.col_ptr[j]; p < pattern.col_ptr[j + 1]; ++p) {
      double& s = (*row_scale)[pattern.row_index[p]];
      s = std::max(s, std::fabs(values[p]) * w[j]);
    }
}

EvalStatus SafeResidual(NonlinearSystem& system, const double* z, double* f) {
  EvalStatus st;
  try {
    st = system.Residual(z, f);
  } catch (const std::exception& e) {
    return {-1, std::string("residual evaluation threw: ") + e.what()};
  } catch (...) {
    return {-1, "residual evaluation threw an unknown exception"};
  }
  if (!st.ok()) {
    if (st.message.empty()) st.message = "residual evaluation failed with code " + std::to_string(st.code);
    return st;
  }
  const int n = system.Size();
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(f[i])) return {1, "non-finite value " + Format(f[i]) + " in " + SafeName(system, i, true)};
  return st;
}

EvalStatus SafeJacobian(NonlinearSystem& system, const double* z, double* values) {
  EvalStatus st;
  try {
    st = system.Jacobian(z, values);
  } catch (const std::exception& e) {
    return {-1, std::string("Jacobian evaluation threw: ") + e.what()};
  } catch (...) {
    return {-1, "Jacobian evaluation threw an unknown exception"};
  }
  if (!st.ok()) {
    if (st.message.empty()) st.message = "Jacobian evaluation failed with code " + std::to_string(st.code);
    return st;
  }
  const SparsePattern& pattern = system.JacobianPattern();
  for (int j = 0; j < pattern.cols; ++j)
    for (int p = pattern.col_ptr[j]; p < pattern.col_ptr[j + 1]; ++p)
      if (!std::isfinite(values[p]))
        return {1, "non-finite Jacobian entry d(" + SafeName(system, pattern.row_index[p], true) + ")/d(" +
                       SafeName(system, j, false) + ")"};
  return st;
}

double ScaledResidualAt(NonlinearSystem& system, const double* z, std::string* why) {
  const int n = system.Size();
  std::vector<double> f(n), w;
  if (!ScalingWeights(system, z, &w, why)) return kNaN;
  EvalStatus st = SafeResidual(system, z, f.data());
  if (!st.ok()) {
    if (why) *why = st.message;
    return kNaN;
  }
  const SparsePattern& pattern = system.JacobianPattern();
  std::vector<double> values(pattern.nnz());
  st = SafeJacobian(system, z, values.data());
  if (!st.ok()) {
    if (why) *why = st.message;
    return kNaN;
  }
  std::vector<double> row_scale;
  RowScales(pattern, values.data(), w, &row_scale);
  double worst = 0.0;
  for (int i = 0; i < n; ++i) worst = std::max(worst, std::fabs(f[i]) / (row_scale[i] > 0.0 ? row_scale[i] : 1.0));
  return worst;
}

}  // namespace costate
