// The registry and the option tables (backends by name, options by name, an unknown name
// is an error with the nearest valid ones).
#include <catch2/catch.hpp>

#include <algorithm>

#include "adapter_test_support.hpp"
#include "costate/ceres/ceres_backend.hpp"
#include "costate/kinsol/kinsol_backend.hpp"
#include "costate/newton/newton_backend.hpp"

using costate::test::Backend;

TEST_CASE("the registry lists newton (the default), kinsol and ceres in order", "[adapter]") {
  const std::vector<std::string> names = costate::BackendNames();
  REQUIRE(names.size() >= 3);
  CHECK(names[0] == "newton");
  CHECK(names[1] == "kinsol");
  CHECK(names[2] == "ceres");
  CHECK(std::string(costate::kDefaultBackend) == "newton");
  for (const costate::BackendInfo& info : costate::ListBackends()) {
    INFO(info.name << ": " << info.reason);
    CHECK_FALSE(info.description.empty());
    CHECK(info.available == info.reason.empty());
    auto b = Backend(info.name);
    CHECK(b->Name() == info.name);
  }
  std::string reason;
  CHECK(Backend("newton")->Available(&reason));
#ifdef COSTATE_HAVE_KINSOL
  CHECK(Backend("kinsol")->Available(&reason));
#endif
#ifdef COSTATE_HAVE_CERES
  CHECK(Backend("ceres")->Available(&reason));
#endif
}

TEST_CASE("an unknown solver name is an error naming the nearest ones", "[adapter]") {
  std::string why;
  CHECK(costate::MakeBackend("kinsl", &why) == nullptr);
  CHECK(why == "unknown solver 'kinsl' (did you mean 'kinsol'?)");
  CHECK(costate::MakeBackend("cres", &why) == nullptr);
  CHECK(why == "unknown solver 'cres' (did you mean 'ceres'?)");
  CHECK(costate::MakeBackend("fsolve", &why) == nullptr);
  CHECK(why.rfind("unknown solver 'fsolve' (known: newton, kinsol, ceres", 0) == 0);
}

TEST_CASE("a backend registered at run time is listed and made by name", "[adapter]") {
  CHECK_FALSE(costate::RegisterBackend("", [] { return std::unique_ptr<costate::SolverBackend>(); }));
  REQUIRE(costate::RegisterBackend("newton_copy", [] { return std::unique_ptr<costate::SolverBackend>(new costate::NewtonBackend()); }));
  const auto names = costate::BackendNames();
  CHECK(std::find(names.begin(), names.end(), "newton_copy") != names.end());
  CHECK(Backend("newton_copy")->Name() == std::string("newton"));
}

TEST_CASE("invalid backend options are clear errors with the suggestion (exact messages)", "[adapter]") {
  std::string why;
  auto kinsol = Backend("kinsol");
  CHECK_FALSE(kinsol->SetOption("max_iter", "10", &why));
  CHECK(why == "unknown option 'max_iter' of solver 'kinsol' (did you mean 'max_iterations'?)");
  CHECK_FALSE(kinsol->SetOption("iterations", "10", &why));
  CHECK(why == "unknown option 'iterations' of solver 'kinsol' (did you mean 'max_iterations'?)");
  CHECK_FALSE(kinsol->SetOption("tolerance", "1e-8", &why));
  CHECK(why == "unknown option 'tolerance' of solver 'kinsol' (did you mean 'function_tolerance' or 'step_tolerance'?)");
  CHECK_FALSE(kinsol->SetOption("globalisation", "armijo", &why));
  CHECK(why == "option 'globalisation' of solver 'kinsol' expects one of linesearch, none, got 'armijo'");
  CHECK_FALSE(kinsol->SetOption("globalisation", "linesarch", &why));
  CHECK(why == "option 'globalisation' of solver 'kinsol' expects one of linesearch, none, got 'linesarch' (did you mean 'linesearch'?)");
  CHECK_FALSE(kinsol->SetOption("max_iterations", "ten", &why));
  CHECK(why == "option 'max_iterations' of solver 'kinsol' expects an integer, got 'ten'");
  CHECK_FALSE(kinsol->SetOption("max_iterations", "0", &why));
  CHECK(why == "option 'max_iterations' of solver 'kinsol': max_iterations must be at least 1, got 0");
  CHECK(kinsol->OptionValues()[3] == std::make_pair(std::string("max_iterations"), std::string("200")));  // kept

  auto ceres = Backend("ceres");
  CHECK_FALSE(ceres->SetOption("linear_solver", "dense_schur", &why));
  CHECK(why == "option 'linear_solver' of solver 'ceres' expects one of sparse_normal_cholesky, dense_qr, got 'dense_schur'");
  CHECK_FALSE(ceres->SetOption("row_scaling", "yes", &why));
  CHECK(why == "option 'row_scaling' of solver 'ceres' expects one of row_norms, rows, one, got 'yes'");
  CHECK_FALSE(ceres->SetOption("function_tolerance", "-1", &why));
  CHECK(why == "option 'function_tolerance' of solver 'ceres': function_tolerance must be non-negative");
  CHECK_FALSE(ceres->SetOption("zzzzzzzzzzzzzzzzzzzzzzzz", "1", &why));
  CHECK(why.rfind("unknown option 'zzzzzzzzzzzzzzzzzzzzzzzz' of solver 'ceres' (known: max_iterations, ", 0) == 0);

  auto newton = Backend("newton");
  CHECK_FALSE(newton->SetOption("restricted", "maybe", &why));
  CHECK(why == "option 'restricted' of solver 'newton' expects true or false, got 'maybe'");
  CHECK_FALSE(newton->SetOption("tolerance", "1e-8x", &why));
  CHECK(why == "option 'tolerance' of solver 'newton' expects a number, got '1e-8x'");
}

