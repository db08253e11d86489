// The midpoint discretisation of the necessary conditions on a mesh (method.md section 3): the
// square nonlinear system F(Z) = 0 that every backend solves.
//
//   Z = (y_0, ..., y_N, rho),  y_k = (x_k, lambda_k)                          2n (N + 1) + r unknowns
//   Psi_k = M(ybar_k) (y_{k+1} - y_k) / h_k + n(ybar_k, u_k, zbar_k),  k = 0..N-1    2n rows each
//   bc(y_0, y_N, rho)                                                          2n + r rows
//
// The controls are not unknowns: on each interval u_k solves g(ybar_k, u) = 0, in closed form or
// by a small damped Newton warm-started from the interval's last value, and enters the Jacobian
// through du/dy = -(dg/du)^{-1} dg/dy (the implicit function theorem). The Jacobian pattern is built
// once (the union of the blocks' patterns, including the fill of dn/du (dg/du)^{-1} dg/dy) and
// filled through precomputed scatter maps.
//
//   costate::Problem problem = costate::Problem::Load("dadebo.so");
//   costate::Discretisation disc(problem, costate::Mesh::Uniform(100, 0.0, 1.0));
//   disc.SetConstant("u_weight", 2.0);              // e.g. between continuation steps
//   std::vector<double> z = disc.InitialGuess();
//   std::vector<double> f(disc.Size());
//   costate::EvalStatus st = disc.Residual(z.data(), f.data());
//   if (!st.ok()) std::cerr << st.message;   // "non-finite value in equation 'costate x' on interval 17 (t = 0.175)"
//
// Not thread-safe: the control warm starts and the workspace are mutable state (one instance per
// thread, or a later per-thread workspace; the generated code itself is thread-safe).
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "costate/data_table.hpp"
#include "costate/mesh.hpp"
#include "costate/nonlinear_system.hpp"
#include "costate/problem.hpp"
#include "costate/solution.hpp"

namespace costate {

struct DiscretisationOptions {
  // Newton on g(ybar, u) = 0 (COSTATE_CONTROLS_NEWTON): converged when every step component
  // satisfies |du_i| <= control_tolerance (1 + |u_i|).
  int control_max_iterations = 50;
  double control_tolerance = 1e-12;
  // Default lower bound of the scaling weights (method.md section 6) for every unknown.
  double scaling_threshold = 1e-6;
  // Threads of the interval loops (ForEachInterval); 0: OpenMP's default (OMP_NUM_THREADS or the
  // cores). Either way at least 256 intervals per thread, and 1 without OpenMP.
  int threads = 0;
  // The minimum principle (method.md section 3): a control root that does not minimise H (d2H/du2
  // not positive definite, or an angle with a lower H elsewhere on its period) is moved to the
  // minimising branch. Off: roots are only checked (CheckMinimumPrinciple), e.g. to test the check.
  bool enforce_minimum = true;
  // Samples of H over the period of an angle control, around the root.
  int angle_samples = 12;
};

// The minimum principle on every interval (CheckMinimumPrinciple): d2H/du2 positive definite
// (Legendre-Clebsch) and, for angle controls, no sample over the period below H at the control.
struct MinimumPrincipleCheck {
  bool ok = true;
  double min_eigenvalue = 0.0;  // the smallest eigenvalue of d2H/du2 over the mesh (NaN: none computed)
  int interval = -1;            // where it occurs
  double z = 0.0;               // that interval's midpoint
  std::string control;          // the control its eigenvector weighs most
  std::vector<int> violating;   // intervals where the condition fails
  std::string message;          // empty when ok; names the intervals and the control otherwise
};

// Objective of method.md section 1 on the mesh: midpoint quadrature of the integrand.
struct ObjectiveValue {
  double total = 0.0;        // initial + final + integral
  double integral = 0.0;     // sum_k h_k f_p(midpoint k)
  double penalty = 0.0;      // sum_k h_k (penalty and barrier part of f_p)
  double initial = 0.0;      // q_i(x_0)
  double final_value = 0.0;  // q_f(x_N)
};

// Outcome of CheckMassMatrix().
struct MassMatrixCheck {
  bool ok = true;
  std::string message;                            // names the node and the dependent rows
  int node = -1;                                  // first node where A is singular
  int singular_nodes = 0;                         // how many nodes are singular
  std::vector<std::string> dependent_equations;   // state equations (rows of A) in the dependency
  std::vector<std::string> dependent_states;      // states (columns of A) in the null space
  // Smallest reciprocal condition seen: sigma_min / sigma_max where the SVD ran, else the
  // cheaper min/max pivot ratio of a full-pivoting LU (an estimate).
  double min_reciprocal_condition = 1.0;
};

class Discretisation final : public NonlinearSystem {
 public:
  using DataTables = std::map<std::string, DataTable>;

