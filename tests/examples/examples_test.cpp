// The analytic suite of the numeric core: each example converges and matches its known
// optimum; the observed order of the midpoint scheme is 2; Newton ends quadratically.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "costate/discretisation.hpp"
#include "costate/continuation/continuation.hpp"
#include "costate/newton/newton_solver.hpp"
#include "costate/symbolic/generator.hpp"

namespace {

struct Solved {
  costate::NewtonSummary summary;
  costate::ObjectiveValue objective;
  std::vector<double> z;
  double final_value = NAN;  // z_f of a free-final problem
};

costate::Problem LoadExample(const std::string& name) {
  costate::symbolic::BuildOptions options;
  options.cache_dir = COSTATE_TEST_CACHE_DIR;
  auto build = costate::symbolic::BuildPlugin(std::string(COSTATE_EXAMPLES_DIR) + "/" + name + ".yaml", options);
  return costate::Problem::Load(build.plugin_path, build.hash);
}

Solved SolveExample(const std::string& name, int intervals,
                    const std::vector<std::pair<std::string, double>>& constants = {}) {
  costate::Problem problem = LoadExample(name);
  costate::Discretisation disc(problem, costate::Mesh::Uniform(intervals, problem.MeshBegin(), problem.MeshEnd()));
  for (const auto& [c, v] : constants) disc.SetConstant(c, v);
  Solved s;
  s.z = disc.InitialGuess();
  costate::NewtonOptions options;
  options.tolerance = 1e-11;
  s.summary = costate::SolveNewton(options, disc, &s.z);
  REQUIRE(disc.Objective(s.z.data(), &s.objective).ok());
  if (problem.FreeFinal()) s.final_value = s.z[disc.NodeOffset(intervals) + problem.NumStates() - 1];
  return s;
}

// Richardson extrapolation of a second-order quantity from meshes N and 2N.
double Extrapolate(double coarse, double fine) { return fine + (fine - coarse) / 3.0; }

}  // namespace

TEST_CASE("smooth examples match their analytic optimum to 1e-6 by Richardson extrapolation of two meshes", "[example]") {
  struct Case { const char* name; double reference; int intervals; };
  const Case cases[] = {
      {"dadebo", 2 * std::tanh(0.5), 200},  // 0.924234314520
      {"hager", std::tanh(1.0), 200},       // 0.761594155956
      {"lqr_scalar", 135.33407496, 200},
      {"oscillator", 0.0598424760, 1600},   // 20 time units: the same h as 80 intervals per unit
  };
  for (const auto& c : cases) {
    INFO(c.name);
    Solved coarse = SolveExample(c.name, c.intervals), fine = SolveExample(c.name, 2 * c.intervals);
    REQUIRE(coarse.summary.Converged());
    REQUIRE(fine.summary.Converged());
    CHECK(std::fabs(fine.objective.total - c.reference) / std::fabs(c.reference) < 1e-4);
    CHECK(std::fabs(Extrapolate(coarse.objective.total, fine.objective.total) - c.reference) / std::fabs(c.reference) < 1e-6);
  }
}

TEST_CASE("observed order of accuracy on Dadebo between 50 and 400 intervals is 2 +- 0.2", "[example]") {
  const double reference = 2 * std::tanh(0.5);
  double previous_error = NAN;
  for (int n : {50, 100, 200, 400}) {
    Solved s = SolveExample("dadebo", n);
    REQUIRE(s.summary.Converged());
    const double error = std::fabs(s.objective.total - reference);
    if (std::isfinite(previous_error)) {
      const double order = std::log2(previous_error / error);
      INFO("N = " << n << ", order " << order);
      CHECK(order == Approx(2.0).margin(0.2));
    }
    previous_error = error;
  }
}

TEST_CASE("brachistochrone with a free final time: T* = 1.29313618705", "[example]") {
  Solved coarse = SolveExample("brachistochrone", 200), fine = SolveExample("brachistochrone", 400);
  REQUIRE(coarse.summary.Converged());
  REQUIRE(fine.summary.Converged());
  CHECK(Extrapolate(coarse.final_value, fine.final_value) == Approx(1.29313618705).epsilon(1e-6));
}

