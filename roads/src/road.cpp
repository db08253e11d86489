#include "costate/roads/road.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "costate/errors.hpp"
#include "format.hpp"

namespace costate {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Cubic Hermite interpolation on [0, h] at u = t / h of values f0, f1 with slopes d0, d1: value and
// derivative.
struct Hermite {
  double h00, h10, h01, h11;      // basis values
  double dh00, dh10, dh01, dh11;  // basis derivatives in u
  explicit Hermite(double u) {
    const double u2 = u * u, u3 = u2 * u;
    h00 = 2 * u3 - 3 * u2 + 1;
    h10 = u3 - 2 * u2 + u;
    h01 = -2 * u3 + 3 * u2;
    h11 = u3 - u2;
    dh00 = 6 * u2 - 6 * u;
    dh10 = 3 * u2 - 4 * u + 1;
    dh01 = -6 * u2 + 6 * u;
    dh11 = 3 * u2 - 2 * u;
  }
  double Value(double h, double f0, double d0, double f1, double d1) const {
    return h00 * f0 + h10 * h * d0 + h01 * f1 + h11 * h * d1;
  }
  double Slope(double h, double f0, double d0, double f1, double d1) const {
    return (dh00 * f0 + dh01 * f1) / h + dh10 * d0 + dh11 * d1;
  }
};

RoadPoint Interpolate(const RoadPoint& a, const RoadPoint& b, double s) {
  const double h = b.s - a.s;
  const Hermite w((s - a.s) / h);
  RoadPoint p;
  p.s = s;
  p.x = w.Value(h, a.x, std::cos(a.psi), b.x, std::cos(b.psi));
  p.y = w.Value(h, a.y, std::sin(a.psi), b.y, std::sin(b.psi));
  p.psi = w.Value(h, a.psi, a.kappa, b.psi, b.kappa);
  p.kappa = w.Value(h, a.kappa, a.dkappa_ds, b.kappa, b.dkappa_ds);
  p.dkappa_ds = w.Slope(h, a.kappa, a.dkappa_ds, b.kappa, b.dkappa_ds);
  p.width_left = w.Value(h, a.width_left, a.dwidth_left_ds, b.width_left, b.dwidth_left_ds);
  p.dwidth_left_ds = w.Slope(h, a.width_left, a.dwidth_left_ds, b.width_left, b.dwidth_left_ds);
  p.width_right = w.Value(h, a.width_right, a.dwidth_right_ds, b.width_right, b.dwidth_right_ds);
  p.dwidth_right_ds = w.Slope(h, a.width_right, a.dwidth_right_ds, b.width_right, b.dwidth_right_ds);
  return p;
}

std::string Fixed(double v, int digits) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

std::string General(double v, int digits = 3) { return roads_detail::Significant(v, digits); }

}  // namespace

double RoadPoint::LeftX() const { return x - width_left * std::sin(psi); }
double RoadPoint::LeftY() const { return y + width_left * std::cos(psi); }
double RoadPoint::RightX() const { return x + width_right * std::sin(psi); }
double RoadPoint::RightY() const { return y - width_right * std::cos(psi); }

void CheckRoadSampleCount(double length, double step, const std::string& who) {
  const double count = length / step;
  if (std::isfinite(count) && count <= kMaxRoadSamples) return;
  char text[160];
  std::snprintf(text, sizeof text, ": the road is %.6g m long: %.3g samples at a step of %.6g m, more than the %.3g allowed",
                length, count, step, kMaxRoadSamples);
  throw InputError(who + text + " (a point far off the others?)");
}

