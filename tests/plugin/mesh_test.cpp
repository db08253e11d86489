#include <catch2/catch.hpp>
#include <cmath>

#include "costate/errors.hpp"
#include "costate/mesh.hpp"

using costate::GradingEnds;
using costate::Mesh;
using costate::MeshSegment;
using costate::MeshSpec;
using Catch::Detail::Approx;

namespace {
constexpr double kPi = 3.14159265358979323846;
std::string BuildError(const MeshSpec& spec, double a = 0.0, double b = 1.0) {
  try {
    Mesh::Build(spec, a, b);
  } catch (const costate::InputError& e) {
    return e.what();
  }
  return "(built)";
}
}  // namespace

TEST_CASE("uniform mesh", "[plugin][mesh]") {
  const Mesh m = Mesh::Uniform(4, 1.0, 3.0);
  CHECK(m.Intervals() == 4);
  CHECK(m.NumNodes() == 5);
  CHECK(m.Node(0) == 1.0);
  CHECK(m.Node(4) == 3.0);
  CHECK(m.Step(1) == Approx(0.5));
  CHECK(m.Midpoint(0) == Approx(1.25));
  CHECK(m.Midpoints().size() == 4);
  CHECK(m.MinStep() == Approx(0.5));
  CHECK(m.MaxStep() == Approx(0.5));
}

TEST_CASE("grading follows the documented maps", "[plugin][mesh]") {
  const double g = 0.6;
  const int n = 10;
  for (GradingEnds ends : {GradingEnds::kBoth, GradingEnds::kInitial, GradingEnds::kFinal}) {
    MeshSpec spec;
    spec.intervals = n;
    spec.grading = g;
    spec.grading_ends = ends;
    const Mesh m = Mesh::Build(spec, 2.0, 4.0);
    for (int k = 0; k <= n; ++k) {
      const double xi = static_cast<double>(k) / n;
      double phi = xi;
      if (ends == GradingEnds::kBoth) phi = xi - g * std::sin(2 * kPi * xi) / (2 * kPi);
      if (ends == GradingEnds::kInitial) phi = xi - g * std::sin(kPi * xi) / kPi;
      if (ends == GradingEnds::kFinal) phi = xi + g * std::sin(kPi * xi) / kPi;
      CHECK(m.Node(k) == Approx(2.0 + 2.0 * phi).epsilon(1e-14));
    }
    CHECK(m.Node(n) == 4.0);
  }
}

TEST_CASE("graded step ratios approach (1 - g) : (1 + g)", "[plugin][mesh]") {
  const double g = 0.5;
  const int n = 2000;
  MeshSpec spec;
  spec.intervals = n;
  spec.grading = g;
  const Mesh both = Mesh::Build(spec, 0.0, 1.0);
  CHECK(both.Step(0) / both.Step(n / 2) == Approx((1 - g) / (1 + g)).epsilon(1e-4));
  CHECK(both.Step(n - 1) / both.Step(n / 2) == Approx((1 - g) / (1 + g)).epsilon(1e-4));
  spec.grading_ends = GradingEnds::kInitial;
  const Mesh initial = Mesh::Build(spec, 0.0, 1.0);
  CHECK(initial.Step(0) / initial.Step(n - 1) == Approx((1 - g) / (1 + g)).epsilon(1e-4));
  spec.grading_ends = GradingEnds::kFinal;
  const Mesh final_end = Mesh::Build(spec, 0.0, 1.0);
  CHECK(final_end.Step(n - 1) / final_end.Step(0) == Approx((1 - g) / (1 + g)).epsilon(1e-4));
  CHECK(costate::GradingMap(0.0, g, GradingEnds::kBoth) == 0.0);
  CHECK(costate::GradingMap(1.0, g, GradingEnds::kFinal) == Approx(1.0));
}

TEST_CASE("segments", "[plugin][mesh]") {
  MeshSpec spec;
  spec.segments = {MeshSegment{0.2, 2}, MeshSegment{1.0, 4, 0.5, GradingEnds::kInitial}};
  const Mesh m = Mesh::Build(spec, 0.0, 1.0);
  REQUIRE(m.Intervals() == 6);
  CHECK(m.Node(1) == Approx(0.1));
  CHECK(m.Node(2) == Approx(0.2));
  const double xi = 0.25;
  CHECK(m.Node(3) == Approx(0.2 + 0.8 * (xi - 0.5 * std::sin(kPi * xi) / kPi)));
  CHECK(m.Node(6) == 1.0);

  // The last `to` may differ from z_f by round-off and is snapped to it.
  spec.segments.back().to = 1.0 + 1e-14;
  CHECK(Mesh::Build(spec, 0.0, 1.0).End() == 1.0);
}

TEST_CASE("mesh validation errors", "[plugin][mesh]") {
  MeshSpec spec;
  CHECK(BuildError(spec) == "mesh: intervals must be positive (got 0)");
  spec.intervals = 10;
  spec.grading = 1.0;
  CHECK(BuildError(spec) == "mesh: grading 1 is outside [0, 1)");
  spec.grading = -0.1;
  CHECK(BuildError(spec) == "mesh: grading -0.1 is outside [0, 1)");
  spec.grading = 0.0;
  spec.segments = {MeshSegment{1.0, 3}};
  CHECK(BuildError(spec) == "mesh: give either intervals or segments, not both");
  spec.intervals = 0;
  spec.segments = {MeshSegment{0.5, 3}, MeshSegment{0.4, 3}};
  CHECK(BuildError(spec) == "mesh segment 2 (to 0.4): 'to' must increase beyond 0.5");
  spec.segments = {MeshSegment{0.5, 0}};
  CHECK(BuildError(spec) == "mesh segment 1 (to 0.5): intervals must be positive (got 0)");
  spec.segments = {MeshSegment{0.5, 3, 0.99}, MeshSegment{0.9, 3}};
  CHECK(BuildError(spec) == "mesh: the last segment ends at 0.9 but the domain ends at 1");
  spec.segments = {MeshSegment{1.0 + 1e-9, 3}};
  CHECK(BuildError(spec) == "mesh: the last segment ends at 1.000000001 but the domain ends at 1");
  spec.segments = {MeshSegment{1.0, 3, 2.0}};
  CHECK(BuildError(spec) == "mesh segment 1 (to 1): grading 2 is outside [0, 1)");
  std::string error;
  CHECK_FALSE(spec.IsValid(0.0, 1.0, &error));
  CHECK(error == "mesh segment 1 (to 1): grading 2 is outside [0, 1)");
  CHECK(BuildError(MeshSpec{}, 1.0, 1.0) == "mesh: the domain [1, 1] is empty");

  CHECK_THROWS_WITH(Mesh({0.0, 0.5, 0.5}), "mesh: node 2 (0.5) does not increase beyond node 1 (0.5)");
  CHECK_THROWS_WITH(Mesh({0.0}), "mesh: at least two nodes are needed (got 1)");
  CHECK(costate::GradingEndsFromString("final") == GradingEnds::kFinal);
  CHECK_THROWS_WITH(costate::GradingEndsFromString("start"), "unknown grading_ends 'start' (expected both, initial or final)");
}
