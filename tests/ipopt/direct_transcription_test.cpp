// The Ipopt direct transcription (adapters/ipopt, method.md section 7):
// direct and indirect objectives agree to the discretisation error, which falls like h^2; the
// multipliers match the costates to the same order; exact derivatives against finite differences;
// Ipopt's failures mapped to our statuses.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "costate/discretisation.hpp"
#include "costate/ipopt/direct_transcription.hpp"
#include "costate/newton/newton_solver.hpp"
#include "costate/symbolic/generator.hpp"

#include "costate/ipopt/ipopt_backend.hpp"
#include "costate/registry/registry.hpp"

namespace {

costate::Problem LoadExample(const std::string& name) {
  costate::symbolic::BuildOptions options;
  options.cache_dir = COSTATE_TEST_CACHE_DIR;
  auto build = costate::symbolic::BuildPlugin(std::string(COSTATE_EXAMPLES_DIR) + "/" + name + ".yaml", options);
  return costate::Problem::Load(build.plugin_path, build.hash);
}

costate::Mesh UniformMesh(const costate::Problem& p, int intervals) {
  return costate::Mesh::Uniform(intervals, p.MeshBegin(), p.MeshEnd());
}

struct Indirect {
  std::unique_ptr<costate::Discretisation> disc;
  std::vector<double> z;
  costate::NewtonSummary summary;
};

Indirect SolveIndirect(const costate::Problem& problem, int intervals) {
  Indirect s;
  s.disc = std::make_unique<costate::Discretisation>(problem, UniformMesh(problem, intervals));
  s.z = s.disc->InitialGuess();
  costate::NewtonOptions options;
  options.tolerance = 1e-12;
  options.max_iterations = 100;
  s.summary = costate::SolveNewton(options, *s.disc, &s.z);
  return s;
}

costate::DirectResult SolveDirectOn(const costate::Problem& problem, int intervals,
                                    const costate::DirectOptions& options = {}) {
  costate::DirectTranscription nlp(problem, UniformMesh(problem, intervals));
  return costate::SolveDirect(nlp, options);
}

// Central differences of a vector function of w, column by column.
template <class F>
std::vector<double> FdJacobianDense(F f, std::vector<double> w, int rows, double rel = 1e-6) {
  const int n = static_cast<int>(w.size());
  std::vector<double> jac(static_cast<size_t>(rows) * n), fp(rows), fm(rows);
  for (int j = 0; j < n; ++j) {
    const double h = rel * std::max(1.0, std::fabs(w[j])), keep = w[j];
    w[j] = keep + h;
    f(w, fp);
    w[j] = keep - h;
    f(w, fm);
    w[j] = keep;
    for (int i = 0; i < rows; ++i) jac[static_cast<size_t>(j) * rows + i] = (fp[i] - fm[i]) / (2 * h);
  }
  return jac;  // column-major rows x n
}

}  // namespace

TEST_CASE("Ipopt status names and our statuses and linear solver names", "[adapter]") {
  CHECK(std::string(costate::IpoptStatusName(0)) == "Solve_Succeeded");
  CHECK(std::string(costate::IpoptStatusName(-1)) == "Maximum_Iterations_Exceeded");
  CHECK(std::string(costate::IpoptStatusName(12345)) == "Unknown_Ipopt_Status");
  CHECK(costate::IpoptStatusToSolveStatus(0) == costate::SolveStatus::kConverged);
  CHECK(costate::IpoptStatusToSolveStatus(-1) == costate::SolveStatus::kIterationLimit);
  CHECK(costate::IpoptStatusToSolveStatus(2) == costate::SolveStatus::kLocalMinimum);
  CHECK(costate::IpoptStatuses().size() == 19);
  for (int s : costate::IpoptStatuses()) CHECK(std::string(costate::IpoptStatusName(s)) != "Unknown_Ipopt_Status");
  std::string why;
  CHECK(costate::ValidLinearSolver("mumps", &why));
  for (const char* name : {"ma77", "ma86", "ma97"}) {
    CHECK_FALSE(costate::ValidLinearSolver(name, &why));
    CHECK(why.find(name) != std::string::npos);
    CHECK(why.find("MUMPS only") != std::string::npos);
    CHECK(why.find("end the process") != std::string::npos);
  }
  CHECK_FALSE(costate::ValidLinearSolver("mumsp", &why));
  CHECK(why.find("did you mean 'mumps'") != std::string::npos);
  costate::DirectOptions o;
  o.ipopt_string_options = {{"option_file_name", "ipopt.opt"}};
  CHECK_FALSE(o.IsValid(&why));
}

