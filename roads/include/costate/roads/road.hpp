// A road for the lap-time examples (method.md section 8): a reference line parameterised by its
// arclength s in [0, Length()], with curvature kappa(s) (positive turning left), the half-widths
// wL(s) to the left and wR(s) to the right of the line in the driving direction, and the line itself
// x(s), y(s), heading psi(s) in a plane frame (x east, y north, psi counter-clockwise from x).
// A model's lateral offset n (positive to the left) then keeps -wR(s) <= n <= wL(s), and its
// 1 - n kappa(s) is smaller than 1 on the inside of a left turn.
//
// A Road comes from a track file (track.hpp: segment lists in YAML, centre-line CSV files fitted by
// smoothing splines) or from the embedded default circuit, and hands its data functions to a model
// as DataTables:
//
//   costate::Road road = costate::LoadRoad("examples/tracks/costate_ring.yaml");
//   auto tables = road.ToDataTables();          // "kappa", "wL", "wR" on [0, road.Length()]
//   costate::Discretisation disc(problem, mesh, std::move(tables));
//   std::cout << road.Info().BriefReport();
//
// Representation: samples of every quantity with its s-derivative at increasing s (at most about a
// metre apart), evaluated by cubic Hermite interpolation between them. That is exact for what
// segment tracks are made of (piecewise linear curvature, piecewise quadratic heading) and for
// linear width transitions. A jump (a curvature or width discontinuity, e.g. a straight meeting an
// arc without a clothoid) is two samples at the same s: the left and the right limit; evaluation at
// exactly that s gives the right limit.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "costate/data_table.hpp"

namespace costate {

// One point of a road: every quantity and the s-derivatives the Hermite interpolation needs
// (x' = cos psi, y' = sin psi and psi' = kappa are implied).
struct RoadPoint {
  double s = 0.0;
  double x = 0.0, y = 0.0;
  double psi = 0.0;            // heading (rad), continuous (not wrapped)
  double kappa = 0.0;          // curvature (1/m), positive turning left
  double dkappa_ds = 0.0;      // d kappa / ds (1/m^2)
  double width_left = 0.0;     // wL (m), distance to the left edge along the left normal
  double width_right = 0.0;    // wR (m), distance to the right edge along the right normal
  double dwidth_left_ds = 0.0;
  double dwidth_right_ds = 0.0;

  // Edge points: the line plus wL along the left normal (-sin psi, cos psi), and plus wR along the
  // right normal (sin psi, -cos psi).
  double LeftX() const;
  double LeftY() const;
  double RightX() const;
  double RightY() const;
};

// How a road fitted to points (centreline_fit.hpp) came out. Distances are from each input point
// to the fitted line (the closest point), not to the curve point at the same parameter.
struct RoadFitReport {
  int points = 0;                 // input points used
  std::string rule;               // how the smoothing was chosen, in words
  double smoothing = 0.0;         // lambda of the position splines (m^3)
  double cutoff_wavelength = 0.0; // its equivalent: features shorter than this are smoothed (m)
  double rms_error = 0.0;         // RMS distance of the input points to the fitted line (m)
  double max_error = 0.0;         // largest distance (m)
  int max_error_point = -1;       // index of the point with the largest distance
  double input_length = 0.0;      // length of the input polygon (closed) (m)
  double width_smoothing = 0.0;   // lambda of the width splines (m^3)
  double width_rms_change = 0.0;  // RMS difference of the smoothed to the re-expressed widths (m)
  // Smoothness of the fitted curvature.
  double curvature_min = 0.0, curvature_max = 0.0;       // (1/m)
  double dkappa_ds_rms = 0.0, dkappa_ds_max = 0.0;       // (1/m^2)
  // For comparison: the three-point (circumcircle) curvature of the raw points, the finite
  // difference a regularised fit replaces.
  double raw_curvature_min = 0.0, raw_curvature_max = 0.0;
  double raw_curvature_rms_deviation = 0.0;  // RMS of raw minus fitted curvature at the points
};

// Figures every road reports. The closure figures integrate kappa(s) (psi' = kappa, x' = cos psi,
// y' = sin psi) from the start pose: they describe the road a model sees through its data
// functions, not the drawn line.
struct RoadInfo {
  std::string name;               // e.g. "costate_ring", "Catalunya"
  std::string origin;             // file or "embedded:NAME"
  std::string source_kind;        // "segments" or "centre-line fit"
  bool closed = false;
  double length = 0.0;            // (m)
  int segments = 0;               // segment tracks: number of segments
  double heading_change = 0.0;    // integral of kappa over [0, L] (rad)
  int turning_number = 0;         // closed roads: heading_change / 2 pi rounded (+1 anticlockwise)
  double closure_gap = 0.0;       // closed roads: |end - start| of the line integrated from kappa (m)
  double closure_heading_error = 0.0;   // heading_change - 2 pi turning_number (rad)
  double closure_curvature_jump = 0.0;  // kappa(0) - kappa(L) (1/m); nonzero: not G2 at the start
  // Largest distance between the line integrated from kappa and the stored line x(s), y(s) (m):
  // how well the curvature describes the drawn road (segments: round-off; fits: the spline's own
  // curvature integrated back).
  double reconstruction_deviation = 0.0;
  double curvature_min = 0.0, curvature_max = 0.0;
  double width_left_min = 0.0, width_left_max = 0.0, width_right_min = 0.0, width_right_max = 0.0;
  std::vector<std::string> notes;       // e.g. closure adjustments made at load time
  std::optional<RoadFitReport> fit;     // centre-line fits only

