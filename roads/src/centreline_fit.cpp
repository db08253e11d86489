#include "costate/roads/centreline_fit.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

#include "costate/did_you_mean.hpp"
#include "costate/errors.hpp"
#include "format.hpp"
#include "periodic_spline.hpp"

namespace costate {

using roads_detail::PeriodicSpline;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string Trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) out.push_back(Trim(field));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

bool ParseNumber(const std::string& s, double* value) {
  if (s.empty()) return false;
  char* end = nullptr;
  *value = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(*value);
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// FitCentreline: the largest chord between consecutive points, in median chords.
constexpr double kMaxChordRatio = 100.0;

std::string Num(double v, int digits = 6) { return roads_detail::Significant(v, digits); }

// A header naming the columns: true with *swap when the left width comes before the right one.
bool LooksLikeHeader(const std::vector<std::string>& fields, bool* swap) {
  if (fields.size() < 4) return false;
  const std::string a = Lower(fields[2]), b = Lower(fields[3]);
  if (a.find("left") != std::string::npos && b.find("right") != std::string::npos) {
    *swap = true;
    return true;
  }
  if (a.find("right") != std::string::npos && b.find("left") != std::string::npos) {
    *swap = false;
    return true;
  }
  return false;
}

// The two splines of a fitted line r(t) = (x(t), y(t)).
struct LineFit {
  PeriodicSpline x, y;
  double lambda = 0.0;
};

LineFit FitLine(const std::vector<double>& t, double period, const std::vector<double>& px,
                const std::vector<double>& py, double lambda) {
  return LineFit{PeriodicSpline(t, period, px, lambda), PeriodicSpline(t, period, py, lambda), lambda};
}

struct Derivatives {
  double x, y, x1, y1, x2, y2, x3, y3;
};

Derivatives At(const LineFit& f, double t) {
  Derivatives d;
  f.x.Evaluate(t, &d.x, &d.x1, &d.x2, &d.x3);
  f.y.Evaluate(t, &d.y, &d.y1, &d.y2, &d.y3);
  return d;
}

Derivatives AtInInterval(const LineFit& f, int i, double t) {
  Derivatives d;
  f.x.EvaluateInInterval(i, t, &d.x, &d.x1, &d.x2, &d.x3);
  f.y.EvaluateInInterval(i, t, &d.y, &d.y1, &d.y2, &d.y3);
  return d;
}

double Curvature(const Derivatives& d) {
  const double v = std::hypot(d.x1, d.y1);
  return (d.x1 * d.y2 - d.y1 * d.x2) / (v * v * v);
}

// d kappa / ds, from kappa = c / v^3 with c = x'y'' - y'x'' and v = |r'|: dkappa/dt =
// (x'y''' - y'x''') / v^3 - 3 c (x'x'' + y'y'') / v^5, and ds = v dt.
double CurvatureSlope(const Derivatives& d) {
  const double v = std::hypot(d.x1, d.y1);
  const double c = d.x1 * d.y2 - d.y1 * d.x2;
  const double dk_dt = (d.x1 * d.y3 - d.y1 * d.x3) / (v * v * v) - 3 * c * (d.x1 * d.x2 + d.y1 * d.y2) / std::pow(v, 5);
  return dk_dt / v;
}

// Each point's closest point on the fitted line (Newton on |r(t) - p|^2 from its own parameter)
// and the signed distance, positive when the point lies to the left of the line.
struct Projection {
  std::vector<double> t, d;
  double rms = 0.0, max = 0.0;
  int argmax = 0;
};

Projection Project(const LineFit& f, const std::vector<double>& t0, const std::vector<double>& px,
                   const std::vector<double>& py, double spacing) {
  const int n = static_cast<int>(t0.size());
  Projection p;
  p.t.resize(n);
  p.d.resize(n);
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    double t = t0[i];
    for (int it = 0; it < 20; ++it) {
      const Derivatives d = At(f, t);
      const double ex = d.x - px[i], ey = d.y - py[i];
      const double g = ex * d.x1 + ey * d.y1;
      double h = d.x1 * d.x1 + d.y1 * d.y1 + ex * d.x2 + ey * d.y2;
      if (!(h > 0.0)) h = d.x1 * d.x1 + d.y1 * d.y1;  // Gauss-Newton where the full Hessian is not positive
      const double step = std::clamp(-g / h, -spacing, spacing);
      t += step;
      if (std::abs(step) < 1e-12 * spacing) break;
    }
    const Derivatives d = At(f, t);
    const double v = std::hypot(d.x1, d.y1);
    const double signed_distance = ((px[i] - d.x) * -d.y1 + (py[i] - d.y) * d.x1) / v;
    p.t[i] = t;
    p.d[i] = signed_distance;
    sum += signed_distance * signed_distance;
    if (std::abs(signed_distance) > p.max) {
      p.max = std::abs(signed_distance);
      p.argmax = i;
    }
  }
  p.rms = std::sqrt(sum / n);
  return p;
}