TEST_CASE("constraint Jacobian and objective gradient and exact Hessian against finite differences", "[adapter]") {
  // pendulum_natural: state-dependent A(x) (W and S_xx non-zero), nonlinear boundary maps
  // (r_f sin(theta_f)), a nonlinear final cost, a barrier; brachistochrone: free final time and a
  // control entering b nonlinearly; pendulum_theta: sin(theta), final cost cos(theta).
  for (const char* name : {"pendulum_natural", "brachistochrone", "pendulum_theta", "lqr_scalar"}) {
    INFO(name);
    costate::Problem problem = LoadExample(name);
    costate::DirectTranscription nlp(problem, UniformMesh(problem, 6));
    const int nv = nlp.NumVariables(), nc = nlp.NumConstraints();
    std::vector<double> w;
    REQUIRE(nlp.StartFromGuess(&w).ok());
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    std::vector<double> lo(nv), hi(nv);
    REQUIRE(nlp.Bounds(lo.data(), hi.data()).ok());
    for (int i = 0; i < nv; ++i) {
      w[i] += 0.1 * U(rng);
      if (std::isfinite(lo[i]) && std::isfinite(hi[i]))
        w[i] = std::min(std::max(w[i], lo[i] + 0.05 * (hi[i] - lo[i])), hi[i] - 0.05 * (hi[i] - lo[i]));
      else if (std::isfinite(lo[i]))  // a free final value: above z_i
        w[i] = std::max(w[i], lo[i] + 0.05);
    }
    std::vector<double> mu(nc);
    for (double& v : mu) v = U(rng);

    // Jacobian of the constraints.
    std::vector<double> jv(nlp.JacobianRows().size());
    REQUIRE(nlp.Jacobian(w.data(), jv.data()).ok());
    auto cons = [&](const std::vector<double>& x, std::vector<double>& c) { REQUIRE(nlp.Constraints(x.data(), c.data()).ok()); };
    const std::vector<double> jfd = FdJacobianDense(cons, w, nc);
    std::vector<double> jdense(static_cast<size_t>(nc) * nv, 0.0);
    for (size_t e = 0; e < jv.size(); ++e) jdense[static_cast<size_t>(nlp.JacobianCols()[e]) * nc + nlp.JacobianRows()[e]] += jv[e];
    double jerr = 0.0, jscale = 1.0;
    for (size_t e = 0; e < jdense.size(); ++e) {
      jerr = std::max(jerr, std::fabs(jdense[e] - jfd[e]));
      jscale = std::max(jscale, std::fabs(jfd[e]));
    }
    CHECK(jerr / jscale < 1e-6);

    // Gradient of the objective.
    std::vector<double> grad(nv);
    REQUIRE(nlp.Gradient(w.data(), grad.data()).ok());
    auto obj = [&](const std::vector<double>& x, std::vector<double>& f) { REQUIRE(nlp.Objective(x.data(), &f[0]).ok()); };
    const std::vector<double> gfd = FdJacobianDense(obj, w, 1);
    double gerr = 0.0, gscale = 1.0;
    for (int i = 0; i < nv; ++i) {
      gerr = std::max(gerr, std::fabs(grad[i] - gfd[i]));
      gscale = std::max(gscale, std::fabs(gfd[i]));
    }
    CHECK(gerr / gscale < 1e-6);

    // Hessian of sigma f + mu^T c against differences of its gradient, with sigma = 0.7 and with
    // Ipopt's sigma = 0 (restoration phase).
    for (double sigma : {0.7, 0.0}) {
      INFO("sigma = " << sigma);
      std::vector<double> hv(nlp.HessianRows().size());
      REQUIRE(nlp.Hessian(w.data(), sigma, mu.data(), hv.data()).ok());
      auto lag_grad = [&](const std::vector<double>& x, std::vector<double>& g) {
        std::vector<double> gf(nv), jx(nlp.JacobianRows().size());
        REQUIRE(nlp.Gradient(x.data(), gf.data()).ok());
        REQUIRE(nlp.Jacobian(x.data(), jx.data()).ok());
        for (int i = 0; i < nv; ++i) g[i] = sigma * gf[i];
        for (size_t e = 0; e < jx.size(); ++e) g[nlp.JacobianCols()[e]] += mu[nlp.JacobianRows()[e]] * jx[e];
      };
      const std::vector<double> hfd = FdJacobianDense(lag_grad, w, nv, 1e-5);
      std::vector<double> hdense(static_cast<size_t>(nv) * nv, 0.0);
      for (size_t e = 0; e < hv.size(); ++e) {
        const int r = nlp.HessianRows()[e], c = nlp.HessianCols()[e];
        REQUIRE(r >= c);
        hdense[static_cast<size_t>(c) * nv + r] += hv[e];
        if (r != c) hdense[static_cast<size_t>(r) * nv + c] += hv[e];
      }
      double herr = 0.0, hscale = 1.0;
      int worst = 0;  // the first entry when every entry agrees exactly
      for (size_t e = 0; e < hdense.size(); ++e) {
        hscale = std::max(hscale, std::fabs(hfd[e]));
        if (std::fabs(hdense[e] - hfd[e]) > herr) {
          herr = std::fabs(hdense[e] - hfd[e]);
          worst = static_cast<int>(e);
        }
      }
      INFO("worst entry: " << nlp.VariableName(worst % nv) << " / " << nlp.VariableName(worst / nv) << ": exact "
                           << hdense[worst] << ", differences " << hfd[worst]);
      CHECK(herr / hscale < 1e-5);
    }
  }
}

