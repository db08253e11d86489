#include "costate/roads/segment_track.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "costate/did_you_mean.hpp"
#include "costate/errors.hpp"
#include "format.hpp"

namespace costate {
namespace {

// The longest segment accepted (m): 1000 km, beyond any road (a road of 2e6 samples is refused anyway).
constexpr double kMaxSegmentLength = 1e6;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

std::string Num(double v, int digits = 8) { return roads_detail::Significant(v, digits); }

// Messages "origin:line: ..." (yaml-cpp marks are 0-based).
struct Context {
  std::string origin;
  std::string At(const YAML::Node& node) const {
    const YAML::Mark mark = node.Mark();
    if (mark.line < 0) return origin + ": ";
    return origin + ":" + std::to_string(mark.line + 1) + ": ";
  }
  int Line(const YAML::Node& node) const { return node.Mark().line < 0 ? 0 : node.Mark().line + 1; }
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& message) const {
    throw InputError(At(node) + message);
  }
  double Number(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) Fail(node, what + " must be a number");
    try {
      const double v = node.as<double>();
      if (!std::isfinite(v)) Fail(node, what + " must be finite");
      return v;
    } catch (const YAML::Exception&) {
      Fail(node, what + " must be a number (got '" + node.Scalar() + "')");
    }
  }
  double Positive(const YAML::Node& node, const std::string& what) const {
    const double v = Number(node, what);
    if (!(v > 0.0)) Fail(node, what + " must be positive (got " + Num(v) + ")");
    return v;
  }
  std::string String(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) Fail(node, what + " must be a string");
    return node.Scalar();
  }
  bool Bool(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) Fail(node, what + " must be true or false");
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      Fail(node, what + " must be true or false (got '" + node.Scalar() + "')");
    }
  }
  void CheckKeys(const YAML::Node& map, const std::vector<std::string>& allowed, const std::string& what) const {
    for (const auto& kv : map) {
      const std::string key = kv.first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        Fail(kv.first, "unknown key '" + key + "' in " + what + Suggestion(key, allowed));
    }
  }
};

// -1 right, +1 left.
double Direction(const Context& c, const YAML::Node& node) {
  const std::string d = c.String(node, "direction");
  if (d == "left") return 1.0;
  if (d == "right") return -1.0;
  c.Fail(node, "direction must be left or right (got '" + d + "')" + Suggestion(d, {"left", "right"}));
}

struct WidthSetting {
  std::optional<double> left, right;
};

WidthSetting ParseWidth(const Context& c, const YAML::Node& node, const std::string& what) {
  if (!node.IsMap()) c.Fail(node, what + " must be a map {left: M, right: M} of half-widths in metres");
  c.CheckKeys(node, {"left", "right"}, what);
  WidthSetting w;
  if (node["left"]) w.left = c.Number(node["left"], what + ".left");
  if (node["right"]) w.right = c.Number(node["right"], what + ".right");
  if ((w.left && *w.left < 0) || (w.right && *w.right < 0)) c.Fail(node, what + ": half-widths must not be negative");
  return w;
}

// A segment as written, before curvatures of clothoids and widths are resolved.
struct Spec {
  Segment seg;
  YAML::Node node;
  bool clothoid_to_next = false;
  std::optional<double> clothoid_target;
  std::optional<WidthSetting> width, to_width;
};

const std::vector<std::string> kKinds = {"straight", "arc", "clothoid"};
const std::vector<std::string> kCommonKeys = {"id", "width", "to_width"};

// Refuses a segment longer than kMaxSegmentLength, as written or as a closure makes it: a typing
// error, whose length would also overflow the piece count of the pose integration (Advance).
void RequireSegmentLength(const Context& c, const YAML::Node& node, const std::string& what, double length) {
  if (length > kMaxSegmentLength)
    c.Fail(node, what + " is " + Num(length) + " m long, more than the " + Num(kMaxSegmentLength) + " m a segment may have");
}