// Arclength of the fitted line over [a, b] inside one knot interval: 5-point Gauss-Legendre of |r'|.
double ArcLength(const LineFit& f, double a, double b) {
  static const double xg[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
  static const double wg[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                               0.2369268850561891};
  const double mid = (a + b) / 2, half = (b - a) / 2;
  double sum = 0.0;
  for (int k = 0; k < 5; ++k) {
    double x1, y1;
    f.x.Evaluate(mid + half * xg[k], nullptr, &x1, nullptr, nullptr);
    f.y.Evaluate(mid + half * xg[k], nullptr, &y1, nullptr, nullptr);
    sum += wg[k] * std::hypot(x1, y1);
  }
  return sum * half;
}

// Cumulative arclength S(t) of the fitted line from t_0, at the knots (size n + 1: the last is the
// whole length) and at any t in [t_0, t_0 + T].
struct ArcLengthTable {
  const LineFit* f = nullptr;
  std::vector<double> at_knot;
  explicit ArcLengthTable(const LineFit& fit) : f(&fit) {
    const std::vector<double>& t = fit.x.Knots();
    const int n = static_cast<int>(t.size());
    at_knot.assign(n + 1, 0.0);
    for (int i = 0; i < n; ++i) {
      const double b = i + 1 < n ? t[i + 1] : t[0] + fit.x.Period();
      at_knot[i + 1] = at_knot[i] + ArcLength(fit, t[i], b);
    }
  }
  double Length() const { return at_knot.back(); }
  // t reduced to one period first.
  double operator()(double t) const {
    const std::vector<double>& k = f->x.Knots();
    const double r = f->x.Reduce(t);
    const int i = f->x.Locate(r);
    return at_knot[i] + ArcLength(*f, k[i], r);
  }
};

struct Choice {
  LineFit fit;
  Projection projection;
  std::string rule;
};

// The smoothing rule (header, step 3).
Choice ChooseSmoothing(const std::vector<double>& t, double period, const std::vector<double>& px,
                       const std::vector<double>& py, double spacing, const CentrelineFitOptions& o) {
  auto evaluate = [&](double lambda) {
    Choice c{FitLine(t, period, px, py, lambda), {}, ""};
    c.projection = Project(c.fit, t, px, py, spacing);
    return c;
  };
  if (o.rule == SmoothingRule::kFixed) {
    Choice c = evaluate(o.smoothing);
    c.rule = "fixed lambda";
    return c;
  }
  auto ok = [&](const Choice& c) { return c.projection.rms <= o.target_rms && c.projection.max <= o.max_error; };
  // Bracket in log lambda, from lambda = h^3 (h the mean spacing: the natural scale of m^3).
  const double scale = spacing * spacing * spacing;
  double lo = 0.0, hi = 0.0;
  Choice good = evaluate(0.0);  // interpolation: zero error, always acceptable
  double lambda = scale;
  Choice c = evaluate(lambda);
  if (ok(c)) {
    good = c;
    lo = lambda;
    while (true) {
      lambda *= 10;
      if (lambda > 1e12 * scale) {  // so smooth it hardly bends: accept the limit
        good.rule = "target RMS " + Num(o.target_rms) + " m and max " + Num(o.max_error) + " m (not reached)";
        return good;
      }
      c = evaluate(lambda);
      if (!ok(c)) break;
      good = c;
      lo = lambda;
    }
    hi = lambda;
  } else {
    hi = lambda;
    while (true) {
      lambda /= 10;
      if (lambda < 1e-10 * scale) {
        good.rule = "interpolation (no smoothing meets target RMS " + Num(o.target_rms) + " m, max " + Num(o.max_error) + " m)";
        return good;
      }
      c = evaluate(lambda);
      if (ok(c)) {
        good = c;
        lo = lambda;
        break;
      }
      hi = lambda;
    }
  }
  // Bisection in log lambda to a ratio of 1.01.
  while (hi / lo > 1.01) {
    const double mid = std::sqrt(lo * hi);
    c = evaluate(mid);
    if (ok(c)) {
      good = c;
      lo = mid;
    } else {
      hi = mid;
    }
  }
  const bool rms_binds = good.projection.rms / o.target_rms >= good.projection.max / o.max_error;
  good.rule = "smoothest fit with RMS <= " + Num(o.target_rms) + " m and max <= " + Num(o.max_error) + " m (" +
              (rms_binds ? "RMS" : "max") + " binding)";
  return good;
}

}  // namespace