  // Throws InputError: a data function without a table, a table for an unknown data function
  // (with "did you mean"), a table that does not cover the mesh; or when the mesh does not span
  // Problem::MeshBegin()..MeshEnd(). With `domain: [0, L]` only the beginning is checked and L takes
  // the mesh's end (SetConstant of L to another value then throws).
  Discretisation(Problem problem, Mesh mesh, DataTables data = {}, DiscretisationOptions options = {});
  ~Discretisation() override;
  Discretisation(const Discretisation&) = delete;
  Discretisation& operator=(const Discretisation&) = delete;

  // NonlinearSystem.
  int Size() const override { return size_; }
  const SparsePattern& JacobianPattern() const override { return pattern_; }
  EvalStatus Residual(const double* z, double* f) override;
  EvalStatus Jacobian(const double* z, double* values) override;
  // "x at node 17 (t = 0.34)", "lambda_x at node 17 (t = 0.34)", "rho theta_f".
  std::string UnknownName(int i) const override;
  // "costate x, interval 17 (t = 0.345)", "boundary condition 'initial x'".
  std::string EquationName(int i) const override;
  void ScalingThresholds(double* threshold) const override;
  // Component j of y at every node is group j; boundary parameter p is group 2n + p.
  void ScalingGroups(int* group) const override;
  // CheckMinimumPrinciple(z).message, else a failure of Objective(z) (the integrand not finite:
  // the iterate lies outside a barrier's domain), else empty.
  std::string RootDefect(const double* z) override;

  // Bytes a discretisation of `problem` on `intervals` intervals and its Newton solve need, from
  // above (the Jacobian pattern and values, its scatter maps, a sparse LU with a fill of 4, about
  // 30 work vectors), and the unknowns and Jacobian entries, which must fit 32-bit indices: a mesh
  // too large for the machine is refused before anything is allocated.
  struct SizeEstimate {
    double bytes = 0.0;
    double unknowns = 0.0;
    double jacobian_nonzeros = 0.0;
  };
  static SizeEstimate Estimate(const Problem& problem, double intervals);

  const Problem& GetProblem() const { return problem_; }
  const DataTables& Tables() const { return data_; }  // the data functions' tables
  const Mesh& GetMesh() const { return mesh_; }
  const DiscretisationOptions& Options() const { return options_; }
  int NumIntervals() const { return mesh_.Intervals(); }
  int NodeOffset(int k) const { return k * ny_; }      // first unknown of y_k
  int ParamOffset() const { return ny_ * (mesh_.Intervals() + 1); }  // first unknown of rho

  // Constants: start at the plugin's defaults; continuation changes them between solves.
  void SetConstant(const std::string& name, double value);  // throws InputError (did you mean)
  void SetConstant(int index, double value);                // throws std::out_of_range
  double Constant(const std::string& name) const;
  const std::vector<double>& Constants() const { return constants_; }
  void SetConstants(const std::vector<double>& values);     // throws std::invalid_argument on size
  void ResetConstants();

  // While *flag is true every Residual and Jacobian fails (unrecoverable, "interrupted"): a signal
  // handler or a time limit sets it, and every backend stops at its next evaluation. nullptr (the default): never.
  void SetInterruptFlag(const std::atomic<bool>* flag) { interrupt_ = flag; }

