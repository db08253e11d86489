#include "costate/data_table.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "costate/did_you_mean.hpp"
#include "costate/errors.hpp"
#include "csv.hpp"

namespace costate {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace

const char* ToString(Interpolation i) { return i == Interpolation::kLinear ? "linear" : "spline"; }

Interpolation InterpolationFromString(const std::string& s) {
  if (s == "linear") return Interpolation::kLinear;
  if (s == "spline") return Interpolation::kSpline;
  throw InputError("unknown interpolation '" + s + "'" + Suggestion(s, {"linear", "spline"}));
}

DataTable DataTable::FromCsv(const std::string& path, const DataTableOptions& options) {
  const detail::CsvFile file = detail::ReadCsvFile(path);
  if (file.rows.empty()) throw InputError(path + ": no data rows");
  int column = 1;
  if (!options.column.empty()) {
    if (file.header.empty())
      throw InputError(path + ": column '" + options.column + "' requested but the file has no header line");
    column = file.Column(options.column);
    if (column < 0) throw InputError(path + ": no column '" + options.column + "'" + Suggestion(options.column, file.header));
    if (column == 0) throw InputError(path + ": column '" + options.column + "' is the z column");
  }
  if (static_cast<int>(file.rows.front().size()) <= column)
    throw InputError(path + ":" + std::to_string(file.line_numbers.front()) + ": expected at least two columns (z, value)");
  std::vector<double> z, v;
  for (size_t i = 0; i < file.rows.size(); ++i) {
    const double zi = file.rows[i][0];
    if (!z.empty() && !(zi > z.back()))
      throw InputError(path + ":" + std::to_string(file.line_numbers[i]) + ": z = " + Num(zi) +
                       " does not increase (previous " + Num(z.back()) + ")");
    z.push_back(zi);
    v.push_back(file.rows[i][column]);
  }
  std::string origin = path;
  if (!options.column.empty()) origin += " column '" + options.column + "'";
  return DataTable(std::move(z), std::move(v), options, origin);
}

DataTable::DataTable(std::vector<double> z, std::vector<double> values, const DataTableOptions& options,
                     std::string origin)
    : z_(std::move(z)), values_(std::move(values)), options_(options), origin_(std::move(origin)) {
  if (z_.size() != values_.size())
    throw InputError(origin_ + ": " + std::to_string(z_.size()) + " z values but " + std::to_string(values_.size()) +
                     " function values");
  if (z_.size() < 2) throw InputError(origin_ + ": at least two points are needed (got " + std::to_string(z_.size()) + ")");
  for (size_t i = 0; i < z_.size(); ++i) {
    if (!std::isfinite(z_[i]) || !std::isfinite(values_[i]))
      throw InputError(origin_ + ": point " + std::to_string(i) + " is not finite");
    if (i > 0 && !(z_[i] > z_[i - 1]))
      throw InputError(origin_ + ": z = " + Num(z_[i]) + " at point " + std::to_string(i) + " does not increase (previous " +
                       Num(z_[i - 1]) + ")");
  }
  if (!(options_.smoothing >= 0.0) || !std::isfinite(options_.smoothing))
    throw InputError(origin_ + ": smoothing must be finite and >= 0 (got " + Num(options_.smoothing) + ")");
  if (options_.interpolation == Interpolation::kSpline && options_.spline_ends == SplineEnds::kNotAKnot &&
      options_.smoothing > 0.0)
    throw InputError(origin_ + ": a smoothing spline has natural ends; not-a-knot needs smoothing = 0");
  Fit();
}

void DataTable::Fit() {
  const int n = static_cast<int>(z_.size());
  fitted_ = values_;
  second_.assign(n, 0.0);
  if (options_.interpolation == Interpolation::kLinear || n == 2) return;
  std::vector<double> h(n - 1);
  for (int i = 0; i + 1 < n; ++i) h[i] = z_[i + 1] - z_[i];
  using Triplet = Eigen::Triplet<double>;
  using SparseMatrix = Eigen::SparseMatrix<double>;

  if (options_.spline_ends == SplineEnds::kNotAKnot) {
    if (n == 3) {
      // Not-a-knot on three points is the interpolating parabola: constant second derivative.
      const double s0 = (values_[1] - values_[0]) / h[0], s1 = (values_[2] - values_[1]) / h[1];
      second_.assign(3, 2.0 * (s1 - s0) / (h[0] + h[1]));
      return;
    }
    // Unknowns: second derivatives M_0..M_{n-1}. Interior rows: continuity of f' (the classical
    // tridiagonal rows, divided by 6); first and last rows: continuity of f''' at z_1, z_{n-2}.
    std::vector<Triplet> t;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
    t.emplace_back(0, 0, h[1]);
    t.emplace_back(0, 1, -(h[0] + h[1]));
    t.emplace_back(0, 2, h[0]);
    for (int j = 1; j + 1 < n; ++j) {
      t.emplace_back(j, j - 1, h[j - 1] / 6.0);
      t.emplace_back(j, j, (h[j - 1] + h[j]) / 3.0);
      t.emplace_back(j, j + 1, h[j] / 6.0);
      rhs[j] = (values_[j + 1] - values_[j]) / h[j] - (values_[j] - values_[j - 1]) / h[j - 1];
    }
    t.emplace_back(n - 1, n - 3, h[n - 2]);
    t.emplace_back(n - 1, n - 2, -(h[n - 3] + h[n - 2]));
    t.emplace_back(n - 1, n - 1, h[n - 3]);
    SparseMatrix a(n, n);
    a.setFromTriplets(t.begin(), t.end());
    Eigen::SparseLU<SparseMatrix> lu;
    lu.compute(a);
    if (lu.info() != Eigen::Success) throw InputError(origin_ + ": the not-a-knot spline system is singular");
    const Eigen::VectorXd m = lu.solve(rhs);
    for (int i = 0; i < n; ++i) second_[i] = m[i];
    return;
  }

  // Natural ends: Reinsch's algorithm (Green & Silverman's notation). Interior second derivatives
  // gamma (n - 2) solve (R + smoothing Q^T Q) gamma = Q^T y, the fitted values are
  // y - smoothing Q gamma; smoothing = 0 is the interpolating natural spline (R gamma = Q^T y).
  const int ni = n - 2;
  std::vector<Triplet> tq, tr;
  for (int j = 1; j + 1 < n; ++j) {
    const int c = j - 1;
    tq.emplace_back(j - 1, c, 1.0 / h[j - 1]);
    tq.emplace_back(j, c, -1.0 / h[j - 1] - 1.0 / h[j]);
    tq.emplace_back(j + 1, c, 1.0 / h[j]);
    tr.emplace_back(c, c, (h[j - 1] + h[j]) / 3.0);
    if (c + 1 < ni) {
      tr.emplace_back(c, c + 1, h[j] / 6.0);
      tr.emplace_back(c + 1, c, h[j] / 6.0);
    }
  }
  SparseMatrix q(n, ni), r(ni, ni);
  q.setFromTriplets(tq.begin(), tq.end());
  r.setFromTriplets(tr.begin(), tr.end());
  Eigen::Map<const Eigen::VectorXd> y(values_.data(), n);
  const Eigen::VectorXd qty = q.transpose() * y;
  SparseMatrix a = r;
  if (options_.smoothing > 0.0) a = SparseMatrix(r + options_.smoothing * SparseMatrix(q.transpose() * q));
  Eigen::SimplicialLDLT<SparseMatrix> ldlt;
  ldlt.compute(a);
  if (ldlt.info() != Eigen::Success) throw InputError(origin_ + ": the spline system is not positive definite");
  const Eigen::VectorXd gamma = ldlt.solve(qty);
  for (int j = 1; j + 1 < n; ++j) second_[j] = gamma[j - 1];
  if (options_.smoothing > 0.0) {
    const Eigen::VectorXd fit = y - options_.smoothing * (q * gamma);
    for (int i = 0; i < n; ++i) fitted_[i] = fit[i];
  }
}

bool DataTable::Covers(double z) const {
  if (options_.out_of_range == OutOfRange::kClamp) return std::isfinite(z);
  const double tol = 1e-12 * std::max({End() - Begin(), std::fabs(Begin()), std::fabs(End())});
  return z >= Begin() - tol && z <= End() + tol;
}

int DataTable::Locate(double z) const {
  if (!Covers(z))
    throw InputError(origin_ + ": z = " + Num(z) + " is outside the table [" + Num(Begin()) + ", " + Num(End()) + "]");
  const auto it = std::upper_bound(z_.begin(), z_.end(), z);
  int i = static_cast<int>(it - z_.begin()) - 1;
  return std::clamp(i, 0, static_cast<int>(z_.size()) - 2);
}

void DataTable::Evaluate(double z, double* value, double* derivative) const {
  const int i = Locate(z);
  double v, d;
  if (z < Begin() || z > End()) {
    // Clamped, or within the round-off tolerance: hold the end value.
    v = z < Begin() ? fitted_.front() : fitted_.back();
    d = 0.0;
    if (options_.out_of_range == OutOfRange::kError) {  // round-off: keep the end slope
      const double hz = z_[i + 1] - z_[i];
      d = (fitted_[i + 1] - fitted_[i]) / hz;
      if (options_.interpolation == Interpolation::kSpline)
        d += (z < Begin() ? -(2.0 * second_[i] + second_[i + 1]) : (second_[i] + 2.0 * second_[i + 1])) * hz / 6.0;
    }
  } else {
    const double hz = z_[i + 1] - z_[i];
    const double a = (z_[i + 1] - z) / hz, b = (z - z_[i]) / hz;
    v = a * fitted_[i] + b * fitted_[i + 1];
    d = (fitted_[i + 1] - fitted_[i]) / hz;
    if (options_.interpolation == Interpolation::kSpline) {
      v += ((a * a * a - a) * second_[i] + (b * b * b - b) * second_[i + 1]) * hz * hz / 6.0;
      d += (-(3.0 * a * a - 1.0) * second_[i] + (3.0 * b * b - 1.0) * second_[i + 1]) * hz / 6.0;
    }
  }
  if (value) *value = v;
  if (derivative) *derivative = d;
}

double DataTable::Value(double z) const {
  double v;
  Evaluate(z, &v, nullptr);
  return v;
}

double DataTable::Derivative(double z) const {
  double d;
  Evaluate(z, nullptr, &d);
  return d;
}

}  // namespace costate
