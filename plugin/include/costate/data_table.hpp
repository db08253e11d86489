// A tabulated data function d(z) of the independent variable (method.md section 1: road
// curvature kappa(s), half-widths), evaluated with its derivative d'(z) at the mesh midpoints.
//
// Interpolation:
//  * linear: piecewise linear; the derivative is the slope of the interval to the right of z
//    (of the last interval at the last point). Not differentiable at the points: prefer a spline
//    for data that enter the dynamics, since Newton needs d'(z) to be meaningful.
//  * spline: a cubic spline, C2.
//      smoothing = 0: interpolating, with natural ends (f'' = 0 at both ends) by default, or
//      not-a-knot ends (exact on any cubic: the better choice for interpolating smooth data).
//      smoothing > 0: Reinsch's smoothing spline, natural ends: the f minimising
//        sum_i (y_i - f(z_i))^2 + smoothing * integral f''(z)^2 dz.
//      smoothing has the units of z^3 (the penalty integral has those of y^2 / z^3), so scale it
//      with the data's spacing; smoothing -> infinity tends to the least-squares straight line.
// Outside [z_0, z_last] (beyond a relative round-off of 1e-12 of the range), Value() and
// Derivative() throw InputError by default; with OutOfRange::kClamp they hold the end value with a
// zero derivative (the derivative of the clamped function). The Discretisation checks coverage of
// the mesh once, so a solve never throws here.
//
//   costate::DataTableOptions options;
//   options.interpolation = costate::Interpolation::kSpline;
//   options.column = "kappa";
//   costate::DataTable kappa = costate::DataTable::FromCsv("track.csv", options);
//   double k = kappa.Value(120.0), dk = kappa.Derivative(120.0);
//
// CSV files: a first column z and one or more value columns separated by commas; blank lines and
// lines starting with '#' are skipped; a first line with a non-numeric field is a header naming
// the columns. Without `column`, the value is the second column.
#pragma once

#include <string>
#include <vector>

namespace costate {

enum class Interpolation { kLinear, kSpline };
const char* ToString(Interpolation i);                    // "linear", "spline"
Interpolation InterpolationFromString(const std::string& s);  // throws InputError

enum class SplineEnds { kNatural, kNotAKnot };
enum class OutOfRange { kError, kClamp };

struct DataTableOptions {
  Interpolation interpolation = Interpolation::kLinear;
  double smoothing = 0.0;  // spline only; >= 0
  SplineEnds spline_ends = SplineEnds::kNatural;  // kNotAKnot needs smoothing = 0
  std::string column;      // value column by header name; empty: the second column
  OutOfRange out_of_range = OutOfRange::kError;
};

class DataTable {
 public:
  // Throws InputError: missing file, unparsable line (file:line), unknown column, fewer than two
  // points, non-increasing z (file:line).
  static DataTable FromCsv(const std::string& path, const DataTableOptions& options = {});
  // From vectors (e.g. a track's curvature). `origin` names the table in messages.
  DataTable(std::vector<double> z, std::vector<double> values, const DataTableOptions& options = {},
            std::string origin = "data table");

  double Value(double z) const;
  double Derivative(double z) const;
  void Evaluate(double z, double* value, double* derivative) const;

  // True when z is inside the table (with the round-off tolerance) or the table clamps.
  bool Covers(double z) const;
  double Begin() const { return z_.front(); }
  double End() const { return z_.back(); }
  int size() const { return static_cast<int>(z_.size()); }
  const std::vector<double>& Z() const { return z_; }
  const std::vector<double>& Values() const { return values_; }  // as given
  // The spline's values at the points (equal to Values() unless smoothing > 0).
  const std::vector<double>& FittedValues() const { return fitted_; }
  const DataTableOptions& Options() const { return options_; }
  const std::string& Origin() const { return origin_; }

 private:
  void Fit();
  int Locate(double z) const;  // interval index, throws InputError outside (kError)

  std::vector<double> z_, values_, fitted_;
  std::vector<double> second_;  // spline second derivatives at the points
  DataTableOptions options_;
  std::string origin_;
};

}  // namespace costate
