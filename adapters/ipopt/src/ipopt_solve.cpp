// SolveDirect with Ipopt 3.11 (MUMPS): the DirectTranscription as an Ipopt::TNLP.
//
// Guarded traps (docs/architecture.md "Toolchain facts"): the headers need HAVE_CSTDDEF (CMake defines it); Ipopt reads
// ./ipopt.opt silently -> Initialize("") reads no option file at all; linear solver names
// ma77/ma86/ma97 make it call exit(1) -> DirectOptions::IsValid admits mumps only, before Ipopt
// sees a name. No exception crosses a callback: each one catches, records the message and returns
// false (a failed evaluation in a line search makes Ipopt cut the step).
#include <IpIpoptApplication.hpp>
#include <IpJournalist.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <ostream>
#include <sstream>

#include "costate/ipopt/direct_transcription.hpp"

namespace costate {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt's output into a std::ostream (instead of stdout).
class StreamJournal : public Ipopt::Journal {
 public:
  StreamJournal(std::ostream* os, Ipopt::EJournalLevel level) : Ipopt::Journal("costate", level), os_(os) {}

 protected:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* str) override { *os_ << str; }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* pformat, va_list ap) override {
    char buffer[4096];
    std::vsnprintf(buffer, sizeof buffer, pformat, ap);
    *os_ << buffer;
  }
  void FlushBufferImpl() override { os_->flush(); }

 private:
  std::ostream* os_;
};

class Tnlp : public Ipopt::TNLP {
 public:
  Tnlp(DirectTranscription& nlp, const std::vector<double>& start, bool exact_hessian)
      : nlp_(nlp), start_(start), exact_(exact_hessian) {}

  // Outcome, read after OptimizeTNLP.
  std::vector<double> x, lambda;
  double objective = NAN;
  bool finalized = false;
  int failures = 0;
  std::string first_failure, last_failure;
  int n_f = 0, n_g = 0, n_jac = 0, n_h = 0;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = nlp_.NumVariables();
    m = nlp_.NumConstraints();
    nnz_jac_g = static_cast<Index>(nlp_.JacobianRows().size());
    nnz_h_lag = exact_ ? static_cast<Index>(nlp_.HessianRows().size()) : 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    return Guard("the variable bounds", [&] {
      EvalStatus st = nlp_.Bounds(x_l, x_u);
      if (!st.ok()) return Fail(st.message);
      for (Index i = 0; i < n; ++i) {  // Ipopt's "infinity" is 1e19 (nlp_lower/upper_bound_inf)
        if (std::isinf(x_l[i])) x_l[i] = -2e19;
        if (std::isinf(x_u[i])) x_u[i] = 2e19;
      }
      std::fill(g_l, g_l + m, 0.0);
      std::fill(g_u, g_u + m, 0.0);
      return true;
    });
  }

  bool get_starting_point(Index n, bool init_x, Number* xs, bool init_z, Number* z_L, Number* z_U, Index m,
                          bool init_lambda, Number* lam) override {
    if (init_x) std::copy(start_.begin(), start_.begin() + n, xs);
    if (init_z) {
      std::fill(z_L, z_L + n, 0.0);
      std::fill(z_U, z_U + n, 0.0);
    }
    if (init_lambda) std::fill(lam, lam + m, 0.0);
    return true;
  }

  bool eval_f(Index, const Number* xs, bool, Number& obj_value) override {
    ++n_f;
    return Guard("the objective", [&] { return Take(nlp_.Objective(xs, &obj_value)); });
  }
  bool eval_grad_f(Index, const Number* xs, bool, Number* grad_f) override {
    return Guard("the objective gradient", [&] { return Take(nlp_.Gradient(xs, grad_f)); });
  }
  bool eval_g(Index, const Number* xs, bool, Index, Number* g) override {
    ++n_g;
    return Guard("the constraints", [&] { return Take(nlp_.Constraints(xs, g)); });
  }
  bool eval_jac_g(Index, const Number* xs, bool, Index, Index nele_jac, Index* iRow, Index* jCol, Number* values) override {
    return Guard("the constraint Jacobian", [&] {
      if (!values) {
        std::copy(nlp_.JacobianRows().begin(), nlp_.JacobianRows().begin() + nele_jac, iRow);
        std::copy(nlp_.JacobianCols().begin(), nlp_.JacobianCols().begin() + nele_jac, jCol);
        return true;
      }
      ++n_jac;
      return Take(nlp_.Jacobian(xs, values));
    });
  }
  bool eval_h(Index, const Number* xs, bool, Number obj_factor, Index, const Number* lam, bool, Index nele_hess, Index* iRow,
              Index* jCol, Number* values) override {
    if (!exact_) return false;
    return Guard("the Hessian of the Lagrangian", [&] {
      if (!values) {
        std::copy(nlp_.HessianRows().begin(), nlp_.HessianRows().begin() + nele_hess, iRow);
        std::copy(nlp_.HessianCols().begin(), nlp_.HessianCols().begin() + nele_hess, jCol);
        return true;
      }
      ++n_h;
      return Take(nlp_.Hessian(xs, obj_factor, lam, values));
    });
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* xs, const Number*, const Number*, Index m, const Number*,
                         const Number* lam, Number obj_value, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    try {
      x.assign(xs, xs + n);
      lambda.assign(lam, lam + m);
      objective = obj_value;
      finalized = true;
    } catch (...) {
      finalized = false;
    }
  }

 private:
  template <class F>
  bool Guard(const char* what, const F& f) {
    try {
      const bool ok = f();
      if (!ok) Record(std::string(what) + ": " + pending_);
      return ok;
    } catch (const std::exception& e) {
      Record(std::string(what) + ": exception: " + e.what());
    } catch (...) {
      Record(std::string(what) + ": unknown exception");
    }
    return false;
  }
  bool Take(const EvalStatus& st) {
    if (st.ok()) return true;
    return Fail(st.message);
  }
  bool Fail(const std::string& message) {
    pending_ = message;
    return false;
  }
  void Record(const std::string& message) {
    ++failures;
    if (first_failure.empty()) first_failure = message;
    last_failure = message;
  }

  DirectTranscription& nlp_;
  const std::vector<double>& start_;
  bool exact_;
  std::string pending_;
};

}  // namespace

