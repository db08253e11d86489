// Options and termination names of the Ceres backend: compiled whether Ceres is built in or not
// (ceres_backend.cpp or ceres_backend_stub.cpp supplies Solve). No Ceres header here.
#include <cmath>

#include "costate/ceres/ceres_backend.hpp"

namespace costate {

// ceres::TerminationType (types.h, Ceres 2.1) in declaration order, with our status before the
// final-cost check of CeresBackend::Solve.
#define COSTATE_CERES_TERMINATION_LIST(X) \
  X(CONVERGENCE, 0, kConverged)           \
  X(NO_CONVERGENCE, 1, kIterationLimit)   \
  X(FAILURE, 2, kInternalError)           \
  X(USER_SUCCESS, 3, kConverged)          \
  X(USER_FAILURE, 4, kEvaluationFailed)

const char* CeresTerminationName(int termination_type) {
  switch (termination_type) {
#define COSTATE_X(name, value, status) \
  case value: return #name;
    COSTATE_CERES_TERMINATION_LIST(COSTATE_X)
#undef COSTATE_X
  }
  return "UNKNOWN";
}

SolveStatus CeresTerminationToStatus(int termination_type) {
  switch (termination_type) {
#define COSTATE_X(name, value, status) \
  case value: return SolveStatus::status;
    COSTATE_CERES_TERMINATION_LIST(COSTATE_X)
#undef COSTATE_X
  }
  return SolveStatus::kInternalError;
}

bool CeresOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& text) {
    if (why) *why = text;
    return false;
  };
  auto non_negative = [](double v) { return v >= 0.0 && std::isfinite(v); };
  if (max_iterations < 1) return fail("max_iterations must be at least 1, got " + std::to_string(max_iterations));
  if (!non_negative(function_tolerance)) return fail("function_tolerance must be non-negative");
  if (!non_negative(gradient_tolerance)) return fail("gradient_tolerance must be non-negative");
  if (!non_negative(parameter_tolerance)) return fail("parameter_tolerance must be non-negative");
  if (!non_negative(residual_tolerance)) return fail("residual_tolerance must be non-negative");
  if (!non_negative(max_final_cost_ratio)) return fail("max_final_cost_ratio must be non-negative");
  if (!non_negative(accept_residual)) return fail("accept_residual must be non-negative");
  if (!(initial_trust_region_radius > 0.0) || !std::isfinite(initial_trust_region_radius))
    return fail("initial_trust_region_radius must be positive");
  if (row_scaling != "row_norms" && row_scaling != "rows" && row_scaling != "one")
    return fail("row_scaling must be row_norms, rows or one, got '" + row_scaling + "'");
  if (linear_solver != "sparse_normal_cholesky" && linear_solver != "dense_qr")
    return fail("linear_solver must be sparse_normal_cholesky or dense_qr, got '" + linear_solver + "'");
  if (trust_region_strategy != "levenberg_marquardt" && trust_region_strategy != "dogleg")
    return fail("trust_region_strategy must be levenberg_marquardt or dogleg, got '" + trust_region_strategy + "'");
  return true;
}

CeresBackend::CeresBackend() {
  table_ = OptionTable("ceres");
  CeresOptions& o = options_;
  table_.AddInt("max_iterations", &o.max_iterations, "Solver::Options::max_num_iterations");
  table_.AddDouble("function_tolerance", &o.function_tolerance, "Ceres: stop when |cost change| / cost is below this");
  table_.AddDouble("gradient_tolerance", &o.gradient_tolerance, "Ceres: stop when the projected gradient is below this");
  table_.AddDouble("parameter_tolerance", &o.parameter_tolerance, "Ceres: stop when the relative step is below this");
  table_.AddDouble("residual_tolerance", &o.residual_tolerance, "root test: stop when ||S F||_2 <= this (0: off)");
  table_.AddDouble("max_final_cost_ratio", &o.max_final_cost_ratio,
                   "CONVERGENCE is a root only when final cost <= this * initial cost");
  table_.AddDouble("accept_residual", &o.accept_residual, "... or when the final scaled residual is at most this");
  table_.AddChoice(
      "row_scaling", {"row_norms", "rows", "one"}, [&o](const std::string& v) { o.row_scaling = v; },
      [&o] { return o.row_scaling; }, "S: 1 / max_j |J_ij|, 1 / max_j |J_ij| w_j (first Jacobian), or 1");
  table_.AddChoice(
      "linear_solver", {"sparse_normal_cholesky", "dense_qr"}, [&o](const std::string& v) { o.linear_solver = v; },
      [&o] { return o.linear_solver; }, "Solver::Options::linear_solver_type (sparse: SuiteSparse CHOLMOD)");
  table_.AddChoice(
      "trust_region_strategy", {"levenberg_marquardt", "dogleg"},
      [&o](const std::string& v) { o.trust_region_strategy = v; }, [&o] { return o.trust_region_strategy; },
      "Solver::Options::trust_region_strategy_type");
  table_.AddDouble("initial_trust_region_radius", &o.initial_trust_region_radius, "Solver::Options::initial_trust_region_radius");
  table_.AddBool("jacobi_scaling", &o.jacobi_scaling, "Solver::Options::jacobi_scaling (column scaling)");
  table_.AddBool("nonmonotonic_steps", &o.nonmonotonic_steps, "Solver::Options::use_nonmonotonic_steps");
  table_.AddBool("scalar_blocks", &o.scalar_blocks, "one residual block per equation, one parameter block per unknown");
}

CeresBackend::~CeresBackend() = default;

std::string CeresBackend::Description() const {
  return "Ceres Solver: Levenberg-Marquardt on 1/2 ||S F||^2, interval blocks, SuiteSparse";
}

}  // namespace costate
