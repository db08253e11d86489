// Loading any track: a segment list (.yaml, .yml; segment_track.hpp), a centre-line CSV (.csv;
// centreline_fit.hpp), or one of the tracks compiled into the library ("embedded:NAME"), which
// tests and examples use so that they never depend on files outside the project.
//
//   costate::Road ring = costate::DefaultCircuit();                 // embedded:costate_ring
//   costate::Road u = costate::LoadRoad("embedded:u_curve");
//   costate::Road cat = costate::LoadRoad("../shared/tracks/tumftm/Catalunya.csv");
//
// The embedded tracks are the files examples/tracks/costate_ring.yaml and
// examples/tracks/u_curve.yaml, copied into the library when it is built (one source of truth).
#pragma once

#include <string>
#include <vector>

#include "costate/roads/centreline_fit.hpp"
#include "costate/roads/road.hpp"
#include "costate/roads/segment_track.hpp"

namespace costate {

struct TrackOptions {
  CentrelineFitOptions fit;  // centre-line files
  double sample_step = 1.0;  // segment tracks: Road sample spacing (m)
};

constexpr const char* kEmbeddedPrefix = "embedded:";
constexpr const char* kDefaultCircuitName = "costate_ring";

// Throws InputError: missing file, unknown extension, unknown embedded name (did you mean), and
// every error of the format readers.
Road LoadRoad(const std::string& spec, const TrackOptions& options = {});

// The embedded default circuit (costate_ring): about 3.6 km, closed, G2 (clothoids everywhere).
Road DefaultCircuit();

std::vector<std::string> EmbeddedTrackNames();
// The YAML text of an embedded track; throws InputError for an unknown name.
const std::string& EmbeddedTrackText(const std::string& name);

}  // namespace costate
