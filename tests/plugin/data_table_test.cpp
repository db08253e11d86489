#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "costate/data_table.hpp"
#include "costate/errors.hpp"
#include "test_support.hpp"

using costate::DataTable;
using costate::DataTableOptions;
using costate::Interpolation;
using Catch::Detail::Approx;

namespace {

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = costate_test::TmpPath(name);
  std::ofstream(path) << text;
  return path;
}

std::string CsvError(const std::string& path, const DataTableOptions& options = {}) {
  try {
    DataTable::FromCsv(path, options);
  } catch (const costate::InputError& e) {
    return e.what();
  }
  return "(read)";
}

// A non-uniform set of points on [0, 2].
std::vector<double> Points(int n) {
  std::vector<double> z(n);
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / (n - 1);
    z[i] = 2.0 * (s + 0.15 * std::sin(3.0 * s) * s * (1 - s));
  }
  return z;
}

DataTableOptions Spline(costate::SplineEnds ends = costate::SplineEnds::kNatural, double smoothing = 0.0) {
  DataTableOptions o;
  o.interpolation = Interpolation::kSpline;
  o.spline_ends = ends;
  o.smoothing = smoothing;
  return o;
}

}  // namespace

TEST_CASE("linear interpolation is exact on a linear function", "[plugin][data]") {
  const std::vector<double> z = Points(7);
  std::vector<double> v;
  for (double x : z) v.push_back(3.0 - 2.5 * x);
  const DataTable t(z, v);
  for (double x : {0.0, 0.13, 0.77, 1.5, 1.999, 2.0}) {
    CHECK(t.Value(x) == Approx(3.0 - 2.5 * x).margin(1e-14));
    CHECK(t.Derivative(x) == Approx(-2.5));
  }
  // Piecewise: the midpoint of an interval of a parabola.
  const DataTable p({0.0, 1.0, 2.0}, {0.0, 1.0, 4.0});
  CHECK(p.Value(1.5) == Approx(2.5));
  CHECK(p.Derivative(1.0) == Approx(3.0));  // the interval to the right
  CHECK(p.Derivative(2.0) == Approx(3.0));  // the last interval at the last point
}

TEST_CASE("splines", "[plugin][data]") {
  const std::vector<double> z = Points(9);
  auto cubic = [](double x) { return 0.5 - x + 0.75 * x * x - 0.3 * x * x * x; };
  auto dcubic = [](double x) { return -1.0 + 1.5 * x - 0.9 * x * x; };
  std::vector<double> v;
  for (double x : z) v.push_back(cubic(x));

  SECTION("not-a-knot interpolation is exact on a cubic") {
    const DataTable t(z, v, Spline(costate::SplineEnds::kNotAKnot));
    for (double x = 0.0; x <= 2.0; x += 0.0625) {
      CHECK(t.Value(x) == Approx(cubic(x)).margin(1e-12));
      CHECK(t.Derivative(x) == Approx(dcubic(x)).margin(1e-11));
    }
  }
  SECTION("natural interpolation passes through the points, is C2, and is exact on a line") {
    const DataTable t(z, v, Spline());
    for (size_t i = 0; i < z.size(); ++i) CHECK(t.Value(z[i]) == Approx(v[i]).margin(1e-13));
    // C1 at an interior point: one-sided differences agree.
    const double zi = z[4], e = 1e-7;
    CHECK((t.Value(zi + e) - t.Value(zi)) / e == Approx((t.Value(zi) - t.Value(zi - e)) / e).epsilon(1e-5));
    CHECK(t.Derivative(zi + 1e-9) == Approx(t.Derivative(zi - 1e-9)).epsilon(1e-7));
    // Far from the natural ends the cubic is reproduced closely, and better on a finer table.
    const std::vector<double> fine = Points(33);
    std::vector<double> vf;
    for (double x : fine) vf.push_back(cubic(x));
    const DataTable tf(fine, vf, Spline());
    CHECK(std::fabs(tf.Value(1.0) - cubic(1.0)) < std::fabs(t.Value(1.0) - cubic(1.0)));
    CHECK(tf.Value(1.0) == Approx(cubic(1.0)).margin(1e-5));
    std::vector<double> line;
    for (double x : z) line.push_back(1.0 + 4.0 * x);
    const DataTable tl(z, line, Spline());
    CHECK(tl.Value(0.333) == Approx(1.0 + 4.0 * 0.333));
    CHECK(tl.Derivative(1.777) == Approx(4.0));
  }
  SECTION("three points: not-a-knot is the parabola") {
    const DataTable t({0.0, 1.0, 3.0}, {1.0, 2.0, 10.0}, Spline(costate::SplineEnds::kNotAKnot));
    CHECK(t.Value(2.0) == Approx(5.0));  // 1 + x^2 ... through (0,1), (1,2), (3,10)
    CHECK(t.Derivative(2.0) == Approx(4.0));
  }
  SECTION("Reinsch smoothing: exact on a line, regression line in the limit") {
    std::vector<double> noisy;
    for (size_t i = 0; i < z.size(); ++i) noisy.push_back(2.0 - 0.5 * z[i] + ((i % 2) ? 0.1 : -0.1));
    const DataTable mild(z, noisy, Spline(costate::SplineEnds::kNatural, 1e-3));
    const DataTable strong(z, noisy, Spline(costate::SplineEnds::kNatural, 1e8));
    // Least-squares line through the noisy data.
    double sz = 0, sv = 0, szz = 0, szv = 0;
    const double n = static_cast<double>(z.size());
    for (size_t i = 0; i < z.size(); ++i) {
      sz += z[i];
      sv += noisy[i];
      szz += z[i] * z[i];
      szv += z[i] * noisy[i];
    }
    const double slope = (n * szv - sz * sv) / (n * szz - sz * sz), intercept = (sv - slope * sz) / n;
    for (double x : {0.0, 0.7, 1.3, 2.0}) CHECK(strong.Value(x) == Approx(intercept + slope * x).margin(1e-6));
    CHECK(strong.Derivative(1.1) == Approx(slope).margin(1e-6));
    // Mild smoothing stays near the data but no longer interpolates it.
    CHECK(std::fabs(mild.FittedValues()[4] - noisy[4]) > 1e-6);
    CHECK(std::fabs(mild.FittedValues()[4] - noisy[4]) < 0.1);
    std::vector<double> line;
    for (double x : z) line.push_back(2.0 - 0.5 * x);
    const DataTable smooth_line(z, line, Spline(costate::SplineEnds::kNatural, 10.0));
    CHECK(smooth_line.Value(0.9) == Approx(2.0 - 0.45));
  }
}

