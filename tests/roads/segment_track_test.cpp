// Segment tracks (roads/segment_track.hpp): geometry against closed forms, clothoids, closure at
// load time, the embedded circuit, and the messages of bad files.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "costate/errors.hpp"
#include "costate/roads/segment_track.hpp"
#include "costate/roads/track.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

costate::Road FromYaml(const std::string& text) {
  return costate::BuildRoad(costate::ParseSegmentTrack(text, "test.yaml"));
}

std::string ErrorOf(const std::string& text) {
  try {
    FromYaml(text);
  } catch (const costate::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("a circle of radius R has curvature 1/R and closes", "[roads]") {
  for (const char* direction : {"left", "right"}) {
    const double R = 80.0, sign = std::string(direction) == "left" ? 1.0 : -1.0;
    const costate::Road road = FromYaml(std::string("closed: true\nwidth: {left: 4, right: 3}\nsegments:\n"
                                                    "  - arc: {radius: 80, angle: 360, direction: ") + direction + "}\n");
    CHECK(road.Closed());
    CHECK(road.Length() == Approx(2 * kPi * R).epsilon(1e-12));
    for (double s : {0.0, 1.3, 100.0, 250.7, road.Length()}) {
      CHECK(road.Kappa(s) == Approx(sign / R).epsilon(1e-12));
      const costate::RoadPoint p = road.At(s);
      // On the circle about (0, sign R), heading s / R.
      CHECK(std::hypot(p.x, p.y - sign * R) == Approx(R).epsilon(1e-9));
      CHECK(p.psi == Approx(sign * s / R).margin(1e-9));
      CHECK(p.width_left == 4.0);
      CHECK(p.width_right == 3.0);
    }
    const costate::RoadInfo& info = road.Info();
    CHECK(info.turning_number == (sign > 0 ? 1 : -1));
    CHECK(std::abs(info.closure_heading_error) < 1e-9);
    CHECK(info.closure_gap < 1e-6);
    CHECK(info.closure_curvature_jump == 0.0);
  }
}

TEST_CASE("the U-curve: length 100 + 50 pi, apex (100, 50), end (0, 100) heading west", "[roads]") {
  const costate::Road road = costate::LoadRoad(COSTATE_TRACKS_DIR "/u_curve.yaml");
  CHECK_FALSE(road.Closed());
  CHECK(road.Length() == Approx(100 + 50 * kPi).epsilon(1e-12));
  // Straight east to (50, 0), half circle about (50, 50) to (50, 100) heading west, straight to (0, 100).
  const costate::RoadPoint arc_start = road.At(50.0), apex = road.At(50 + 25 * kPi), arc_end = road.At(50 + 50 * kPi),
                           end = road.At(road.Length());
  CHECK(arc_start.x == Approx(50).margin(1e-9));
  CHECK(arc_start.y == Approx(0).margin(1e-9));
  CHECK(apex.x == Approx(100).margin(1e-9));
  CHECK(apex.y == Approx(50).margin(1e-9));
  CHECK(apex.psi == Approx(kPi / 2).margin(1e-12));
  CHECK(arc_end.x == Approx(50).margin(1e-9));
  CHECK(arc_end.y == Approx(100).margin(1e-9));
  CHECK(end.x == Approx(0).margin(1e-9));
  CHECK(end.y == Approx(100).margin(1e-9));
  CHECK(end.psi == Approx(kPi).margin(1e-12));
  CHECK(road.Kappa(25.0) == 0.0);
  CHECK(road.Kappa(50.0) == Approx(0.02));  // a jump: the right limit at the joint
  CHECK(road.Kappa(120.0) == Approx(0.02));
  CHECK(road.Kappa(road.Length() - 1) == 0.0);
  CHECK(road.WidthLeft(10.0) == 1.85);
  CHECK(road.WidthRight(200.0) == 1.85);
  CHECK(road.Info().heading_change == Approx(kPi).epsilon(1e-12));
  // The embedded copy is the same file.
  CHECK(costate::EmbeddedTrackText("u_curve") == ReadFile(COSTATE_TRACKS_DIR "/u_curve.yaml"));
  CHECK(costate::LoadRoad("embedded:u_curve").Length() == road.Length());
}

TEST_CASE("a clothoid's curvature is linear in s and its heading quadratic", "[roads]") {
  const costate::Road road = FromYaml(
      "width: {left: 2, right: 2}\n"
      "segments:\n"
      "  - straight: 10\n"
      "  - clothoid: {length: 30, to_curvature: 0.02}\n"
      "  - arc: {curvature: 0.02, length: 20}\n"
      "  - clothoid: 40\n"  // to the next segment's curvature
      "  - arc: {radius: 25, angle: 30, direction: right}\n");
  for (double u = 0; u <= 30; u += 0.37) {
    const costate::RoadPoint p = road.At(10 + u);
    CHECK(p.kappa == Approx(0.02 * u / 30).margin(1e-14));
    CHECK(p.psi == Approx(0.02 * u * u / 60).margin(1e-12));
  }
  CHECK(road.At(20.0).dkappa_ds == Approx(0.02 / 30));
  // The second clothoid goes from 0.02 to -1/25 over 40 m.
  for (double u = 0; u <= 40; u += 1.9)
    CHECK(road.Kappa(60 + u) == Approx(0.02 + (-0.04 - 0.02) * u / 40).margin(1e-14));
  // Position: an independent integration of the Fresnel integrals (trapezoid, 1 mm steps).
  double x = 10, y = 0;
  const double h = 0.001;
  for (int k = 0; k < 30000; ++k) {
    const double u0 = k * h, u1 = (k + 1) * h;
    x += h / 2 * (std::cos(0.02 * u0 * u0 / 60) + std::cos(0.02 * u1 * u1 / 60));
    y += h / 2 * (std::sin(0.02 * u0 * u0 / 60) + std::sin(0.02 * u1 * u1 / 60));
  }
  CHECK(road.X(40.0) == Approx(x).margin(1e-6));
  CHECK(road.Y(40.0) == Approx(y).margin(1e-6));
  // Curvature continuous through the clothoids: no jump anywhere.
  for (size_t i = 1; i < road.Samples().size(); ++i)
    CHECK(road.Samples()[i].kappa == Approx(road.Samples()[i - 1].kappa).margin(0.021));
}

TEST_CASE("closure at load time: one arc's angle and two straights' lengths, exactly", "[roads]") {
  // A rough rectangle that neither turns by 360 deg nor closes as written.
  const std::string text =
      "closed: true\n"
      "width: {left: 5, right: 5}\n"
      "closure: {heading: last, position: [bottom, left], tolerance: 0.001}\n"
      "segments:\n"
      "  - straight: {length: 300, id: bottom}\n"
      "  - clothoid: 20\n"
      "  - arc: {radius: 40, angle: 62, direction: left}\n"
      "  - clothoid: 20\n"
      "  - straight: 150\n"
      "  - clothoid: 20\n"
      "  - arc: {radius: 40, angle: 65, direction: left}\n"
      "  - clothoid: 20\n"
      "  - straight: 280\n"
      "  - clothoid: 20\n"
      "  - arc: {radius: 40, angle: 60, direction: left}\n"
      "  - clothoid: 20\n"
      "  - straight: {length: 170, id: left}\n"
      "  - clothoid: 20\n"
      "  - arc: {radius: 40, angle: 58, direction: left, id: last}\n"
      "  - clothoid: 20\n";
  const costate::SegmentTrack track = costate::ParseSegmentTrack(text, "rect.yaml");
  REQUIRE(track.notes.size() == 3);
  const costate::Road road = costate::BuildRoad(track);
  CHECK(road.Info().turning_number == 1);
  CHECK(std::abs(road.Info().closure_heading_error) < 1e-12);
  CHECK(road.Info().closure_gap < 1e-6);
  // Each corner turns 90 deg with the clothoids' 2 x 20 / (2 x 40) rad = 28.65 deg: the last arc
  // is set to 360 - 3 x 28.65 - (62 + 65 + 60) - 28.65 deg.
  const double clothoid_deg = 20.0 / 40.0 * 180 / kPi;
  const costate::Segment& last = track.segments[14];
  CHECK(last.length / 40 * 180 / kPi == Approx(360 - 4 * clothoid_deg - 62 - 65 - 60).epsilon(1e-12));
  // Without the adjustment the same track reports its gap, and the tolerance makes it an error.
  std::string unadjusted = text;
  unadjusted.replace(unadjusted.find("closure: {heading: last, position: [bottom, left], tolerance: 0.001}"),
                     std::string("closure: {heading: last, position: [bottom, left], tolerance: 0.001}").size(),
                     "closure: {tolerance: 0.5}");
  const std::string message = ErrorOf(unadjusted);
  CHECK_THAT(message, Catch::Contains("does not close") && Catch::Contains("closure.tolerance 0.5"));
  // Parallel straights cannot close a gap in every direction.
  std::string parallel = text;
  parallel.replace(parallel.find("[bottom, left]"), 14, "[bottom, top]");
  parallel.replace(parallel.find("straight: 280"), 13, "straight: {length: 280, id: top}");
  CHECK_THAT(ErrorOf(parallel), Catch::Contains("parallel"));
}

TEST_CASE("the embedded circuit: closed, 2.5 to 4 km, G2, a realistic mix of corners", "[roads]") {
  const costate::Road road = costate::DefaultCircuit();
  const costate::RoadInfo& info = road.Info();
  CHECK(road.Closed());
  CHECK(road.Name() == "costate_ring");
  CHECK(road.Length() > 2500);
  CHECK(road.Length() < 4000);
  CHECK(info.turning_number == 1);
  CHECK(std::abs(info.heading_change - 2 * kPi) < 1e-9);
  CHECK(info.closure_gap < 0.01);
  CHECK(info.closure_curvature_jump == 0.0);
  CHECK(info.reconstruction_deviation < 1e-6);
  // Curvature and widths continuous: the two limits at every segment joint agree.
  const auto& samples = road.Samples();
  for (size_t i = 1; i < samples.size(); ++i)
    if (samples[i].s == samples[i - 1].s) {
      CHECK(samples[i].kappa == Approx(samples[i - 1].kappa).margin(1e-12));
      CHECK(samples[i].width_left == Approx(samples[i - 1].width_left).margin(1e-12));
    }
  // The corners, from the resolved segment list.
  const costate::SegmentTrack track = costate::ParseSegmentTrack(costate::EmbeddedTrackText("costate_ring"), "ring");
  double longest_straight = 0, tightest = 1e9, widest = 0;
  int clothoids = 0, reversals = 0;
  for (const costate::Segment& s : track.segments) {
    if (s.kind == costate::SegmentKind::kStraight) longest_straight = std::max(longest_straight, s.length);
    if (s.kind == costate::SegmentKind::kArc) {
      tightest = std::min(tightest, 1 / std::abs(s.curvature_start));
      widest = std::max(widest, 1 / std::abs(s.curvature_start));
    }
    if (s.kind == costate::SegmentKind::kClothoid) {
      ++clothoids;
      if (s.curvature_start * s.curvature_end < 0) ++reversals;  // chicane or kink
    }
  }
  CHECK(longest_straight >= 600);  // a long straight
  CHECK(tightest <= 20);           // a hairpin
  CHECK(widest >= 150);            // fast sweepers
  CHECK(reversals >= 1);           // a chicane
  CHECK(clothoids >= 20);          // transitions into and out of every corner
  // The embedded text is the example file (one source of truth).
  CHECK(costate::EmbeddedTrackText("costate_ring") == ReadFile(COSTATE_TRACKS_DIR "/costate_ring.yaml"));
  CHECK(costate::LoadRoad(COSTATE_TRACKS_DIR "/costate_ring.yaml").Length() == Approx(road.Length()).epsilon(1e-14));
}

TEST_CASE("widths: global, per segment from its start, linear to_width", "[roads]") {
  const costate::Road road = FromYaml(
      "width: {left: 5, right: 4}\n"
      "segments:\n"
      "  - straight: 100\n"
      "  - straight: {length: 100, to_width: {left: 7}}\n"
      "  - straight: 50\n"
      "  - straight: {length: 50, width: {right: 2}}\n");
  CHECK(road.WidthLeft(50) == 5);
  CHECK(road.WidthRight(50) == 4);
  CHECK(road.WidthLeft(150) == Approx(6));
  CHECK(road.At(150).dwidth_left_ds == Approx(0.02));
  CHECK(road.WidthLeft(225) == Approx(7));
  CHECK(road.WidthRight(225) == 4);
  CHECK(road.WidthRight(275) == 2);
  CHECK(road.WidthRight(250) == 2);  // a jump: the right limit
}

TEST_CASE("segment track errors name the file and line", "[roads]") {
  const std::string head = "width: {left: 2, right: 2}\nsegments:\n  - straight: 10\n";
  CHECK_THAT(ErrorOf(head + "  - curve: 50\n"),
             Catch::StartsWith("test.yaml:4: unknown segment kind 'curve'") && Catch::Contains("straight, arc or clothoid"));
  CHECK_THAT(ErrorOf(head + "  - clothiod: 20\n"), Catch::Contains("did you mean 'clothoid'"));
  CHECK_THAT(ErrorOf(head + "  - arc: {radius: -50, angle: 90, direction: left}\n"),
             Catch::StartsWith("test.yaml:4: ") && Catch::Contains("radius must be positive (got -50"));
  CHECK_THAT(ErrorOf(head + "  - arc: {radius: 50, angle: 90}\n"), Catch::Contains("needs a direction"));
  CHECK_THAT(ErrorOf(head + "  - arc: {radius: 50, angle: 90, length: 3, direction: left}\n"), Catch::Contains("exactly one of"));
  CHECK_THAT(ErrorOf(head + "  - arc: {radius: 50, angle: 90, direction: up}\n"), Catch::Contains("left or right"));
  CHECK_THAT(ErrorOf(head + "  - straight: -5\n"), Catch::Contains("test.yaml:4:") && Catch::Contains("must be positive"));
  CHECK_THAT(ErrorOf(head + "  - straight: abc\n"), Catch::Contains("must be a number"));
  // Longer than any road (a fuzzing finding: 1.2e11 m overflowed the integration's piece count).
  CHECK_THAT(ErrorOf(head + "  - straight: 2e6\n"),
             Catch::StartsWith("test.yaml:4: segment 2 (straight) is 2000000 m long, more than the 1000000 m a segment may have"));
  CHECK_THAT(ErrorOf(head + "  - arc: {radius: 1e5, angle: 1000, direction: left}\n"), Catch::Contains("m long, more than the 1000000 m"));
  // ... also when a closure makes it so (a nearly straight arc closing a 10 deg heading gap).
  CHECK_THAT(ErrorOf("closed: true\nwidth: {left: 2, right: 2}\nclosure: {heading: t}\nsegments:\n"
                     "  - arc: {radius: 50, angle: 350, direction: left}\n  - arc: {radius: 1e9, length: 100, direction: left, id: t}\n"),
             Catch::StartsWith("test.yaml:3: closing the heading, arc 't' (line 6) is ") &&
                 Catch::Contains("m long, more than the 1000000 m a segment may have"));
  CHECK_THAT(ErrorOf(head + "  - clothoid: 20\n"), Catch::Contains("last clothoid of an open track"));
  CHECK_THAT(ErrorOf(head + "  - clothoid: 20\n  - clothoid: {length: 5, to_curvature: 0}\n"),
             Catch::Contains("followed by another clothoid"));
  CHECK_THAT(ErrorOf("segments:\n  - straight: 10\n"), Catch::Contains("no half-width"));
  CHECK_THAT(ErrorOf("widht: {left: 2, right: 2}\nsegments:\n  - straight: 10\n"),
             Catch::StartsWith("test.yaml:1: unknown key 'widht'") && Catch::Contains("did you mean 'width'"));
  CHECK_THAT(ErrorOf("width: {left: 2, right: 2}\nsegments: [{straight: 10}\n"), Catch::StartsWith("test.yaml:") && Catch::Contains("YAML"));
  CHECK_THAT(ErrorOf(head + "closure: {heading: x}\n"), Catch::Contains("closure is for closed tracks"));
  CHECK_THAT(ErrorOf("closed: true\n" + head + "closure: {heading: nope}\n"), Catch::Contains("no segment with id 'nope'"));
}