Road::Road(std::vector<RoadPoint> samples, bool closed, RoadInfo info, std::vector<double> breakpoints)
    : samples_(std::move(samples)), breakpoints_(std::move(breakpoints)), closed_(closed), info_(std::move(info)) {
  // Named with the file it came from (a centre-line CSV's samples follow from its points).
  const std::string who = (info_.origin.empty() ? std::string() : info_.origin + ": ") + "road '" + info_.name + "'";
  if (samples_.size() < 2) throw InputError(who + ": fewer than two samples");
  if (samples_.front().s != 0.0) throw InputError(who + ": the first sample is not at s = 0");
  for (size_t i = 1; i < samples_.size(); ++i) {
    const double ds = samples_[i].s - samples_[i - 1].s;
    if (!(ds >= 0.0) || !std::isfinite(samples_[i].s))
      throw InputError(who + ": sample " + std::to_string(i) + " at s = " + General(samples_[i].s, 10) +
                       " does not follow s = " + General(samples_[i - 1].s, 10));
    if (ds == 0.0) {
      if (i + 1 < samples_.size() && samples_[i + 1].s == samples_[i].s)
        throw InputError(who + ": three samples at s = " + General(samples_[i].s, 10));
      // Two limits: a jump when the values differ, a kink (only the slopes differ) otherwise.
      const RoadPoint& a = samples_[i - 1];
      const RoadPoint& b = samples_[i];
      auto differ = [](double u, double v) { return std::abs(u - v) > 1e-12 * std::max(1.0, std::abs(u) + std::abs(v)); };
      if (differ(a.kappa, b.kappa) || differ(a.width_left, b.width_left) || differ(a.width_right, b.width_right))
        jumps_.push_back(b.s);
      breakpoints_.push_back(b.s);
    }
  }
  if (!(Length() > 0.0)) throw InputError(who + ": zero length");
  std::sort(breakpoints_.begin(), breakpoints_.end());
  breakpoints_.erase(std::unique(breakpoints_.begin(), breakpoints_.end()), breakpoints_.end());
  breakpoints_.erase(std::remove_if(breakpoints_.begin(), breakpoints_.end(),
                                    [&](double b) { return !(b > 0.0 && b < Length()); }),
                     breakpoints_.end());
  ComputeInfo();
}

double Road::Wrap(double s) const {
  const double length = Length();
  const double tol = 1e-9 * length;
  if (s >= -tol && s <= length + tol) return std::clamp(s, 0.0, length);
  if (!closed_)
    throw InputError("road '" + info_.name + "': s = " + General(s, 10) + " is outside [0, " + General(length, 10) + "]");
  double w = std::fmod(s, length);
  if (w < 0) w += length;
  return w;
}

int Road::Locate(double s) const {
  const int n = static_cast<int>(samples_.size());
  auto it = std::upper_bound(samples_.begin(), samples_.end(), s,
                             [](double value, const RoadPoint& p) { return value < p.s; });
  int i = static_cast<int>(it - samples_.begin()) - 1;
  i = std::clamp(i, 0, n - 2);
  while (i > 0 && !(samples_[i + 1].s > samples_[i].s)) --i;  // s = L at a final jump
  return i;
}

RoadPoint Road::At(double s) const {
  s = Wrap(s);
  const int i = Locate(s);
  return Interpolate(samples_[i], samples_[i + 1], s);
}

void Road::ComputeInfo() {
  info_.closed = closed_;
  info_.length = Length();
  // Integrate psi' = kappa, x' = cos psi, y' = sin psi with RK4 on steps of at most 0.25 m inside
  // each sample interval (kappa from the Hermite interpolant: exact for piecewise linear kappa).
  const RoadPoint& first = samples_.front();
  double x = first.x, y = first.y, psi = first.psi;
  double deviation = 0.0;
  for (size_t i = 0; i + 1 < samples_.size(); ++i) {
    const RoadPoint& a = samples_[i];
    const RoadPoint& b = samples_[i + 1];
    const double h = b.s - a.s;
    if (h <= 0.0) continue;
    const int steps = std::max(1, static_cast<int>(std::ceil(h / 0.25)));
    const double dh = h / steps;
    auto kappa = [&](double s) {
      const Hermite w((s - a.s) / h);
      return w.Value(h, a.kappa, a.dkappa_ds, b.kappa, b.dkappa_ds);
    };
    for (int k = 0; k < steps; ++k) {
      const double s0 = a.s + k * dh;
      const double k0 = kappa(s0), km = kappa(s0 + dh / 2), k1 = kappa(s0 + dh);
      // RK4 on (x, y, psi): psi's stages need only kappa; x and y use the stage headings.
      const double p1 = psi;
      const double p2 = psi + dh / 2 * k0;
      const double p3 = psi + dh / 2 * km;
      const double p4 = psi + dh * km;
      x += dh / 6 * (std::cos(p1) + 2 * std::cos(p2) + 2 * std::cos(p3) + std::cos(p4));
      y += dh / 6 * (std::sin(p1) + 2 * std::sin(p2) + 2 * std::sin(p3) + std::sin(p4));
      psi += dh / 6 * (k0 + 4 * km + k1);
    }
    deviation = std::max(deviation, std::hypot(x - b.x, y - b.y));
  }
  const RoadPoint& last = samples_.back();
  info_.reconstruction_deviation = deviation;
  info_.heading_change = psi - first.psi;
  if (closed_) {
    info_.turning_number = static_cast<int>(std::lround(info_.heading_change / (2 * kPi)));
    info_.closure_heading_error = info_.heading_change - 2 * kPi * info_.turning_number;
    info_.closure_gap = std::hypot(x - first.x, y - first.y);
    info_.closure_curvature_jump = first.kappa - last.kappa;
  } else {
    info_.turning_number = 0;
    info_.closure_heading_error = 0.0;
    info_.closure_gap = 0.0;
    info_.closure_curvature_jump = 0.0;
  }
  info_.curvature_min = info_.curvature_max = first.kappa;
  info_.width_left_min = info_.width_left_max = first.width_left;
  info_.width_right_min = info_.width_right_max = first.width_right;
  for (const RoadPoint& p : samples_) {
    info_.curvature_min = std::min(info_.curvature_min, p.kappa);
    info_.curvature_max = std::max(info_.curvature_max, p.kappa);
    info_.width_left_min = std::min(info_.width_left_min, p.width_left);
    info_.width_left_max = std::max(info_.width_left_max, p.width_left);
    info_.width_right_min = std::min(info_.width_right_min, p.width_right);
    info_.width_right_max = std::max(info_.width_right_max, p.width_right);
  }
}

