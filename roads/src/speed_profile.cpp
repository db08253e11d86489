#include "costate/roads/speed_profile.hpp"

#include <algorithm>
#include <cmath>

#include "costate/errors.hpp"
#include "format.hpp"

namespace costate {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxSubstep = 0.25;  // m: the sub-step of the RK4 passes

std::string Number(double v) { return roads_detail::Significant(v, 10); }

// The passes in w = V^2 along the given points.
class Passes {
 public:
  Passes(const std::vector<double>& s, const std::vector<double>& kappa, const SpeedLimits& limits)
      : s_(s), kappa_(kappa), limits_(limits) {
    // Where the engine's power equals the drag, P = drag V^3: no faster on any straight.
    double top = limits.top_speed;
    if (limits.drag > 0.0 && std::isfinite(limits.power)) top = std::min(top, std::cbrt(limits.power / limits.drag));
    top2_ = top * top;
  }

  // The apex limit V^2 |kappa| <= grip, and the top speed.
  double Limit(double k) const {
    const double a = std::fabs(k);
    return a > 0.0 ? std::min(top2_, limits_.grip / a) : top2_;
  }
  double NodeLimit(int i) const { return Limit(kappa_[i]); }

  // w after the interval from point i to i + 1 (forward) or from i + 1 to i (backward).
  double Forward(int i, double w) const { return Integrate(i, w, +1); }
  double Backward(int i, double w) const { return Integrate(i, w, -1); }

 private:
  // The grip left along the path on the friction circle at w = V^2.
  double GripLeft(double w, double k) const {
    const double r = w * std::fabs(k) / limits_.grip;
    return r < 1.0 ? limits_.grip * std::sqrt(1.0 - r * r) : 0.0;
  }
  // d(w)/d(distance travelled): accelerating forwards, braking (read backwards).
  double Slope(double w, double k, int direction) const {
    if (direction > 0) {
      const double drive = w > 0.0 ? std::min(GripLeft(w, k), limits_.power / std::sqrt(w)) : GripLeft(w, k);
      return 2.0 * (drive - limits_.drag * w);
    }
    return 2.0 * (GripLeft(w, k) + limits_.drag * w);
  }

  double Integrate(int i, double w, int direction) const {
    const double h = s_[i + 1] - s_[i];
    const double k_from = direction > 0 ? kappa_[i] : kappa_[i + 1];
    const double k_to = direction > 0 ? kappa_[i + 1] : kappa_[i];
    if (std::isinf(w)) return Limit(k_to);  // no limit behind: the first finite one starts the pass
    const int parts = std::max(1, static_cast<int>(std::ceil(h / kMaxSubstep)));
    const double hs = h / parts;
    auto kappa_at = [&](double fraction) { return k_from + fraction * (k_to - k_from); };
    for (int p = 0; p < parts; ++p) {
      const double k0 = kappa_at(static_cast<double>(p) / parts);
      const double km = kappa_at((p + 0.5) / parts);
      const double k1 = kappa_at(static_cast<double>(p + 1) / parts);
      const double lm = Limit(km), l1 = Limit(k1);
      const double d1 = Slope(w, k0, direction);
      const double d2 = Slope(std::min(w + 0.5 * hs * d1, lm), km, direction);
      const double d3 = Slope(std::min(w + 0.5 * hs * d2, lm), km, direction);
      const double d4 = Slope(std::min(w + hs * d3, l1), k1, direction);
      w = std::max(0.0, std::min(w + hs * (d1 + 2.0 * d2 + 2.0 * d3 + d4) / 6.0, l1));
    }
    return w;
  }

  const std::vector<double>& s_;
  const std::vector<double>& kappa_;
  const SpeedLimits& limits_;
  double top2_ = kInf;
};

}  // namespace

void SpeedLimits::Check(const std::string& what) const {
  auto fail = [&](const std::string& name, double value, const std::string& rule) {
    throw InputError(what + ": " + name + " is " + Number(value) + ", it must be " + rule);
  };
  if (!(grip > 0.0) || !std::isfinite(grip)) fail("grip", grip, "positive and finite (m/s^2)");
  if (!(power > 0.0)) fail("power", power, "positive (W/kg)");
  if (!(drag >= 0.0) || !std::isfinite(drag)) fail("drag", drag, "non-negative and finite (1/m)");
  if (!(top_speed > 0.0)) fail("top", top_speed, "positive (m/s)");
  if (start_speed && (!(*start_speed >= 0.0) || !std::isfinite(*start_speed)))
    fail("start", *start_speed, "non-negative and finite (m/s)");
}

