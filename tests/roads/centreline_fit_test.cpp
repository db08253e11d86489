// Centre-line fits (roads/centreline_fit.hpp): a synthetic noisy ellipse against its exact
// curvature, widths re-expressed relative to the fitted line, the real Catalunya file (skipped when
// ../shared/tracks is absent), and the messages of bad CSV files.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "costate/errors.hpp"
#include "costate/roads/centreline_fit.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Ellipse {
  double a, b;
  double X(double t) const { return a * std::cos(t); }
  double Y(double t) const { return b * std::sin(t); }
  double Curvature(double t) const {
    return a * b / std::pow(a * a * std::sin(t) * std::sin(t) + b * b * std::cos(t) * std::cos(t), 1.5);
  }
  double Speed(double t) const { return std::hypot(a * std::sin(t), b * std::cos(t)); }
  // Parameter of the closest point to (x, y) (Newton from the angle).
  double Closest(double x, double y) const {
    double t = std::atan2(y / b, x / a);
    for (int k = 0; k < 30; ++k) {
      const double ex = X(t) - x, ey = Y(t) - y;
      const double dx = -a * std::sin(t), dy = b * std::cos(t);
      const double g = ex * dx + ey * dy;
      const double h = dx * dx + dy * dy + ex * -X(t) + ey * -Y(t);
      t -= g / h;
    }
    return t;
  }
};