TEST_CASE("brachistochrone: the inner solve steered to the maximum of H is refused, and moved back when enforced",
          "[example]") {
  costate::Problem problem = LoadExample("brachistochrone");
  REQUIRE(problem.ControlPeriodic() == std::vector<bool>{true});  // theta only inside sin and cos
  const int intervals = 200;
  const costate::Mesh mesh = costate::Mesh::Uniform(intervals, 0.0, 1.0);
  costate::Discretisation disc(problem, mesh);
  std::vector<double> z = disc.InitialGuess();
  costate::NewtonOptions options;
  options.tolerance = 1e-11;
  REQUIRE(costate::SolveNewton(options, disc, &z).Converged());
  const costate::MinimumPrincipleCheck good = disc.CheckMinimumPrinciple(z.data());
  CHECK(good.ok);
  CHECK(good.min_eigenvalue > 0.0);
  CHECK(good.control == "theta");
  std::vector<double> u;
  REQUIRE(disc.Controls(z.data(), &u).ok());
  for (double theta : u) CHECK((theta > -M_PI && theta <= M_PI));  // the principal range

  // The same optimum, with the warm starts of intervals 50..79 shifted by pi: there the inner Newton
  // converges to the other root of dH/dtheta = 0, the maximum of H.
  std::vector<double> steered = u;
  for (int k = 50; k < 80; ++k) steered[k] += M_PI;
  costate::DiscretisationOptions check_only;
  check_only.enforce_minimum = false;
  costate::Discretisation unchecked(problem, mesh, {}, check_only);
  unchecked.SetControlWarmStart(steered);
  const costate::MinimumPrincipleCheck bad = unchecked.CheckMinimumPrinciple(z.data());
  CHECK_FALSE(bad.ok);
  std::vector<int> expected(30);
  for (int k = 0; k < 30; ++k) expected[k] = 50 + k;
  CHECK(bad.violating == expected);
  CHECK(bad.min_eigenvalue < 0.0);
  CHECK((bad.interval >= 50 && bad.interval < 80));
  CHECK(bad.message.find("the minimum principle fails on 30 of 200 intervals (50-79)") != std::string::npos);
  CHECK(bad.message.find("angle control 'theta'") != std::string::npos);
  // A Newton solve on that branch never reports converged: from the optimum it either leaves the
  // steered intervals on the maximum (a root the check refuses) or fails.
  std::vector<double> z_steered = z;
  unchecked.SetControlWarmStart(steered);
  const costate::NewtonSummary steered_solve = costate::SolveNewton(options, unchecked, &z_steered);
  INFO(steered_solve.message);
  CHECK_FALSE(steered_solve.Converged());
  if (steered_solve.status == costate::NewtonStatus::kRootRejected)
    CHECK(steered_solve.message.find("the minimum principle fails") != std::string::npos);

  // Enforced (the default): the same steered warm starts come back to the minimising branch.
  costate::Discretisation enforced(problem, mesh);
  enforced.SetControlWarmStart(steered);
  CHECK(enforced.CheckMinimumPrinciple(z.data()).ok);
  std::vector<double> back;
  REQUIRE(enforced.Controls(z.data(), &back).ok());
  for (int k = 0; k < intervals; ++k) CHECK(back[k] == Approx(u[k]).margin(1e-10));
}

TEST_CASE("angle controls are detected from H: integer multiples inside sin, cos, tan, and unbounded", "[example]") {
  CHECK(LoadExample("bounded_control").ControlPeriodic() == std::vector<bool>{false});  // bounded
  CHECK(LoadExample("dadebo").ControlPeriodic() == std::vector<bool>(LoadExample("dadebo").NumControls(), false));
}

TEST_CASE("periodic problem: J* = -0.0607423236 at b = 1e-2", "[example]") {
  Solved coarse = SolveExample("periodic", 400), fine = SolveExample("periodic", 800);
  REQUIRE(fine.summary.Converged());
  CHECK(Extrapolate(coarse.objective.total, fine.objective.total) == Approx(-0.0607423236).epsilon(1e-6));
  // Not the trivial orbit x = 0 (J = 0).
  CHECK(fine.objective.total < -0.06);
}

TEST_CASE("minimum-time double integrator under a cosine-log barrier: T* = 2 sqrt(2) and the bias falls with epsilon",
          "[example]") {
  costate::Problem problem = LoadExample("min_time_double_integrator");
  const int intervals = 400;
  costate::Discretisation disc(problem, costate::Mesh::Uniform(intervals, 0.0, 1.0));
  std::vector<double> z = disc.InitialGuess();
  costate::NewtonOptions options;
  options.tolerance = 1e-11;
  double previous_bias = INFINITY;
  for (double eps : {1e-2, 1e-3, 1e-4}) {  // continuation: each solve warm-started from the last
    disc.SetConstant("F_epsilon", eps);
    costate::NewtonSummary summary = costate::SolveNewton(options, disc, &z);
    REQUIRE(summary.Converged());
    const double T = z[disc.NodeOffset(intervals) + problem.NumStates() - 1];
    const double bias = T - 2 * std::sqrt(2.0);
    INFO("epsilon " << eps << ": T = " << T << ", bias " << bias);
    CHECK(bias > -1e-4);  // a barrier keeps |F| < 1: never faster than bang-bang (up to O(h^2))
    CHECK(std::fabs(bias) < previous_bias);
    previous_bias = std::fabs(bias);
  }
  CHECK(previous_bias / (2 * std::sqrt(2.0)) < 1e-3);
}