TEST_CASE("outside the table: error by default, or clamp", "[plugin][data]") {
  const DataTable t({0.0, 1.0}, {0.0, 2.0}, DataTableOptions{}, "kappa table");
  CHECK_THROWS_WITH(t.Value(1.5), "kappa table: z = 1.5 is outside the table [0, 1]");
  CHECK(t.Value(1.0 + 1e-15) == Approx(2.0));  // round-off at the end is accepted
  CHECK_FALSE(t.Covers(-0.1));
  DataTableOptions clamp;
  clamp.out_of_range = costate::OutOfRange::kClamp;
  const DataTable c({0.0, 1.0}, {0.0, 2.0}, clamp);
  CHECK(c.Value(5.0) == 2.0);
  CHECK(c.Derivative(5.0) == 0.0);
  CHECK(c.Value(-5.0) == 0.0);
  CHECK(c.Covers(1e9));
}

TEST_CASE("data tables from CSV files", "[plugin][data]") {
  const std::string good = WriteFile("track.csv",
                                     "# a track\n"
                                     "s, kappa, width\n"
                                     "0, 0.0, 5\n"
                                     "\n"
                                     "# a comment between rows\n"
                                     "10, 0.02, 6\n"
                                     "20, 0.02, 7\n");
  const DataTable t = DataTable::FromCsv(good);
  CHECK(t.size() == 3);
  CHECK(t.Value(5.0) == Approx(0.01));
  DataTableOptions width;
  width.column = "width";
  const DataTable w = DataTable::FromCsv(good, width);
  CHECK(w.Value(15.0) == Approx(6.5));
  CHECK(w.Origin() == good + " column 'width'");

  const std::string plain = WriteFile("plain.csv", "0 1\n1 3\n2 5\n");
  CHECK(DataTable::FromCsv(plain).Value(1.5) == Approx(4.0));

  CHECK(CsvError(costate_test::TmpPath("missing.csv")) ==
        "cannot open '" + costate_test::TmpPath("missing.csv") + "': no such file or not readable");
  const std::string bad = WriteFile("bad.csv", "s,kappa\n0,1\n1,abc\n");
  CHECK(CsvError(bad) == bad + ":3: cannot parse 'abc' as a number (column 2)");
  const std::string order = WriteFile("order.csv", "0,1\n# c\n2,1\n1,1\n");
  CHECK(CsvError(order) == order + ":4: z = 1 does not increase (previous 2)");
  const std::string ragged = WriteFile("ragged.csv", "s,kappa\n0,1\n1\n");
  CHECK(CsvError(ragged) == ragged + ":3: expected 2 fields, found 1");
  DataTableOptions kapa;
  kapa.column = "kapa";
  CHECK(CsvError(good, kapa) == good + ": no column 'kapa' (did you mean 'kappa'?)");
  CHECK(CsvError(plain, kapa) == plain + ": column 'kapa' requested but the file has no header line");
  const std::string one = WriteFile("one.csv", "z,v\n0,1\n");
  CHECK(CsvError(one) == one + ": at least two points are needed (got 1)");
}

TEST_CASE("table construction errors", "[plugin][data]") {
  CHECK_THROWS_WITH(DataTable({0.0, 1.0}, {1.0}), "data table: 2 z values but 1 function values");
  CHECK_THROWS_WITH(DataTable({0.0, 0.0}, {1.0, 2.0}), "data table: z = 0 at point 1 does not increase (previous 0)");
  CHECK_THROWS_WITH(DataTable({0.0, 1.0, 2.0}, {1.0, 2.0, 3.0}, Spline(costate::SplineEnds::kNotAKnot, 1.0)),
                    "data table: a smoothing spline has natural ends; not-a-knot needs smoothing = 0");
  CHECK_THROWS_WITH(costate::InterpolationFromString("splin"), "unknown interpolation 'splin' (did you mean 'spline'?)");
}
