// Direct transcription of a model (method.md section 7): the same model, the same midpoint rule,
// the controls as NLP variables, solved by Ipopt with exact first and second derivatives from the
// plugin. It cross-checks the indirect solution (objective gap, multipliers against costates) and
// gives the indirect Newton a start on a coarse mesh (`--guess direct`, DirectGuess below).
//
//   costate::Problem problem = costate::Problem::Load("dadebo.so");
//   costate::Mesh mesh = costate::Mesh::Uniform(100, problem.MeshBegin(), problem.MeshEnd());
//   costate::DirectTranscription nlp(problem, mesh);
//   costate::DirectOptions options;                       // documented defaults below
//   costate::DirectResult r = costate::SolveDirect(nlp, options);
//   std::cout << r.BriefReport() << "\n";   // "ipopt: Converged (Solve_Succeeded), 6 iterations, objective 0.92424..."
//   // r.solution: states, controls, rho and the costates recovered from the multipliers;
//   // r.z: the same as unknowns of a Discretisation on this mesh.
//   costate::DirectComparison c = costate::CompareWithIndirect(r, indirect_disc, z_indirect.data());
//
// The NLP (w = (x_0 .. x_N, u_0 .. u_{N-1}, rho), n (N + 1) + m N + r variables):
//
//   minimize   q_i(x_0) + q_f(x_N) + sum_k h_k f_p(xbar_k, u_k, zbar_k)
//   subject to c_k = A(xbar_k) (x_{k+1} - x_k) / h_k + b(xbar_k, u_k, zbar_k) = 0    k = 0 .. N-1
//              x_0 - L_i(rho) = 0,  x_N - L_f(rho) = 0             (the first 2n rows of eval_bc)
//              rho_j - value_j = 0 for a switchable parameter that is fixed (switch = 1)
//
// Multipliers and costates. Ipopt's Lagrangian is sigma J + mu^T c (its sign convention). With
// lambda_k = mu_k / h_k the interval terms become h_k (f_p + lambda_k^T (A delta_k + b)), the
// midpoint quadrature of the augmented integrand of method.md section 2. The midpoint rule is
// symplectic: when A is constant, the NLP's KKT conditions ARE the indirect scheme of method.md
// section 3, with
//
//   mu_k / h_k = (lambda_k + lambda_{k+1}) / 2                 (no sign change: costate's lambda)
//   A(x_0)^T lambda_0 = grad q_i(x_0) + nu_0,   A(x_N)^T lambda_N = -(grad q_f(x_N) + nu_N)
//
// (nu_0, nu_N: the multipliers of x_0 - L_i, x_N - L_f). Eliminating the controls and the nodal
// costates from the indirect equations gives the KKT system: the interior costate rows of two
// adjacent intervals add up to the KKT row of their shared node, the control rows are the same,
// the transversality rows are the KKT rows of rho. So on the same mesh the two methods have the
// same states, controls and objective (to the solvers' tolerances, not to O(h^2)), and the
// costates are recovered exactly (CostateRecovery::kMidpointAverage). With a state-dependent
// A(x) the costate equations differ (the direct one weighs A(xbar) with the midpoint multiplier):
// states, controls and costates differ by O(h^2). The state equations are the same, so the
// indirect solution is feasible for the NLP, O(h^2) from its optimum where the objective is
// stationary: 0 <= J_indirect - J_direct = O(h^4). Checked on Dadebo (the NLP's multipliers
// satisfy lambda = 2u exactly), the analytic suite and the double pendulum in tests/ipopt.
//
// Second derivatives: the Hessian of interval k's part of the Lagrangian is that of
// sigma h H(xbar, mu / (sigma h), u) (eval_dn_dy, eval_dn_du, eval_dg_dy, eval_dg_du: d grad H) plus
// that of S = mu^T A(xbar) delta (eval_S_xx, eval_W), chained to (x_k, x_{k+1}). The endpoint
// costs and nonlinear boundary maps have no second derivatives in the ABI: they are taken by
// central finite differences of eval_endpoint and eval_bc_rho (see the .cpp; exact for the linear
// maps and quadratic costs of the examples up to rounding).
//
// Control bounds (eval_u_bounds): by default the NLP minimises the penalised cost of the indirect
// method, and Ipopt's variable bounds keep each bounded control strictly inside [a, b] (a relative
// margin), where the barrier is defined. With DirectControlBounds::kInequality the control-bound
// penalties are switched off (their `<control>_epsilon` constants set to 0, which makes the
// families of method.md section 5 vanish identically) and [a, b] become true bounds of the NLP.
// Path constraints are not in the ABI as functions g_j(x, u), so they always stay penalties.
#pragma once