  // A few lines: name, length, closure, curvature range, fit errors, notes.
  std::string BriefReport() const;
};

// How ToDataTables() samples the road.
struct RoadTableOptions {
  double step = 1.0;  // sample spacing (m); rounded down so that the length is a whole number of steps
  std::string kappa_name = "kappa";
  std::string width_left_name = "wL";
  std::string width_right_name = "wR";
  // Empty: linear for segment roads (exact on their piecewise linear curvature), spline
  // (interpolating, not-a-knot) for fitted roads.
  std::optional<Interpolation> interpolation;
  // A jump (curvature or width) becomes a linear ramp of this length centred on it: tables need
  // increasing z, and a ramp keeps linear interpolation exact on either side. (m)
  double jump_ramp = 0.5;
  OutOfRange out_of_range = OutOfRange::kError;
};

// The most samples a road may have (2 million: 2000 km at 1 m). A longer road, or one whose
// length is not finite, is refused before its samples are allocated (CheckRoadSampleCount).
constexpr double kMaxRoadSamples = 2e6;
// Throws InputError "<who>: the road is L m long: ... samples at step h, more than ..." when
// length / step exceeds kMaxRoadSamples or is not finite.
void CheckRoadSampleCount(double length, double step, const std::string& who);

class Road {
 public:
  // Samples at non-decreasing s starting at 0 (two equal s: a jump); `breakpoints` are the s of
  // kinks (segment ends) that tables should include. Throws InputError on bad samples. Computes
  // the closure figures of `info` (and its length, closed flag, curvature and width ranges).
  Road(std::vector<RoadPoint> samples, bool closed, RoadInfo info, std::vector<double> breakpoints = {});

  double Length() const { return samples_.back().s; }
  bool Closed() const { return closed_; }
  const std::string& Name() const { return info_.name; }
  const RoadInfo& Info() const { return info_; }

  // Everything at s. Closed roads take s modulo the length; open roads throw InputError outside
  // [0, L] (beyond a round-off of 1e-9 L).
  RoadPoint At(double s) const;
  double Kappa(double s) const { return At(s).kappa; }
  double WidthLeft(double s) const { return At(s).width_left; }
  double WidthRight(double s) const { return At(s).width_right; }
  double X(double s) const { return At(s).x; }
  double Y(double s) const { return At(s).y; }
  double Heading(double s) const { return At(s).psi; }

  // Points about `step` apart (a whole number of steps per length), plus every breakpoint, with
  // both sides of every jump. For drawing and for exports.
  std::vector<RoadPoint> Sample(double step) const;
  // The stored samples (see the representation note above).
  const std::vector<RoadPoint>& Samples() const { return samples_; }
  const std::vector<double>& Breakpoints() const { return breakpoints_; }

  // The data functions for a model: tables of kappa, wL and wR over [0, Length()] (names from the
  // options), sampled as RoadTableOptions describes.
  std::map<std::string, DataTable> ToDataTables(const RoadTableOptions& options = {}) const;
  // The abscissae ToDataTables() uses (increasing; 0 and Length() included).
  std::vector<double> TableAbscissae(const RoadTableOptions& options = {}) const;

  // Appends to Info().notes (loaders explain what they did).
  void AddNote(std::string note);

 private:
  int Locate(double s) const;  // index i of the interval [s_i, s_i+1) with s_i < s_i+1
  double Wrap(double s) const;
  void ComputeInfo();

  std::vector<RoadPoint> samples_;
  std::vector<double> breakpoints_;
  std::vector<double> jumps_;  // s of the jumps (equal-s sample pairs)
  bool closed_ = false;
  RoadInfo info_;
};

}  // namespace costate
