// Periodic cubic smoothing spline (Reinsch's spline on a closed curve), internal to roads/.
//
// For knots t_0 < ... < t_{n-1} < t_0 + T (period T) and values y_i it is the periodic C2 cubic f
// minimising
//     sum_i (y_i - f(t_i))^2 + lambda * integral over one period of f''(t)^2 dt,
// lambda >= 0 (units of t^3; lambda = 0 interpolates). With g_i = f(t_i), gamma_i = f''(t_i),
// h_i = t_{i+1} - t_i (cyclic), Q the cyclic tridiagonal matrix (Q g)_i = (g_{i+1} - g_i)/h_i -
// (g_i - g_{i-1})/h_{i-1} (symmetric) and R the cyclic tridiagonal (h_{i-1} + h_i)/3 on the
// diagonal, h_i/6 beside it, a periodic cubic spline satisfies Q g = R gamma and the penalty is
// gamma' R gamma; the minimiser solves (Green and Silverman 1994, section 2.3, made cyclic)
//     (R + lambda Q Q) gamma = Q y,   g = y - lambda Q gamma,
// a sparse symmetric positive definite (cyclic pentadiagonal) system.
//
// Frequency response on uniform knots h: a sinusoid of wavelength l is kept by the factor
// 1 / (1 + lambda h (2 pi / l)^4), so lambda corresponds to the cutoff wavelength
// 2 pi (lambda h)^(1/4) (CutoffWavelength()).
#pragma once

#include <vector>

namespace costate::roads_detail {

class PeriodicSpline {
 public:
  PeriodicSpline() = default;
  // Throws InputError for fewer than 3 knots, non-increasing knots or t_{n-1} >= t_0 + period.
  PeriodicSpline(std::vector<double> t, double period, const std::vector<double>& y, double lambda);

  // f and its first three derivatives at any t (taken modulo the period).
  void Evaluate(double t, double* f, double* f1, double* f2, double* f3) const;
  // The cubic of interval i (t_i to t_i+1) at t, which may be either end: one-sided derivatives at
  // the knots, where the third derivative jumps. t is not reduced.
  void EvaluateInInterval(int i, double t, double* f, double* f1, double* f2, double* f3) const;
  double Value(double t) const;

  const std::vector<double>& Knots() const { return t_; }
  const std::vector<double>& FittedValues() const { return g_; }
  double Period() const { return period_; }
  int Interval(double t) const;  // i with t_i <= t < t_{i+1} (t reduced to [t_0, t_0 + T))
  double Reduce(double t) const;   // into [t_0, t_0 + T)
  int Locate(double reduced) const;  // Interval() of an already reduced t (no second reduction)

  static double CutoffWavelength(double lambda, double mean_spacing);
  static double LambdaForCutoff(double wavelength, double mean_spacing);

 private:
  std::vector<double> t_, h_, g_, gamma_;
  double period_ = 0.0;
};

}  // namespace costate::roads_detail