std::vector<RoadPoint> Road::Sample(double step) const {
  if (!(step > 0.0)) throw InputError("road sampling step must be positive (got " + General(step) + ")");
  const double length = Length();
  const int n = std::max(1, static_cast<int>(std::ceil(length / step - 1e-9)));
  std::vector<double> where;
  for (int k = 0; k <= n; ++k) where.push_back(length * k / n);
  where.insert(where.end(), breakpoints_.begin(), breakpoints_.end());
  where.insert(where.end(), jumps_.begin(), jumps_.end());
  std::sort(where.begin(), where.end());
  const double tol = 1e-9 * length;
  std::vector<double> unique;
  for (double s : where)
    if (unique.empty() || s - unique.back() > tol) unique.push_back(s);
  std::vector<RoadPoint> out;
  size_t next_jump = 0;
  for (double s : unique) {
    while (next_jump < jumps_.size() && jumps_[next_jump] < s - tol) ++next_jump;
    if (next_jump < jumps_.size() && std::abs(jumps_[next_jump] - s) <= tol) {
      // Both limits, exactly as stored.
      for (size_t i = 1; i < samples_.size(); ++i)
        if (samples_[i].s == jumps_[next_jump] && samples_[i - 1].s == samples_[i].s) {
          out.push_back(samples_[i - 1]);
          out.push_back(samples_[i]);
          break;
        }
      continue;
    }
    out.push_back(At(s));
  }
  return out;
}

std::vector<double> Road::TableAbscissae(const RoadTableOptions& options) const {
  if (!(options.step > 0.0)) throw InputError("road table step must be positive (got " + General(options.step) + ")");
  if (!(options.jump_ramp > 0.0)) throw InputError("road table jump_ramp must be positive (got " + General(options.jump_ramp) + ")");
  const double length = Length();
  const int n = std::max(1, static_cast<int>(std::ceil(length / options.step - 1e-9)));
  const double step = length / n;
  // Points that must be there: kinks exactly, jumps as the two ends of a ramp.
  std::vector<double> special;
  for (double b : breakpoints_)
    if (!std::binary_search(jumps_.begin(), jumps_.end(), b)) special.push_back(b);
  const double half = std::min(options.jump_ramp, step) / 2;
  std::vector<std::pair<double, double>> ramps;
  for (double j : jumps_) {
    const double lo = std::max(0.0, j - half), hi = std::min(length, j + half);
    ramps.emplace_back(lo, hi);
    special.push_back(lo);
    special.push_back(hi);
  }
  special.push_back(0.0);
  special.push_back(length);
  std::sort(special.begin(), special.end());
  const double tol = 1e-9 * length;
  std::vector<double> keep;
  for (double s : special)
    if (keep.empty() || s - keep.back() > tol) keep.push_back(s);
  // Grid points not too close to a special point and not inside a ramp.
  std::vector<double> all = keep;
  for (int k = 1; k < n; ++k) {
    const double s = length * k / n;
    auto it = std::lower_bound(keep.begin(), keep.end(), s);
    double nearest = 1e300;
    if (it != keep.end()) nearest = std::min(nearest, *it - s);
    if (it != keep.begin()) nearest = std::min(nearest, s - *(it - 1));
    if (nearest < 0.25 * step) continue;
    bool in_ramp = false;
    for (const auto& r : ramps) in_ramp = in_ramp || (s > r.first && s < r.second);
    if (!in_ramp) all.push_back(s);
  }
  std::sort(all.begin(), all.end());
  return all;
}

