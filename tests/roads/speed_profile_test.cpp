// The quasi-steady speed profile (roads/speed_profile.hpp) against closed-form speeds.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "costate/errors.hpp"
#include "costate/roads/speed_profile.hpp"

using costate::InputError;
using costate::QuasiSteadySpeed;
using costate::SpeedLimits;
using costate::SpeedProfile;

namespace {

std::vector<double> Grid(double length, int intervals) {
  std::vector<double> s(intervals + 1);
  for (int i = 0; i <= intervals; ++i) s[i] = length * i / intervals;
  return s;
}

}  // namespace

TEST_CASE("speed profile: a circle is driven at its apex speed, in the time 2 pi R / V", "[roads]") {
  const double radius = 50.0, grip = 9.81;
  const double length = 2.0 * M_PI * radius;
  const std::vector<double> s = Grid(length, 400);
  const std::vector<double> kappa(s.size(), 1.0 / radius);
  SpeedLimits limits;
  limits.grip = grip;
  const SpeedProfile p = QuasiSteadySpeed(s, kappa, limits);
  const double apex = std::sqrt(grip * radius);
  for (size_t i = 0; i < s.size(); ++i) {
    REQUIRE(p.speed[i] == Approx(apex).epsilon(1e-12));
    REQUIRE(std::fabs(p.ax[i]) < 1e-9);
    REQUIRE(p.ay[i] == Approx(grip).epsilon(1e-12));
  }
  REQUIRE(p.lap_time == Approx(length / apex).epsilon(1e-12));
}

TEST_CASE("speed profile: straight into a hairpin, accelerating and braking at the grip", "[roads]") {
  // 300 m straight, then a 10 m radius arc: no power limit, no drag, so V^2 is linear in s on either
  // side of the braking point (RK4 is exact there) and the braking ends at the arc's apex speed.
  const double grip = 10.0, radius = 10.0, straight = 300.0, start = 20.0;
  const int intervals = 600;
  const std::vector<double> s = Grid(straight + 50.0, intervals + 100);
  std::vector<double> kappa(s.size());
  for (size_t i = 0; i < s.size(); ++i) kappa[i] = s[i] > straight + 1e-9 ? 1.0 / radius : 0.0;
  SpeedLimits limits;
  limits.grip = grip;
  limits.start_speed = start;
  const SpeedProfile p = QuasiSteadySpeed(s, kappa, limits);
  const double apex2 = grip * radius;
  // Between the last straight point and the first arc point kappa rises linearly, and the braking
  // there has less grip left: the entry speed lies between the apex speed and what full grip gives.
  const int entry = 600;  // s = 300
  const double w_entry = p.speed[entry] * p.speed[entry];
  REQUIRE(w_entry > apex2);
  REQUIRE(w_entry < apex2 + 2.0 * grip * 0.5);
  for (int i = 0; i <= entry; ++i) {
    const double forward = start * start + 2.0 * grip * s[i];
    const double braking = w_entry + 2.0 * grip * (straight - s[i]);
    INFO("s = " << s[i]);
    REQUIRE(p.speed[i] == Approx(std::sqrt(std::min(forward, braking))).epsilon(1e-12));
  }
  REQUIRE(p.speed.front() == Approx(start).epsilon(1e-12));
  REQUIRE_FALSE(p.start_too_fast);
  REQUIRE(p.speed.back() == Approx(std::sqrt(apex2)).epsilon(1e-12));
  // Accelerating at the start: V dV/ds = grip; braking well before the arc: -grip.
  REQUIRE(p.ax[10] == Approx(grip).epsilon(1e-9));
  REQUIRE(p.ax[500] == Approx(-grip).epsilon(1e-9));
}

TEST_CASE("speed profile: power and drag give the top speed (P/D)^(1/3) and V dV/ds = P/V - D V^2", "[roads]") {
  const std::vector<double> s = Grid(3000.0, 3000);
  const std::vector<double> kappa(s.size(), 0.0);
  SpeedLimits limits;
  limits.grip = 20.0;
  limits.power = 200.0;
  limits.drag = 6e-4;
  limits.start_speed = 30.0;
  const SpeedProfile p = QuasiSteadySpeed(s, kappa, limits);
  const double top = std::cbrt(limits.power / limits.drag);
  for (size_t i = 1; i + 1 < s.size(); ++i) {
    const double v = p.speed[i];
    REQUIRE(v < top);
    REQUIRE(v > p.speed[i - 1]);
    // ax is a central difference of V^2 (second order): 1e-3 m/s^2 of about 6 at the start
    REQUIRE(p.ax[i] == Approx(limits.power / v - limits.drag * v * v).margin(1e-3));
  }
  REQUIRE(p.speed.back() > 0.99 * top);
}