Spec ParseSegment(const Context& c, const YAML::Node& item, int index) {
  const std::string what = "segment " + std::to_string(index + 1);
  if (!item.IsMap())
    c.Fail(item, what + " must be a map with one of straight, arc, clothoid (e.g. {straight: 50})");
  Spec spec;
  spec.node = item;
  spec.seg.line = c.Line(item);
  std::string kind_key;
  YAML::Node body;
  for (const auto& kv : item) {
    const std::string key = kv.first.Scalar();
    if (std::find(kKinds.begin(), kKinds.end(), key) != kKinds.end()) {
      if (!kind_key.empty()) c.Fail(kv.first, what + " has two kinds ('" + kind_key + "' and '" + key + "')");
      kind_key = key;
      body = kv.second;
    } else if (std::find(kCommonKeys.begin(), kCommonKeys.end(), key) == kCommonKeys.end()) {
      std::vector<std::string> all = kKinds;
      all.insert(all.end(), kCommonKeys.begin(), kCommonKeys.end());
      c.Fail(kv.first, "unknown segment kind '" + key + "' in " + what + " (expected straight, arc or clothoid)" +
                           Suggestion(key, all));
    }
  }
  if (kind_key.empty()) c.Fail(item, what + " has no kind (expected straight, arc or clothoid)");
  // Common keys, beside the kind key or inside its map.
  auto common = [&](const YAML::Node& map) {
    if (map["id"]) spec.seg.id = c.String(map["id"], what + ".id");
    if (map["width"]) spec.width = ParseWidth(c, map["width"], what + ".width");
    if (map["to_width"]) spec.to_width = ParseWidth(c, map["to_width"], what + ".to_width");
  };
  common(item);
  const std::string label = what + " (" + kind_key + ")";
  if (kind_key == "straight") {
    spec.seg.kind = SegmentKind::kStraight;
    if (body.IsScalar()) {
      spec.seg.length = c.Positive(body, label + " length");
    } else if (body.IsMap()) {
      c.CheckKeys(body, {"length", "id", "width", "to_width"}, label);
      if (!body["length"]) c.Fail(body, label + " needs a length");
      spec.seg.length = c.Positive(body["length"], label + " length");
      common(body);
    } else {
      c.Fail(body, label + " must be a length or a map {length: M}");
    }
  } else if (kind_key == "arc") {
    spec.seg.kind = SegmentKind::kArc;
    if (!body.IsMap())
      c.Fail(body, label + " must be a map, e.g. {radius: 50, angle: 90, direction: left}");
    c.CheckKeys(body, {"radius", "curvature", "direction", "angle", "sweep", "length", "id", "width", "to_width"}, label);
    common(body);
    double kappa = 0.0;
    if (body["radius"] && body["curvature"]) c.Fail(body, label + ": give radius or curvature, not both");
    if (body["radius"]) {
      const double r = c.Number(body["radius"], label + " radius");
      if (!(r > 0.0))
        c.Fail(body["radius"], label + " radius must be positive (got " + Num(r) + "; turn right with direction: right)");
      if (!body["direction"]) c.Fail(body, label + " needs a direction (left or right)");
      kappa = Direction(c, body["direction"]) / r;
    } else if (body["curvature"]) {
      kappa = c.Number(body["curvature"], label + " curvature");
      if (kappa == 0.0) c.Fail(body["curvature"], label + " curvature must not be zero (use a straight)");
      if (body["direction"]) c.Fail(body["direction"], label + ": a signed curvature needs no direction");
    } else {
      c.Fail(body, label + " needs a radius (with a direction) or a signed curvature");
    }
    const int forms = (body["angle"] ? 1 : 0) + (body["sweep"] ? 1 : 0) + (body["length"] ? 1 : 0);
    if (forms != 1) c.Fail(body, label + " needs exactly one of angle (degrees), sweep (degrees) or length (m)");
    if (body["length"]) {
      spec.seg.length = c.Positive(body["length"], label + " length");
    } else {
      const YAML::Node a = body["angle"] ? body["angle"] : body["sweep"];
      const double angle = c.Positive(a, label + " angle (degrees)");
      spec.seg.length = angle * kDeg / std::abs(kappa);
      spec.seg.angle_given = true;
    }
    spec.seg.curvature_start = spec.seg.curvature_end = kappa;
  } else {
    spec.seg.kind = SegmentKind::kClothoid;
    if (body.IsScalar()) {
      spec.seg.length = c.Positive(body, label + " length");
      spec.clothoid_to_next = true;
    } else if (body.IsMap()) {
      c.CheckKeys(body, {"length", "to_curvature", "to_radius", "direction", "id", "width", "to_width"}, label);
      common(body);
      if (!body["length"]) c.Fail(body, label + " needs a length");
      spec.seg.length = c.Positive(body["length"], label + " length");
      if (body["to_curvature"] && body["to_radius"]) c.Fail(body, label + ": give to_curvature or to_radius, not both");
      if (body["to_curvature"]) {
        spec.clothoid_target = c.Number(body["to_curvature"], label + " to_curvature");
      } else if (body["to_radius"]) {
        const double r = c.Number(body["to_radius"], label + " to_radius");
        if (!(r > 0.0)) c.Fail(body["to_radius"], label + " to_radius must be positive (got " + Num(r) + ")");
        if (!body["direction"]) c.Fail(body, label + " needs a direction (left or right) with to_radius");
        spec.clothoid_target = Direction(c, body["direction"]) / r;
      } else {
        if (body["direction"]) c.Fail(body["direction"], label + ": direction goes with to_radius");
        spec.clothoid_to_next = true;
      }
    } else {
      c.Fail(body, label + " must be a length or a map {length: M, to_curvature: K}");
    }
  }
  RequireSegmentLength(c, body, label, spec.seg.length);
  return spec;
}

