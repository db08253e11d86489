// Roads from centre-line points: the CSV format of TUMFTM's racetrack-database
// (`# x_m,y_m,w_tr_right_m,w_tr_left_m`: centre line in metres, distances to the right and left
// boundary along the normal; about 5 m apart; a closed loop whose last point does not repeat the
// first), fitted by a regularised smoothing spline so that the curvature is smooth.
//
// Why a fit: such points are noisy (map data, smoothed, widths from satellite images); a second
// difference of 0.1 m noise at 5 m spacing is a curvature error of about 0.01 1/m, as large as the
// curvature of a 100 m corner. Method (each step documented in centreline_fit.cpp):
//  1. parameterise the points by cumulative chord length t (closed: period = polygon length);
//  2. fit periodic cubic smoothing splines x(t), y(t) with a common lambda, minimising
//     sum |p_i - r(t_i)|^2 + lambda * integral |r''(t)|^2 dt;
//  3. choose lambda by the rule in the options (default: the smoothest fit whose RMS distance of
//     the points to the fitted line is at most target_rms = 0.1 m and whose largest distance is at
//     most max_error = 1 m; found by bisection in log lambda);
//  4. re-parameterise by the arclength of the fitted line at each point's projection and fit again
//     (arclength_iterations times, default once), so t is close to arclength;
//  5. curvature kappa = (x' y'' - y' x'') / |r'|^3 from the spline's derivatives, resampled at true
//     arclength (Gauss-Legendre quadrature of |r'|);
//  6. widths re-expressed relative to the fitted line (a point d to the left of the fitted line
//     has wL' = wL + d, wR' = wR - d), then smoothed by a periodic smoothing spline in s whose
//     lambda corresponds to a cutoff wavelength (default 20 m).
//
//   costate::CentrelineData data = costate::ReadCentrelineCsv("Catalunya.csv");
//   costate::Road road = costate::FitCentreline(data);
//   std::cout << road.Info().BriefReport();   // length, position error, curvature smoothness
#pragma once

#include <string>
#include <vector>

#include "costate/roads/road.hpp"

namespace costate {

struct CentrelinePoint {
  double x = 0.0, y = 0.0;
  double width_right = 0.0, width_left = 0.0;
  int line = 0;  // line in the file (1-based), for messages
};

struct CentrelineData {
  std::string path;   // for messages and RoadInfo::origin
  std::string name;   // the file's stem
  std::vector<CentrelinePoint> points;
};

// Reads a centre-line CSV: lines starting with '#' and blank lines are skipped; the first
// non-comment line may be a header (non-numeric); every other line holds x, y, w_right, w_left
// (a header, commented or not, naming the left width before the right one swaps the columns).
// A last point equal to the first (an explicitly closed file) is dropped. Throws InputError with
// "file:line: ..." for a line that does not parse, a negative width or two equal consecutive points.
CentrelineData ReadCentrelineCsv(const std::string& path);

enum class SmoothingRule {
  kTargetError,  // the smoothest fit with RMS distance <= target_rms and max distance <= max_error
  kFixed,        // lambda = smoothing
};
const char* ToString(SmoothingRule rule);                        // "target-error", "fixed"
SmoothingRule SmoothingRuleFromString(const std::string& name);  // throws InputError

struct CentrelineFitOptions {
  SmoothingRule rule = SmoothingRule::kTargetError;
  double target_rms = 0.1;     // m; of the order of the noise of map-derived centre lines
  double max_error = 1.0;      // m; caps the corner cutting in the tightest hairpins
  double smoothing = 0.0;      // m^3; kFixed only
  int arclength_iterations = 1;
  double width_cutoff = 20.0;  // m; width features shorter than this are smoothed away; 0: no smoothing
  double sample_step = 1.0;    // m; spacing of the Road's samples (at most)

  // Empty when valid; otherwise the first problem, naming the option.
  std::string Validate() const;
};

// Fits a closed road to the points (at least 5). Throws InputError on invalid options or data.
Road FitCentreline(const CentrelineData& data, const CentrelineFitOptions& options = {});

// ReadCentrelineCsv + FitCentreline.
Road LoadCentrelineCsv(const std::string& path, const CentrelineFitOptions& options = {});

}  // namespace costate