bool IpoptAvailable(std::string* reason) {
  if (reason) reason->clear();
  return true;
}

DirectResult SolveDirect(DirectTranscription& nlp, const DirectOptions& options, std::vector<double> start, std::ostream* log) {
  const auto t0 = std::chrono::steady_clock::now();
  DirectResult result;
  result.ipopt_status_name = "none";
  auto finish = [&](SolveStatus status, const std::string& message) {
    result.status = status;
    result.message = message;
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
  };
  std::string why;
  if (!options.IsValid(&why)) return finish(SolveStatus::kInvalidInput, "invalid ipopt options: " + why);
  if (start.empty()) {
    EvalStatus st = nlp.StartFromGuess(&start);
    if (!st.ok()) return finish(SolveStatus::kNonFiniteResidual, "the model's guess cannot be evaluated: " + st.message);
  }
  if (static_cast<int>(start.size()) != nlp.NumVariables())
    return finish(SolveStatus::kInvalidInput, "the start point has " + std::to_string(start.size()) + " values, the NLP " +
                                                  std::to_string(nlp.NumVariables()) + " variables");
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, "tol=%g acceptable_tol=%g max_iter=%d", options.tolerance, options.acceptable_tolerance,
                options.max_iterations);
  result.options_used = std::string(buffer) + " linear_solver=" + options.linear_solver + " hessian_approximation=" +
                        ToString(options.hessian) + " control_bounds=" + ToString(options.control_bounds) +
                        " mu_strategy=" + options.mu_strategy;

  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<Tnlp> tnlp;
  int status = Ipopt::Internal_Error;
  try {
    app = new Ipopt::IpoptApplication(/*create_console_out=*/false);
    app->RethrowNonIpoptException(false);
    if (log && options.print_level > 0) {
      Ipopt::SmartPtr<Ipopt::Journal> journal =
          new StreamJournal(log, static_cast<Ipopt::EJournalLevel>(std::min(options.print_level, 12)));
      app->Jnlst()->AddJournal(journal);
    }
    Ipopt::SmartPtr<Ipopt::OptionsList> o = app->Options();
    bool ok = true;
    std::string bad;
    auto set_s = [&](const std::string& k, const std::string& v) {
      if (!o->SetStringValue(k, v)) ok = false, bad += " " + k + "=" + v;
    };
    auto set_n = [&](const std::string& k, double v) {
      if (!o->SetNumericValue(k, v)) ok = false, bad += " " + k;
    };
    auto set_i = [&](const std::string& k, int v) {
      if (!o->SetIntegerValue(k, v)) ok = false, bad += " " + k;
    };
    set_i("print_level", log ? options.print_level : 0);
    set_s("sb", "yes");  // no banner
    set_n("tol", options.tolerance);
    set_n("acceptable_tol", options.acceptable_tolerance);
    set_i("max_iter", options.max_iterations);
    set_s("linear_solver", options.linear_solver);
    set_s("hessian_approximation", options.hessian == DirectHessian::kExact ? "exact" : "limited-memory");
    set_s("mu_strategy", options.mu_strategy);
    // Never evaluate outside the bounds: the barrier of a bounded control is undefined there.
    set_n("bound_relax_factor", 0.0);
    for (const auto& kv : options.ipopt_string_options) set_s(kv.first, kv.second);
    for (const auto& kv : options.ipopt_numeric_options) set_n(kv.first, kv.second);
    for (const auto& kv : options.ipopt_integer_options) set_i(kv.first, kv.second);
    if (!ok) return finish(SolveStatus::kInvalidInput, "Ipopt rejected the options" + bad);
    // "" : read no option file (Ipopt would otherwise read ./ipopt.opt silently).
    status = app->Initialize("");
    if (status != Ipopt::Solve_Succeeded) {
      result.ipopt_status = status;
      result.ipopt_status_name = IpoptStatusName(status);
      return finish(SolveStatus::kInvalidInput, std::string("Ipopt failed to initialise (") + IpoptStatusName(status) + ")");
    }
    tnlp = new Tnlp(nlp, start, options.hessian == DirectHessian::kExact);
    status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(tnlp)));
  } catch (const std::exception& e) {
    return finish(SolveStatus::kInternalError, std::string("Ipopt threw: ") + e.what());
  } catch (...) {
    return finish(SolveStatus::kInternalError, "Ipopt threw an unknown exception");
  }

  result.ipopt_status = status;
  result.ipopt_status_name = IpoptStatusName(status);
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
  if (Ipopt::IsValid(stats)) {
    result.iterations = stats->IterationCount();
    double dual_inf = 0, constr_viol = 0, compl_ = 0, kkt = 0;
    stats->Infeasibilities(dual_inf, constr_viol, compl_, kkt);
    result.dual_infeasibility = dual_inf;
  }
  result.objective_evaluations = tnlp->n_f;
  result.constraint_evaluations = tnlp->n_g;
  result.jacobian_evaluations = tnlp->n_jac;
  result.hessian_evaluations = tnlp->n_h;

  SolveStatus ours = IpoptStatusToSolveStatus(status);
  std::string message = std::string("Ipopt: ") + result.ipopt_status_name;
  if (tnlp->failures > 0)
    message += "; " + std::to_string(tnlp->failures) + " failed evaluation(s), first: " + tnlp->first_failure +
               (tnlp->failures > 1 ? "; last: " + tnlp->last_failure : "");

  result.w = tnlp->finalized ? tnlp->x : start;
  result.multipliers = tnlp->finalized ? tnlp->lambda : std::vector<double>(nlp.NumConstraints(), 0.0);
  try {
    ObjectiveValue parts;
    EvalStatus st = nlp.ObjectiveParts(result.w.data(), &parts);
    if (st.ok()) {
      result.objective_parts = parts;
      result.objective = parts.total;
    } else {
      result.objective = tnlp->objective;
      message += "; the objective at the last iterate: " + st.message;
    }
    std::vector<double> c(nlp.NumConstraints());
    st = nlp.Constraints(result.w.data(), c.data());
    result.constraint_violation = 0.0;
    if (st.ok())
      for (double v : c) result.constraint_violation = std::max(result.constraint_violation, std::fabs(v));
    else
      result.constraint_violation = NAN;
    st = nlp.MakeSolution(result.w.data(), result.multipliers.data(), &result.solution);
    if (st.ok()) st = nlp.IndirectUnknowns(result.w.data(), result.multipliers.data(), &result.z);
    if (!st.ok()) {
      message += "; costates from the multipliers: " + st.message;
      if (ours == SolveStatus::kConverged) ours = SolveStatus::kEvaluationFailed;
    }
  } catch (const std::exception& e) {
    message += std::string("; post-processing failed: ") + e.what();
    if (ours == SolveStatus::kConverged) ours = SolveStatus::kInternalError;
  }
  return finish(ours, message);
}

}  // namespace costate