struct Pose {
  double x, y, psi;
};

double HeadingAt(const Segment& s, double u) {
  return (s.curvature_start + 0.5 * (s.curvature_end - s.curvature_start) * u / s.length) * u;
}

// The pose at u2 from the pose at u1 (same segment): exact heading, x and y by 5-point
// Gauss-Legendre on pieces of at most 2 m (the heading changes by at most 2 kappa there).
Pose Advance(const Segment& s, Pose p, double u1, double u2) {
  static const double xg[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
  static const double wg[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                               0.2369268850561891};
  const double base = p.psi - HeadingAt(s, u1);
  const int pieces = std::max(1, static_cast<int>(std::ceil((u2 - u1) / 2.0)));
  const double h = (u2 - u1) / pieces;
  for (int k = 0; k < pieces; ++k) {
    const double mid = u1 + (k + 0.5) * h;
    for (int g = 0; g < 5; ++g) {
      const double psi = base + HeadingAt(s, mid + 0.5 * h * xg[g]);
      p.x += 0.5 * h * wg[g] * std::cos(psi);
      p.y += 0.5 * h * wg[g] * std::sin(psi);
    }
  }
  p.psi = base + HeadingAt(s, u2);
  return p;
}

Pose EndPose(const std::vector<Segment>& segs, Pose p) {
  for (const Segment& s : segs) p = Advance(s, p, 0.0, s.length);
  return p;
}

std::string Describe(const Segment& s) {
  std::string d = std::string(ToString(s.kind));
  if (!s.id.empty()) d += " '" + s.id + "'";
  return d + " (line " + std::to_string(s.line) + ")";
}

int FindId(const Context& c, const std::vector<Spec>& specs, const YAML::Node& node, const std::string& what) {
  const std::string id = c.String(node, what);
  std::vector<std::string> ids;
  int found = -1;
  for (size_t i = 0; i < specs.size(); ++i) {
    if (specs[i].seg.id.empty()) continue;
    ids.push_back(specs[i].seg.id);
    if (specs[i].seg.id == id) {
      if (found >= 0) c.Fail(node, what + ": id '" + id + "' names two segments");
      found = static_cast<int>(i);
    }
  }
  if (found < 0) c.Fail(node, what + ": no segment with id '" + id + "'" + Suggestion(id, ids));
  return found;
}

}  // namespace

const char* ToString(SegmentKind kind) {
  switch (kind) {
    case SegmentKind::kStraight: return "straight";
    case SegmentKind::kArc: return "arc";
    case SegmentKind::kClothoid: return "clothoid";
  }
  return "?";
}