#ifndef COSTATE_HAVE_IPOPT

TEST_CASE("without Ipopt the NLP evaluates and solving reports Unavailable", "[adapter]") {
  std::string why;
  CHECK_FALSE(costate::IpoptAvailable(&why));
  CHECK_FALSE(why.empty());
  costate::Problem problem = LoadExample("dadebo");
  costate::DirectTranscription nlp(problem, UniformMesh(problem, 10));
  costate::DirectResult r = costate::SolveDirect(nlp, {});
  CHECK(r.status == costate::SolveStatus::kUnavailable);
  CHECK(r.message.find("unavailable") != std::string::npos);
  std::unique_ptr<costate::SolverBackend> backend = costate::MakeBackend("ipopt", &why);
  REQUIRE(backend);
  CHECK_FALSE(backend->Available(&why));
  costate::Discretisation disc(problem, UniformMesh(problem, 10));
  std::vector<double> z = disc.InitialGuess();
  CHECK(backend->Solve(disc, &z).status == costate::SolveStatus::kUnavailable);
}

#else

TEST_CASE("Dadebo: the multipliers are +h lambda with lambda = 2u at the midpoints exactly", "[adapter]") {
  costate::Problem problem = LoadExample("dadebo");
  costate::DirectTranscription nlp(problem, UniformMesh(problem, 40));
  costate::DirectResult r = costate::SolveDirect(nlp, {});
  INFO(r.BriefReport());
  REQUIRE(r.Converged());
  CHECK(r.ipopt_status_name == "Solve_Succeeded");
  std::vector<double> lambda;
  nlp.MidpointCostates(r.multipliers.data(), &lambda);
  double err = 0.0;
  for (int k = 0; k < 40; ++k) err = std::max(err, std::fabs(lambda[k] - 2 * r.w[nlp.ControlOffset(k)]));
  CHECK(err < 1e-8);
  CHECK(lambda[20] > 0.0);  // the costate's sign of method.md (lambda = -p), not its opposite
  CHECK(r.objective == Approx(2 * std::tanh(0.5)).epsilon(1e-3));
}