  // Replaces the table of one data function (same checks as the constructor).
  void SetData(const std::string& name, DataTable table);

  void SetScalingThreshold(double threshold);
  // Per component of y (2n, applied at every node) and of rho (r).
  void SetScalingThresholds(const std::vector<double>& y, const std::vector<double>& rho);

  // Z from the model's guess (eval_guess at the nodes, eval_param_guess from the guessed ends);
  // also resets the control warm starts to the guess at the midpoints.
  EvalStatus InitialGuess(std::vector<double>* z);
  std::vector<double> InitialGuess();  // throws EvalError
  // Z from a solution on any mesh (interpolated when its nodes differ); sets the control warm
  // starts from its midpoint controls (NaN entries from the model's guess); rho from the solution
  // when it has one, else from eval_param_guess at the interpolated ends. Throws InputError when
  // the solution belongs to another model (state names differ), EvalError when a guess fails.
  std::vector<double> UnknownsFrom(const Solution& solution, std::vector<std::string>* notes = nullptr);

  // Least-squares costates for a start whose states and controls are guessed but whose costates
  // are not (method.md section 3, "Starts"): with the states of *z and the controls at the warm
  // starts held fixed, the costate rows, the boundary conditions and the control equations g are
  // linear in the node costates; they are replaced by the minimiser of
  //   sum_k h_k (w^2 |costate rows_k|^2 + |g_k|^2) + w^2 |bc|^2 + mu^2 |lambda - lambda_z|^2
  // (w = kCostateRowWeight, mu small): the costate equations and transversality conditions almost
  // exactly, the guessed controls as nearly stationary as those allow. Zero costates make g
  // degenerate (dg/du = 0 when H depends on u only through lambda); these do not. Fails without
  // changing *z when the model has no controls or an evaluation fails.
  EvalStatus EstimateCostates(std::vector<double>* z);

  // Controls at the midpoints (N x m, interval-major).
  EvalStatus Controls(const double* z, std::vector<double>* u);
  // Costates at the midpoints (N x n): (lambda_k + lambda_{k+1}) / 2 when A is constant, the
  // momentum form's A(xbar)^{-T} (P_k + P_{k+1}) / 2 when it depends on the states (method.md
  // section 3). They are the multipliers mu_k / h_k of the direct midpoint transcription.
  EvalStatus MidpointCostates(const double* z, std::vector<double>* lambda);
  EvalStatus Objective(const double* z, ObjectiveValue* out);
  // dJ/dc_j = sum_k h_k dH/dc_j(midpoint k, y' = delta_k) + d(q_i + q_f)/dc_j + boundary-map terms
  // (eval_dH_dc, eval_dq_dc), at a solution Z: the sensitivity of the optimum to each constant;
  // NaN for the domain's end L of `domain: [0, L]` (it moves the mesh).
  EvalStatus Sensitivity(const double* z, std::vector<double>* dj_dc);
  // A(x) at every node of Z must be non-singular (method.md section 1: keep the implicit form,
  // but it must be invertible); reports the first singular node and the dependent rows by name.
  MassMatrixCheck CheckMassMatrix(const double* z);
  // The solution at Z; when its controls cannot be solved (the failure is returned), *out still
  // holds the nodes, states, costates and parameters, with NaN controls.
  EvalStatus MakeSolution(const double* z, Solution* out);
  // Solves the controls at Z (as Residual does) and checks the minimum principle on every interval.
  // A failing control solve gives ok = false with its message.
  MinimumPrincipleCheck CheckMinimumPrinciple(const double* z);

  // The current control warm starts (N x m; NaN until first computed).
  const std::vector<double>& ControlWarmStart() const { return warm_u_; }
  void SetControlWarmStart(const std::vector<double>& u);  // NaN entries: from the guess

  // "t = 0.34", or "normalised t = 0.34" for a free-final problem.
  std::string PointLabel(double z) const;

