// IpoptBackend (ipopt_backend.hpp): the registry's view of SolveDirect.
#include "costate/ipopt/ipopt_backend.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <ostream>
#include <sstream>

#include "costate/registry/option_table.hpp"

namespace costate {

IpoptBackend::IpoptBackend() {
  table_ = OptionTable("ipopt");
  DirectOptions& o = options_;
  table_.AddDouble("tolerance", &o.tolerance, "Ipopt tol: the scaled KKT error at which it stops with Solve_Succeeded");
  table_.AddDouble("acceptable_tolerance", &o.acceptable_tolerance, "Ipopt acceptable_tol (Solved_To_Acceptable_Level: NoProgress)");
  table_.AddInt("max_iterations", &o.max_iterations, "Ipopt max_iter");
  table_.AddInt("print_level", &o.print_level, "Ipopt print_level 0..12 into the iteration log (0: the summary line only)");
  table_.AddChoice(
      "linear_solver", {"mumps", "ma27", "ma57", "ma77", "ma86", "ma97", "pardiso", "wsmp"},
      [&o](const std::string& v) { o.linear_solver = v; }, [&o] { return o.linear_solver; },
      "Ipopt linear_solver; this Ipopt 3.11 has mumps only (the others are rejected before Ipopt sees them)");
  table_.AddChoice(
      "hessian_approximation", {"exact", "limited-memory"},
      [&o](const std::string& v) { o.hessian = v == "exact" ? DirectHessian::kExact : DirectHessian::kLimitedMemory; },
      [&o] { return std::string(ToString(o.hessian)); }, "exact second derivatives from the plugin, or Ipopt's L-BFGS");
  table_.AddChoice(
      "control_bounds", {"penalised", "inequality"},
      [&o](const std::string& v) {
        o.control_bounds = v == "inequality" ? DirectControlBounds::kInequality : DirectControlBounds::kPenalised;
      },
      [&o] { return std::string(ToString(o.control_bounds)); },
      "penalised: the model's barrier in the cost (as the indirect method); inequality: penalties off, true bounds");
  table_.AddDouble("bound_margin", &o.bound_margin, "penalised bounds: keep a barrier's control margin (b - a) inside [a, b]");
  table_.AddChoice(
      "mu_strategy", {"monotone", "adaptive"}, [&o](const std::string& v) { o.mu_strategy = v; },
      [&o] { return o.mu_strategy; }, "Ipopt mu_strategy");
}

IpoptBackend::~IpoptBackend() = default;

std::string IpoptBackend::Description() const {
  return "Ipopt direct transcription (same midpoint rule, controls as NLP variables, exact Hessian, MUMPS); "
         "costates from the multipliers";
}

bool IpoptBackend::Available(std::string* reason) const { return IpoptAvailable(reason); }

SolveResult IpoptBackend::DoSolve(NonlinearSystem& system, std::vector<double>* z) {
  const auto t0 = std::chrono::steady_clock::now();
  SolveResult result;
  result.backend = Name();
  result.initial_scaled_residual = result.final_scaled_residual = std::numeric_limits<double>::quiet_NaN();
  auto done = [&](SolveStatus status, const std::string& message) {
    result.status = status;
    result.message = message;
    result.timings.total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    result.timings.solver = result.timings.total - result.timings.evaluation;
    if (log_ && print_level_ > 0) *log_ << result.BriefReport() << "\n";
    return result;
  };
  auto* disc = dynamic_cast<Discretisation*>(&system);
  if (!disc)
    return done(SolveStatus::kInvalidInput,
                "solver 'ipopt' solves the direct transcription of an optimal control problem: it needs a "
                "costate::Discretisation, not a general nonlinear system");
  const Problem& problem = disc->GetProblem();
  try {
    DirectTranscription nlp(problem, disc->GetMesh(), disc->Tables(), disc->Constants(), options_.control_bounds, options_.bound_margin);
    // Start: the states and rho of z, the controls of the discretisation's warm start (the guess or
    // the last solve), else the model's guess.
    std::vector<double> w;
    EvalStatus st = nlp.StartFromGuess(&w);
    if (!st.ok()) return done(SolveStatus::kNonFiniteResidual, "the model's guess: " + st.message);
    const int n = problem.NumStates(), m = problem.NumControls(), r = problem.NumParams(), N = disc->NumIntervals();
    for (int k = 0; k <= N; ++k)
      for (int i = 0; i < n; ++i) w[nlp.StateOffset(k) + i] = (*z)[disc->NodeOffset(k) + i];
    for (int j = 0; j < r; ++j) w[nlp.ParamOffset() + j] = (*z)[disc->ParamOffset() + j];
    const std::vector<double>& warm = disc->ControlWarmStart();
    std::vector<double> lo(nlp.NumVariables()), hi(nlp.NumVariables());
    nlp.Bounds(lo.data(), hi.data());
    for (int k = 0; k < N; ++k)
      for (int j = 0; j < m; ++j) {
        const int i = nlp.ControlOffset(k) + j;
        const double v = warm.size() == static_cast<size_t>(N) * m ? warm[static_cast<size_t>(k) * m + j] : NAN;
        if (std::isfinite(v) && v > lo[i] && v < hi[i]) w[i] = v;
      }
    std::string residual_why;
    result.initial_scaled_residual = ScaledResidualAt(system, z->data(), &residual_why);

    last_ = SolveDirect(nlp, options_, w, log_);
    result.backend_code = last_.ipopt_status;
    result.backend_code_name = last_.ipopt_status_name;
    result.iterations = last_.iterations;
    result.residual_evaluations = last_.constraint_evaluations;
    result.jacobian_evaluations = last_.jacobian_evaluations;
    result.details = {{"direct_objective", last_.objective},
                      {"constraint_violation", last_.constraint_violation},
                      {"dual_infeasibility", last_.dual_infeasibility},
                      {"hessian_evaluations", static_cast<double>(last_.hessian_evaluations)}};
    std::ostringstream report;
    report << last_.BriefReport() << "\n" << last_.options_used << "\n";
    result.report = report.str();
    if (!last_.z.empty()) {
      *z = last_.z;
      std::vector<double> u(last_.w.begin() + nlp.ControlOffset(0), last_.w.begin() + nlp.ParamOffset());
      disc->SetControlWarmStart(u);
      result.final_scaled_residual = ScaledResidualAt(system, z->data(), &residual_why);
    }
    return done(last_.status, last_.message);
  } catch (const std::exception& e) {
    return done(SolveStatus::kInternalError, std::string("solver 'ipopt': ") + e.what());
  }
}

}  // namespace costate