#include <iosfwd>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "costate/registry/backend.hpp"
#include "costate/data_table.hpp"
#include "costate/discretisation.hpp"
#include "costate/mesh.hpp"
#include "costate/problem.hpp"
#include "costate/solution.hpp"

namespace costate {

enum class DirectHessian {
  kExact,          // eval_h from the plugin's second derivatives (hessian_approximation exact)
  kLimitedMemory,  // Ipopt's L-BFGS (hessian_approximation limited-memory)
};
const char* ToString(DirectHessian h);  // "exact", "limited-memory"

enum class DirectControlBounds {
  kPenalised,   // the model's penalty/barrier in the cost; bounds only keep u where it is defined
  kInequality,  // the control-bound penalties off, [a, b] as true bounds of the NLP
};
const char* ToString(DirectControlBounds b);  // "penalised", "inequality"

struct DirectOptions {
  // Ipopt tol: the scaled KKT error at which Ipopt stops with Solve_Succeeded.
  double tolerance = 1e-10;
  // Ipopt acceptable_tol (Solved_To_Acceptable_Level, reported as NoProgress).
  double acceptable_tolerance = 1e-8;
  int max_iterations = 3000;  // Ipopt max_iter
  // Ipopt print_level 0..12, printed to the log stream of SolveDirect (nothing when it is null).
  int print_level = 0;
  // Only "mumps": the Debian Ipopt 3.11 has no HSL, Pardiso or WSMP, and the names ma77, ma86 and
  // ma97 make it call exit(1). Validated here before Ipopt sees the name (ValidLinearSolver).
  std::string linear_solver = "mumps";
  DirectHessian hessian = DirectHessian::kExact;
  DirectControlBounds control_bounds = DirectControlBounds::kPenalised;
  // kPenalised: a bounded control lives in [a + margin (b - a), b - margin (b - a)] (Ipopt's
  // bound_relax_factor is 0, so Ipopt never evaluates outside).
  double bound_margin = 1e-10;
  // Ipopt mu_strategy: "monotone" (Ipopt's default) or "adaptive".
  std::string mu_strategy = "monotone";
  // Extra Ipopt options by name, applied last (after our validation of linear_solver and
  // option_file_name; a name Ipopt does not know gives Invalid_Option).
  std::vector<std::pair<std::string, std::string>> ipopt_string_options;
  std::vector<std::pair<std::string, double>> ipopt_numeric_options;
  std::vector<std::pair<std::string, int>> ipopt_integer_options;

