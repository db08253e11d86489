// `costate track`: show a track as a PNG, export its data tables, print its figures.
//
//   costate track show examples/tracks/costate_ring.yaml -o ring.png [--profile]
//   costate track export ../shared/tracks/tumftm/Catalunya.csv -o tables/ --step 1
//   costate track info embedded:costate_ring
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "arguments.hpp"
#include "commands.hpp"
#include "costate/errors.hpp"
#include "costate/roads/speed_profile.hpp"
#include "costate/roads/track.hpp"

namespace costate::cli {

namespace fs = std::filesystem;

namespace {

const char* const kTrackUsage = R"(usage:
  costate track show FILE -o OUT.png [--profile] [--step DS]   draw the track (gnuplot, pngcairo)
  costate track export FILE -o DIR [--step DS] [--force] [--qss NAME=VALUE]...
                                                               write DIR/{kappa,wL,wR,road}.csv
  costate track info FILE                                      print length, closure, fit figures
FILE: a segment list (.yaml), a centre-line CSV (.csv: x_m,y_m,w_tr_right_m,w_tr_left_m) or
embedded:NAME (embedded: costate_ring, u_curve). Centre-line fit options:
  --target-rms M      RMS distance of the points to the fitted line at most M (default 0.1)
  --max-error M       largest distance at most M (default 1)
  --smoothing L       a fixed smoothing lambda (m^3) instead of the two targets
  --width-cutoff M    width features shorter than M metres are smoothed (default 20; 0: none)
The quasi-steady speed profile along the reference line (a start for lap models; docs/method.md
section 8), written as DIR/{V_qss,ax_qss,ay_qss}.csv when any --qss is given:
  --qss grip=A        the largest acceleration in any direction, m/s^2 (a friction circle: mu g); required
  --qss power=P       engine power per unit mass, W/kg (default: no limit)
  --qss drag=D        drag per unit mass cD/m, 1/m: a deceleration D V^2 (default 0)
  --qss top=V         top speed, m/s (default: none)
  --qss start=V       the speed at s = 0 of an open lap; without it the lap is periodic (closed roads)
)";

struct TrackArgs {
  std::string sub, file, output;
  double step = 1.0;
  bool profile = false, force = false;
  TrackOptions options;
  std::optional<SpeedLimits> qss;  // --qss given
};

double NumberArg(const std::string& option, const std::string& value) {
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (value.empty() || *end != '\0' || !std::isfinite(v))
    throw InputError(option + " needs a number (got '" + value + "')");
  return v;
}

std::string Format(double v, int digits = 12) {
  std::ostringstream o;
  o << std::setprecision(digits) << v;
  return o.str();
}

// A round length (1, 2 or 5 times a power of ten) near a fifth of the extent.
double ScaleBar(double extent) {
  const double target = extent / 5;
  const double p = std::pow(10.0, std::floor(std::log10(target)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= target) return m * p;
  return p;
}

void WriteRoadCsv(const fs::path& file, const std::vector<RoadPoint>& points) {
  std::ofstream out(file);
  out << "s,x,y,psi,kappa,wL,wR,x_left,y_left,x_right,y_right\n" << std::setprecision(17);
  for (const RoadPoint& p : points)
    out << p.s << ',' << p.x << ',' << p.y << ',' << p.psi << ',' << p.kappa << ',' << p.width_left << ','
        << p.width_right << ',' << p.LeftX() << ',' << p.LeftY() << ',' << p.RightX() << ',' << p.RightY() << '\n';
  if (!out) throw InputError("cannot write " + file.string());
}

std::string Quote(const std::string& s) {  // a single-quoted gnuplot string
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

int Show(const TrackArgs& a, const Road& road) {
  if (a.output.empty()) throw InputError("track show needs -o OUT.png");
  const std::vector<RoadPoint> points = road.Sample(a.step);
  char pattern[] = "/tmp/costate-track-XXXXXX";
  if (!mkdtemp(pattern)) throw InputError("cannot create a temporary directory");
  const fs::path tmp = pattern;
  const fs::path csv = tmp / "road.csv";
  WriteRoadCsv(csv, points);
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const RoadPoint& p : points)
    for (auto [x, y] : {std::pair<double, double>{p.LeftX(), p.LeftY()}, {p.RightX(), p.RightY()}}) {
      xmin = std::min(xmin, x);
      xmax = std::max(xmax, x);
      ymin = std::min(ymin, y);
      ymax = std::max(ymax, y);
    }
  const double extent = std::max(xmax - xmin, ymax - ymin);
  const double margin = 0.06 * extent;
  const double bar = ScaleBar(extent);
  const RoadPoint& start = points.front();
  const double arrow = 0.06 * extent;
  const RoadInfo& info = road.Info();
  std::ostringstream title;
  title << info.name << ": " << std::fixed << std::setprecision(1) << info.length << " m, "
        << (info.closed ? "closed" : "open");
  if (info.closed) title << ", closure gap " << std::scientific << std::setprecision(1) << info.closure_gap << " m";
  if (info.fit) title << ", fit RMS " << std::fixed << std::setprecision(2) << info.fit->rms_error << " m";

  std::ostringstream g;
  g << std::setprecision(10);
  g << "set terminal pngcairo size 1000," << (a.profile ? 1400 : 1000) << " font ',10'\n"
    << "set output " << Quote(a.output) << "\n"
    << "set datafile separator ','\nset termoption noenhanced\n";
  if (a.profile) g << "set multiplot\nset origin 0,0.36\nset size 1,0.64\n";
  g << "set title " << Quote(title.str()) << "\n"
    << "set size ratio -1\nset grid\nset xlabel 'x (m)'\nset ylabel 'y (m)'\nset key top right box opaque\n"
    << "set xrange [" << xmin - margin << ":" << xmax + margin << "]\n"
    << "set yrange [" << ymin - 2 * margin << ":" << ymax + margin << "]\n"
    // Scale bar at the bottom left, start marker with an arrow in the driving direction.
    << "set arrow 1 from " << xmin << "," << ymin - 1.2 * margin << " to " << xmin + bar << "," << ymin - 1.2 * margin
    << " nohead lw 4 lc rgb 'black' front\n"
    << "set label 1 " << Quote(Format(bar, 6) + " m") << " at " << xmin + bar / 2 << "," << ymin - 0.7 * margin
    << " center front\n"
    << "set arrow 2 from " << start.x << "," << start.y << " to " << start.x + arrow * std::cos(start.psi) << ","
    << start.y + arrow * std::sin(start.psi) << " lw 3 lc rgb 'red' front\n"
    << "plot " << Quote(csv.string()) << " skip 1 using 2:3 with lines dt 2 lw 1 lc rgb 'gray40' title 'reference line', "
    << "'' skip 1 using 8:9 with lines lw 2 lc rgb '#1f5fbf' title 'left edge', "
    << "'' skip 1 using 10:11 with lines lw 2 lc rgb '#bf3f1f' title 'right edge', "
    << "'-' using 1:2 with points pt 7 ps 2 lc rgb 'red' title 'start'\n"
    << start.x << "," << start.y << "\ne\n";
  if (a.profile) {
    g << "unset arrow\nunset label\nset size noratio\nset autoscale\nunset key\n"
      << "set xrange [0:" << road.Length() << "]\n"
      << "set origin 0,0.18\nset size 1,0.18\nset title 'curvature'\nset xlabel 's (m)'\nset ylabel 'kappa (1/m)'\n"
      << "plot " << Quote(csv.string()) << " skip 1 using 1:5 with lines lw 1.5 lc rgb 'black' notitle\n"
      << "set key top right\nset origin 0,0\nset size 1,0.18\nset title 'half-widths'\nset ylabel 'm'\n"
      << "plot " << Quote(csv.string()) << " skip 1 using 1:6 with lines lw 1.5 lc rgb '#1f5fbf' title 'wL', "
      << "'' skip 1 using 1:7 with lines lw 1.5 lc rgb '#bf3f1f' title 'wR'\n"
      << "unset multiplot\n";
  }
  g << "set output\n";
  const fs::path script = tmp / "track.gnuplot";
  std::ofstream(script) << g.str();
  const fs::path log = tmp / "gnuplot.log";
  const int rc = std::system(("gnuplot " + Quote(script.string()) + " > " + Quote(log.string()) + " 2>&1").c_str());
  if (rc != 0 || !fs::exists(a.output)) {
    std::cerr << "costate track show: gnuplot failed (is gnuplot installed?); script and log kept in " << tmp.string()
              << "\n";
    return kExitBadInput;
  }
  fs::remove_all(tmp);
  std::cout << info.BriefReport() << "wrote " << a.output << "\n";
  return kExitConverged;
}

int Export(const TrackArgs& a, const Road& road) {
  if (a.output.empty()) throw InputError("track export needs -o DIR");
  RoadTableOptions options;
  options.step = a.step;
  const auto tables = road.ToDataTables(options);
  const fs::path dir = a.output;
  fs::create_directories(dir);
  std::vector<std::string> names = {options.kappa_name, options.width_left_name, options.width_right_name};
  const DataTable& kappa = tables.at(options.kappa_name);
  std::optional<SpeedProfile> qss;
  if (a.qss) {
    if (!a.qss->start_speed && !road.Info().closed)
      throw InputError("--qss: the road is open, so the lap needs its start speed (--qss start=V)");
    qss = QuasiSteadySpeed(kappa.Z(), kappa.Values(), *a.qss);
    names.insert(names.end(), {"V_qss", "ax_qss", "ay_qss"});
  }
  if (!a.force)
    for (const std::string& n : names)
      if (fs::exists(dir / (n + ".csv")))
        throw InputError((dir / (n + ".csv")).string() + " exists (use --force to overwrite)");
  std::string written;
  for (const std::string& n : names) {
    const std::vector<double>& values = n == "V_qss"    ? qss->speed
                                        : n == "ax_qss" ? qss->ax
                                        : n == "ay_qss" ? qss->ay
                                                        : tables.at(n).Values();
    const fs::path file = dir / (n + ".csv");
    std::ofstream out(file);
    out << "s," << n << "\n" << std::setprecision(17);  // round trip: the last s is the model's domain end
    for (int i = 0; i < kappa.size(); ++i) out << kappa.Z()[i] << ',' << values[i] << '\n';
    if (!out) throw InputError("cannot write " + file.string());
    written += (written.empty() ? "" : ", ") + file.string();
  }
  WriteRoadCsv(dir / "road.csv", road.Sample(a.step));
  const RoadInfo& info = road.Info();
  std::cout << info.BriefReport();
  std::cout << "tables: " << kappa.size() << " points over [0, " << Format(road.Length(), 10) << "] m (step "
            << Format(a.step, 6) << " m, " << ToString(kappa.Options().interpolation) << " interpolation intended)\n";
  std::cout << "length " << std::fixed << std::setprecision(3) << info.length << " m, points " << kappa.size()
            << ", closure gap " << std::scientific << std::setprecision(2) << info.closure_gap << " m";
  if (info.fit)
    std::cout << ", fit position error RMS " << std::fixed << std::setprecision(3) << info.fit->rms_error << " m, max "
              << info.fit->max_error << " m";
  std::cout << "\nmodel domain: [0, " << Format(road.Length(), 17) << "]";
  if (qss) {
    const auto [slowest, fastest] = std::minmax_element(qss->speed.begin(), qss->speed.end());
    std::cout << "\nquasi-steady lap on the reference line (" << (a.qss->start_speed ? "open" : "periodic")
              << "): " << std::fixed << std::setprecision(3) << qss->lap_time << " s, speed " << std::setprecision(2)
              << *slowest << " to " << *fastest << " m/s";
    if (qss->start_too_fast)
      std::cout << "\nnote: the start speed " << *a.qss->start_speed << " m/s is more than the braking pass allows at"
                << " s = 0 (" << qss->speed.front() << " m/s); the profile starts there";
  }
  std::cout << "\nwrote " << written << ", " << (dir / "road.csv").string() << "\n";
  std::cout << "use: costate solve MODEL.yaml --data " << dir.string()
            << (info.fit ? " --interpolation spline" : "") << "\n  or: costate solve MODEL.yaml --data " << options.kappa_name << "=" << (dir / "kappa.csv").string()
            << " --data " << options.width_left_name << "=" << (dir / (options.width_left_name + ".csv")).string()
            << " --data " << options.width_right_name << "=" << (dir / (options.width_right_name + ".csv")).string()
            << (info.fit ? " --interpolation spline" : "") << "\n";
  return kExitConverged;
}

}  // namespace

int Track(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::cout << kTrackUsage;
    return args.empty() ? kExitBadInput : kExitConverged;
  }
  TrackArgs a;
  a.sub = args[0];
  if (a.sub != "show" && a.sub != "export" && a.sub != "info") {
    std::cerr << "costate track: unknown sub-command '" << a.sub << "' (show, export, info)\n" << kTrackUsage;
    return kExitBadInput;
  }
  try {
    for (size_t i = 1; i < args.size(); ++i) {
      const std::string& arg = args[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= args.size()) throw InputError(arg + " needs a value");
        return args[++i];
      };
      if (arg == "-o" || arg == "--output") a.output = value();
      else if (arg == "--step") a.step = NumberArg(arg, value());
      else if (arg == "--profile") a.profile = true;
      else if (arg == "--force") a.force = true;
      else if (arg == "--target-rms") a.options.fit.target_rms = NumberArg(arg, value());
      else if (arg == "--max-error") a.options.fit.max_error = NumberArg(arg, value());
      else if (arg == "--smoothing") {
        a.options.fit.smoothing = NumberArg(arg, value());
        a.options.fit.rule = SmoothingRule::kFixed;
      } else if (arg == "--width-cutoff") a.options.fit.width_cutoff = NumberArg(arg, value());
      else if (arg == "--qss") {
        if (!a.qss) a.qss.emplace();
        const auto [name, number] = SplitAssignment(value(), "--qss");
        const double v = NumberArg("--qss " + name, number);
        if (name == "grip") a.qss->grip = v;
        else if (name == "power") a.qss->power = v;
        else if (name == "drag") a.qss->drag = v;
        else if (name == "top") a.qss->top_speed = v;
        else if (name == "start") a.qss->start_speed = v;
        else throw InputError("--qss: unknown limit '" + name + "' (grip, power, drag, top, start)");
      }
      else if (!arg.empty() && arg[0] == '-') throw InputError("unknown option '" + arg + "'");
      else if (a.file.empty()) a.file = arg;
      else throw InputError("more than one track file ('" + a.file + "', '" + arg + "')");
    }
    if (a.file.empty()) throw InputError("no track file");
    if (!(a.step > 0.0)) throw InputError("--step must be positive");
    if (a.qss && a.sub != "export") throw InputError("--qss is an option of track export");
    if (a.qss) a.qss->Check("--qss");
    const Road road = LoadRoad(a.file, a.options);
    if (a.sub == "show") return Show(a, road);
    if (a.sub == "export") return Export(a, road);
    std::cout << road.Info().BriefReport();
    return kExitConverged;
  } catch (const InputError& e) {
    std::cerr << "costate track " << a.sub << ": " << e.what() << "\n";
    return kExitBadInput;
  }
}

}  // namespace costate::cli