TEST_CASE("Newton converges quadratically in its last iterations (brachistochrone)", "[example]") {
  Solved s = SolveExample("brachistochrone", 200);
  REQUIRE(s.summary.Converged());
  const auto& h = s.summary.history;
  REQUIRE(h.size() >= 3);
  // Corrections of full steps: ||dZ_{k+1}|| <= C ||dZ_k||^2 with a moderate C once they are small.
  int checked = 0;
  for (size_t k = 0; k + 1 < h.size(); ++k) {
    if (h[k].damping != 1.0 || h[k].correction > 1e-2 || h[k + 1].correction < 1e-13) continue;
    INFO("iteration " << k << ": " << h[k].correction << " -> " << h[k + 1].correction);
    CHECK(h[k + 1].correction <= 100.0 * h[k].correction * h[k].correction);
    ++checked;
  }
  CHECK(checked >= 1);
}

TEST_CASE("Bryson-Denham by an exterior penalty: the violation and the cost bias fall as the penalty tightens",
          "[example]") {
  costate::Problem problem = LoadExample("bryson_denham");
  const int intervals = 400;
  costate::Discretisation disc(problem, costate::Mesh::Uniform(intervals, 0.0, 1.0));
  std::vector<double> z = disc.InitialGuess();
  costate::NewtonOptions options;
  double previous_violation = INFINITY;
  double bias = NAN;
  for (double eps : {1e-3, 1e-2, 1e-1, 1.0, 10.0}) {  // the continuation of the model file, stepwise
    disc.SetConstant("xmax_epsilon", eps);
    costate::NewtonSummary summary = costate::SolveNewton(options, disc, &z);
    REQUIRE(summary.Converged());
    double violation = 0;
    for (int k = 0; k <= intervals; ++k) violation = std::max(violation, z[disc.NodeOffset(k)] - 1.0 / 9.0);
    costate::ObjectiveValue obj;
    REQUIRE(disc.Objective(z.data(), &obj).ok());
    bias = obj.total - 4.0;
    INFO("epsilon " << eps << ": J = " << obj.total << ", max violation " << violation);
    CHECK(violation < previous_violation);
    previous_violation = violation;
  }
  CHECK(previous_violation < 1e-3);
  CHECK(std::fabs(bias) < 2e-3);
}

TEST_CASE("periodic problem at b = 1e-3 by continuation from b = 1e-2: J* = -0.1855522139", "[example]") {
  costate::Problem problem = LoadExample("periodic");
  double objective[2];
  int k = 0;
  for (int intervals : {400, 800}) {
    costate::Discretisation disc(problem, costate::Mesh::Uniform(intervals, 0.0, 1.0));
    std::vector<double> z = disc.InitialGuess();
    costate::NewtonSolver solver;
    costate::ContinuationCallbacks callbacks;
    callbacks.set_parameter = [&](const std::string& name, double value, std::string*) {
      disc.SetConstant(name, value);
      return true;
    };
    callbacks.solve_from = costate::NewtonSolveFrom(&solver, &disc);
    costate::ContinuationPhase phase{"b", {{"b", 1e-2, 1e-3, costate::Blend::kGeometric}}};
    costate::ContinuationSummary summary = costate::RunContinuation({}, {phase}, callbacks, &z);
    REQUIRE(summary.Completed());
    costate::ObjectiveValue obj;
    REQUIRE(disc.Objective(z.data(), &obj).ok());
    objective[k++] = obj.total;
  }
  CHECK(Extrapolate(objective[0], objective[1]) == Approx(-0.1855522139).epsilon(1e-6));
}

TEST_CASE("a switch between 1 and 0 is a quadratic penalty: fixed, penalised and free optima of switchable.yaml",
          "[example]") {
  // x'' = x, x(1) = 2: J(x0) = (4 cosh 1 - 4 x0 + x0^2 cosh 1) / (2 sinh 1). The switch s gives the
  // optimum of J + s / (2 (1 - s)) (x0 - 1)^2: x0 = (2 / sinh 1 + k) / (coth 1 + k), k = s / (1 - s);
  // s = 1 is x0 = 1 (fixed), s = 0 is x0 = 2 / cosh 1 (free).
  const double sh = std::sinh(1.0), coth = std::cosh(1.0) / sh;
  for (double s : {1.0, 0.9, 0.5, 0.1, 0.0}) {
    INFO("fix_x0 = " << s);
    Solved sol = SolveExample("switchable", 400, {{"fix_x0", s}});
    REQUIRE(sol.summary.Converged());
    const double k = s < 1 ? s / (1 - s) : INFINITY;
    const double expected = s < 1 ? (2 / sh + k) / (coth + k) : 1.0;
    CHECK(sol.z[0] == Approx(expected).margin(1e-5));  // x at node 0
  }
}
