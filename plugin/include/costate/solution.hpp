// A solution of the discretised problem: nodes, y = (x, lambda) at the nodes, rho, and the
// controls at the midpoints where they live (method.md section 3), with CSV input and output and
// interpolation onto another mesh (warm starts: `--guess previous/solution.csv`).
//
//   costate::Solution s;
//   discretisation.MakeSolution(z.data(), &s);
//   s.WriteCsv("run/solution.csv");            // also run/solution_midpoints.csv
//   std::vector<std::string> notes;
//   costate::Solution old = costate::Solution::ReadCsv("run/solution.csv", problem, &notes);
//   std::vector<double> z0 = other_discretisation.UnknownsFrom(old, &notes);  // any mesh
//
// Files: solution.csv has a header row and one row per node: the independent variable, each
// state, each costate as lambda_<state>, each control at the node; solution_midpoints.csv has the
// independent variable at the midpoints and each control. Values have 17 significant digits. For
// a free-final problem (nodes are the normalised z in [0, 1]) both files start with a column
// "<independent>_normalised" before the physical independent variable
// z_initial + z (z_f - z_initial), z_f being the last state.
#pragma once

#include <string>
#include <vector>

namespace costate {

class Mesh;
class Problem;

struct Solution {
  std::string model_name;
  std::string independent;  // name of the independent variable
  bool free_final = false;  // nodes are normalised, the last state holds z_f
  double z_initial = 0.0;   // the model's z_i, for the physical independent variable
  std::vector<std::string> state_names, control_names, param_names;

  std::vector<double> nodes;        // N + 1, in the plugin's z
  std::vector<double> y;            // (N + 1) x 2n, node-major: y[k * 2n + j], x then lambda
  std::vector<double> rho;          // r; empty when unknown (a solution read from CSV)
  std::vector<double> u_midpoints;  // N x m, interval-major; NaN marks an unknown control
  std::vector<double> u_nodes;      // (N + 1) x m, from ComputeNodeControls()

  int NumStates() const { return static_cast<int>(state_names.size()); }
  int NumControls() const { return static_cast<int>(control_names.size()); }
  int Intervals() const { return static_cast<int>(nodes.size()) - 1; }
  double State(int node, int i) const { return y[node * 2 * NumStates() + i]; }
  double Costate(int node, int i) const { return y[node * 2 * NumStates() + NumStates() + i]; }
  double ControlAtMidpoint(int interval, int i) const { return u_midpoints[interval * NumControls() + i]; }
  double ControlAtNode(int node, int i) const { return u_nodes[node * NumControls() + i]; }

  // Controls at the nodes from those at the midpoints: linear interpolation between the two
  // adjacent midpoints (the plain average on a uniform mesh), and the nearest midpoint's value at
  // the two end nodes (one-sided; unlike extrapolation it stays inside a barrier's bounds).
  void ComputeNodeControls();
  // The independent variable at the nodes (physical, also for free-final problems).
  std::vector<double> PhysicalNodes() const;

  // Throws InputError when the sizes are inconsistent, OutputError when a file cannot be written
  // (each file is replaced atomically or not at all: WriteFileAtomically). An empty midpoint_path
  // means MidpointPath(path).
  void WriteCsv(const std::string& path, const std::string& midpoint_path = "") const;
  // "run/solution.csv" -> "run/solution_midpoints.csv".
  static std::string MidpointPath(const std::string& path);

  // Reads a solution written by WriteCsv (or any CSV with those column names) for `problem`,
  // matching columns by name. A missing state column is an error; a missing costate column is
  // filled with 0, a missing control with NaN (the discretisation then starts that control from
  // the model's guess), each with a note; unknown columns are ignored with a note. Midpoint
  // controls come from MidpointPath(path) when it exists, else from the node controls. rho is
  // left empty: it is guessed from the ends (eval_param_guess) when the solution is used.
  // Throws InputError (file:line for unparsable lines).
  static Solution ReadCsv(const std::string& path, const Problem& problem, std::vector<std::string>* notes = nullptr);
  // The names and the independent variable of `problem` on `nodes`, with no values yet.
  static Solution Empty(const Problem& problem, std::vector<double> nodes = {});

  // The same solution on other nodes: y by linear interpolation in z, midpoint controls by linear
  // interpolation between the old midpoints (held constant beyond the first and last). The new
  // nodes must span the same interval (within 1e-9 relative), else InputError.
  Solution InterpolateOnto(const std::vector<double>& new_nodes) const;
  Solution InterpolateOnto(const Mesh& mesh) const;
};

}  // namespace costate