 private:
  struct Workspace;
  void BuildPattern();
  void EvaluateData();  // d_node_, dd_node_, d_mid_, dd_mid_ from data_ (mesh_data.hpp)
  EvalStatus SolveControls(int k, Workspace& ws);
  EvalStatus ControlStart(int k, Workspace& ws, bool* bounded);
  EvalStatus ControlNewton(int k, Workspace& ws, bool bounded);
  EvalStatus MinimisingBranch(int k, Workspace& ws, bool bounded, double* curvature, bool* below);
  EvalStatus RecordMinimum(int k, Workspace& ws, double curvature, bool below);
  bool HessianAt(Workspace& ws, const double* u);
  double CurvatureAt(Workspace& ws, const double* u);
  bool ConvexAt(Workspace& ws, const double* u);
  double HamiltonianAt(Workspace& ws, const double* u);
  EvalStatus PrepareInterval(int k, const double* z, Workspace& ws);
  std::unique_ptr<Workspace> MakeWorkspace() const;
  // body(k, ws) for every interval k, split over the threads (each with its own workspace); the
  // status of the first failing interval in mesh order, as the serial loop would return it.
  EvalStatus ForEachInterval(const std::function<EvalStatus(int k, Workspace& ws)>& body);
  EvalStatus GuessAt(double z, const double* d, const double* dd, double* out, const std::string& where);
  EvalStatus ParamGuess(const double* y0, const double* yN, double* rho);
  costate_boundary_point BoundaryPoint(const double* y0, const double* yN, const double* rho) const;

  Problem problem_;
  Mesh mesh_;
  DataTables data_;
  DiscretisationOptions options_;
  int n_ = 0, ny_ = 0, m_ = 0, r_ = 0, nd_ = 0, nc_ = 0, size_ = 0;
  std::vector<double> constants_;
  std::vector<double> d_mid_, dd_mid_, d_node_, dd_node_;  // data at midpoints and nodes
  std::vector<double> warm_u_;                             // N x m
  // Per interval at its last control solve: the smallest eigenvalue of d2H/du2, the control its
  // eigenvector weighs most, and whether an angle sample lay below H (the minimum principle).
  std::vector<double> curvature_;
  std::vector<int> curvature_control_;
  std::vector<char> sample_below_;
  bool has_periodic_ = false;
  bool record_curvature_ = false;  // CheckMinimumPrinciple: every interval records its eigenvalue
  const std::atomic<bool>* interrupt_ = nullptr;
  EvalStatus Interrupted() const;
  bool fixed_controls_ = false;    // EstimateCostates: the controls stay at the warm starts, du/dy = 0
  std::vector<double> threshold_y_, threshold_rho_;

  // Jacobian structure (built once): the local 2n x 2n block pattern P shared by both blocks of
  // every interval, maps from each plugin block into P, and from P into the global CSC values.
  SparsePattern pattern_;
  int nnz_block_ = 0;
  std::vector<int> block_row_, block_col_;                  // P in CSC order
  std::vector<int> m_to_block_, dmv_to_block_, dndy_to_block_;
  // Fill of dn/du du/dy: D[prod_pos] += dn_du[prod_entry] * du_dy[prod_ludy] (du_dy row-major m x 2n).
  std::vector<int> prod_entry_, prod_dudy_, prod_pos_;
  std::vector<int> left_to_global_, right_to_global_;      // N x nnz_block_
  std::vector<int> bc_y0_to_global_, bc_yN_to_global_, bc_rho_to_global_;

  // A depends on the states: the costate rows use the momentum form (method.md section 3).
  bool momentum_form_ = false;
  EvalStatus MomentumMidpoint(int k, const double* y0, const double* y1, Workspace& ws);
  EvalStatus MomentumJacobian(int k, double* values, Workspace& ws);

  std::unique_ptr<Workspace> ws_;                       // the serial work (thread 0 of ForEachInterval)
  std::vector<std::unique_ptr<Workspace>> thread_ws_;   // threads 1, 2, ...
};

}  // namespace costate