  bool IsValid(std::string* why) const;
};

// False with *why for a linear solver name this Ipopt cannot take: the HSL, Pardiso and WSMP
// names (with the reason), anything else unknown (with "did you mean").
bool ValidLinearSolver(const std::string& name, std::string* why);

// True when costate was built with Ipopt (COSTATE_WITH_IPOPT and pkg-config ipopt found).
bool IpoptAvailable(std::string* reason = nullptr);

// Ipopt's ApplicationReturnStatus by value: "Solve_Succeeded", "Maximum_Iterations_Exceeded", ...;
// "Unknown_Ipopt_Status" otherwise. Independent of Ipopt being built in.
const char* IpoptStatusName(int status);
// Our status for an Ipopt return status.
SolveStatus IpoptStatusToSolveStatus(int status);
// Every ApplicationReturnStatus of Ipopt 3.11, for tests and documentation.
const std::vector<int>& IpoptStatuses();

// How nodal costates are recovered from the multipliers.
enum class CostateRecovery {
  // The indirect scheme's costates: the recursion (P_k + P_{k+1}) / 2 = A(xbar_k)^T mu_k / h_k on
  // the momenta P_k = A(x_k)^T lambda_k from both ends (EndCostates), blended linearly. Exact.
  kMidpointAverage,
  // Linear interpolation of the midpoint values mu_k / h_k to the nodes (extrapolation at the
  // ends): smooth, O(h^2) from the indirect costates.
  kInterpolation,
};
const char* ToString(CostateRecovery c);  // "midpoint-average", "interpolation"

// The NLP on one mesh. Evaluation only (no Ipopt here): SolveDirect drives it.
class DirectTranscription {
 public:
  using DataTables = Discretisation::DataTables;

  // constants: empty means the plugin's defaults. Throws InputError like Discretisation (mesh span,
  // data tables).
  DirectTranscription(Problem problem, Mesh mesh, DataTables data = {}, std::vector<double> constants = {},
                      DirectControlBounds control_bounds = DirectControlBounds::kPenalised, double bound_margin = 1e-10);

  const Problem& GetProblem() const { return problem_; }
  const Mesh& GetMesh() const { return mesh_; }
  const std::vector<double>& Constants() const { return constants_; }
  DirectControlBounds ControlBoundsMode() const { return bounds_mode_; }

  int NumVariables() const { return num_vars_; }
  int NumConstraints() const { return num_cons_; }
  int StateOffset(int node) const { return node * n_; }
  int ControlOffset(int interval) const { return n_ * (mesh_.NumNodes()) + interval * m_; }
  int ParamOffset() const { return n_ * mesh_.NumNodes() + m_ * mesh_.Intervals(); }
  int IntervalRow(int interval) const { return interval * n_; }  // first of its n rows
  int BoundaryRow() const { return n_ * mesh_.Intervals(); }     // first of the 2n + fixed rows
  // Indices j of the boundary parameters fixed by a switch (an extra row rho_j - value = 0).
  const std::vector<int>& FixedParamRows() const { return fixed_rows_; }

  // "x at node 3 (t = 0.3)", "u on interval 2 (t = 0.25)", "rho x_f".
  std::string VariableName(int i) const;
  // "state x, interval 2 (t = 0.25)", "boundary condition 'initial x'".
  std::string ConstraintName(int i) const;

  // Variable bounds (controls: eval_u_bounds at the midpoints, see DirectControlBounds) and
  // constraint bounds (all equalities: 0).
  EvalStatus Bounds(double* w_lower, double* w_upper) const;

  EvalStatus Objective(const double* w, double* f);
  EvalStatus Gradient(const double* w, double* grad);
  EvalStatus Constraints(const double* w, double* c);
  // Triplets of the constraint Jacobian (no duplicates), values in that order.
  const std::vector<int>& JacobianRows() const { return jac_row_; }
  const std::vector<int>& JacobianCols() const { return jac_col_; }
  EvalStatus Jacobian(const double* w, double* values);
  // Lower triangle (row >= col) of the Hessian of sigma J(w) + mu^T c(w), no duplicates.
  const std::vector<int>& HessianRows() const { return hess_row_; }
  const std::vector<int>& HessianCols() const { return hess_col_; }
  EvalStatus Hessian(const double* w, double sigma, const double* mu, double* values);

  // Objective split like Discretisation::Objective (integral, penalty part, endpoint costs).
  EvalStatus ObjectiveParts(const double* w, ObjectiveValue* out);

  // Start points: the model's guess (eval_guess at the nodes and midpoints, eval_param_guess),
  // or a solution on any mesh (interpolated; NaN controls from the guess; rho guessed when the
  // solution has none). Controls are moved inside their bounds.
  EvalStatus StartFromGuess(std::vector<double>* w);
  std::vector<double> StartFromSolution(const Solution& solution);

