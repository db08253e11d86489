// The mesh z_0 < z_1 < ... < z_N of the midpoint discretisation (method.md section 3).
//
// A MeshSpec is what a user writes: either `intervals` (N uniform or graded intervals over the
// whole domain) or a list of `segments`, each ending at `to` with its own `intervals` and grading.
// Mesh::Build() validates it (InputError with a clear message) and places the nodes.
//
// Grading (cures the end oscillation of the paper's Fig. 1 by refining near the ends): a segment
// [z_a, z_a + L] with n intervals has nodes z_k = z_a + L * phi(k / n), g in [0, 1):
//   both ends:     phi(xi) = xi - g sin(2 pi xi) / (2 pi)   steps end : middle = (1 - g) : (1 + g)
//   initial only:  phi(xi) = xi - g sin(pi xi) / pi         steps initial : final = (1 - g) : (1 + g)
//   final only:    phi(xi) = xi + g sin(pi xi) / pi         steps initial : final = (1 + g) : (1 - g)
// phi is increasing for g < 1 (phi' = 1 - g cos(...) > 0), maps [0, 1] onto itself, and g = 0
// gives the uniform mesh. The step ratios are those of phi', i.e. exact in the limit n -> infinity.
//
//   costate::MeshSpec spec;
//   spec.segments = {{0.2, 40, 0.5, costate::GradingEnds::kInitial}, {1.0, 100}};
//   costate::Mesh mesh = costate::Mesh::Build(spec, 0.0, 1.0);
//
// For a free-final problem z is the normalised variable: the mesh spans [0, 1] (Problem::MeshBegin/End).
#pragma once

#include <string>
#include <vector>

namespace costate {

enum class GradingEnds { kBoth, kInitial, kFinal };
const char* ToString(GradingEnds ends);               // "both", "initial", "final"
GradingEnds GradingEndsFromString(const std::string& s);  // throws InputError

struct MeshSegment {
  double to = 0.0;     // end of the segment, in the problem's z units
  int intervals = 0;   // > 0
  double grading = 0.0;  // g in [0, 1)
  GradingEnds grading_ends = GradingEnds::kBoth;
};

struct MeshSpec {
  // Whole-domain form (used when `segments` is empty).
  int intervals = 0;
  double grading = 0.0;
  GradingEnds grading_ends = GradingEnds::kBoth;
  // Segment form; the last `to` must equal the end of the domain (within 1e-12 relative).
  std::vector<MeshSegment> segments;

  // Ceres-style check: false with a message in *error when the spec is unusable on [z_begin, z_end].
  bool IsValid(double z_begin, double z_end, std::string* error) const;
};

// The grading map phi of the header comment, xi in [0, 1].
double GradingMap(double xi, double g, GradingEnds ends);

class Mesh {
 public:
  // Validates the spec (throws InputError) and builds the nodes on [z_begin, z_end].
  static Mesh Build(const MeshSpec& spec, double z_begin, double z_end);
  static Mesh Uniform(int intervals, double z_begin, double z_end);
  // Any strictly increasing node list with at least two nodes (throws InputError otherwise).
  explicit Mesh(std::vector<double> nodes);

  int Intervals() const { return static_cast<int>(nodes_.size()) - 1; }  // N
  int NumNodes() const { return static_cast<int>(nodes_.size()); }       // N + 1
  const std::vector<double>& Nodes() const { return nodes_; }
  double Node(int k) const { return nodes_[k]; }
  double Step(int k) const { return nodes_[k + 1] - nodes_[k]; }          // h_k
  double Midpoint(int k) const { return 0.5 * (nodes_[k] + nodes_[k + 1]); }  // zbar_k
  std::vector<double> Midpoints() const;
  double Begin() const { return nodes_.front(); }
  double End() const { return nodes_.back(); }
  double MinStep() const;
  double MaxStep() const;

 private:
  std::vector<double> nodes_;
};

}  // namespace costate
