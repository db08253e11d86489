// Test systems implementing costate::NonlinearSystem directly (no plugin), for the [newton] tests.
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "costate/nonlinear_system.hpp"

namespace costate {
namespace testing {

// Discretised Bratu problem u'' + c exp(u) = 0 on (0, 1), u(0) = u(1) = 0, with n interior nodes and
// the three-point second difference: F_i = (u_{i-1} - 2 u_i + u_{i+1}) / h^2 + c exp(u_i).
// Two solutions for 0 < c < c* ~ 3.5138 (fold), none above.
class BratuSystem : public NonlinearSystem {
 public:
  BratuSystem(int n, double c) : n_(n), c_(c), h_(1.0 / (n + 1)) {
    pattern_.rows = pattern_.cols = n;
    pattern_.col_ptr.push_back(0);
    for (int j = 0; j < n; ++j) {
      for (int i = std::max(0, j - 1); i <= std::min(n - 1, j + 1); ++i) pattern_.row_index.push_back(i);
      pattern_.col_ptr.push_back(static_cast<int>(pattern_.row_index.size()));
    }
  }
  void set_c(double c) { c_ = c; }
  double c() const { return c_; }
  double x(int i) const { return (i + 1) * h_; }

  int Size() const override { return n_; }
  const SparsePattern& JacobianPattern() const override { return pattern_; }
  EvalStatus Residual(const double* u, double* f) override {
    ++residual_calls;
    const double inv_h2 = 1.0 / (h_ * h_);
    for (int i = 0; i < n_; ++i) {
      const double left = i > 0 ? u[i - 1] : 0.0;
      const double right = i + 1 < n_ ? u[i + 1] : 0.0;
      f[i] = (left - 2.0 * u[i] + right) * inv_h2 + c_ * std::exp(u[i]);
    }
    return {};
  }
  EvalStatus Jacobian(const double* u, double* values) override {
    const double inv_h2 = 1.0 / (h_ * h_);
    for (int j = 0; j < n_; ++j) {
      for (int p = pattern_.col_ptr[j]; p < pattern_.col_ptr[j + 1]; ++p) {
        const int i = pattern_.row_index[p];
        values[p] = i == j ? -2.0 * inv_h2 + c_ * std::exp(u[j]) : inv_h2;
      }
    }
    return {};
  }
  std::string UnknownName(int i) const override {
    return "u at node " + std::to_string(i + 1) + " (x = " + std::to_string(x(i)) + ")";
  }
  std::string EquationName(int i) const override { return "Bratu equation at node " + std::to_string(i + 1); }
  void ScalingThresholds(double* threshold) const override {
    for (int i = 0; i < n_; ++i) threshold[i] = 1e-3;
  }

  int residual_calls = 0;

 private:
  int n_;
  double c_;
  double h_;
  SparsePattern pattern_;
};

// Exact solution of the continuous Bratu problem on its lower branch (c < c*):
// u(x) = -2 log(cosh((x - 1/2) t / 2) / cosh(t / 4)) with t = sqrt(2 c) cosh(t / 4).
inline double BratuExact(double c, double x) {
  double t = 1.0;
  for (int k = 0; k < 200; ++k) {  // fixed point, contracting on the lower branch
    t = std::sqrt(2.0 * c) * std::cosh(t / 4.0);
  }
  return -2.0 * std::log(std::cosh((x - 0.5) * t / 2.0) / std::cosh(t / 4.0));
}

// A small system given by callbacks, with a dense pattern. The Jacobian callback fills a row-major
// dense n x n matrix; entries are copied into the CSC pattern.
class DenseSystem : public NonlinearSystem {
 public:
  using ResidualFunction = std::function<EvalStatus(const double* z, double* f)>;
  using JacobianFunction = std::function<void(const double* z, double* dense_row_major)>;

  DenseSystem(int n, ResidualFunction residual, JacobianFunction jacobian)
      : n_(n), residual_(std::move(residual)), jacobian_(std::move(jacobian)), dense_(n * n) {
    pattern_.rows = pattern_.cols = n;
    pattern_.col_ptr.push_back(0);
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) pattern_.row_index.push_back(i);
      pattern_.col_ptr.push_back(static_cast<int>(pattern_.row_index.size()));
    }
    thresholds_.assign(n, 1e-6);
  }
  int Size() const override { return n_; }
  const SparsePattern& JacobianPattern() const override { return pattern_; }
  EvalStatus Residual(const double* z, double* f) override { return residual_(z, f); }
  EvalStatus Jacobian(const double* z, double* values) override {
    jacobian_(z, dense_.data());
    for (int j = 0; j < n_; ++j) {
      for (int i = 0; i < n_; ++i) values[j * n_ + i] = dense_[i * n_ + j];
    }
    return {};
  }
  std::string UnknownName(int i) const override { return "x" + std::to_string(i); }
  std::string EquationName(int i) const override { return "equation f" + std::to_string(i); }
  void ScalingThresholds(double* threshold) const override {
    for (int i = 0; i < n_; ++i) threshold[i] = thresholds_[i];
  }
  std::vector<double> thresholds_;

