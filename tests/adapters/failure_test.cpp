// Failure mapping: a solve that cannot converge gives our status with the
// backend's own code and name; a non-finite residual inside a KINSOL or Ceres callback is a
// recoverable error, not a crash; unrecoverable failures and exceptions of the system become
// statuses too.
#include <catch2/catch.hpp>

#include "adapter_test_support.hpp"

using costate::SolveStatus;
using costate::test::Backend;
using costate::test::FailingSystem;
using costate::test::ToySystem;

namespace {

std::vector<std::string> AvailableBackends() {
  std::vector<std::string> names;
  for (const std::string& name : {"newton", "kinsol", "ceres"}) {
    std::string reason;
    if (Backend(name)->Available(&reason)) names.push_back(name);
    else WARN(name << " skipped: " << reason);
  }
  return names;
}

}  // namespace

TEST_CASE("an iteration limit of 1 on the pendulum: IterationLimit with each backend's own code", "[adapter]") {
  const std::map<std::string, std::pair<int, std::string>> expected = {
      {"newton", {1, "IterationLimit"}}, {"kinsol", {-6, "KIN_MAXITER_REACHED"}}, {"ceres", {1, "NO_CONVERGENCE"}}};
  for (const std::string& name : AvailableBackends()) {
    INFO(name);
    auto disc = costate::test::MakeExample("pendulum_theta");
    std::vector<double> z = disc->InitialGuess();
    auto backend = Backend(name);
    std::string why;
    REQUIRE(backend->SetOption("max_iterations", "1", &why));
    costate::SolveResult r = backend->Solve(*disc, &z);
    INFO(r.BriefReport());
    CHECK(r.status == SolveStatus::kIterationLimit);
    CHECK(r.backend_code == expected.at(name).first);
    CHECK(r.backend_code_name == expected.at(name).second);
    CHECK(r.iterations <= 2);
    CHECK_FALSE(r.message.empty());
  }
}

TEST_CASE("a system without a root is not Converged, and Ceres' CONVERGENCE at a minimum of |F| is LocalMinimum", "[adapter]") {
  // F(u) = (u0^2 + 1, u1 - 1): |F| is smallest at u0 = 0, where F0 = 1 and dF0/du0 = 0.
  ToySystem system(
      2, [](const double* u, double* f) { f[0] = u[0] * u[0] + 1.0; f[1] = u[1] - 1.0; },
      [](const double* u, double* j) { j[0] = 2 * u[0]; j[1] = 0; j[2] = 0; j[3] = 1; });
  for (const std::string& name : AvailableBackends()) {
    INFO(name);
    std::vector<double> z = {0.7, 0.0};
    auto backend = Backend(name);
    // With the root-finding defaults Ceres creeps towards u0 = 0 until its iteration limit
    // (NO_CONVERGENCE, also not Converged); with Ceres' own default function tolerance it calls the
    // minimum CONVERGENCE, which is the case in point.
    std::string why;
    if (name == "ceres") REQUIRE(backend->SetOption("function_tolerance", "1e-6", &why));
    costate::SolveResult r = backend->Solve(system, &z);
    INFO(r.BriefReport());
    CHECK(r.status != SolveStatus::kConverged);
    CHECK_FALSE(r.backend_code_name.empty());
    if (name == "kinsol") CHECK(r.backend_code_name.rfind("KIN_", 0) == 0);
    if (name == "ceres") {
      CHECK(r.status == SolveStatus::kLocalMinimum);
      CHECK(r.backend_code_name == "CONVERGENCE");
      CHECK(r.message.find("not a root") != std::string::npos);
      // 1/2 (S_0 F_0)^2 at u0 = 0, with the row scaling S_0 = 1 / |dF0/du0| = 1 / 1.4 from the start.
      CHECK(r.Detail("final_cost") == Approx(0.5 / (1.4 * 1.4)).epsilon(1e-6));
    }
  }
}

TEST_CASE("a singular Jacobian at the start names the unknown (kinsol: KIN_LSETUP_FAIL from KLU)", "[adapter]") {
  // F(u) = (u0^2 - 1, u1 - 1) from u0 = 0: dF0/du0 = 0 there.
  ToySystem system(
      2, [](const double* u, double* f) { f[0] = u[0] * u[0] - 1.0; f[1] = u[1] - 1.0; },
      [](const double* u, double* j) { j[0] = 2 * u[0]; j[1] = 0; j[2] = 0; j[3] = 1; });
  for (const std::string& name : AvailableBackends()) {
    if (name == "ceres") continue;  // least squares: a zero column is a zero gradient, not a failure
    INFO(name);
    std::vector<double> z = {0.0, 0.0};
    costate::SolveResult r = Backend(name)->Solve(system, &z);
    INFO(r.BriefReport());
    CHECK(r.status == SolveStatus::kSingularJacobian);
    CHECK(r.message.find("u0") != std::string::npos);
    if (name == "kinsol") CHECK(r.backend_code_name == "KIN_LSETUP_FAIL");
  }
}

TEST_CASE("a NaN residual at trial points far from the start is recoverable: the backends step back and converge",
          "[adapter]") {
  // The atan root: the full Newton step from 1.9 overshoots to -3.1 (and full steps diverge), and
  // the wrapper answers NaN beyond |u| > 2.5, so every backend must shorten its step at least once.
  ToySystem atan_system(
      1, [](const double* u, double* f) { f[0] = std::atan(u[0]); },
      [](const double* u, double* j) { j[0] = 1.0 / (1.0 + u[0] * u[0]); });
  for (const std::string& name : AvailableBackends()) {
    INFO(name);
    FailingSystem system(&atan_system, FailingSystem::Mode::kNaNOutsideBall, {0.0}, 2.5);
    std::vector<double> z = {1.9};
    auto backend = Backend(name);
    costate::SolveResult r = backend->Solve(system, &z);
    INFO(r.BriefReport());
    CHECK(system.refused() >= 1);
    CHECK(r.status == SolveStatus::kConverged);
    CHECK(std::fabs(z[0]) < 1e-8);
  }
}