TEST_CASE("speed profile: a closed lap does not depend on where it starts", "[roads]") {
  // Two corners of different radius joined by straights, sampled with the start at s = 0 and again
  // with the start moved by a quarter lap.
  const int intervals = 2000;
  const double length = 2000.0;
  auto curvature = [&](double x) {
    x = std::fmod(x, length);
    if (x >= 400 && x < 400 + M_PI * 30) return 1.0 / 30;
    if (x >= 1300 && x < 1300 + M_PI * 60) return 1.0 / 60;
    return 0.0;
  };
  SpeedLimits limits;
  limits.grip = 9.81;
  limits.power = 190.0;
  limits.drag = 6e-4;
  const std::vector<double> s = Grid(length, intervals);
  std::vector<double> kappa(s.size()), shifted(s.size());
  const int shift = intervals / 4;
  for (int i = 0; i <= intervals; ++i) {
    kappa[i] = curvature(s[i]);
    shifted[i] = curvature(s[i] + s[shift]);
  }
  const SpeedProfile a = QuasiSteadySpeed(s, kappa, limits);
  const SpeedProfile b = QuasiSteadySpeed(s, shifted, limits);
  REQUIRE(a.speed.front() == Approx(a.speed.back()).epsilon(1e-14));
  for (int i = 0; i <= intervals; ++i) {
    REQUIRE(b.speed[i] == Approx(a.speed[(i + shift) % intervals]).epsilon(1e-9));
    REQUIRE(b.ax[i] == Approx(a.ax[(i + shift) % intervals]).margin(1e-7));
  }
  REQUIRE(a.lap_time == Approx(b.lap_time).epsilon(1e-12));
  // The tighter corner is entered at its apex speed; inside it the drag slows the point mass down,
  // since the friction circle leaves no grip along the path to make up for it.
  REQUIRE(a.speed[400] == Approx(std::sqrt(9.81 * 30)).epsilon(1e-12));
  REQUIRE(a.speed[420] < a.speed[400]);
}

TEST_CASE("speed profile: a start too fast for the first corner is flagged", "[roads]") {
  const std::vector<double> s = Grid(100.0, 100);
  std::vector<double> kappa(s.size(), 0.0);
  for (size_t i = 20; i < s.size(); ++i) kappa[i] = 1.0 / 12;  // a 12 m hairpin 20 m after the start
  SpeedLimits limits;
  limits.grip = 9.81;
  limits.start_speed = 40.0;
  const SpeedProfile p = QuasiSteadySpeed(s, kappa, limits);
  REQUIRE(p.start_too_fast);
  REQUIRE(p.speed.front() < 30.0);  // sqrt(9.81 (12 + 2 * 20)) = 22.6 m/s at most
  REQUIRE(p.speed[50] == Approx(std::sqrt(9.81 * 12)).epsilon(1e-12));
}

TEST_CASE("speed profile: bad limits and points are refused with the reason", "[roads]") {
  const std::vector<double> s = Grid(10.0, 10);
  const std::vector<double> kappa(s.size(), 0.01);
  SpeedLimits limits;
  REQUIRE_THROWS_WITH(QuasiSteadySpeed(s, kappa, limits),
                      "quasi-steady speed profile: grip is 0, it must be positive and finite (m/s^2)");
  limits.grip = 9.81;
  limits.drag = -1;
  REQUIRE_THROWS_WITH(QuasiSteadySpeed(s, kappa, limits),
                      "quasi-steady speed profile: drag is -1, it must be non-negative and finite (1/m)");
  limits.drag = 0;
  std::vector<double> back = s;
  back[5] = back[4];
  REQUIRE_THROWS_WITH(QuasiSteadySpeed(back, kappa, limits),
                      "quasi-steady speed profile: s must increase, but s = 4 at point 5 follows 4");
  const std::vector<double> straight(s.size(), 0.0);
  REQUIRE_THROWS_WITH(QuasiSteadySpeed(s, straight, limits),
                      Catch::Matchers::Contains("the road has no curve and the speed no limit"));
}