const char* ToString(SmoothingRule rule) { return rule == SmoothingRule::kFixed ? "fixed" : "target-error"; }

SmoothingRule SmoothingRuleFromString(const std::string& name) {
  if (name == "fixed") return SmoothingRule::kFixed;
  if (name == "target-error") return SmoothingRule::kTargetError;
  throw InputError("unknown smoothing rule '" + name + "'" + Suggestion(name, {"target-error", "fixed"}));
}

std::string CentrelineFitOptions::Validate() const {
  if (rule == SmoothingRule::kTargetError) {
    if (!(target_rms > 0.0)) return "target_rms must be positive (got " + Num(target_rms) + ")";
    if (!(max_error > 0.0)) return "max_error must be positive (got " + Num(max_error) + ")";
  }
  if (rule == SmoothingRule::kFixed && !(smoothing >= 0.0 && std::isfinite(smoothing)))
    return "smoothing must be >= 0 (got " + Num(smoothing) + ")";
  if (arclength_iterations < 0 || arclength_iterations > 10)
    return "arclength_iterations must be in 0..10 (got " + std::to_string(arclength_iterations) + ")";
  if (!(width_cutoff >= 0.0 && std::isfinite(width_cutoff))) return "width_cutoff must be >= 0 (got " + Num(width_cutoff) + ")";
  if (!(sample_step > 0.0)) return "sample_step must be positive (got " + Num(sample_step) + ")";
  return "";
}