  // Costates from the multipliers mu of the NumConstraints() rows (see the header comment).
  void MidpointCostates(const double* mu, std::vector<double>* lambda) const;  // N x n: mu_k / h_k
  // lambda_0 and lambda_N (n each) from the boundary multipliers.
  EvalStatus EndCostates(const double* w, const double* mu, double* lambda0, double* lambdaN);
  // A at node k, or at xbar_k on interval k (midpoint), dense column-major n x n.
  EvalStatus MassMatrixAtNode(const double* w, int k, std::vector<double>* a);
  EvalStatus MassMatrixAt(const double* w, int k, bool midpoint, std::vector<double>* a);
  EvalStatus NodeCostates(const double* w, const double* mu, std::vector<double>* lambda,  // (N + 1) x n
                          CostateRecovery method = CostateRecovery::kMidpointAverage);
  // y = (x, lambda) at the nodes with the recovered costates, the controls, rho.
  EvalStatus MakeSolution(const double* w, const double* mu, Solution* out,
                          CostateRecovery method = CostateRecovery::kMidpointAverage);
  // The unknowns Z = (y_0 .. y_N, rho) of a Discretisation on the same mesh.
  EvalStatus IndirectUnknowns(const double* w, const double* mu, std::vector<double>* z,
                              CostateRecovery method = CostateRecovery::kMidpointAverage);

 private:
  struct IntervalPoint;
  void BuildPatterns();
  void DetectBoundaryStructure();
  EvalStatus Prepare(int k, const double* w, const double* lambda, IntervalPoint& ip);
  costate_boundary_point BoundaryPoint(const double* w);
  EvalStatus EndpointCosts(const double* x0, const double* xN, const double* rho, double* q);
  EvalStatus EndpointGradient(const double* w, double* g0, double* gN);
  EvalStatus EndpointHessian(const double* w, std::vector<double>* h0, std::vector<double>* hN);
  EvalStatus BoundaryRows(const double* w, double* rows);
  EvalStatus GuessAt(double z, const double* d, const double* dd, double* out);
  std::string PointLabel(double z) const;

  Problem problem_;
  Mesh mesh_;
  DataTables data_;
  std::vector<double> constants_;
  DirectControlBounds bounds_mode_;
  double bound_margin_;
  int n_ = 0, m_ = 0, r_ = 0, nd_ = 0, num_vars_ = 0, num_cons_ = 0;
  std::vector<double> d_mid_, dd_mid_, d_node_, dd_node_;
  std::vector<int> fixed_rows_;   // rho indices j whose boundary row 2n + j is a constraint
  bool nonlinear_maps_ = false;   // L_i, L_f (or fixed rows) not affine in rho

  // Local patterns (dense masks turned into lists) and their scatter maps into the globals.
  std::vector<std::pair<int, int>> pc_x_, pc_u_;   // constraint rows x (x | u) of one interval
  std::vector<int> jac_row_, jac_col_;
  int jac_interval_nnz_ = 0;
  std::vector<int> bc_y0_pos_, bc_yN_pos_, bc_rho_pos_;  // Jacobian value index per plugin entry (-1: unused)
  std::vector<std::pair<int, int>> ph_xx_diag_, ph_xx_off_, ph_ux_, ph_uu_;
  std::vector<int> hess_row_, hess_col_;
  // Per interval, index of each local Hessian entry: [xx_diag at k | xx_diag at k+1 | xx_off | ux at k | ux at k+1 | uu].
  std::vector<int> hess_interval_pos_;
  int hess_interval_count_ = 0;
  std::vector<int> hess_x0_pos_, hess_xN_pos_, hess_rho_pos_;  // dense lower triangles n(n+1)/2, r(r+1)/2