namespace {

struct GapRow {
  int intervals = 0;
  double direct = 0, indirect = 0, gap = 0;
  double midpoint_identity = 0;  // |mu_k / h_k - the indirect midpoint costate|, relative
  double recovered = 0;          // nodal costates, CostateRecovery::kMidpointAverage, relative
  double interpolated = 0;       // nodal costates, CostateRecovery::kInterpolation, relative
  double states = 0;             // max |x_direct - x_indirect|
};

// Both methods on one mesh, each from the model's guess; with indirect_from_direct the indirect
// Newton starts from the direct solution instead (the hybrid of method.md section 7).
GapRow CompareOn(const costate::Problem& problem, int intervals, bool indirect_from_direct = false) {
  costate::DirectTranscription nlp(problem, UniformMesh(problem, intervals));
  costate::DirectResult dr = costate::SolveDirect(nlp, {});
  INFO(dr.BriefReport());
  REQUIRE(dr.Converged());
  Indirect ind;
  if (indirect_from_direct) {
    ind.disc = std::make_unique<costate::Discretisation>(problem, UniformMesh(problem, intervals));
    ind.z = ind.disc->UnknownsFrom(dr.solution);
    costate::NewtonOptions options;
    options.tolerance = 1e-12;
    ind.summary = costate::SolveNewton(options, *ind.disc, &ind.z);
  } else {
    ind = SolveIndirect(problem, intervals);
  }
  INFO(ind.summary.BriefReport());
  REQUIRE(ind.summary.Converged());
  costate::DirectComparison c = costate::CompareWithIndirect(dr, *ind.disc, ind.z.data());
  GapRow row;
  row.intervals = intervals;
  row.direct = c.direct_objective;
  row.indirect = c.indirect_objective;
  row.gap = c.objective_gap;
  row.midpoint_identity = c.max_scaled_midpoint_error;
  row.recovered = c.max_scaled_costate_error;
  row.states = c.max_state_error;
  REQUIRE(nlp.MakeSolution(dr.w.data(), dr.multipliers.data(), &dr.solution, costate::CostateRecovery::kInterpolation).ok());
  row.interpolated = costate::CompareWithIndirect(dr, *ind.disc, ind.z.data()).max_scaled_costate_error;
  return row;
}

void PrintHeader() {
  std::printf("%-16s %5s %17s %17s %10s %9s %9s %9s %9s %6s\n", "model", "N", "J direct", "J indirect", "gap", "mu/h-lmid",
              "lambda", "interp", "states", "ratio");
}
void PrintRow(const char* name, const GapRow& r, double ratio) {
  std::printf("%-16s %5d %17.12f %17.12f %10.2e %9.2e %9.2e %9.2e %9.2e %6.2f\n", name, r.intervals, r.direct, r.indirect,
              r.gap, r.midpoint_identity, r.recovered, r.interpolated, r.states, ratio);
}

}  // namespace

TEST_CASE("direct and indirect are one scheme, for constant and for state-dependent A", "[adapter]") {
  // The midpoint rule is symplectic: the NLP's KKT system is the indirect scheme with
  // mu_k / h_k = its midpoint costate ((lambda_k + lambda_{k+1}) / 2 for constant A; for a
  // state-dependent A, as the double pendulum's m2 l1 l2 cos(th1 - th2), the momentum form's
  // A(xbar)^{-T} (P_k + P_{k+1}) / 2 with P = A^T lambda). So on one mesh the objectives agree to
  // the solvers' tolerances (far inside the O(h^2) discretisation error) and the costates are
  // recovered exactly; interpolating mu_k / h_k to the nodes instead is second order (ratio 4).
  struct Case {
    const char* name;
    int intervals;
  };
  const Case cases[] = {{"dadebo", 20},     {"hager", 20},           {"lqr_scalar", 20},
                        {"oscillator", 80}, {"brachistochrone", 20}, {"pendulum_theta", 60},
                        {"double_pendulum", 150}};
  PrintHeader();
  for (const Case& c : cases) {
    INFO(c.name);
    costate::Problem problem = LoadExample(c.name);
    const GapRow coarse = CompareOn(problem, c.intervals), fine = CompareOn(problem, 2 * c.intervals);
    const double ratio = coarse.interpolated / fine.interpolated;
    PrintRow(c.name, coarse, NAN);
    PrintRow(c.name, fine, ratio);
    for (const GapRow* r : {&coarse, &fine}) {
      INFO("N = " << r->intervals);
      // Discretisation error of the objective at these meshes: 1e-4 .. 1e-2 relative.
      CHECK(std::fabs(r->gap) < 1e-9 * std::max(1.0, std::fabs(r->indirect)));
      CHECK(r->states < 1e-7);
      CHECK(r->midpoint_identity < 1e-7);
      CHECK(r->recovered < 1e-6);
    }
    CHECK(ratio == Approx(4.0).margin(0.5));
  }
}

