// The cross-backend conformance suite, one test run against every backend: every available backend solves every
// example from the model's own guess (through the model's continuation when it has one); newton and
// kinsol agree on every nodal value to 1e-8 and ceres to 1e-6 (relative, scaled by max(1, |z|)),
// and all match the known optimum of the example's header comment within the discretisation error
// of the file's mesh (method.md section 3: O(h^2)).
#include <catch2/catch.hpp>

#include <map>

#include "adapter_test_support.hpp"
#include "costate/newton/newton_backend.hpp"

namespace {

using costate::test::MakeExample;

struct Case {
  const char* model;
  double reference;        // from the model file's header comment
  bool final_time;         // the reference is the free final time, not the objective
  double reference_tolerance;  // relative; the discretisation error at the file's mesh, with margin
};

// Agreement with newton demanded of each backend; a backend registered later (e.g. a direct method)
// is not in this table and is skipped: it solves another problem.
const std::map<std::string, double> kAgreement = {{"kinsol", 1e-8}, {"ceres", 1e-6}};

void RunConformance(const Case& c) {
  INFO("model " << c.model);
  const auto phases = costate::test::FilePhases(c.model);

  // The default solver first: it defines the solution the others must reproduce.
  std::unique_ptr<costate::Discretisation> disc = MakeExample(c.model);
  std::vector<double> z_newton = disc->InitialGuess();
  costate::NewtonBackend newton;
  newton.options().tolerance = 1e-11;
  bool completed = false;
  costate::SolveResult r = costate::test::SolveWithContinuation(newton, *disc, phases, &z_newton, &completed);
  INFO("newton: " << r.BriefReport());
  REQUIRE(completed);
  REQUIRE(r.status == costate::SolveStatus::kConverged);
  CHECK(r.backend_code_name == "Converged");
  CHECK(r.final_scaled_residual < 1e-12);

  auto check_reference = [&](const std::vector<double>& z, costate::Discretisation& d) {
    double value = 0.0;
    if (c.final_time) {
      value = z[d.NodeOffset(d.NumIntervals()) + d.GetProblem().NumStates() - 1];
    } else {
      costate::ObjectiveValue objective;
      REQUIRE(d.Objective(z.data(), &objective).ok());
      value = objective.total;
    }
    INFO("value " << value << ", reference " << c.reference);
    CHECK(std::fabs(value - c.reference) <= c.reference_tolerance * std::fabs(c.reference));
  };
  check_reference(z_newton, *disc);

  for (const std::string& name : costate::BackendNames()) {
    if (name == "newton") continue;
    auto tolerance = kAgreement.find(name);
    if (tolerance == kAgreement.end()) continue;
    std::unique_ptr<costate::SolverBackend> backend = costate::test::Backend(name);
    std::string reason;
    if (!backend->Available(&reason)) {
      WARN("backend " << name << " skipped: " << reason);
      continue;
    }
    INFO("backend " << name);
    // A fresh discretisation: the same start (and the same control warm starts) as newton had.
    std::unique_ptr<costate::Discretisation> d = MakeExample(c.model);
    std::vector<double> z = d->InitialGuess();
    costate::SolveResult result = costate::test::SolveWithContinuation(*backend, *d, phases, &z, &completed);
    INFO(result.BriefReport());
    REQUIRE(completed);
    REQUIRE(result.status == costate::SolveStatus::kConverged);
    CHECK(result.backend == name);
    CHECK_FALSE(result.backend_code_name.empty());
    int where = -1;
    const double difference = costate::test::MaxScaledDifference(z, z_newton, &where);
    INFO("largest difference " << difference << " at " << (where >= 0 ? d->UnknownName(where) : std::string("-")));
    CHECK(difference <= tolerance->second);
    check_reference(z, *d);
  }
}

}  // namespace

TEST_CASE("conformance: dadebo, J* = 2 tanh(1/2)", "[adapter]") {
  RunConformance({"dadebo", 2 * std::tanh(0.5), false, 1e-4});
}
TEST_CASE("conformance: hager, J* = tanh(1)", "[adapter]") { RunConformance({"hager", std::tanh(1.0), false, 1e-4}); }
TEST_CASE("conformance: lqr_scalar, J* = 135.33407496", "[adapter]") {
  RunConformance({"lqr_scalar", 135.33407496, false, 1e-4});
}
TEST_CASE("conformance: oscillator, J* = 0.0598424760", "[adapter]") {
  RunConformance({"oscillator", 0.0598424760, false, 2e-3});  // 20 time units on 400 intervals
}
TEST_CASE("conformance: brachistochrone, T* = 1.29313618705", "[adapter]") {
  RunConformance({"brachistochrone", 1.29313618705, true, 1e-4});
}
TEST_CASE("conformance: periodic (cyclic), J* = -0.0607423236", "[adapter]") {
  RunConformance({"periodic", -0.0607423236, false, 1e-3});
}
TEST_CASE("conformance: bryson_denham through its continuation, J* = 4", "[adapter]") {
  RunConformance({"bryson_denham", 4.0, false, 1e-3});  // exterior penalty at epsilon = 10
}
TEST_CASE("conformance: min_time_double_integrator through its continuation, T* = 2 sqrt(2)", "[adapter]") {
  RunConformance({"min_time_double_integrator", 2 * std::sqrt(2.0), true, 1e-4});  // barrier at epsilon = 1e-5
}
TEST_CASE("conformance: pendulum_theta, J = 4.78351876", "[adapter]") {
  RunConformance({"pendulum_theta", 4.78351876, false, 1e-3});
}