std::map<std::string, DataTable> Road::ToDataTables(const RoadTableOptions& options) const {
  const std::vector<double> z = TableAbscissae(options);
  std::vector<double> kappa, wl, wr;
  kappa.reserve(z.size());
  for (double s : z) {
    const RoadPoint p = At(s);
    kappa.push_back(p.kappa);
    wl.push_back(p.width_left);
    wr.push_back(p.width_right);
  }
  if (options.kappa_name.empty() || options.width_left_name.empty() || options.width_right_name.empty())
    throw InputError("road table names must not be empty");
  DataTableOptions table;
  const bool fitted = info_.fit.has_value();
  table.interpolation = options.interpolation.value_or(fitted ? Interpolation::kSpline : Interpolation::kLinear);
  table.spline_ends = table.interpolation == Interpolation::kSpline ? SplineEnds::kNotAKnot : SplineEnds::kNatural;
  table.out_of_range = options.out_of_range;
  std::map<std::string, DataTable> out;
  const std::string origin = "road '" + info_.name + "'";
  out.emplace(options.kappa_name, DataTable(z, kappa, table, origin + " " + options.kappa_name));
  if (out.count(options.width_left_name)) throw InputError("road table names must differ");
  out.emplace(options.width_left_name, DataTable(z, wl, table, origin + " " + options.width_left_name));
  if (out.count(options.width_right_name)) throw InputError("road table names must differ");
  out.emplace(options.width_right_name, DataTable(z, wr, table, origin + " " + options.width_right_name));
  return out;
}

void Road::AddNote(std::string note) { info_.notes.push_back(std::move(note)); }

std::string RoadInfo::BriefReport() const {
  std::ostringstream o;
  o << name << " (" << origin << ", " << source_kind;
  if (segments > 0) o << ", " << segments << " segments";
  o << "): " << (closed ? "closed circuit" : "open road") << ", length " << Fixed(length, 3) << " m\n";
  o << "  heading change " << Fixed(heading_change * 180 / kPi, 6) << " deg";
  if (closed) {
    o << " (turning number " << turning_number << "), closure gap " << General(closure_gap) << " m, heading error "
      << General(closure_heading_error) << " rad";
    if (closure_curvature_jump != 0.0) o << ", curvature jump at the start " << General(closure_curvature_jump) << " 1/m";
  }
  o << "\n";
  const double kmax = std::max(std::abs(curvature_min), std::abs(curvature_max));
  o << "  curvature " << General(curvature_min, 4) << " .. " << General(curvature_max, 4) << " 1/m";
  if (kmax > 0) o << " (tightest radius " << General(1.0 / kmax, 4) << " m)";
  o << "; half-widths left " << General(width_left_min, 4) << " .. " << General(width_left_max, 4) << " m, right "
    << General(width_right_min, 4) << " .. " << General(width_right_max, 4) << " m\n";
  if (fit) {
    const RoadFitReport& f = *fit;
    o << "  fit of " << f.points << " points (input polygon " << Fixed(f.input_length, 1) << " m): " << f.rule
      << "; lambda " << General(f.smoothing) << " m^3 (cutoff wavelength " << General(f.cutoff_wavelength) << " m)\n";
    o << "  position error: RMS " << General(f.rms_error) << " m, max " << General(f.max_error) << " m (point "
      << f.max_error_point << "); widths smoothed by lambda " << General(f.width_smoothing) << " m^3 (RMS change "
      << General(f.width_rms_change) << " m)\n";
    o << "  curvature smoothness: |dkappa/ds| RMS " << General(f.dkappa_ds_rms) << ", max " << General(f.dkappa_ds_max)
      << " 1/m^2; raw three-point curvature " << General(f.raw_curvature_min, 4) << " .. "
      << General(f.raw_curvature_max, 4) << " 1/m, RMS deviation from the fit " << General(f.raw_curvature_rms_deviation)
      << " 1/m\n";
  }
  o << "  line integrated from kappa deviates from the drawn line by at most " << General(reconstruction_deviation)
    << " m\n";
  for (const std::string& note : notes) o << "  note: " << note << "\n";
  return o.str();
}

}  // namespace costate