TEST_CASE("Ipopt failures: an iteration limit of 1 keeps Ipopt's name and ma97 is rejected before Ipopt runs", "[adapter]") {
  costate::Problem problem = LoadExample("pendulum_theta");
  costate::DirectOptions options;
  options.max_iterations = 1;
  costate::DirectResult r = SolveDirectOn(problem, 40, options);
  CHECK(r.status == costate::SolveStatus::kIterationLimit);
  CHECK(r.ipopt_status_name == "Maximum_Iterations_Exceeded");
  CHECK(r.iterations == 1);
  CHECK(r.message.find("Maximum_Iterations_Exceeded") != std::string::npos);
  CHECK(r.solution.Intervals() == 40);  // the last iterate is still there

  options = {};
  options.linear_solver = "ma97";
  r = SolveDirectOn(problem, 40, options);  // Ipopt 3.11 would call exit(1) here
  CHECK(r.status == costate::SolveStatus::kInvalidInput);
  CHECK(r.ipopt_status_name == "none");
  CHECK(r.message.find("linear solver 'ma97' is not available") != std::string::npos);
}

TEST_CASE("an ipopt.opt in the working directory is not read", "[adapter]") {
  {
    std::ofstream opt("ipopt.opt");
    opt << "max_iter 1\n";
  }
  costate::Problem problem = LoadExample("pendulum_theta");  // nonlinear: more than one iteration
  costate::DirectResult r = SolveDirectOn(problem, 40);
  std::remove("ipopt.opt");
  INFO(r.BriefReport());
  CHECK(r.Converged());
  CHECK(r.iterations > 1);
}

TEST_CASE("a non-finite evaluation is a failed callback and not a crash", "[adapter]") {
  costate::Problem problem = LoadExample("dadebo");
  costate::DirectTranscription nlp(problem, UniformMesh(problem, 10));
  std::vector<double> w;
  REQUIRE(nlp.StartFromGuess(&w).ok());
  w[3] = NAN;
  costate::DirectResult r = costate::SolveDirect(nlp, {}, w);
  CHECK_FALSE(r.Converged());
  INFO(r.message);
  CHECK(r.message.find("non-finite") != std::string::npos);
}

TEST_CASE("limited-memory Hessian and true control bounds", "[adapter]") {
  costate::Problem dadebo = LoadExample("dadebo");
  costate::DirectOptions options;
  options.hessian = costate::DirectHessian::kLimitedMemory;
  options.tolerance = 1e-8;
  costate::DirectResult lbfgs = SolveDirectOn(dadebo, 40, options);
  costate::DirectResult exact = SolveDirectOn(dadebo, 40);
  REQUIRE(lbfgs.Converged());
  REQUIRE(exact.Converged());
  CHECK(lbfgs.objective == Approx(exact.objective).epsilon(1e-8));
  CHECK(exact.iterations < lbfgs.iterations);

  // bounded_control: maximise x(3) with |u| <= 1: bang-bang, x(3) = 2.25 (u = 1 to t = 1.5, then -1).
  costate::Problem bc = LoadExample("bounded_control");
  options = {};
  options.control_bounds = costate::DirectControlBounds::kInequality;
  costate::DirectTranscription nlp(bc, UniformMesh(bc, 60), {}, {}, options.control_bounds);
  costate::DirectResult r = costate::SolveDirect(nlp, options);
  INFO(r.BriefReport());
  REQUIRE(r.Converged());
  CHECK(r.objective_parts.penalty == Approx(0.0).margin(1e-12));
  CHECK(r.objective == Approx(-2.25).epsilon(1e-3));
  double umax = 0.0;
  for (int k = 0; k < 60; ++k) umax = std::max(umax, std::fabs(r.w[nlp.ControlOffset(k)]));
  CHECK(umax <= 1.0);
  CHECK(umax > 1.0 - 1e-6);
}

