#include "costate/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "costate/errors.hpp"

namespace costate {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string Num(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

bool CheckGrading(double g, const std::string& where, std::string* error) {
  if (!(g >= 0.0 && g < 1.0)) {
    *error = where + ": grading " + Num(g) + " is outside [0, 1)";
    return false;
  }
  return true;
}

}  // namespace

const char* ToString(GradingEnds ends) {
  switch (ends) {
    case GradingEnds::kBoth: return "both";
    case GradingEnds::kInitial: return "initial";
    case GradingEnds::kFinal: return "final";
  }
  return "?";
}

GradingEnds GradingEndsFromString(const std::string& s) {
  if (s == "both") return GradingEnds::kBoth;
  if (s == "initial") return GradingEnds::kInitial;
  if (s == "final") return GradingEnds::kFinal;
  throw InputError("unknown grading_ends '" + s + "' (expected both, initial or final)");
}

double GradingMap(double xi, double g, GradingEnds ends) {
  switch (ends) {
    case GradingEnds::kBoth: return xi - g * std::sin(2.0 * kPi * xi) / (2.0 * kPi);
    case GradingEnds::kInitial: return xi - g * std::sin(kPi * xi) / kPi;
    case GradingEnds::kFinal: return xi + g * std::sin(kPi * xi) / kPi;
  }
  return xi;
}

bool MeshSpec::IsValid(double z_begin, double z_end, std::string* error) const {
  std::string local;
  if (error == nullptr) error = &local;
  if (!(std::isfinite(z_begin) && std::isfinite(z_end) && z_end > z_begin)) {
    *error = "mesh: the domain [" + Num(z_begin) + ", " + Num(z_end) + "] is empty";
    return false;
  }
  if (segments.empty()) {
    if (intervals <= 0) {
      *error = "mesh: intervals must be positive (got " + std::to_string(intervals) + ")";
      return false;
    }
    return CheckGrading(grading, "mesh", error);
  }
  if (intervals != 0) {
    *error = "mesh: give either intervals or segments, not both";
    return false;
  }
  double from = z_begin;
  for (size_t i = 0; i < segments.size(); ++i) {
    const MeshSegment& s = segments[i];
    const std::string where = "mesh segment " + std::to_string(i + 1) + " (to " + Num(s.to) + ")";
    if (s.intervals <= 0) {
      *error = where + ": intervals must be positive (got " + std::to_string(s.intervals) + ")";
      return false;
    }
    if (!CheckGrading(s.grading, where, error)) return false;
    if (!std::isfinite(s.to) || !(s.to > from)) {
      *error = where + ": 'to' must increase beyond " + Num(from);
      return false;
    }
    from = s.to;
  }
  // The last segment must close the domain; a relative tolerance absorbs decimal round-off.
  const double scale = std::max({std::fabs(z_end), std::fabs(z_begin), z_end - z_begin});
  if (std::fabs(from - z_end) > 1e-12 * scale) {
    *error = "mesh: the last segment ends at " + Num(from) + " but the domain ends at " + Num(z_end);
    return false;
  }
  return true;
}

Mesh Mesh::Build(const MeshSpec& spec, double z_begin, double z_end) {
  std::string error;
  if (!spec.IsValid(z_begin, z_end, &error)) throw InputError(error);
  std::vector<MeshSegment> segments = spec.segments;
  if (segments.empty()) segments.push_back({z_end, spec.intervals, spec.grading, spec.grading_ends});
  segments.back().to = z_end;  // exactly, after the tolerance check
  std::vector<double> nodes{z_begin};
  double from = z_begin;
  for (const MeshSegment& s : segments) {
    const double length = s.to - from;
    for (int k = 1; k < s.intervals; ++k) {
      nodes.push_back(from + length * GradingMap(static_cast<double>(k) / s.intervals, s.grading, s.grading_ends));
    }
    nodes.push_back(s.to);
    from = s.to;
  }
  return Mesh(std::move(nodes));
}

Mesh Mesh::Uniform(int intervals, double z_begin, double z_end) {
  MeshSpec spec;
  spec.intervals = intervals;
  return Build(spec, z_begin, z_end);
}

Mesh::Mesh(std::vector<double> nodes) : nodes_(std::move(nodes)) {
  if (nodes_.size() < 2) throw InputError("mesh: at least two nodes are needed (got " + std::to_string(nodes_.size()) + ")");
  for (size_t k = 0; k < nodes_.size(); ++k) {
    if (!std::isfinite(nodes_[k])) throw InputError("mesh: node " + std::to_string(k) + " is not finite");
    if (k > 0 && !(nodes_[k] > nodes_[k - 1]))
      throw InputError("mesh: node " + std::to_string(k) + " (" + Num(nodes_[k]) + ") does not increase beyond node " +
                       std::to_string(k - 1) + " (" + Num(nodes_[k - 1]) + ")");
  }
}

std::vector<double> Mesh::Midpoints() const {
  std::vector<double> out(Intervals());
  for (int k = 0; k < Intervals(); ++k) out[k] = Midpoint(k);
  return out;
}

double Mesh::MinStep() const {
  double h = Step(0);
  for (int k = 1; k < Intervals(); ++k) h = std::min(h, Step(k));
  return h;
}

double Mesh::MaxStep() const {
  double h = Step(0);
  for (int k = 1; k < Intervals(); ++k) h = std::max(h, Step(k));
  return h;
}

}  // namespace costate