 private:
  int n_;
  ResidualFunction residual_;
  JacobianFunction jacobian_;
  std::vector<double> dense_;
  SparsePattern pattern_;
};

// G(Z) = S F(Z) for a constant dense non-singular S (row-major). Affine-invariant Newton must
// produce the same iterates for G as for F.
class ScaledSystem : public NonlinearSystem {
 public:
  ScaledSystem(NonlinearSystem* base, std::vector<double> s) : base_(base), s_(std::move(s)) {
    const int n = base->Size();
    pattern_.rows = pattern_.cols = n;
    pattern_.col_ptr.push_back(0);
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) pattern_.row_index.push_back(i);
      pattern_.col_ptr.push_back(static_cast<int>(pattern_.row_index.size()));
    }
    base_values_.resize(base->JacobianPattern().nnz());
    f_.resize(n);
  }
  int Size() const override { return base_->Size(); }
  const SparsePattern& JacobianPattern() const override { return pattern_; }
  EvalStatus Residual(const double* z, double* g) override {
    EvalStatus st = base_->Residual(z, f_.data());
    if (!st.ok()) return st;
    const int n = Size();
    for (int i = 0; i < n; ++i) {
      double sum = 0.0;
      for (int k = 0; k < n; ++k) sum += s_[i * n + k] * f_[k];
      g[i] = sum;
    }
    return {};
  }
  EvalStatus Jacobian(const double* z, double* values) override {
    EvalStatus st = base_->Jacobian(z, base_values_.data());
    if (!st.ok()) return st;
    const int n = Size();
    const SparsePattern& bp = base_->JacobianPattern();
    // Column j of S J is S times column j of J.
    for (int j = 0; j < n; ++j) {
      double* column = values + j * n;
      for (int i = 0; i < n; ++i) column[i] = 0.0;
      for (int p = bp.col_ptr[j]; p < bp.col_ptr[j + 1]; ++p) {
        const int k = bp.row_index[p];
        for (int i = 0; i < n; ++i) column[i] += s_[i * n + k] * base_values_[p];
      }
    }
    return {};
  }
  std::string UnknownName(int i) const override { return base_->UnknownName(i); }
  std::string EquationName(int i) const override { return "scaled " + base_->EquationName(i); }
  void ScalingThresholds(double* threshold) const override { base_->ScalingThresholds(threshold); }

 private:
  NonlinearSystem* base_;
  std::vector<double> s_;
  SparsePattern pattern_;
  std::vector<double> base_values_;
  std::vector<double> f_;
};

// F_i = atan(z_i - 1) + 0.1 (z_i - z_{i-1}) with z_{-1} = 1: root z = 1, lower bidiagonal Jacobian.
// Undamped Newton diverges from |z - 1| > 1.39 (atan's classic), so a far start needs damping.
class ArctanSystem : public NonlinearSystem {
 public:
  explicit ArctanSystem(int n) : n_(n) {
    pattern_.rows = pattern_.cols = n;
    pattern_.col_ptr.push_back(0);
    for (int j = 0; j < n; ++j) {
      pattern_.row_index.push_back(j);
      if (j + 1 < n) pattern_.row_index.push_back(j + 1);
      pattern_.col_ptr.push_back(static_cast<int>(pattern_.row_index.size()));
    }
  }
  int Size() const override { return n_; }
  const SparsePattern& JacobianPattern() const override { return pattern_; }
  EvalStatus Residual(const double* z, double* f) override {
    for (int i = 0; i < n_; ++i) {
      const double left = i > 0 ? z[i - 1] : 1.0;
      f[i] = std::atan(z[i] - 1.0) + 0.1 * (z[i] - left);
    }
    return {};
  }
  EvalStatus Jacobian(const double* z, double* values) override {
    for (int j = 0; j < n_; ++j) {
      int p = pattern_.col_ptr[j];
      const double d = z[j] - 1.0;
      values[p++] = 1.0 / (1.0 + d * d) + 0.1;
      if (j + 1 < n_) values[p] = -0.1;
    }
    return {};
  }
  std::string UnknownName(int i) const override { return "z" + std::to_string(i); }
  std::string EquationName(int i) const override { return "arctan equation " + std::to_string(i); }
  void ScalingThresholds(double* threshold) const override {
    for (int i = 0; i < n_; ++i) threshold[i] = 1e-2;
  }

 private:
  int n_;
  SparsePattern pattern_;
};

}  // namespace testing
}  // namespace costate
