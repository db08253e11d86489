// Shared by the adapter tests: example models as discretisations, toy systems, wrappers that fail.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "costate/registry/backend.hpp"
#include "costate/registry/registry.hpp"
#include "costate/discretisation.hpp"
#include "costate/continuation/continuation.hpp"
#include "costate/run/run.hpp"
#include "costate/symbolic/generator.hpp"

namespace costate::test {

inline std::string ExamplePath(const std::string& name) { return std::string(COSTATE_EXAMPLES_DIR) + "/" + name + ".yaml"; }

inline Model LoadModel(const std::string& name) {
  symbolic::BuildOptions options;
  options.cache_dir = COSTATE_TEST_CACHE_DIR;
  return Model::FromFile(ExamplePath(name), options);
}

inline Problem LoadExample(const std::string& name) { return LoadModel(name).GetProblem(); }

// The example on its own mesh (the model file's intervals, uniform), or on `intervals`.
inline std::unique_ptr<Discretisation> MakeExample(const std::string& name, int intervals = 0) {
  Problem problem = LoadExample(name);
  if (intervals <= 0) intervals = symbolic::ReadSettings(ExamplePath(name)).mesh.intervals;
  return std::make_unique<Discretisation>(problem, Mesh::Uniform(intervals, problem.MeshBegin(), problem.MeshEnd()));
}

// The continuation phases of the model file, as `costate solve` builds them (run/run.hpp).
inline std::vector<ContinuationPhase> FilePhases(const std::string& name) { return ModelContinuation(LoadModel(name)); }

// Solves from *z with the backend, through the model's continuation when it has one. Returns the
// last solve's result; *continued is false when the continuation did not complete.
inline SolveResult SolveWithContinuation(SolverBackend& backend, Discretisation& disc,
                                         const std::vector<ContinuationPhase>& phases, std::vector<double>* z,
                                         bool* completed) {
  SolveResult last;
  if (phases.empty()) {
    last = backend.Solve(disc, z);
    *completed = last.Converged();
    return last;
  }
  ContinuationCallbacks callbacks;
  callbacks.set_parameter = [&](const std::string& name, double value, std::string* why) {
    try {
      disc.SetConstant(name, value);
      return true;
    } catch (const std::exception& e) {
      *why = e.what();
      return false;
    }
  };
  callbacks.solve_from = [&](std::vector<double>* zz) {
    last = backend.Solve(disc, zz);
    return SolveOutcome{last.Converged(), last.iterations, last.message};
  };
  ContinuationSummary summary = RunContinuation({}, phases, callbacks, z);
  *completed = summary.Completed() && last.Converged();
  return last;
}

// A small explicit system: F and J by lambdas, unknowns "u0", "u1", ..., equations "f0", ...
class ToySystem : public NonlinearSystem {
 public:
  using ResidualFn = std::function<void(const double*, double*)>;
  using JacobianFn = std::function<void(const double*, double*)>;  // dense, column-major n x n
  ToySystem(int n, ResidualFn f, JacobianFn j) : n_(n), f_(std::move(f)), j_(std::move(j)) {
    pattern_.rows = pattern_.cols = n;
    pattern_.col_ptr.push_back(0);
    for (int c = 0; c < n; ++c) {
      for (int r = 0; r < n; ++r) pattern_.row_index.push_back(r);
      pattern_.col_ptr.push_back(static_cast<int>(pattern_.row_index.size()));
    }
  }
  int Size() const override { return n_; }
  const SparsePattern& JacobianPattern() const override { return pattern_; }
  EvalStatus Residual(const double* z, double* f) override {
    f_(z, f);
    return {};
  }
  EvalStatus Jacobian(const double* z, double* values) override {
    j_(z, values);
    return {};
  }
  std::string UnknownName(int i) const override { return "u" + std::to_string(i); }
  std::string EquationName(int i) const override { return "f" + std::to_string(i); }
  void ScalingThresholds(double* t) const override { std::fill(t, t + n_, 1e-6); }

 private:
  int n_;
  ResidualFn f_;
  JacobianFn j_;
  SparsePattern pattern_;
};

// Forwards to another system but fails where told: a recoverable NaN for trial points outside a
// ball (max_i |z_i - centre_i| > radius), an unrecoverable code or an exception after a number of
// residual evaluations.
class FailingSystem : public NonlinearSystem {
 public:
  enum class Mode { kNaNOutsideBall, kUnrecoverableAfter, kThrowAfter };
  FailingSystem(NonlinearSystem* inner, Mode mode, std::vector<double> centre = {}, double radius = 0.0, int after = 0)
      : inner_(inner), mode_(mode), centre_(std::move(centre)), radius_(radius), after_(after) {}
  int Size() const override { return inner_->Size(); }
  const SparsePattern& JacobianPattern() const override { return inner_->JacobianPattern(); }
  EvalStatus Residual(const double* z, double* f) override {
    ++residuals_;
    if (mode_ == Mode::kNaNOutsideBall) {
      double distance = 0.0;
      for (int i = 0; i < Size(); ++i) distance = std::max(distance, std::fabs(z[i] - centre_[i]));
      if (distance > radius_) {
        ++refused_;
        for (int i = 0; i < Size(); ++i) f[i] = NAN;
        return {1, "NaN: trial point " + std::to_string(distance) + " from the centre"};
      }
    } else if (residuals_ > after_) {
      if (mode_ == Mode::kThrowAfter) throw std::runtime_error("the test system throws");
      return {-1, "the test system fails for good"};
    }
    return inner_->Residual(z, f);
  }
  EvalStatus Jacobian(const double* z, double* values) override { return inner_->Jacobian(z, values); }
  std::string UnknownName(int i) const override { return inner_->UnknownName(i); }
  std::string EquationName(int i) const override { return inner_->EquationName(i); }
  void ScalingThresholds(double* t) const override { inner_->ScalingThresholds(t); }
  int refused() const { return refused_; }
  int residuals() const { return residuals_; }

 private:
  NonlinearSystem* inner_;
  Mode mode_;
  std::vector<double> centre_;
  double radius_;
  int after_;
  int residuals_ = 0;
  int refused_ = 0;
};

// max_i |a_i - b_i| / max(1, |b_i|): the agreement of two solutions (relative, scaled).
inline double MaxScaledDifference(const std::vector<double>& a, const std::vector<double>& b, int* where = nullptr) {
  double worst = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double d = std::fabs(a[i] - b[i]) / std::max(1.0, std::fabs(b[i]));
    if (!(d <= worst)) {
      worst = d;
      if (where) *where = static_cast<int>(i);
    }
  }
  return worst;
}

inline std::unique_ptr<SolverBackend> Backend(const std::string& name) {
  std::string why;
  auto b = MakeBackend(name, &why);
  if (!b) throw std::runtime_error(why);
  return b;
}

}  // namespace costate::test
