// Road (roads/road.hpp): evaluation, wrapping, sampling, and the data tables a model reads.
#include <catch2/catch.hpp>

#include <cmath>

#include "costate/errors.hpp"
#include "costate/roads/segment_track.hpp"
#include "costate/roads/track.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

costate::Road FromYaml(const std::string& text) {
  return costate::BuildRoad(costate::ParseSegmentTrack(text, "test.yaml"));
}

}  // namespace

TEST_CASE("data tables of a segment road: names, coverage, exact linear interpolation", "[roads]") {
  const costate::Road road = costate::DefaultCircuit();
  const auto tables = road.ToDataTables();
  REQUIRE(tables.size() == 3);
  const costate::DataTable& kappa = tables.at("kappa");
  const costate::DataTable& wl = tables.at("wL");
  const costate::DataTable& wr = tables.at("wR");
  CHECK(kappa.Begin() == 0.0);
  CHECK(kappa.End() == Approx(road.Length()).epsilon(1e-15));
  CHECK(kappa.Options().interpolation == costate::Interpolation::kLinear);
  CHECK(kappa.size() >= 0.99 * road.Length());  // about one point per metre
  // Piecewise linear curvature with every segment joint in the table: linear interpolation is exact.
  for (double s = 0.0; s < road.Length(); s += 0.731) {
    CHECK(kappa.Value(s) == Approx(road.Kappa(s)).margin(1e-12));
    CHECK(wl.Value(s) == Approx(road.WidthLeft(s)).margin(1e-12));
    CHECK(wr.Value(s) == Approx(road.WidthRight(s)).margin(1e-12));
  }
  // Closed and G2: the tables are periodic.
  CHECK(kappa.Values().front() == Approx(kappa.Values().back()).margin(1e-14));
  CHECK(wl.Values().front() == Approx(wl.Values().back()).margin(1e-14));

  costate::RoadTableOptions options;
  options.kappa_name = "k";
  options.width_left_name = "left";
  options.width_right_name = "right";
  options.step = 5.0;
  options.interpolation = costate::Interpolation::kSpline;
  const auto named = road.ToDataTables(options);
  CHECK(named.count("k") == 1);
  CHECK(named.count("left") == 1);
  CHECK(named.count("right") == 1);
  CHECK(named.at("k").Options().interpolation == costate::Interpolation::kSpline);
  CHECK(named.at("k").size() < kappa.size() / 4);
  options.width_right_name = "k";
  CHECK_THROWS_AS(road.ToDataTables(options), costate::InputError);
}

TEST_CASE("a curvature jump becomes a short ramp in the tables", "[roads]") {
  const costate::Road road = costate::LoadRoad("embedded:u_curve");
  costate::RoadTableOptions options;
  const auto tables = road.ToDataTables(options);
  const costate::DataTable& kappa = tables.at("kappa");
  // Ramp of jump_ramp = 0.5 m centred on s = 50 and on s = 50 + 50 pi.
  const std::vector<double>& z = kappa.Z();
  CHECK(std::find(z.begin(), z.end(), 49.75) != z.end());
  CHECK(std::find(z.begin(), z.end(), 50.25) != z.end());
  CHECK(kappa.Value(49.75) == 0.0);
  CHECK(kappa.Value(50.25) == Approx(0.02));
  CHECK(kappa.Value(50.0) == Approx(0.01));
  CHECK(kappa.Value(10.0) == 0.0);
  CHECK(kappa.Value(120.0) == Approx(0.02));
  const double end_of_arc = 50 + 50 * kPi;
  CHECK(kappa.Value(end_of_arc - 0.25) == Approx(0.02));
  CHECK(kappa.Value(end_of_arc + 0.25) == Approx(0.0).margin(1e-15));
  for (size_t i = 1; i < z.size(); ++i) CHECK(z[i] > z[i - 1]);
}

TEST_CASE("At wraps on closed roads and throws outside an open one", "[roads]") {
  const costate::Road ring = costate::DefaultCircuit();
  const double L = ring.Length();
  CHECK(ring.Kappa(L + 600.0) == Approx(ring.Kappa(600.0)).margin(1e-12));
  CHECK(ring.X(-100.0) == Approx(ring.X(L - 100.0)).margin(1e-6));
  const costate::Road u = costate::LoadRoad("embedded:u_curve");
  CHECK_THROWS_AS(u.At(-1.0), costate::InputError);
  CHECK_THROWS_WITH(u.At(u.Length() + 1.0), Catch::Contains("outside [0, "));
  CHECK_NOTHROW(u.At(u.Length() * (1 + 1e-12)));
}

TEST_CASE("Sample: a whole number of steps, every joint, both limits of a jump", "[roads]") {
  const costate::Road u = costate::LoadRoad("embedded:u_curve");
  const std::vector<costate::RoadPoint> points = u.Sample(10.0);
  CHECK(points.front().s == 0.0);
  CHECK(points.back().s == Approx(u.Length()));
  int at_joint = 0;
  for (const costate::RoadPoint& p : points)
    if (std::abs(p.s - 50.0) < 1e-9) ++at_joint;
  CHECK(at_joint == 2);  // kappa 0 and 0.02
  CHECK_THROWS_AS(u.Sample(0.0), costate::InputError);
}

TEST_CASE("edges lie along the normals, left positive", "[roads]") {
  const costate::Road road = FromYaml("width: {left: 3, right: 2}\nsegments:\n  - straight: 100\n");
  const costate::RoadPoint p = road.At(40.0);
  CHECK(p.LeftX() == Approx(40.0));
  CHECK(p.LeftY() == Approx(3.0));
  CHECK(p.RightY() == Approx(-2.0));
  CHECK(road.Info().BriefReport().find("open road, length 100.000 m") != std::string::npos);
}

TEST_CASE("a Road rejects bad samples", "[roads]") {
  costate::RoadPoint a, b;
  b.s = -1.0;
  CHECK_THROWS_AS(costate::Road({a}, false, {}), costate::InputError);
  CHECK_THROWS_AS(costate::Road({a, b}, false, {}), costate::InputError);
  b.s = 0.0;
  CHECK_THROWS_WITH(costate::Road({a, b}, false, {}), Catch::Contains("zero length"));
}