CentrelineData ReadCentrelineCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the centre-line file");
  CentrelineData data;
  data.path = path;
  data.name = std::filesystem::path(path).stem().string();
  std::string line;
  int number = 0;
  bool swap = false, seen_data = false, seen_header = false;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string trimmed = Trim(line);
    if (trimmed.empty()) continue;
    const std::string where = path + ":" + std::to_string(number) + ": ";
    if (trimmed[0] == '#') {
      bool s = false;
      if (!seen_data && !seen_header && LooksLikeHeader(SplitFields(trimmed.substr(1)), &s)) {
        swap = s;
        seen_header = true;
      }
      continue;
    }
    const std::vector<std::string> fields = SplitFields(trimmed);
    double v[4];
    bool numeric = fields.size() == 4;
    int bad = -1;
    for (size_t k = 0; k < fields.size() && k < 4; ++k)
      if (!ParseNumber(fields[k], &v[k])) {
        numeric = false;
        if (bad < 0) bad = static_cast<int>(k);
      }
    if (!seen_data && !seen_header && bad >= 0) {  // an uncommented header line
      bool s = false;
      if (LooksLikeHeader(fields, &s)) swap = s;
      seen_header = true;
      continue;
    }
    if (!numeric) {
      if (fields.size() != 4)
        throw InputError(where + "expected 4 comma-separated numbers (x_m, y_m, w_tr_right_m, w_tr_left_m), got " +
                         std::to_string(fields.size()) + " field" + (fields.size() == 1 ? "" : "s") + ": '" + trimmed + "'");
      throw InputError(where + "field " + std::to_string(bad + 1) + " ('" + fields[bad] + "') is not a number");
    }
    seen_data = true;
    CentrelinePoint p;
    p.x = v[0];
    p.y = v[1];
    p.width_right = swap ? v[3] : v[2];
    p.width_left = swap ? v[2] : v[3];
    p.line = number;
    if (p.width_right < 0 || p.width_left < 0) throw InputError(where + "negative width");
    if (!data.points.empty() && std::hypot(p.x - data.points.back().x, p.y - data.points.back().y) < 1e-6)
      throw InputError(where + "the same point as line " + std::to_string(data.points.back().line));
    data.points.push_back(p);
  }
  if (data.points.size() >= 2 &&
      std::hypot(data.points.back().x - data.points.front().x, data.points.back().y - data.points.front().y) < 1e-6)
    data.points.pop_back();  // an explicitly closed loop
  if (data.points.size() < 5)
    throw InputError(path + ": " + std::to_string(data.points.size()) + " points; a closed centre line needs at least 5");
  return data;
}

namespace {

// Step 1: the chord-length parameter of the closed polygon into *t_out, and its length. Refuses
// coinciding points and a point far off the others (a typo in a coordinate makes two chords
// hundreds of times the spacing) with their lines, instead of fitting a road thousands of
// kilometres long.
double ChordLengths(const std::vector<double>& px, const std::vector<double>& py, const std::string& who,
                    std::vector<double>* t_out) {
  const int n = static_cast<int>(px.size());
  std::vector<double>& t = *t_out;
  t.assign(n, 0.0);
  std::vector<double> chords(n);
  double polygon = 0.0;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    chords[i] = std::hypot(px[j] - px[i], py[j] - py[i]);
    if (!(chords[i] > 0.0))
      throw InputError(who + ": points " + std::to_string(i) + " and " + std::to_string(j) + " coincide");
    if (i + 1 < n) t[i + 1] = t[i] + chords[i];
    polygon += chords[i];
  }
  {
    std::vector<double> sorted = chords;
    std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
    const double median = sorted[n / 2];
    for (int i = 0; i < n; ++i)
      if (chords[i] > kMaxChordRatio * median) {
        const int j = (i + 1) % n;
        throw InputError(who + ": points " + std::to_string(i + 1) + " and " + std::to_string(j + 1) + " (counting from 1) are " +
                         Num(chords[i]) + " m apart, " +
                         Num(chords[i] / median) + " times the median spacing " + Num(median) + " m (a point far off the others?)");
      }
  }
  return polygon;
}

// The finite difference a fit replaces: the circumcircle of three consecutive raw points, its range
// and its RMS deviation from the fitted curvature at the points' feet.
void RawCurvature(const std::vector<double>& px, const std::vector<double>& py, const LineFit& fit, const Projection& proj,
                  RoadFitReport* report) {
  const int n = static_cast<int>(px.size());
  double dev2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const int a = (i + n - 1) % n, c = (i + 1) % n;
    const double ux = px[i] - px[a], uy = py[i] - py[a], vx = px[c] - px[i], vy = py[c] - py[i];
    const double cross = ux * vy - uy * vx;
    const double raw = 2 * cross / (std::hypot(ux, uy) * std::hypot(vx, vy) * std::hypot(px[c] - px[a], py[c] - py[a]));
    if (i == 0) report->raw_curvature_min = report->raw_curvature_max = raw;
    report->raw_curvature_min = std::min(report->raw_curvature_min, raw);
    report->raw_curvature_max = std::max(report->raw_curvature_max, raw);
    dev2 += std::pow(raw - Curvature(At(fit, proj.t[i])), 2);
  }
  report->raw_curvature_rms_deviation = std::sqrt(dev2 / n);
}

}  // namespace

