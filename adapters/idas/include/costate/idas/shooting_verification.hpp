// Verification of a collocated solution by shooting (method.md section 7): from the node y_k of a
// converged midpoint solution, integrate the necessary conditions
//
//   F(z, y, y') = M(y) y' + n(y, u(y, z), z) = 0,     g(y, u) = 0 eliminating u
//
// as an implicit ODE with SUNDIALS IDAS (BDF, user Jacobian D + cj M in a SUNSparseMatrix, KLU)
// over a window of `window` intervals, and compare the trajectory with the collocated nodes
// y_{k+1} .. y_{k+m} of the window. The defect at a node is, per component,
// |y_shoot - y_coll| / max(1, |y_coll|); a window reports its max and RMS over the nodes and
// components it compares. The windows are consecutive: [z_0, z_m], [z_m, z_2m], ..., the last one
// shorter when m does not divide N.
//
// For a midpoint solution the defect is O(L h^2) in a window of length L = m h (the global error
// of the scheme is a smooth h^2 e(z); the flow from y_k carries h^2 e(z_k), not h^2 e(z_{k+m}));
// so under refinement at a fixed window *length* (m doubled when h halves) it falls like h^2, at a
// fixed number m of intervals like h^3. Short windows keep the unstable directions of the
// Hamiltonian system (costates growing like exp(|eig| L)) from amplifying the defect.
//
// With frozen_controls the controls are the solution's midpoint values, held on their intervals.
//
// A free-final problem is integrated in the normalised variable, as the plugin states it (z in
// [0, 1], z_f the last state). Rho does not enter the differential equations.
//
//   costate::ShootingOptions options;           // window 4, rtol 1e-10, atol 1e-12, threshold 1e-4
//   costate::ShootingVerification check(problem, disc.Constants(), tables, options);
//   costate::ShootingReport report = check.Run(solution);   // a costate::Solution (nodes, y, controls)
//   std::cout << report.Table();
//   if (!report.Passed()) std::cerr << report.message;
//
// Failures (an IDAS error flag, a non-finite residual, controls that cannot be solved, a singular
// M at a window start) are values in the report: each names its window, the IDAS flag
// (IDAGetReturnFlagName) and the last evaluation failure; nothing throws once Run() has started
// integrating, nothing exits. Bad input (a solution of another model, a mesh outside the domain,
// missing data tables, invalid options) throws InputError.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "costate/data_table.hpp"
#include "costate/problem.hpp"
#include "costate/solution.hpp"

namespace costate {

struct ShootingOptions {
  int window = 4;            // intervals per window (>= 1)
  double rtol = 1e-10;       // IDAS relative tolerance
  double atol = 1e-12;       // IDAS absolute tolerance
  double threshold = 1e-4;   // Passed() when every window integrated and the max scaled defect is below
  long max_steps = 50000;    // IDAS internal steps per window
  int control_max_iterations = 50;    // Newton on g(y, u) = 0 (COSTATE_CONTROLS_NEWTON)
  double control_tolerance = 1e-12;   // |du_i| <= tol (1 + |u_i|)
  // Integrate with the solution's controls, each interval's midpoint value held over the interval
  // (IDAS restarted at every node), instead of eliminating u(y) from g = 0: the state and costate
  // equations under the computed controls. The elimination couples the costates back into the
  // dynamics through du/dy; where that loop is fast (a penalty's curvature times a cheap control,
  // e.g. the rate barriers of a vehicle model) the Hamiltonian flow grows by orders of magnitude
  // within one interval and free shooting cannot verify anything, while the frozen controls keep the
  // flow's own time scales. The control equations are then not checked by shooting.
  bool frozen_controls = false;
  // Throws InputError naming the first invalid option.
  void Validate() const;
};

struct ShootingWindow {
  int index = 0;
  int first_node = 0;   // the start y_k
  int last_node = 0;    // k + m (or N)
  double z_begin = 0.0, z_end = 0.0;   // the plugin's z (normalised when free final)
  bool ok = false;
  std::string flag;     // "IDA_SUCCESS", or the IDAS flag name of the failure, or "EVALUATION" at the start
  std::string message;  // empty when ok; else what failed, where, and the last evaluation failure
  double failed_at = 0.0;              // z reached when the integration failed
  double max_defect = 0.0;             // over nodes first+1 .. last and all 2n components (scaled)
  double rms_defect = 0.0;
  double end_defect = 0.0;             // max over components at last_node alone
  int worst_node = -1;
  int worst_component = -1;
  std::string worst_name;              // "lambda_x"
  int compared_nodes = 0;
  long steps = 0, residual_evaluations = 0, jacobian_evaluations = 0;
};

struct ShootingReport {
  bool ok = false;                // every window integrated
  double threshold = 1e-4;
  double max_defect = 0.0;        // over the windows that integrated
  double rms_defect = 0.0;        // over every compared value of those windows
  int worst_window = -1;
  int failed_windows = 0;
  std::string message;            // one line: the verdict, or the first failure
  // Shooting checks the differential equations only (two models with the same Hamiltonian flow
  // pass alike); the boundary rows bc(y_0, y_N, rho) at the solution's ends are reported beside
  // it, not part of Passed(): max |bc_i| and its row; rho from the solution, else guessed from
  // the ends (eval_param_guess, as the Discretisation does).
  double boundary_residual = 0.0;
  std::string boundary_worst;
  std::vector<ShootingWindow> windows;
  ShootingOptions options;

  bool Passed() const { return ok && max_defect < threshold; }
  // A fixed-width table, one line per window, then the overall line.
  std::string Table() const;
  // Windows whose node range [first_node, last_node] contains `node`.
  std::vector<int> WindowsContaining(int node) const;
};

// False with *reason when this costate was built without IDAS (the class then throws from Run).
bool ShootingAvailable(std::string* reason = nullptr);

class ShootingVerification {
 public:
  using DataTables = std::map<std::string, DataTable>;

  // constants: the solve's values (empty: the plugin's defaults). Throws InputError on a wrong
  // number of constants, missing or unknown data tables, tables not covering the domain, or
  // invalid options.
  ShootingVerification(Problem problem, std::vector<double> constants = {}, DataTables data = {},
                       ShootingOptions options = {});
  ~ShootingVerification();
  ShootingVerification(const ShootingVerification&) = delete;
  ShootingVerification& operator=(const ShootingVerification&) = delete;

  const ShootingOptions& Options() const { return options_; }
  void SetOptions(const ShootingOptions& options);  // Validate()s

  // Throws InputError when the solution is not one of this model on its domain (state names,
  // sizes, nodes spanning Problem::MeshBegin()..MeshEnd()). Everything else is in the report.
  ShootingReport Run(const Solution& solution);

 private:
  struct Integrator;
  void CheckSolution(const Solution& solution) const;
  ShootingWindow IntegrateWindow(Integrator& in, const Solution& solution, int k0, int index, double* sum_sq, long* count) const;
  double BoundaryResidual(const Solution& solution, std::string* worst) const;
  Problem problem_;
  std::vector<double> constants_;
  DataTables data_;
  ShootingOptions options_;
};

}  // namespace costate
