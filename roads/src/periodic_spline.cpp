#include "periodic_spline.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <string>

#include "costate/errors.hpp"

namespace costate::roads_detail {

constexpr double kPi = 3.14159265358979323846;

PeriodicSpline::PeriodicSpline(std::vector<double> t, double period, const std::vector<double>& y, double lambda)
    : t_(std::move(t)), period_(period) {
  const int n = static_cast<int>(t_.size());
  if (n < 3) throw InputError("periodic spline: fewer than 3 knots");
  if (static_cast<int>(y.size()) != n) throw InputError("periodic spline: knots and values differ in number");
  if (!(lambda >= 0.0) || !std::isfinite(lambda)) throw InputError("periodic spline: smoothing must be >= 0");
  h_.resize(n);
  for (int i = 0; i < n; ++i) {
    h_[i] = (i + 1 < n ? t_[i + 1] : t_[0] + period_) - t_[i];
    if (!(h_[i] > 0.0)) throw InputError("periodic spline: knots do not increase within one period");
  }
  // Assemble R + lambda Q Q (Q symmetric, so Q' Q = Q Q) and Q y.
  using Triplet = Eigen::Triplet<double>;
  std::vector<Triplet> rq, qq;
  auto at = [n](int i) { return ((i % n) + n) % n; };
  Eigen::SparseMatrix<double> Q(n, n), R(n, n);
  for (int i = 0; i < n; ++i) {
    const double hm = h_[at(i - 1)], hp = h_[i];
    qq.emplace_back(i, at(i - 1), 1.0 / hm);
    qq.emplace_back(i, i, -1.0 / hm - 1.0 / hp);
    qq.emplace_back(i, at(i + 1), 1.0 / hp);
    rq.emplace_back(i, at(i - 1), hm / 6);
    rq.emplace_back(i, i, (hm + hp) / 3);
    rq.emplace_back(i, at(i + 1), hp / 6);
  }
  Q.setFromTriplets(qq.begin(), qq.end());  // n = 3: the cyclic neighbours coincide and add up
  R.setFromTriplets(rq.begin(), rq.end());
  Eigen::VectorXd yv = Eigen::Map<const Eigen::VectorXd>(y.data(), n);
  Eigen::SparseMatrix<double> M = R;
  if (lambda > 0.0) M += lambda * (Q * Q);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(M);
  if (solver.info() != Eigen::Success) throw InputError("periodic spline: factorisation failed");
  const Eigen::VectorXd gamma = solver.solve(Q * yv);
  const Eigen::VectorXd g = lambda > 0.0 ? Eigen::VectorXd(yv - lambda * (Q * gamma)) : yv;
  g_.assign(g.data(), g.data() + n);
  gamma_.assign(gamma.data(), gamma.data() + n);
}

double PeriodicSpline::Reduce(double t) const {
  double r = std::fmod(t - t_[0], period_);
  if (r < 0) r += period_;
  if (!(r < period_)) r = 0.0;  // -tiny + period rounds to period
  return t_[0] + r;
}

int PeriodicSpline::Locate(double reduced) const {
  auto it = std::upper_bound(t_.begin(), t_.end(), reduced);
  return std::max(0, static_cast<int>(it - t_.begin()) - 1);
}

int PeriodicSpline::Interval(double t) const { return Locate(Reduce(t)); }

void PeriodicSpline::Evaluate(double t, double* f, double* f1, double* f2, double* f3) const {
  t = Reduce(t);  // reduced once: the interval and the local coordinate agree
  EvaluateInInterval(Locate(t), t, f, f1, f2, f3);
}

void PeriodicSpline::EvaluateInInterval(int i, double t, double* f, double* f1, double* f2, double* f3) const {
  const int n = static_cast<int>(t_.size());
  const int j = (i + 1) % n;
  const double h = h_[i];
  const double a = (t_[i] + h - t) / h, b = 1.0 - a;  // weights of knot i and knot i+1
  const double c0 = gamma_[i], c1 = gamma_[j];
  if (f) *f = a * g_[i] + b * g_[j] + ((a * a * a - a) * c0 + (b * b * b - b) * c1) * h * h / 6;
  if (f1) *f1 = (g_[j] - g_[i]) / h - (3 * a * a - 1) / 6 * h * c0 + (3 * b * b - 1) / 6 * h * c1;
  if (f2) *f2 = a * c0 + b * c1;
  if (f3) *f3 = (c1 - c0) / h;
}

double PeriodicSpline::Value(double t) const {
  double f;
  Evaluate(t, &f, nullptr, nullptr, nullptr);
  return f;
}

double PeriodicSpline::CutoffWavelength(double lambda, double mean_spacing) {
  return 2 * kPi * std::pow(lambda * mean_spacing, 0.25);
}

double PeriodicSpline::LambdaForCutoff(double wavelength, double mean_spacing) {
  return std::pow(wavelength / (2 * kPi), 4) / mean_spacing;
}

}  // namespace costate::roads_detail