namespace {

SegmentTrack ParseSegmentTrackSections(const std::string& yaml_text, const std::string& origin) {
  const Context c{origin};
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(origin + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": YAML: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(origin + ": a track file is a YAML map with a segments list");
  c.CheckKeys(root, {"name", "description", "closed", "start", "width", "closure", "segments"}, "the track file");
  SegmentTrack track;
  track.origin = origin;
  if (root["name"]) track.name = c.String(root["name"], "name");
  if (root["description"]) track.description = c.String(root["description"], "description");
  if (root["closed"]) track.closed = c.Bool(root["closed"], "closed");
  double start_curvature = 0.0;
  if (root["start"]) {
    const YAML::Node s = root["start"];
    if (!s.IsMap()) c.Fail(s, "start must be a map {x: M, y: M, heading: DEG}");
    c.CheckKeys(s, {"x", "y", "heading", "curvature"}, "start");
    if (s["x"]) track.start_x = c.Number(s["x"], "start.x");
    if (s["y"]) track.start_y = c.Number(s["y"], "start.y");
    if (s["heading"]) track.start_heading = c.Number(s["heading"], "start.heading (degrees)") * kDeg;
    if (s["curvature"]) start_curvature = c.Number(s["curvature"], "start.curvature");
  }
  WidthSetting width;
  if (root["width"]) width = ParseWidth(c, root["width"], "width");
  const YAML::Node list = root["segments"];
  if (!list) c.Fail(root, "no segments list");
  if (!list.IsSequence() || list.size() == 0) c.Fail(list, "segments must be a non-empty list");
  std::vector<Spec> specs;
  for (size_t i = 0; i < list.size(); ++i) specs.push_back(ParseSegment(c, list[i], static_cast<int>(i)));
  const int n = static_cast<int>(specs.size());

  // Clothoid curvatures: start where the previous segment ends, end at the target or at the next
  // segment's start (closed tracks wrap around).
  for (int i = 0; i < n; ++i) {
    Spec& sp = specs[i];
    if (sp.seg.kind != SegmentKind::kClothoid || !sp.clothoid_to_next) continue;
    const int next = i + 1 < n ? i + 1 : (track.closed ? 0 : -1);
    if (next < 0) c.Fail(sp.node, "the last clothoid of an open track needs to_curvature or to_radius");
    if (specs[next].seg.kind == SegmentKind::kClothoid)
      c.Fail(sp.node, "clothoid without a target curvature followed by another clothoid: give to_curvature");
    sp.clothoid_target = specs[next].seg.curvature_start;  // a straight or an arc: known
  }
  for (int i = 0; i < n; ++i) {
    Spec& sp = specs[i];
    if (sp.seg.kind != SegmentKind::kClothoid) continue;
    sp.seg.curvature_end = *sp.clothoid_target;
    if (i == 0) {
      if (track.closed) {
        const Spec& last = specs[n - 1];
        sp.seg.curvature_start = last.seg.kind == SegmentKind::kClothoid ? *last.clothoid_target : last.seg.curvature_end;
      } else {
        sp.seg.curvature_start = start_curvature;
      }
    } else {
      sp.seg.curvature_start = specs[i - 1].seg.curvature_end;  // resolved: earlier in this loop or not a clothoid
    }
  }
  // Widths: a current width, changed by `width` (from a segment's start) and `to_width` (at its end).
  WidthSetting current = width;
  for (int i = 0; i < n; ++i) {
    Spec& sp = specs[i];
    if (sp.width) {
      if (sp.width->left) current.left = sp.width->left;
      if (sp.width->right) current.right = sp.width->right;
    }
    if (!current.left || !current.right)
      c.Fail(sp.node, "no half-width for segment " + std::to_string(i + 1) +
                          ": give width: {left: M, right: M} at the top or on the first segment");
    sp.seg.width_left_start = *current.left;
    sp.seg.width_right_start = *current.right;
    if (sp.to_width) {
      if (sp.to_width->left) current.left = sp.to_width->left;
      if (sp.to_width->right) current.right = sp.to_width->right;
    }
    sp.seg.width_left_end = *current.left;
    sp.seg.width_right_end = *current.right;
  }

  // Closure (see the header): the heading first, then the position, both exact.
  if (root["closure"]) {
    const YAML::Node cl = root["closure"];
    if (!track.closed) c.Fail(cl, "closure is for closed tracks (closed: true)");
    if (!cl.IsMap()) c.Fail(cl, "closure must be a map {heading: ARC_ID, position: [ID, ID], tolerance: M}");
    c.CheckKeys(cl, {"heading", "position", "tolerance", "heading_tolerance"}, "closure");
    if (cl["tolerance"]) track.closure_tolerance = c.Positive(cl["tolerance"], "closure.tolerance (m)");
    if (cl["heading_tolerance"])
      track.closure_heading_tolerance = c.Positive(cl["heading_tolerance"], "closure.heading_tolerance (degrees)") * kDeg;
    if (cl["heading"]) {
      const int j = FindId(c, specs, cl["heading"], "closure.heading");
      Segment& arc = specs[j].seg;
      if (arc.kind != SegmentKind::kArc) c.Fail(cl["heading"], "closure.heading must name an arc, not a " + std::string(ToString(arc.kind)));
      double turn = 0.0;
      for (const Spec& sp : specs) turn += 0.5 * (sp.seg.curvature_start + sp.seg.curvature_end) * sp.seg.length;
      const long turns = std::lround(turn / (2 * kPi));
      if (turns == 0) c.Fail(cl["heading"], "the segments turn by " + Num(turn / kDeg, 6) + " deg in all, not near a multiple of 360");
      const double new_length = arc.length + (2 * kPi * turns - turn) / arc.curvature_start;
      if (!(new_length > 0.0))
        c.Fail(cl["heading"], "closing the heading would give " + Describe(arc) + " a negative length (" + Num(new_length, 6) +
                                  " m): the other segments turn by " + Num((turn - arc.length * arc.curvature_start) / kDeg, 6) + " deg");
      std::string note = "closure: " + Describe(arc) + " ";
      if (arc.angle_given)
        note += "turns " + Num(new_length * std::abs(arc.curvature_start) / kDeg, 8) + " deg instead of " +
                Num(arc.length * std::abs(arc.curvature_start) / kDeg, 8) + " deg";
      else
        note += "is " + Num(new_length, 8) + " m long instead of " + Num(arc.length, 8) + " m";
      note += " so that the heading turns by " + std::to_string(turns * 360) + " deg";
      RequireSegmentLength(c, cl["heading"], "closing the heading, " + Describe(arc), new_length);
      track.notes.push_back(note);
      arc.length = new_length;
    }
    if (cl["position"]) {
      const YAML::Node pos = cl["position"];
      if (!pos.IsSequence() || pos.size() != 2) c.Fail(pos, "closure.position must list two straight ids, e.g. [main, back]");
      const int a = FindId(c, specs, pos[0], "closure.position");
      const int b = FindId(c, specs, pos[1], "closure.position");
      if (a == b) c.Fail(pos, "closure.position names the same straight twice");
      for (int k : {a, b})
        if (specs[k].seg.kind != SegmentKind::kStraight)
          c.Fail(pos, "closure.position must name straights; " + Describe(specs[k].seg) + " is not one");
      std::vector<Segment> segs;
      for (const Spec& sp : specs) segs.push_back(sp.seg);
      const Pose start{track.start_x, track.start_y, track.start_heading};
      const Pose end = EndPose(segs, start);
      Pose at = start;
      double heading_a = 0.0, heading_b = 0.0;
      for (int i = 0; i < n; ++i) {
        if (i == a) heading_a = at.psi;
        if (i == b) heading_b = at.psi;
        at = Advance(segs[i], at, 0.0, segs[i].length);
      }
      // da * (cos a, sin a) + db * (cos b, sin b) = start - end.
      const double ca = std::cos(heading_a), sa = std::sin(heading_a), cb = std::cos(heading_b), sb = std::sin(heading_b);
      const double det = ca * sb - sa * cb;
      if (std::abs(det) < std::sin(10 * kDeg))
        c.Fail(pos, "closure.position: the straights " + Describe(segs[a]) + " and " + Describe(segs[b]) +
                        " are within 10 deg of parallel, so they cannot close a gap in every direction");
      const double gx = start.x - end.x, gy = start.y - end.y;
      const double da = (gx * sb - gy * cb) / det, db = (ca * gy - sa * gx) / det;
      for (auto [k, d] : {std::pair<int, double>{a, da}, std::pair<int, double>{b, db}}) {
        Segment& s = specs[k].seg;
        if (!(s.length + d > 0.0))
          c.Fail(pos, "closing the gap of " + Num(std::hypot(gx, gy), 6) + " m would give " + Describe(s) +
                          " a negative length (" + Num(s.length + d, 6) + " m)");
        RequireSegmentLength(c, pos, "closing the gap, " + Describe(s), s.length + d);
        track.notes.push_back("closure: " + Describe(s) + " is " + Num(s.length + d, 8) + " m long instead of " +
                              Num(s.length, 8) + " m so that the end meets the start");
        s.length += d;
      }
    }
  }
  for (const Spec& sp : specs) track.segments.push_back(sp.seg);
  return track;
}

}  // namespace

SegmentTrack ParseSegmentTrack(const std::string& yaml_text, const std::string& origin) {
  try {
    return ParseSegmentTrackSections(yaml_text, origin);
  } catch (const YAML::Exception& e) {  // a node of another kind than the reader expects
    throw InputError(origin + (e.mark.is_null() ? std::string() : ":" + std::to_string(e.mark.line + 1)) +
                     ": unexpected YAML structure: " + e.msg);
  }
}

SegmentTrack ReadSegmentTrack(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the track file");
  std::stringstream text;
  text << in.rdbuf();
  SegmentTrack track = ParseSegmentTrack(text.str(), path);
  if (track.name.empty()) {
    std::string stem = path;
    const size_t slash = stem.find_last_of('/');
    if (slash != std::string::npos) stem = stem.substr(slash + 1);
    const size_t dot = stem.find_last_of('.');
    if (dot != std::string::npos) stem = stem.substr(0, dot);
    track.name = stem;
  }
  return track;
}

Road BuildRoad(const SegmentTrack& track, double sample_step) {
  if (!(sample_step > 0.0)) throw InputError("segment track sample step must be positive");
  if (track.segments.empty()) throw InputError(track.origin + ": no segments");
  double total = 0.0;
  for (const Segment& seg : track.segments) total += seg.length;
  CheckRoadSampleCount(total, sample_step, track.origin);
  std::vector<RoadPoint> samples;
  std::vector<double> breakpoints;
  Pose pose{track.start_x, track.start_y, track.start_heading};
  double s0 = 0.0;
  for (size_t i = 0; i < track.segments.size(); ++i) {
    const Segment& seg = track.segments[i];
    const int pieces = std::max(1, static_cast<int>(std::ceil(seg.length / sample_step - 1e-9)));
    const double dk = (seg.curvature_end - seg.curvature_start) / seg.length;
    const double dwl = (seg.width_left_end - seg.width_left_start) / seg.length;
    const double dwr = (seg.width_right_end - seg.width_right_start) / seg.length;
    Pose p = pose;
    double u_previous = 0.0;
    for (int k = 0; k <= pieces; ++k) {
      const double u = seg.length * k / pieces;
      p = Advance(seg, p, u_previous, u);
      u_previous = u;
      // Both ends of every segment are stored: equal s, the left and the right limit.
      RoadPoint r;
      r.s = k == pieces ? s0 + seg.length : s0 + u;
      r.x = p.x;
      r.y = p.y;
      r.psi = p.psi;
      r.kappa = seg.curvature_start + dk * u;
      r.dkappa_ds = dk;
      r.width_left = seg.width_left_start + dwl * u;
      r.width_right = seg.width_right_start + dwr * u;
      r.dwidth_left_ds = dwl;
      r.dwidth_right_ds = dwr;
      samples.push_back(r);
    }
    pose = p;
    s0 += seg.length;
    if (i + 1 < track.segments.size()) breakpoints.push_back(s0);
  }
  RoadInfo info;
  info.name = track.name;
  info.origin = track.origin;
  info.source_kind = "segments";
  info.segments = static_cast<int>(track.segments.size());
  info.notes = track.notes;
  Road road(std::move(samples), track.closed, std::move(info), std::move(breakpoints));
  const RoadInfo& ri = road.Info();
  if (track.closed && track.closure_tolerance < 0 && ri.closure_gap > 0.01)
    road.AddNote("the circuit does not close: the end is " + Num(ri.closure_gap, 6) +
                 " m from the start (closure: {heading: ARC_ID, position: [ID, ID]} adjusts the track)");
  if (track.closed && std::abs(ri.closure_curvature_jump) > 1e-9)
    road.AddNote("the curvature jumps by " + Num(ri.closure_curvature_jump, 6) + " 1/m where the lap restarts");
  if (track.closed) {
    if (track.closure_tolerance >= 0 && ri.closure_gap > track.closure_tolerance)
      throw InputError(track.origin + ": the circuit does not close: the end is " + Num(ri.closure_gap, 6) +
                       " m from the start (closure.tolerance " + Num(track.closure_tolerance, 6) +
                       " m; closure: {heading: ARC_ID, position: [ID, ID]} adjusts the track)");
    if (track.closure_heading_tolerance >= 0 && std::abs(ri.closure_heading_error) > track.closure_heading_tolerance)
      throw InputError(track.origin + ": the circuit's heading turns by " + Num(ri.heading_change / kDeg, 8) +
                       " deg, not a multiple of 360 (closure.heading_tolerance " +
                       Num(track.closure_heading_tolerance / kDeg, 6) + " deg)");
  }
  return road;
}

}  // namespace costate