SpeedProfile QuasiSteadySpeed(const std::vector<double>& s, const std::vector<double>& kappa,
                              const SpeedLimits& limits) {
  const std::string what = "quasi-steady speed profile";
  limits.Check(what);
  if (s.size() != kappa.size() || s.size() < 2)
    throw InputError(what + ": needs at least two points with a curvature each (got " + std::to_string(s.size()) +
                     " and " + std::to_string(kappa.size()) + ")");
  const int n = static_cast<int>(s.size()) - 1;  // intervals
  for (int i = 0; i <= n; ++i) {
    if (!std::isfinite(s[i]) || !std::isfinite(kappa[i]))
      throw InputError(what + ": point " + std::to_string(i) + " is not finite");
    if (i > 0 && !(s[i] > s[i - 1]))
      throw InputError(what + ": s must increase, but s = " + Number(s[i]) + " at point " + std::to_string(i) +
                       " follows " + Number(s[i - 1]));
  }
  const Passes passes(s, kappa, limits);
  std::vector<double> forward(n + 1), backward(n + 1);
  const bool closed = !limits.start_speed.has_value();
  if (closed) {
    // Point n is point 0 again. Both passes start at the lowest apex limit and run two laps; the
    // second lap no longer depends on the start.
    int lowest = 0;
    for (int i = 1; i < n; ++i)
      if (passes.NodeLimit(i) < passes.NodeLimit(lowest)) lowest = i;
    if (std::isinf(passes.NodeLimit(lowest)))
      throw InputError(what + ": the road has no curve and the speed no limit (give power and drag, or top)");
    double w = passes.NodeLimit(lowest);
    for (int t = 0, p = lowest; t < 2 * n; ++t) {
      w = passes.Forward(p, w);
      p = p + 1 == n ? 0 : p + 1;
      forward[p] = w;
    }
    w = passes.NodeLimit(lowest);
    for (int t = 0, p = lowest; t < 2 * n; ++t) {
      const int interval = p == 0 ? n - 1 : p - 1;
      w = passes.Backward(interval, w);
      p = interval;
      backward[p] = w;
    }
    forward[n] = forward[0];
    backward[n] = backward[0];
  } else {
    forward[0] = std::min(*limits.start_speed * *limits.start_speed, passes.NodeLimit(0));
    for (int i = 0; i < n; ++i) forward[i + 1] = passes.Forward(i, forward[i]);
    backward[n] = passes.NodeLimit(n);
    for (int i = n - 1; i >= 0; --i) backward[i] = passes.Backward(i, backward[i + 1]);
  }

  SpeedProfile profile;
  profile.s = s;
  std::vector<double> w(n + 1);
  for (int i = 0; i <= n; ++i) w[i] = std::min(forward[i], backward[i]);
  if (!closed) profile.start_too_fast = *limits.start_speed * *limits.start_speed > w[0] * (1.0 + 1e-12);
  profile.speed.resize(n + 1);
  profile.ax.resize(n + 1);
  profile.ay.resize(n + 1);
  for (int i = 0; i <= n; ++i) {
    profile.speed[i] = std::sqrt(w[i]);
    profile.ay[i] = w[i] * kappa[i];
  }
  // V dV/ds = (1/2) d(V^2)/ds, by central differences: one-sided at the ends of an open lap, across
  // the start line of a closed one (point n is point 0).
  auto distance = [&](int from, int to) {  // along the lap; across the start line when to < from
    return from < to ? s[to] - s[from] : (s[n] - s[from]) + (s[to] - s[0]);
  };
  for (int i = 0; i <= n; ++i) {
    const int before = i > 0 ? i - 1 : closed ? n - 1 : 0;
    const int after = i < n ? i + 1 : closed ? 1 : n;
    profile.ax[i] = 0.5 * (w[after] - w[before]) / distance(before, after);
  }
  // The time of an interval on which V^2 is linear in s: 2 h / (V_i + V_{i+1}).
  for (int i = 0; i < n; ++i) {
    const double sum = profile.speed[i] + profile.speed[i + 1];
    profile.lap_time += sum > 0.0 ? 2.0 * (s[i + 1] - s[i]) / sum : kInf;
  }
  return profile;
}

}  // namespace costate