TEST_CASE("options set by name reach the typed structs and read back exactly", "[adapter]") {
  std::string why;
  costate::KinsolBackend kinsol;
  REQUIRE(kinsol.SetOption("globalisation", "NONE", &why));  // choices are case-insensitive
  CHECK(kinsol.options().globalisation == costate::KinsolGlobalisation::kNone);
  REQUIRE(kinsol.SetOption("function_tolerance", "3.3e-14", &why));
  CHECK(kinsol.options().function_tolerance == 3.3e-14);
  REQUIRE(kinsol.SetOption("function_scaling", "one", &why));
  CHECK(kinsol.options().function_scaling == costate::KinsolFunctionScaling::kOne);

  costate::CeresBackend ceres;
  REQUIRE(ceres.SetOption("nonmonotonic_steps", "off", &why));
  CHECK_FALSE(ceres.options().nonmonotonic_steps);
  REQUIRE(ceres.SetOption("trust_region_strategy", "dogleg", &why));
  CHECK(ceres.options().trust_region_strategy == "dogleg");

  costate::NewtonBackend newton;
  REQUIRE(newton.SetOption("linear_solver", "umfpack", &why));
  CHECK(newton.options().linear_solver == costate::LinearSolverType::kUmfpack);
  REQUIRE(newton.SetOption("relaxation_measure", "scaledresidual", &why));
  CHECK(newton.options().relaxation_measure == costate::RelaxationMeasure::kScaledResidual);
  REQUIRE(newton.SetOption("tolerance", "0.1", &why));

  // Every value reads back as a string that sets exactly the same value (summary.json's "options").
  for (costate::SolverBackend* b : {static_cast<costate::SolverBackend*>(&kinsol), static_cast<costate::SolverBackend*>(&ceres),
                                    static_cast<costate::SolverBackend*>(&newton)}) {
    const auto before = b->OptionValues();
    for (const auto& [name, value] : before) {
      INFO(b->Name() << " " << name << " = " << value);
      CHECK(b->SetOption(name, value, &why));
    }
    CHECK(b->OptionValues() == before);
  }
  CHECK(newton.options().tolerance == 0.1);
}

TEST_CASE("every KINSOL flag of kinsol.h maps to a status, the failures never to Converged", "[adapter]") {
  const std::vector<int>& flags = costate::KinsolFlags();
  CHECK(flags.size() == 21);
  for (int flag : flags) {
    const std::string name = costate::KinsolFlagName(flag);
    INFO(flag << " " << name);
    CHECK(name.rfind("KIN_", 0) == 0);
    CHECK(name != "KIN_UNKNOWN_FLAG");
    const costate::SolveStatus status = costate::KinsolFlagToStatus(flag);
    if (flag < 0) CHECK(status != costate::SolveStatus::kConverged);
  }
  CHECK(costate::KinsolFlagToStatus(-6) == costate::SolveStatus::kIterationLimit);
  CHECK(costate::KinsolFlagToStatus(-7) == costate::SolveStatus::kDiverging);
  CHECK(costate::KinsolFlagToStatus(-14) == costate::SolveStatus::kNonFiniteResidual);
  CHECK(costate::KinsolFlagToStatus(12345) == costate::SolveStatus::kInternalError);
  CHECK(std::string(costate::KinsolFlagName(12345)) == "KIN_UNKNOWN_FLAG");

  const char* names[] = {"CONVERGENCE", "NO_CONVERGENCE", "FAILURE", "USER_SUCCESS", "USER_FAILURE"};
  for (int t = 0; t < 5; ++t) CHECK(std::string(costate::CeresTerminationName(t)) == names[t]);
  CHECK(costate::CeresTerminationToStatus(1) == costate::SolveStatus::kIterationLimit);
  CHECK(costate::CeresTerminationToStatus(4) == costate::SolveStatus::kEvaluationFailed);
}

TEST_CASE("SolveStatus names round-trip", "[adapter]") {
  for (const char* name : {"Converged", "IterationLimit", "NoProgress", "Diverging", "LocalMinimum", "SingularJacobian",
                           "NonFiniteResidual", "EvaluationFailed", "LinearSolverFailed", "InvalidInput", "Interrupted",
                           "Unavailable", "InternalError"}) {
    costate::SolveStatus s;
    REQUIRE(costate::FromString(name, &s));
    CHECK(std::string(costate::ToString(s)) == name);
    CHECK(std::string(costate::Describe(s)).size() > 10);
  }
  costate::SolveStatus s;
  CHECK_FALSE(costate::FromString("Convergd", &s));
}
