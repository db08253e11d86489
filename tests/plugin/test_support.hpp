// Shared helpers of the plugin tests: fixture paths, the analytic Dadebo optimum, a few plain
// Newton steps (a test device only: the real solver lives in adapters/newton) and a
// finite-difference Jacobian.
#pragma once

#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <cmath>
#include <string>
#include <vector>

#include "costate/discretisation.hpp"

namespace costate_test {

inline std::string TmpPath(const std::string& name) { return std::string(COSTATE_TEST_TMP) + "/" + name; }

// Dadebo: x'' = x, x(0) = x(1) = 1.
inline double XStar(double t) { return std::cosh(t - 0.5) / std::cosh(0.5); }
inline double LambdaStar(double t) { return 2.0 * std::sinh(t - 0.5) / std::cosh(0.5); }
inline const double kJStar = 2.0 * std::tanh(0.5);  // 0.924234314520...

// The analytic optimum sampled at the nodes (rho left 0).
inline std::vector<double> AnalyticZ(const costate::Discretisation& d) {
  std::vector<double> z(d.Size(), 0.0);
  for (int k = 0; k < d.GetMesh().NumNodes(); ++k) {
    const double t = d.GetMesh().Node(k);
    z[d.NodeOffset(k)] = XStar(t);
    z[d.NodeOffset(k) + 1] = LambdaStar(t);
  }
  return z;
}

inline double MaxAbs(const std::vector<double>& v) {
  double a = 0.0;
  for (double x : v) a = std::max(a, std::fabs(x));
  return a;
}

inline Eigen::SparseMatrix<double> Assemble(const costate::SparsePattern& p, const std::vector<double>& values) {
  Eigen::SparseMatrix<double> j(p.rows, p.cols);
  std::vector<Eigen::Triplet<double>> t;
  for (int c = 0; c < p.cols; ++c)
    for (int e = p.col_ptr[c]; e < p.col_ptr[c + 1]; ++e) t.emplace_back(p.row_index[e], c, values[e]);
  j.setFromTriplets(t.begin(), t.end());
  return j;
}

// Dense Jacobian from the sparse one.
inline Eigen::MatrixXd DenseJacobian(costate::Discretisation& d, const std::vector<double>& z) {
  std::vector<double> values(d.JacobianPattern().nnz());
  const costate::EvalStatus st = d.Jacobian(z.data(), values.data());
  if (!st.ok()) throw std::runtime_error(st.message);
  return Eigen::MatrixXd(Assemble(d.JacobianPattern(), values));
}

// Central differences of the residual, column by column.
inline Eigen::MatrixXd FiniteDifferenceJacobian(costate::Discretisation& d, const std::vector<double>& z) {
  const int n = d.Size();
  Eigen::MatrixXd fd(n, n);
  std::vector<double> zp = z, fp(n), fm(n);
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::fabs(z[j]));
    zp[j] = z[j] + h;
    if (!d.Residual(zp.data(), fp.data()).ok()) throw std::runtime_error("residual failed");
    zp[j] = z[j] - h;
    if (!d.Residual(zp.data(), fm.data()).ok()) throw std::runtime_error("residual failed");
    zp[j] = z[j];
    for (int i = 0; i < n; ++i) fd(i, j) = (fp[i] - fm[i]) / (2.0 * h);
  }
  return fd;
}

// A few undamped Newton steps with a sparse LU. Returns the final max-norm residual.
inline double NewtonSolve(costate::Discretisation& d, std::vector<double>* z, int iterations = 10, double tol = 1e-12) {
  const int n = d.Size();
  std::vector<double> f(n), values(d.JacobianPattern().nnz());
  for (int it = 0; it < iterations; ++it) {
    if (!d.Residual(z->data(), f.data()).ok()) throw std::runtime_error("residual failed");
    if (MaxAbs(f) <= tol) return MaxAbs(f);
    const costate::EvalStatus st = d.Jacobian(z->data(), values.data());
    if (!st.ok()) throw std::runtime_error(st.message);
    Eigen::SparseMatrix<double> j = Assemble(d.JacobianPattern(), values);
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.compute(j);
    if (lu.info() != Eigen::Success) throw std::runtime_error("singular Jacobian");
    const Eigen::VectorXd dz = lu.solve(Eigen::Map<Eigen::VectorXd>(f.data(), n));
    for (int i = 0; i < n; ++i) (*z)[i] -= dz[i];
  }
  d.Residual(z->data(), f.data());
  return MaxAbs(f);
}

}  // namespace costate_test
