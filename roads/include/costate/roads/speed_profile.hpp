// The quasi-steady speed profile of a road: how fast a point mass with a friction circle, an engine
// power and drag can drive along the road's reference line (docs/method.md section 8, "A start that
// already drives the track"). It is the start of the lap models' continuation: their first problem
// tracks this profile on the centre line, so the guess already brakes before every corner and is
// feasible on any road, however tight its hairpins (a constant start speed is not).
//
//   costate::SpeedLimits limits;
//   limits.grip = 1.0 * 9.81;             // mu g: the largest acceleration in any direction (m/s^2)
//   limits.power = 230000.0 / 1200.0;     // P / m (W/kg)
//   limits.drag = 0.75 / 1200.0;          // cD / m (1/m)
//   limits.start_speed = 45.0;            // an open lap; empty: a closed (periodic) lap
//   costate::SpeedProfile qss = costate::QuasiSteadySpeed(kappa.Z(), kappa.Values(), limits);
//
// The passes (the classical quasi-steady lap simulation): at each point the apex limit
// V^2 |kappa| <= grip (and V <= top_speed); forwards d(V^2)/ds = 2 (min(a_grip, power / V) - drag V^2)
// with the grip left on the circle a_grip = grip sqrt(1 - (V^2 kappa / grip)^2); backwards
// -d(V^2)/ds = 2 (a_grip + drag V^2); the profile is the smallest of the three. Each pass is RK4 in
// V^2 on sub-steps of at most 0.25 m (kappa linear between the given points), clipped to the apex
// limit. A closed lap runs each pass over two laps from the point with the lowest apex limit and keeps
// the second, which no longer depends on where it started.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace costate {

struct SpeedLimits {
  double grip = 0.0;                                          // m/s^2, > 0 (mu g for a friction circle)
  double power = std::numeric_limits<double>::infinity();     // W/kg: drive acceleration <= power / V
  double drag = 0.0;                                          // 1/m: drag deceleration drag V^2 (cD / m)
  double top_speed = std::numeric_limits<double>::infinity(); // m/s
  std::optional<double> start_speed;                          // m/s at s = 0: an open lap; empty: closed
  // Throws InputError naming the limit that is out of range (what: "costate track export --qss").
  void Check(const std::string& what) const;
};

struct SpeedProfile {
  std::vector<double> s;
  std::vector<double> speed;  // V (m/s)
  // The acceleration along the path, V dV/ds (m/s^2): the tyre force per unit mass minus the drag
  // deceleration drag V^2 (a model adds its own drag to get the force).
  std::vector<double> ax;
  std::vector<double> ay;     // across the path, V^2 kappa (m/s^2), positive turning left
  double lap_time = 0.0;      // integral of ds / V (s), trapezoidal
  // An open lap whose start speed is too high to brake for the first corner within the grip: the
  // profile starts at start_speed and drops to what the braking pass allows at the next point.
  bool start_too_fast = false;
};

// `s` increasing (at least two points), `kappa` (1/m) at those points. Throws InputError on bad input.
SpeedProfile QuasiSteadySpeed(const std::vector<double>& s, const std::vector<double>& kappa,
                              const SpeedLimits& limits);

}  // namespace costate