// Points every `spacing` metres of arclength with Gaussian noise of `sigma` on x and y.
costate::CentrelineData NoisyEllipse(const Ellipse& e, double spacing, double sigma, double* perimeter) {
  const int fine = 200000;
  std::vector<double> t(fine + 1), s(fine + 1, 0.0);
  for (int k = 0; k <= fine; ++k) t[k] = 2 * kPi * k / fine;
  for (int k = 1; k <= fine; ++k) s[k] = s[k - 1] + 0.5 * (e.Speed(t[k - 1]) + e.Speed(t[k])) * (t[k] - t[k - 1]);
  *perimeter = s[fine];
  const int n = static_cast<int>(std::round(s[fine] / spacing));
  std::mt19937 rng(20240611);
  std::normal_distribution<double> noise(0.0, sigma);
  costate::CentrelineData data;
  data.name = "ellipse";
  int k = 0;
  for (int i = 0; i < n; ++i) {
    const double target = s[fine] * i / n;
    while (s[k + 1] < target) ++k;
    const double tt = t[k] + (t[k + 1] - t[k]) * (target - s[k]) / (s[k + 1] - s[k]);
    costate::CentrelinePoint p;
    p.x = e.X(tt) + noise(rng);
    p.y = e.Y(tt) + noise(rng);
    p.width_left = 5.0;
    p.width_right = 4.0;
    data.points.push_back(p);
  }
  return data;
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = std::string(COSTATE_TEST_TMP) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string ReadError(const std::string& path) {
  try {
    costate::ReadCentrelineCsv(path);
  } catch (const costate::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("a noisy ellipse: smooth curvature within a few percent, noise-level position error", "[roads]") {
  const Ellipse e{150.0, 100.0};
  double perimeter = 0.0;
  const costate::CentrelineData data = NoisyEllipse(e, 5.0, 0.1, &perimeter);
  const costate::Road road = costate::FitCentreline(data);
  const costate::RoadInfo& info = road.Info();
  REQUIRE(info.fit);
  const costate::RoadFitReport& fit = *info.fit;
  INFO(info.BriefReport());
  CHECK(road.Closed());
  CHECK(info.turning_number == 1);
  CHECK(info.fit->rule.find("RMS binding") != std::string::npos);
  CHECK(std::abs(info.closure_heading_error) < 1e-5);
  CHECK(info.closure_gap < 0.01);
  CHECK(road.Length() == Approx(perimeter).epsilon(1e-3));
  // Position error of the order of the noise (0.1 m on each coordinate, so 0.1 m across the line).
  CHECK(fit.rms_error > 0.05);
  CHECK(fit.rms_error <= 0.1);
  CHECK(fit.max_error < 0.5);
  // The fitted line is closer to the true ellipse than the points are.
  double true_sq = 0.0, kappa_err_max = 0.0, kappa_err_sq = 0.0, kappa_sq = 0.0;
  const std::vector<costate::RoadPoint>& samples = road.Samples();
  for (const costate::RoadPoint& p : samples) {
    const double t = e.Closest(p.x, p.y);
    true_sq += std::pow(std::hypot(p.x - e.X(t), p.y - e.Y(t)), 2);
    const double err = p.kappa - e.Curvature(t);
    kappa_err_max = std::max(kappa_err_max, std::abs(err));
    kappa_err_sq += err * err;
    kappa_sq += std::pow(e.Curvature(t), 2);
  }
  const double kappa_max = e.a / (e.b * e.b);
  INFO("curvature error: max " << kappa_err_max / kappa_max << " of the largest curvature, RMS "
                               << std::sqrt(kappa_err_sq / kappa_sq) << " relative");
  CHECK(std::sqrt(true_sq / samples.size()) < 0.06);
  CHECK(kappa_err_max < 0.05 * kappa_max);                 // within a few percent of the exact curvature (3.8 %)
  CHECK(std::sqrt(kappa_err_sq / kappa_sq) < 0.03);        // RMS, relative
  // What the fit replaces: the raw three-point curvature is off by tens of percent.
  CHECK(fit.raw_curvature_rms_deviation > 0.3 * std::sqrt(kappa_sq / samples.size()));
  CHECK(fit.raw_curvature_max > 1.3 * kappa_max);
  // Widths: the edges of the noisy points, re-expressed and smoothed, stay near 5 and 4 m.
  CHECK(info.width_left_min > 4.7);
  CHECK(info.width_left_max < 5.3);
  CHECK(info.width_right_min > 3.7);
  CHECK(info.width_right_max < 4.3);
  // Tables for a model: spline interpolation, covering the lap, periodic.
  const auto tables = road.ToDataTables();
  const costate::DataTable& kappa = tables.at("kappa");
  CHECK(kappa.Options().interpolation == costate::Interpolation::kSpline);
  CHECK(kappa.End() == Approx(road.Length()));
  CHECK(kappa.Values().front() == Approx(kappa.Values().back()).margin(1e-12));
}

TEST_CASE("widths are re-expressed relative to the fitted line", "[roads]") {
  // A circle of radius 100 whose points zig-zag by 0.3 m across it, each with widths that keep
  // the edges on circles of radius 100 - 5 (left, inside) and 100 + 4 (right).
  costate::CentrelineData data;
  const int n = 126;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * i / n, d = (i % 2 == 0 ? 0.3 : -0.3);  // d: to the left (inside)
    costate::CentrelinePoint p;
    p.x = (100 - d) * std::cos(t);
    p.y = (100 - d) * std::sin(t);
    p.width_left = 5 - d;
    p.width_right = 4 + d;
    data.points.push_back(p);
  }
  // A fixed lambda that damps the 10 m zig-zag about 1500-fold (its curvature, 0.3 (pi / 5)^2 =
  // 0.12 1/m, to below 1e-4) but shrinks the circle by about lambda h / R^3 = 1 cm only
  // (periodic_spline.hpp: the frequency response).
  costate::CentrelineFitOptions options;
  options.rule = costate::SmoothingRule::kFixed;
  options.smoothing = 2000.0;
  const costate::Road road = costate::FitCentreline(data, options);
  const costate::RoadFitReport& fit = *road.Info().fit;
  CHECK(fit.rms_error == Approx(0.3).margin(0.02));  // the zig-zag is smoothed away
  for (double s = 0; s < road.Length(); s += 7.3) {
    const costate::RoadPoint p = road.At(s);
    CHECK(std::hypot(p.x, p.y) == Approx(100).margin(0.02));
    CHECK(p.kappa == Approx(0.01).margin(2e-4));
    CHECK(std::hypot(p.LeftX(), p.LeftY()) == Approx(95).margin(0.05));
    CHECK(std::hypot(p.RightX(), p.RightY()) == Approx(104).margin(0.05));
  }
}

TEST_CASE("the fixed smoothing rule and the options' validation", "[roads]") {
  const Ellipse e{120.0, 90.0};
  double perimeter = 0.0;
  const costate::CentrelineData data = NoisyEllipse(e, 5.0, 0.05, &perimeter);
  costate::CentrelineFitOptions options;
  options.rule = costate::SmoothingRule::kFixed;
  options.smoothing = 0.0;  // interpolation
  const costate::Road interpolated = costate::FitCentreline(data, options);
  CHECK(interpolated.Info().fit->rms_error < 1e-6);
  options.smoothing = 50.0;
  const costate::Road smoothed = costate::FitCentreline(data, options);
  CHECK(smoothed.Info().fit->smoothing == 50.0);
  CHECK(smoothed.Info().fit->dkappa_ds_rms < 0.5 * interpolated.Info().fit->dkappa_ds_rms);
  options.smoothing = -1.0;
  CHECK_THROWS_WITH(costate::FitCentreline(data, options), Catch::Contains("smoothing must be >= 0"));
  options = {};
  options.target_rms = 0.0;
  CHECK_THROWS_WITH(costate::FitCentreline(data, options), Catch::Contains("target_rms must be positive"));
  CHECK(costate::SmoothingRuleFromString("fixed") == costate::SmoothingRule::kFixed);
  CHECK_THROWS_WITH(costate::SmoothingRuleFromString("fixd"), Catch::Contains("did you mean 'fixed'"));
}

TEST_CASE("the real Catalunya centre line (TUMFTM, ../shared/tracks)", "[roads]") {
  const std::string path = COSTATE_SHARED_TRACKS_DIR "/tumftm/Catalunya.csv";
  if (!std::filesystem::exists(path)) {
    WARN("skipped: " << path << " is absent (the track data live outside the project)");
    return;
  }
  const costate::CentrelineData data = costate::ReadCentrelineCsv(path);
  CHECK(data.points.size() == 931);
  CHECK(data.name == "Catalunya");
  const costate::Road road = costate::FitCentreline(data);
  const costate::RoadInfo& info = road.Info();
  const costate::RoadFitReport& fit = *info.fit;
  INFO(info.BriefReport());
  CHECK(road.Length() == Approx(4649.8).epsilon(0.005));
  CHECK(fit.input_length == Approx(4649.8).epsilon(1e-4));
  CHECK(std::abs(info.turning_number) == 1);  // one loop (clockwise: -1)
  CHECK(std::abs(info.closure_heading_error) < 1e-4);
  CHECK(info.closure_gap < 0.05);
  CHECK(fit.max_error < 1.0);
  CHECK(fit.rms_error < 0.3);
  // Plausible curvature: the tightest corner has a centre-line radius above 10 m.
  CHECK(std::max(-info.curvature_min, info.curvature_max) < 0.1);
  CHECK(info.width_left_min > 3.0);
  CHECK(info.width_right_min > 3.0);
}

TEST_CASE("centre-line CSV errors name the file and line", "[roads]") {
  const std::string header = "# x_m,y_m,w_tr_right_m,w_tr_left_m\n";
  const std::string good = "0,0,5,5\n10,0,5,5\n20,5,5,5\n10,10,5,5\n0,10,5,5\n";
  CHECK_THAT(ReadError(WriteTemp("bad_number.csv", header + "0,0,5,5\n10,abc,5,5\n")),
             Catch::EndsWith("bad_number.csv:3: field 2 ('abc') is not a number"));
  CHECK_THAT(ReadError(WriteTemp("bad_fields.csv", header + "0,0,5,5\n10,0,5\n")),
             Catch::Contains("bad_fields.csv:3: expected 4 comma-separated numbers") && Catch::Contains("got 3 fields"));
  CHECK_THAT(ReadError(WriteTemp("negative.csv", header + "0,0,5,-1\n")), Catch::Contains("negative.csv:2: negative width"));
  CHECK_THAT(ReadError(WriteTemp("repeat.csv", header + "0,0,5,5\n0,0,5,5\n")), Catch::Contains("repeat.csv:3: the same point as line 2"));
  CHECK_THAT(ReadError(WriteTemp("few.csv", header + "0,0,5,5\n1,0,5,5\n")), Catch::Contains("at least 5"));
  CHECK_THAT(ReadError(std::string(COSTATE_TEST_TMP) + "/missing.csv"), Catch::Contains("cannot open"));
  // A header naming the left width first swaps the columns; an explicit closing point is dropped.
  const costate::CentrelineData swapped =
      costate::ReadCentrelineCsv(WriteTemp("swapped.csv", "x_m,y_m,w_tr_left_m,w_tr_right_m\n0,0,7,3\n10,0,7,3\n20,5,7,3\n10,10,7,3\n0,10,7,3\n0,0,7,3\n"));
  CHECK(swapped.points.size() == 5);
  CHECK(swapped.points[0].width_left == 7);
  CHECK(swapped.points[0].width_right == 3);
  CHECK(costate::ReadCentrelineCsv(WriteTemp("good.csv", header + good)).points.size() == 5);
  // One point far off the others (found by fuzzing: the fit then allocated a sample per metre of a
  // 1e9 m road, or took seconds for a 1600 km one): refused with the two points and the spacing.
  const std::string outlier = header + "0,0,5,5\n100,0,5,5\n100,100,5,5\n50,150,5,5\n0,100,5,5\n-1e6,50,5,5\n";
  CHECK_THROWS_WITH(costate::LoadCentrelineCsv(WriteTemp("outlier.csv", outlier)),
                    Catch::Contains("outlier.csv: points 5 and 6 (counting from 1) are 1e+06 m apart") &&
                        Catch::Contains("times the median spacing") && Catch::Contains("(a point far off the others?)"));
}