  std::vector<double> zeros_y_, zeros_u_, buf_, bp_y0_, bp_yN_;
};

struct DirectResult {
  SolveStatus status = SolveStatus::kInvalidInput;
  std::string message;
  int ipopt_status = 0;            // ApplicationReturnStatus
  std::string ipopt_status_name;   // "Solve_Succeeded", "Maximum_Iterations_Exceeded", ...
  int iterations = 0;
  double objective = 0.0;          // the NLP's objective at w (penalised cost, as the indirect one)
  ObjectiveValue objective_parts;
  double constraint_violation = 0.0;  // max |c_i(w)|
  double dual_infeasibility = 0.0;    // Ipopt's unscaled value
  double seconds = 0.0;
  int objective_evaluations = 0, constraint_evaluations = 0, jacobian_evaluations = 0, hessian_evaluations = 0;
  std::vector<double> w;            // NLP variables (DirectTranscription layout)
  std::vector<double> multipliers;  // Ipopt's constraint multipliers mu
  Solution solution;                // states, costates from mu, controls, rho
  std::vector<double> z;            // the same as Discretisation unknowns on this mesh
  std::string options_used;         // "tol=1e-10 linear_solver=mumps hessian=exact ..."

  bool Converged() const { return status == SolveStatus::kConverged; }
  // "ipopt: Converged (Solve_Succeeded), 14 iterations, objective 0.924249, violation 3e-15, 0.02 s"
  std::string BriefReport() const;
};

// Solves the NLP from `start` (DirectTranscription layout; empty: StartFromGuess). Never throws
// for an outcome: invalid options give InvalidInput, an unavailable Ipopt Unavailable, Ipopt's
// statuses are mapped (IpoptStatusToSolveStatus) with their names kept. Exceptions inside Ipopt's
// callbacks are caught (the callback returns false) and named in the message.
DirectResult SolveDirect(DirectTranscription& nlp, const DirectOptions& options, std::vector<double> start = {},
                         std::ostream* log = nullptr);

// Every k-th node of a mesh (keeps its grading); the last node always stays. factor >= 1.
Mesh CoarsenMesh(const Mesh& mesh, int factor);

// `--guess direct`: Ipopt on a coarse mesh, then the states and the costates recovered from the
// multipliers as a Solution, usable with Discretisation::UnknownsFrom on any finer mesh (which
// interpolates). The outcome is in *result (when given); the Solution is the last iterate whatever
// it is.
Solution DirectGuess(const Problem& problem, const Mesh& coarse_mesh, const DirectOptions& options,
                     const DirectTranscription::DataTables& data = {}, const std::vector<double>& constants = {},
                     DirectResult* result = nullptr, std::ostream* log = nullptr);

// Direct against indirect on the same mesh.
struct DirectComparison {
  double direct_objective = 0.0;
  double indirect_objective = 0.0;
  double objective_gap = 0.0;           // direct - indirect
  double relative_objective_gap = 0.0;  // |gap| / max(1e-300, |indirect|)
  // Costates: max over nodes of |lambda_direct - lambda_indirect|, absolute and relative to the
  // largest |lambda_indirect| of that costate (floor 1e-8), per costate and over all.
  std::vector<double> costate_error;
  std::vector<double> scaled_costate_error;
  double max_scaled_costate_error = 0.0;
  int worst_costate = -1, worst_node = -1;
  double max_state_error = 0.0;  // max |x_direct - x_indirect| over nodes and states
  double max_control_error = 0.0;  // at the midpoints
  // max_k |mu_k / h_k - (lambda_k + lambda_{k+1}) / 2| over the indirect costates, relative like
  // scaled_costate_error: the identity of the header comment (round-off for constant A).
  double max_scaled_midpoint_error = 0.0;
  std::string Report(const Problem& problem) const;
};
// z: a solution of disc (same mesh as direct.solution). Throws std::invalid_argument on a mesh or
// size mismatch, EvalError when the indirect objective or controls cannot be evaluated.
DirectComparison CompareWithIndirect(const DirectResult& direct, Discretisation& disc, const double* z);

}  // namespace costate