Road FitCentreline(const CentrelineData& data, const CentrelineFitOptions& options) {
  const std::string invalid = options.Validate();
  if (!invalid.empty()) throw InputError("centre-line fit: " + invalid);
  const int n = static_cast<int>(data.points.size());
  const std::string who = data.path.empty() ? std::string("centre line") : data.path;
  if (n < 5) throw InputError(who + ": a closed centre line needs at least 5 points (got " + std::to_string(n) + ")");
  std::vector<double> px(n), py(n), wl(n), wr(n);
  for (int i = 0; i < n; ++i) {
    px[i] = data.points[i].x;
    py[i] = data.points[i].y;
    wl[i] = data.points[i].width_left;
    wr[i] = data.points[i].width_right;
  }
  // Step 1: chord length.
  std::vector<double> t;
  const double polygon = ChordLengths(px, py, who, &t);
  double period = polygon;
  const double spacing = polygon / n;
  // Steps 2 and 3, then step 4: re-parameterise by the fitted line's arclength and choose again.
  Choice choice = ChooseSmoothing(t, period, px, py, spacing, options);
  for (int iteration = 0; iteration < options.arclength_iterations; ++iteration) {
    const ArcLengthTable arc(choice.fit);
    std::vector<double> s(n);
    for (int i = 0; i < n; ++i) s[i] = arc(choice.projection.t[i]);
    const double s0 = s[0];
    bool increasing = true;
    for (int i = 0; i < n; ++i) {
      s[i] -= s0;
      if (s[i] < 0) s[i] += arc.Length();
      if (i > 0 && !(s[i] > s[i - 1])) increasing = false;
    }
    if (!increasing || !(s[n - 1] < arc.Length())) break;  // keep the chord parameterisation
    t = s;
    period = arc.Length();
    choice = ChooseSmoothing(t, period, px, py, period / n, options);
  }
  const LineFit& fit = choice.fit;
  const Projection& proj = choice.projection;
  const ArcLengthTable arc(fit);
  const double length = arc.Length();

  // Step 6: widths relative to the fitted line, at the arclength of each point's foot.
  std::vector<std::pair<double, int>> order(n);
  for (int i = 0; i < n; ++i) {
    double s = std::fmod(arc(proj.t[i]), length);
    if (s < 0) s += length;
    order[i] = {s, i};
  }
  std::sort(order.begin(), order.end());
  std::vector<double> ws, wl_rel, wr_rel;
  for (const auto& [s, i] : order) {
    if (!ws.empty() && !(s > ws.back() + 1e-9)) continue;
    ws.push_back(s);
    wl_rel.push_back(wl[i] + proj.d[i]);
    wr_rel.push_back(wr[i] - proj.d[i]);
  }
  const double width_lambda = options.width_cutoff > 0.0
                                  ? PeriodicSpline::LambdaForCutoff(options.width_cutoff, length / ws.size())
                                  : 0.0;
  const PeriodicSpline width_left(ws, length, wl_rel, width_lambda);
  const PeriodicSpline width_right(ws, length, wr_rel, width_lambda);
  double width_change = 0.0;
  for (size_t k = 0; k < ws.size(); ++k)
    width_change += std::pow(width_left.FittedValues()[k] - wl_rel[k], 2) + std::pow(width_right.FittedValues()[k] - wr_rel[k], 2);
  width_change = std::sqrt(width_change / (2.0 * ws.size()));

  // Step 5: samples at true arclength, every knot interval split into pieces of at most
  // sample_step. Each knot gives two samples at the same s, the limits from either side: the cubic's
  // third derivative, hence d kappa / ds, jumps there, and the Road's Hermite interpolation of kappa
  // stays exact to round-off inside each interval only with both slopes.
  const std::vector<double>& knots = fit.x.Knots();
  CheckRoadSampleCount(length, options.sample_step, who);
  std::vector<RoadPoint> samples;
  samples.reserve(static_cast<size_t>(length / options.sample_step) + 3 * n);
  double psi_previous = 0.0;
  auto make_point = [&](const Derivatives& d, double s) {
    RoadPoint p;
    p.s = s;
    p.x = d.x;
    p.y = d.y;
    double psi = std::atan2(d.y1, d.x1);
    if (!samples.empty()) psi += 2 * kPi * std::round((psi_previous - psi) / (2 * kPi));  // continuous heading
    p.psi = psi;
    psi_previous = psi;
    p.kappa = Curvature(d);
    p.dkappa_ds = CurvatureSlope(d);
    double ws_at = std::fmod(s, length);
    if (ws_at < 0) ws_at += length;
    width_left.Evaluate(ws_at, &p.width_left, &p.dwidth_left_ds, nullptr, nullptr);
    width_right.Evaluate(ws_at, &p.width_right, &p.dwidth_right_ds, nullptr, nullptr);
    return p;
  };
  for (int i = 0; i < n; ++i) {
    const double a = knots[i];
    const double b = i + 1 < n ? knots[i + 1] : knots[0] + period;
    const int pieces = std::max(1, static_cast<int>(std::ceil((arc.at_knot[i + 1] - arc.at_knot[i]) / options.sample_step)));
    double s = arc.at_knot[i];
    for (int k = 0; k <= pieces; ++k) {
      const double ta = k == pieces ? b : a + (b - a) * k / pieces;
      if (k > 0) s += ArcLength(fit, a + (b - a) * (k - 1) / pieces, ta);
      if (k == pieces) s = arc.at_knot[i + 1];  // the same sum, without round-off drift
      samples.push_back(make_point(AtInInterval(fit, i, ta), s));
    }
  }
  {
    // The closing sample repeats the start exactly (x, y, kappa, widths), heading continued.
    RoadPoint& last = samples.back();
    const RoadPoint& first = samples.front();
    last.x = first.x;
    last.y = first.y;
    last.kappa = first.kappa;
    last.width_left = first.width_left;
    last.width_right = first.width_right;
    last.dwidth_left_ds = first.dwidth_left_ds;
    last.dwidth_right_ds = first.dwidth_right_ds;
  }

  RoadFitReport report;
  report.points = n;
  report.rule = choice.rule;
  report.smoothing = fit.lambda;
  report.cutoff_wavelength = PeriodicSpline::CutoffWavelength(fit.lambda, length / n);
  report.rms_error = proj.rms;
  report.max_error = proj.max;
  report.max_error_point = proj.argmax;
  report.input_length = polygon;
  report.width_smoothing = width_lambda;
  report.width_rms_change = width_change;
  report.curvature_min = report.curvature_max = samples.front().kappa;
  double dk2 = 0.0;
  for (const RoadPoint& p : samples) {
    report.curvature_min = std::min(report.curvature_min, p.kappa);
    report.curvature_max = std::max(report.curvature_max, p.kappa);
    dk2 += p.dkappa_ds * p.dkappa_ds;
    report.dkappa_ds_max = std::max(report.dkappa_ds_max, std::abs(p.dkappa_ds));
  }
  report.dkappa_ds_rms = std::sqrt(dk2 / samples.size());
  RawCurvature(px, py, fit, proj, &report);

  RoadInfo info;
  info.name = data.name.empty() ? "centre line" : data.name;
  info.origin = data.path.empty() ? "points" : data.path;
  info.source_kind = "centre-line fit";
  info.fit = report;
  std::vector<double> breakpoints;  // smooth everywhere: no kinks to keep
  return Road(std::move(samples), true, std::move(info), std::move(breakpoints));
}

Road LoadCentrelineCsv(const std::string& path, const CentrelineFitOptions& options) {
  return FitCentreline(ReadCentrelineCsv(path), options);
}

}  // namespace costate