TEST_CASE("NaN trial points on the pendulum: recoverable inside KINSOL and Ceres callbacks, no crash", "[adapter]") {
  auto disc = costate::test::MakeExample("pendulum_theta");
  const std::vector<double> start = disc->InitialGuess();
  // NaN outside a ball around the start that contains the solution (found by newton) with a
  // margin: the first full steps of KINSOL and the first trust-region steps of Ceres leave it.
  std::vector<double> solution = start;
  REQUIRE(Backend("newton")->Solve(*disc, &solution).Converged());
  double distance = 0.0;
  for (size_t i = 0; i < start.size(); ++i) distance = std::max(distance, std::fabs(solution[i] - start[i]));
  for (const std::string& name : AvailableBackends()) {
    if (name == "newton") continue;
    INFO(name);
    auto d = costate::test::MakeExample("pendulum_theta");
    FailingSystem system(d.get(), FailingSystem::Mode::kNaNOutsideBall, start, 2.0 * distance);
    std::vector<double> z = start;
    auto backend = Backend(name);
    std::string why;
    // Ceres' default first trust region keeps its first steps inside the ball; a huge one makes the
    // first trial the Gauss-Newton (= Newton) step, which leaves it as KINSOL's does.
    if (name == "ceres") REQUIRE(backend->SetOption("initial_trust_region_radius", "1e16", &why));
    costate::SolveResult r = backend->Solve(system, &z);
    INFO(r.BriefReport() << "; refused " << system.refused() << " of " << system.residuals() << " residuals");
    CHECK(system.refused() >= 1);
    CHECK(r.status != SolveStatus::kInternalError);
    CHECK(r.status != SolveStatus::kNonFiniteResidual);  // the start is fine
    CHECK(r.Converged());  // both step back into the ball and find the root
    if (r.Converged()) CHECK(costate::test::MaxScaledDifference(z, solution) < 1e-6);
    for (double v : z) REQUIRE(std::isfinite(v));
  }
}

TEST_CASE("a non-finite residual at the start is NonFiniteResidual for every backend", "[adapter]") {
  ToySystem system(
      1, [](const double* u, double* f) { f[0] = std::log(u[0]); }, [](const double* u, double* j) { j[0] = 1.0 / u[0]; });
  for (const std::string& name : AvailableBackends()) {
    INFO(name);
    std::vector<double> z = {-1.0};
    costate::SolveResult r = Backend(name)->Solve(system, &z);
    INFO(r.BriefReport());
    CHECK(r.status == SolveStatus::kNonFiniteResidual);
    CHECK(r.message.find("f0") != std::string::npos);
  }
}

TEST_CASE("unrecoverable failures and exceptions of the system become EvaluationFailed", "[adapter]") {
  for (FailingSystem::Mode mode : {FailingSystem::Mode::kUnrecoverableAfter, FailingSystem::Mode::kThrowAfter}) {
    for (const std::string& name : AvailableBackends()) {
      INFO(name << (mode == FailingSystem::Mode::kThrowAfter ? " (throws)" : " (code -1)"));
      auto disc = costate::test::MakeExample("pendulum_theta");
      FailingSystem system(disc.get(), mode, {}, 0.0, 3);
      std::vector<double> z = disc->InitialGuess();
      costate::SolveResult r = Backend(name)->Solve(system, &z);
      INFO(r.BriefReport());
      CHECK(r.status == SolveStatus::kEvaluationFailed);
      CHECK(r.message.find(mode == FailingSystem::Mode::kThrowAfter ? "the test system throws" : "fails for good") !=
            std::string::npos);
      if (name == "kinsol") CHECK(r.backend_code_name == "KIN_SYSFUNC_FAIL");
      if (name == "ceres") CHECK(r.backend_code_name == "USER_FAILURE");
    }
  }
}

TEST_CASE("a result reports the backend's figures and the common scaled residual", "[adapter]") {
  auto disc = costate::test::MakeExample("brachistochrone");
  for (const std::string& name : AvailableBackends()) {
    INFO(name);
    std::vector<double> z = disc->InitialGuess();
    costate::SolveResult r = Backend(name)->Solve(*disc, &z);
    INFO(r.BriefReport());
    REQUIRE(r.Converged());
    CHECK(r.iterations >= 1);
    CHECK(r.residual_evaluations >= r.iterations);
    CHECK(r.jacobian_evaluations >= 1);
    CHECK(r.initial_scaled_residual > 1e-3);
    CHECK(r.final_scaled_residual < 1e-9);
    CHECK(r.timings.total >= r.timings.evaluation);
    CHECK_FALSE(r.report.empty());
    CHECK(r.BriefReport().rfind(name + ": Converged", 0) == 0);
    if (name == "ceres") {
      CHECK(r.Detail("final_cost") <= 1e-16 * r.Detail("initial_cost"));
      CHECK(r.Detail("cache_misses") == 0);  // the shared evaluation serves every residual block
    }
    if (name == "kinsol") CHECK(r.Detail("backtracks") >= 0);
  }
}
