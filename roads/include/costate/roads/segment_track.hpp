// Roads from a list of segments in YAML (examples/tracks/README.md has the whole format):
// straights, circular arcs and clothoids (curvature linear in s, for curvature-continuous G2
// roads), with half-widths, optionally closed into a circuit whose closure is solved at load time.
//
//   name: u_curve
//   width: {left: 1.85, right: 1.85}          # half-widths (m), from here on
//   segments:
//     - straight: 50
//     - arc: {radius: 50, angle: 180, direction: left}
//     - clothoid: {length: 30, to_curvature: 0.02}
//
// Segments: `straight: L` or {length}; `arc:` {radius, direction} or {curvature} (signed, positive
// left) with {angle} (degrees; `sweep` is a synonym) or {length}; `clothoid: L` or {length} ending
// at the next segment's curvature, or with {to_curvature} or {to_radius, direction}; a clothoid
// starts at the curvature where the previous segment ends. Every segment may carry `id`, `width`
// (from its start on, a jump if it differs) and `to_width` (linear over the segment to this, kept
// afterwards), either beside the kind key or inside its map.
//
// Closed tracks (`closed: true`) report the gap of the line integrated from the curvature; with
//   closure: {heading: ARC_ID, position: [STRAIGHT_ID, STRAIGHT_ID], tolerance: 0.01}
// the arc's angle is changed so that the heading turns by exactly 2 pi (times the turning number),
// then the two straights' lengths are changed so that the end meets the start: both exactly (the
// first is linear in the arc's length, the second a 2x2 linear system in the straights' lengths,
// since lengthening a straight translates everything after it), and `tolerance` (m) makes a gap
// above it an error.
#pragma once

#include <string>
#include <vector>

#include "costate/roads/road.hpp"

namespace costate {

enum class SegmentKind { kStraight, kArc, kClothoid };
const char* ToString(SegmentKind kind);  // "straight", "arc", "clothoid"

// A segment with everything resolved (curvature and widths at both ends).
struct Segment {
  SegmentKind kind = SegmentKind::kStraight;
  std::string id;  // empty when not given
  int line = 0;    // in the track file (1-based)
  double length = 0.0;
  double curvature_start = 0.0, curvature_end = 0.0;  // (1/m), positive left
  double width_left_start = 0.0, width_left_end = 0.0;
  double width_right_start = 0.0, width_right_end = 0.0;
  bool angle_given = false;  // arcs: given by their angle (closure notes report angles then)
};

struct SegmentTrack {
  std::string name;
  std::string origin;  // file path or "embedded:NAME"
  std::string description;
  bool closed = false;
  double start_x = 0.0, start_y = 0.0, start_heading = 0.0;  // (m, m, rad)
  std::vector<Segment> segments;  // after the closure adjustment
  double closure_tolerance = -1.0;         // m; < 0: report only
  double closure_heading_tolerance = -1.0; // rad; < 0: report only
  std::vector<std::string> notes;          // what the closure adjustment changed
};

// Parses and resolves a track (closure included). `origin` names it in messages, which read
// "origin:line: ...". Throws InputError.
SegmentTrack ParseSegmentTrack(const std::string& yaml_text, const std::string& origin);
SegmentTrack ReadSegmentTrack(const std::string& path);

// The road of a resolved track, sampled at most `sample_step` apart. Throws InputError when a
// closure tolerance is exceeded.
Road BuildRoad(const SegmentTrack& track, double sample_step = 1.0);

}  // namespace costate