TEST_CASE("DirectGuess: Ipopt on a coarse mesh starts the indirect Newton on a fine one", "[adapter]") {
  costate::Problem problem = LoadExample("pendulum_theta");
  const costate::Mesh fine = UniformMesh(problem, 200);
  costate::DirectOptions options;
  options.tolerance = 1e-8;
  costate::DirectResult dr;
  costate::Solution guess = costate::DirectGuess(problem, costate::CoarsenMesh(fine, 4), options, {}, {}, &dr);
  INFO(dr.BriefReport());
  REQUIRE(dr.Converged());
  CHECK(guess.Intervals() == 50);
  costate::Discretisation disc(problem, fine);
  std::vector<double> z = disc.UnknownsFrom(guess);
  costate::NewtonOptions newton;
  newton.tolerance = 1e-11;
  costate::NewtonSummary from_direct = costate::SolveNewton(newton, disc, &z);
  INFO(from_direct.BriefReport());
  CHECK(from_direct.Converged());
  Indirect from_model = SolveIndirect(problem, 200);
  std::printf("pendulum_theta N = 200: Newton from the model's guess %d iterations (%s), from DirectGuess on N = 50 %d\n",
              from_model.summary.iterations, costate::ToString(from_model.summary.status), from_direct.iterations);
  CHECK(from_direct.iterations <= 8);
}

TEST_CASE("the ipopt backend through the registry solves a Discretisation", "[adapter]") {
  std::string why;
  std::unique_ptr<costate::SolverBackend> backend = costate::MakeBackend("ipopt", &why);
  REQUIRE(backend);
  CHECK(backend->Available(&why));
  CHECK_FALSE(backend->SetOption("linear_solver", "ma97", &why));
  CHECK(why.find("MUMPS only") != std::string::npos);
  CHECK_FALSE(backend->SetOption("linear_solver", "mumsp", &why));
  CHECK(why.find("did you mean 'mumps'") != std::string::npos);
  costate::Problem problem = LoadExample("hager");
  Indirect ind = SolveIndirect(problem, 50);
  REQUIRE(ind.summary.Converged());
  costate::Discretisation disc(problem, UniformMesh(problem, 50));
  std::vector<double> z = disc.InitialGuess();
  costate::SolveResult r = backend->Solve(disc, &z);
  INFO(r.BriefReport() << "\n" << r.message);
  REQUIRE(r.Converged());
  CHECK(r.backend_code_name == "Solve_Succeeded");
  double err = 0.0;
  for (size_t i = 0; i < z.size(); ++i) err = std::max(err, std::fabs(z[i] - ind.z[i]));
  CHECK(err < 1e-2);
  CHECK(r.final_scaled_residual < 1e-2);

  std::unique_ptr<costate::SolverBackend> limited = costate::MakeBackend("ipopt", &why);
  REQUIRE(limited->SetOption("max_iterations", "1", &why));
  costate::Problem pendulum = LoadExample("pendulum_theta");  // hager is linear-quadratic: one step
  costate::Discretisation pdisc(pendulum, UniformMesh(pendulum, 40));
  z = pdisc.InitialGuess();
  r = limited->Solve(pdisc, &z);
  INFO(r.BriefReport());
  CHECK(r.status == costate::SolveStatus::kIterationLimit);
  CHECK(r.backend_code_name == "Maximum_Iterations_Exceeded");
}

#endif  // COSTATE_HAVE_IPOPT
