// [newton] The affine-invariant damped Newton (method.md section 6) on systems with known behaviour.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "costate/newton/newton_solver.hpp"
#include "test_systems.hpp"

using costate::EvalStatus;
using costate::NewtonOptions;
using costate::NewtonSolver;
using costate::NewtonStatus;
using costate::NewtonSummary;
using costate::testing::ArctanSystem;
using costate::testing::BratuExact;
using costate::testing::BratuSystem;
using costate::testing::DenseSystem;
using costate::testing::ScaledSystem;

namespace {

// x^2 + y^2 = 4, exp(x) + y = 1: roots near (-1.8163, 0.8374) and (1.0042, -1.7296).
DenseSystem CircleExponential() {
  return DenseSystem(
      2,
      [](const double* z, double* f) {
        f[0] = z[0] * z[0] + z[1] * z[1] - 4.0;
        f[1] = std::exp(z[0]) + z[1] - 1.0;
        return EvalStatus{};
      },
      [](const double* z, double* j) {
        j[0] = 2.0 * z[0];
        j[1] = 2.0 * z[1];
        j[2] = std::exp(z[0]);
        j[3] = 1.0;
      });
}

// Constant dense non-singular, non-diagonal matrix for the affine invariance test (row-major).
std::vector<double> MixingMatrix(int n) {
  std::vector<double> s(n * n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) s[i * n + j] = (i == j ? 3.0 : 0.0) + std::cos(1.0 + 3.0 * i + 7.0 * j);
  }
  return s;
}

double MaxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

}  // namespace

TEST_CASE("Newton status and relaxation measure round-trip through strings", "[newton]") {
  for (NewtonStatus s : {NewtonStatus::kConverged, NewtonStatus::kIterationLimit, NewtonStatus::kDampingTooSmall,
                         NewtonStatus::kSingularJacobian, NewtonStatus::kNonFiniteResidual,
                         NewtonStatus::kEvaluationFailed, NewtonStatus::kLinearSolverFailed,
                         NewtonStatus::kInvalidInput, NewtonStatus::kInterrupted}) {
    NewtonStatus back = NewtonStatus::kConverged;
    REQUIRE(costate::FromString(costate::ToString(s), &back));
    CHECK(back == s);
    CHECK(std::string(costate::Describe(s)).size() > 10);
  }
  NewtonStatus status = NewtonStatus::kConverged;
  CHECK(costate::FromString("dampingtoosmall", &status));
  CHECK(status == NewtonStatus::kDampingTooSmall);
  CHECK_FALSE(costate::FromString("Diverged", &status));
  CHECK(std::string(costate::ToString(NewtonStatus::kSingularJacobian)) == "SingularJacobian");

  costate::RelaxationMeasure measure = costate::RelaxationMeasure::kScaledResidual;
  REQUIRE(costate::FromString("ScaledCorrection", &measure));
  CHECK(measure == costate::RelaxationMeasure::kScaledCorrection);
}

TEST_CASE("options validation names the option and its value", "[newton]") {
  NewtonOptions options;
  std::string why;
  CHECK(options.IsValid(&why));

  options.tolerance = -1.0;
  REQUIRE_FALSE(options.IsValid(&why));
  CHECK(why == "NewtonOptions::tolerance must be positive, got -1");

  options = NewtonOptions();
  options.relaxed_acceptance = 0.5;
  REQUIRE_FALSE(options.IsValid(&why));
  CHECK(why == "NewtonOptions::relaxed_acceptance must be at least 1, got 0.5");

  options = NewtonOptions();
  options.initial_damping = 0.0;
  REQUIRE_FALSE(options.IsValid(&why));
  CHECK(why == "NewtonOptions::initial_damping must be in [lambda_min, 1], got 0");

  options = NewtonOptions();
  options.linear_solver_options.refactor_quality_ratio = 2.0;
  REQUIRE_FALSE(options.IsValid(&why));
  CHECK(why == "LinearSolverOptions::refactor_quality_ratio must be in [0, 1], got 2");

  // Solve refuses invalid options with the same message and leaves z alone.
  options = NewtonOptions();
  options.tolerance = -1.0;
  BratuSystem bratu(9, 1.0);
  std::vector<double> z(9, 0.25);
  NewtonSummary summary = costate::SolveNewton(options, bratu, &z);
  CHECK(summary.status == NewtonStatus::kInvalidInput);
  CHECK(summary.message == "NewtonOptions::tolerance must be positive, got -1");
  CHECK(z == std::vector<double>(9, 0.25));
}

TEST_CASE("a small algebraic system converges to its known root", "[newton]") {
  DenseSystem system = CircleExponential();
  std::vector<double> z = {1.0, -1.0};
  NewtonSummary summary = costate::SolveNewton(NewtonOptions(), system, &z);
  INFO(summary.FullReport());
  REQUIRE(summary.Converged());
  std::vector<double> f(2);
  system.Residual(z.data(), f.data());
  CHECK(MaxAbs(f) < 1e-13);
  CHECK(z[0] == Approx(1.0041687384).epsilon(1e-9));
  CHECK(z[1] == Approx(-1.7296372870).epsilon(1e-9));
  CHECK(summary.iterations <= 6);
  CHECK(summary.final_scaled_correction <= 1e-10);
  CHECK(summary.final_scaled_residual < 1e-13);
  CHECK(summary.jacobian_evaluations == static_cast<int>(summary.history.size()));
}

TEST_CASE("discrete Bratu converges to the midpoint-rule solution with second-order error", "[newton]") {
  // u'' + exp(u) = 0; n odd so that x = 1/2 is a node.
  double error[2];
  int k = 0;
  for (int n : {49, 99}) {
    BratuSystem bratu(n, 1.0);
    std::vector<double> u;
    NewtonSummary summary = costate::SolveNewton(NewtonOptions(), bratu, &u);
    INFO(summary.FullReport());
    REQUIRE(summary.Converged());
    CHECK(summary.iterations <= 4);
    std::vector<double> f(n);
    bratu.Residual(u.data(), f.data());
    CHECK(MaxAbs(f) < 1e-9);  // F has the scale 1/h^2 ~ 1e4
    error[k++] = std::fabs(u[n / 2] - BratuExact(1.0, 0.5));
  }
  CHECK(error[0] < 1e-4);
  CHECK(error[0] / error[1] == Approx(4.0).epsilon(0.05));  // O(h^2)
}

TEST_CASE("the last iterations converge quadratically", "[newton]") {
  BratuSystem bratu(60, 3.0);
  NewtonOptions options;
  options.tolerance = 1e-12;
  std::vector<double> u;
  NewtonSummary summary = costate::SolveNewton(options, bratu, &u);
  INFO(summary.FullReport());
  REQUIRE(summary.Converged());
  // Corrections ||dZ^k|| and, after the last step, ||dZbar||, the first-order estimate of the next.
  std::vector<double> d;
  for (const auto& r : summary.history) d.push_back(r.correction);
  d.push_back(summary.history.back().simplified_correction);
  int checked = 0;
  for (size_t k = 0; k + 1 < d.size(); ++k) {
    if (d[k] > 1e-2 || d[k + 1] < 1e-14) continue;  // outside the local regime, or at rounding level
    CAPTURE(k, d[k], d[k + 1]);
    CHECK(summary.history[k].damping == 1.0);
    CHECK(d[k + 1] / (d[k] * d[k]) < 1.0);                       // ||dZ_{k+1}|| <= c ||dZ_k||^2
    CHECK(std::log(d[k + 1]) / std::log(d[k]) == Approx(2.0).margin(0.3));  // exponent ~ 2
    ++checked;
  }
  CHECK(checked >= 2);
}

TEST_CASE("a far start needs damping and still converges", "[newton]") {
  // atan: undamped Newton from |z - 1| > 1.39 diverges or cycles.
  ArctanSystem system(10);
  std::vector<double> z(10, 20.0);
  NewtonSummary summary = costate::SolveNewton(NewtonOptions(), system, &z);
  INFO(summary.FullReport());
  REQUIRE(summary.Converged());
  for (double zi : z) CHECK(zi == Approx(1.0).margin(1e-10));
  double smallest = 1.0;
  for (const auto& r : summary.history) smallest = std::min(smallest, r.damping);
  CHECK(smallest < 1.0);
  CHECK(summary.history.back().damping == 1.0);
  // Far away the relaxed test (C = 10) accepted a step the strict test would have refused;
  // near the solution C = 1.
  CHECK(summary.history.front().acceptance_factor == 10.0);
  CHECK(summary.history.front().relaxed);
  CHECK(summary.history.front().contraction > 1.0);
  CHECK(summary.history.back().acceptance_factor == 1.0);
}

TEST_CASE("the larger-step retry never repeats a rejected step: it bisects in log lambda", "[newton]") {
  // 40 linear unknowns and one with a steep exponential wall short of the full Newton step (root
  // near 3.08, the step from 0 goes to 5): the non-linearity sits in one unknown, as a barrier at
  // one mesh point does. The full step fails; 0.1 passes with a large mu' that proposes 1 again.
  const int n = 41;
  auto solve = [n](bool bracket, std::string* log_text) {
    DenseSystem system(
        n,
        [n](const double* z, double* f) {
          for (int i = 0; i + 1 < n; ++i) f[i] = z[i] - 1.0 - 0.01 * z[n - 1];
          f[n - 1] = z[n - 1] - 5.0 + std::exp(20.0 * (z[n - 1] - 3.0));
          return EvalStatus{};
        },
        [n](const double* z, double* j) {
          std::fill(j, j + n * n, 0.0);
          for (int i = 0; i + 1 < n; ++i) {
            j[i * n + i] = 1.0;
            j[i * n + n - 1] = -0.01;
          }
          j[(n - 1) * n + n - 1] = 1.0 + 20.0 * std::exp(20.0 * (z[n - 1] - 3.0));
        });
    system.thresholds_.assign(n, 1.0);
    NewtonOptions options;
    options.bracket_damping = bracket;
    options.print_level = 2;
    std::ostringstream log;
    options.log = &log;
    std::vector<double> z(n, 0.0);
    NewtonSummary summary = costate::SolveNewton(options, system, &z);
    *log_text = log.str();
    CHECK(z[n - 1] - 5.0 + std::exp(20.0 * (z[n - 1] - 3.0)) == Approx(0.0).margin(1e-9));
    return summary;
  };
  // True when some trial of an iteration is at least as long as a step rejected before it.
  auto repeats_a_rejected_step = [](const std::string& log_text) {
    std::istringstream lines(log_text);
    std::string line;
    double shortest_rejected = 2.0;
    bool repeats = false;
    while (std::getline(lines, line)) {
      if (line.find("trial lambda") == std::string::npos) {
        shortest_rejected = 2.0;  // an iteration row (or the header): a new iteration begins
        continue;
      }
      const double lambda = std::stod(line.substr(line.find("lambda") + 6));
      repeats = repeats || lambda >= shortest_rejected;
      if (line.find("rejected") != std::string::npos) shortest_rejected = std::min(shortest_rejected, lambda);
    }
    return repeats;
  };
  std::string with_log, without_log;
  NewtonSummary with = solve(true, &with_log);
  NewtonSummary without = solve(false, &without_log);
  INFO("with bracket_damping:\n" << with_log << "\nwithout:\n" << without_log);
  REQUIRE(with.Converged());
  REQUIRE(without.Converged());
  CHECK(repeats_a_rejected_step(without_log));  // the scenario exercises the retry
  CHECK_FALSE(repeats_a_rejected_step(with_log));
  CHECK(with.iterations <= without.iterations);
  CHECK(with.residual_evaluations < without.residual_evaluations);
}

TEST_CASE("a cautious first damping is raised by the larger-step retry", "[newton]") {
  BratuSystem bratu(30, 2.0);
  NewtonOptions options;
  options.initial_damping = 0.01;  // Deuflhard's choice for highly nonlinear problems
  options.print_level = 2;
  std::ostringstream log;
  options.log = &log;
  std::vector<double> u;
  NewtonSummary summary = costate::SolveNewton(options, bratu, &u);
  INFO(log.str());
  REQUIRE(summary.Converged());
  CHECK(summary.history[0].predicted_damping == 0.01);
  CHECK(summary.larger_step_retries >= 1);
  CHECK(summary.history[0].damping > 0.04);  // mu' >= 4 lambda triggered the retry
  CHECK(summary.history[0].trials == 2);
  CHECK_THAT(log.str(), Catch::Contains("accepted, retry larger"));
  NewtonSummary plain = costate::SolveNewton(NewtonOptions(), bratu, &u);
  CHECK(plain.Converged());
}

TEST_CASE("the relaxed-step limit breaks the atan Newton cycle", "[newton]") {
  // Without the safeguard C = 10 accepts the 2-cycle z -> 2 - z (theta = 1) forever.
  ArctanSystem system(10);
  NewtonOptions options;
  options.max_iterations = 60;
  options.relaxed_step_limit = std::numeric_limits<int>::max();
  std::vector<double> z(10, 20.0);
  NewtonSummary cycling = costate::SolveNewton(options, system, &z);
  CHECK(cycling.status == NewtonStatus::kIterationLimit);
  CHECK_THAT(cycling.message, Catch::Contains("no convergence in 60 iterations"));
  CHECK(cycling.history.back().relaxed);

  options.relaxed_step_limit = 5;
  z.assign(10, 20.0);
  NewtonSummary safe = costate::SolveNewton(options, system, &z);
  CHECK(safe.Converged());
  int longest_run = 0, run = 0;
  for (const auto& r : safe.history) {
    run = r.relaxed ? run + 1 : 0;
    longest_run = std::max(longest_run, run);
  }
  CHECK(longest_run <= 5);
}

TEST_CASE("iterates are invariant under F -> S F for a constant non-singular S", "[newton]") {
  // The error-oriented method decides on J^{-1} F only, so S cancels (method.md section 6).
  ArctanSystem base(12);
  ScaledSystem scaled(&base, MixingMatrix(12));
  NewtonOptions options;
  options.record_iterates = true;
  SECTION("default options (relaxed regime chosen on the correction)") {
    CHECK(options.relaxation_measure == costate::RelaxationMeasure::kScaledCorrection);
  }
  SECTION("strict test everywhere (C = 1)") { options.relaxed_acceptance = 1.0; }

  std::vector<double> z1(12, 20.0), z2(12, 20.0);
  for (int i = 0; i < 12; ++i) z1[i] = z2[i] = 20.0 - i;  // not all equal
  NewtonSummary a = costate::SolveNewton(options, base, &z1);
  NewtonSummary b = costate::SolveNewton(options, scaled, &z2);
  INFO(a.FullReport() << "\n" << b.FullReport());
  REQUIRE(a.Converged());
  REQUIRE(b.Converged());
  REQUIRE(a.history.size() == b.history.size());
  REQUIRE(a.iterates.size() == b.iterates.size());
  bool damped = false;
  for (size_t k = 0; k < a.history.size(); ++k) {
    CAPTURE(k);
    CHECK(a.history[k].damping == Approx(b.history[k].damping).epsilon(1e-9));
    CHECK(a.history[k].trials == b.history[k].trials);
    CHECK(a.history[k].correction == Approx(b.history[k].correction).epsilon(1e-8));
    damped = damped || a.history[k].damping < 1.0;
  }
  CHECK(damped);  // the comparison covers damped steps
  for (size_t k = 0; k < a.iterates.size(); ++k) {
    for (int i = 0; i < 12; ++i) {
      CAPTURE(k, i);
      CHECK(a.iterates[k][i] == Approx(b.iterates[k][i]).epsilon(1e-9).margin(1e-12));
    }
  }
}

TEST_CASE("row scaling leaves the residual-measured variant invariant too", "[newton]") {
  // The scaled residual divides each row by its Jacobian row maximum, so a diagonal S cancels.
  ArctanSystem base(8);
  std::vector<double> s(64, 0.0);
  for (int i = 0; i < 8; ++i) s[i * 8 + i] = std::pow(10.0, i - 4);
  ScaledSystem scaled(&base, s);
  NewtonOptions options;
  options.relaxation_measure = costate::RelaxationMeasure::kScaledResidual;
  options.record_iterates = true;
  std::vector<double> z1(8, 20.0), z2(8, 20.0);
  NewtonSummary a = costate::SolveNewton(options, base, &z1);
  NewtonSummary b = costate::SolveNewton(options, scaled, &z2);
  REQUIRE(a.Converged());
  REQUIRE(b.Converged());
  REQUIRE(a.history.size() == b.history.size());
  for (size_t k = 0; k < a.history.size(); ++k) {
    CHECK(a.history[k].damping == Approx(b.history[k].damping).epsilon(1e-9));
    CHECK(a.history[k].scaled_residual == Approx(b.history[k].scaled_residual).epsilon(1e-9));
  }
}

TEST_CASE("corrections that stagnate at the round-off level end converged, and say so", "[newton]") {
  // f = z - 1 plus a deterministic "rounding noise" of 1e-10 that the Jacobian does not see: near
  // the root every correction is noise of that size, ten times the tolerance, and no damping
  // passes the monotonicity test reliably.
  DenseSystem noisy(
      1,
      [](const double* z, double* f) {
        f[0] = z[0] - 1.0 + 1e-10 * std::sin(1e13 * z[0]);
        return EvalStatus{};
      },
      [](const double*, double* j) { j[0] = 1.0; });
  NewtonOptions options;
  options.tolerance = 1e-11;
  std::vector<double> z = {3.0};
  NewtonSummary summary = costate::SolveNewton(options, noisy, &z);
  INFO(summary.FullReport());
  REQUIRE(summary.Converged());
  CHECK(summary.message.find("stagnates at the round-off level (tolerance 1e-11, accepted below 100 times it)") !=
        std::string::npos);
  CHECK(std::fabs(z[0] - 1.0) < 1e-9);

  SECTION("roundoff_factor = 0 refuses such an end") {
    options.roundoff_factor = 0.0;
    z = {3.0};
    NewtonSummary strict = costate::SolveNewton(options, noisy, &z);
    INFO(strict.FullReport());
    CHECK_FALSE(strict.Converged());
  }
}

TEST_CASE("a system without a root fails with DampingTooSmall or IterationLimit", "[newton]") {
  DenseSystem no_root(
      1,
      [](const double* z, double* f) {
        f[0] = z[0] * z[0] + 1.0;
        return EvalStatus{};
      },
      [](const double* z, double* j) { j[0] = 2.0 * z[0]; });
  const double start = GENERATE(0.7, 3.0, -11.0);
  CAPTURE(start);
  std::vector<double> z = {start};
  NewtonSummary summary = costate::SolveNewton(NewtonOptions(), no_root, &z);
  INFO(summary.FullReport());
  CHECK((summary.status == NewtonStatus::kDampingTooSmall || summary.status == NewtonStatus::kIterationLimit));
  CHECK_FALSE(summary.message.empty());
  CHECK(std::isfinite(z[0]));
}

TEST_CASE("a residual that is not finite at the start is reported with the equation", "[newton]") {
  SECTION("the system flags it (recoverable code) with its own message") {
    DenseSystem system(
        2,
        [](const double*, double* f) {
          f[0] = f[1] = 0.0;
          return EvalStatus{1, "dynamics of x1 is NaN at mesh point 3 (t = 0.3)"};
        },
        [](const double*, double* j) { j[0] = j[3] = 1.0; j[1] = j[2] = 0.0; });
    std::vector<double> z = {1.0, 2.0};
    NewtonSummary summary = costate::SolveNewton(NewtonOptions(), system, &z);
    CHECK(summary.status == NewtonStatus::kNonFiniteResidual);
    CHECK_THAT(summary.message, Catch::Contains("dynamics of x1 is NaN at mesh point 3 (t = 0.3)"));
    CHECK(z == std::vector<double>({1.0, 2.0}));
  }
  SECTION("the system returns NaN silently: the solver names the equation") {
    BratuSystem bratu(20, 1.0);
    std::vector<double> u(20, 0.0);
    u[6] = 1000.0;  // exp overflows in equation 7
    NewtonSummary summary = costate::SolveNewton(NewtonOptions(), bratu, &u);
    CHECK(summary.status == NewtonStatus::kNonFiniteResidual);
    CHECK_THAT(summary.message, Catch::Contains("Bratu equation at node 7"));
    CHECK_THAT(summary.message, Catch::Contains("inf"));
  }
  SECTION("an unrecoverable code is an evaluation failure") {
    DenseSystem system(
        1, [](const double*, double*) { return EvalStatus{-2, "plugin lost its data table"}; },
        [](const double*, double* j) { j[0] = 1.0; });
    std::vector<double> z = {0.0};
    NewtonSummary summary = costate::SolveNewton(NewtonOptions(), system, &z);
    CHECK(summary.status == NewtonStatus::kEvaluationFailed);
    CHECK_THAT(summary.message, Catch::Contains("plugin lost its data table"));
  }
}

TEST_CASE("a singular Jacobian names the unknown of the singular column", "[newton]") {
  // x2 appears in no equation with a non-zero derivative.
  DenseSystem system(
      3,
      [](const double* z, double* f) {
        f[0] = z[0] + z[1] - 3.0;
        f[1] = z[0] - z[1] + 1.0;
        f[2] = z[0] * z[0] - 1.0;
        return EvalStatus{};
      },
      [](const double* z, double* j) {
        const double dense[9] = {1.0, 1.0, 0.0, 1.0, -1.0, 0.0, 2.0 * z[0], 0.0, 0.0};
        std::copy(dense, dense + 9, j);
      });
  const costate::LinearSolverType type =
      GENERATE(costate::LinearSolverType::kKlu, costate::LinearSolverType::kUmfpack);
  NewtonOptions options;
  options.linear_solver = type;
  std::vector<double> z = {0.5, 0.5, 0.5};
  NewtonSummary summary = costate::SolveNewton(options, system, &z);
  CHECK(summary.status == NewtonStatus::kSingularJacobian);
  CHECK_THAT(summary.message, Catch::Contains("no pivot for x2 (column 2)"));
  CHECK(summary.iterations == 0);
}

TEST_CASE("an evaluation failure at a trial point halves the damping", "[newton]") {
  // log(x) = log(2) from x = 10: the full Newton step lands at x < 0, outside the domain.
  int failures = 0;
  DenseSystem system(
      1,
      [&failures](const double* z, double* f) {
        if (z[0] <= 0.0) {
          ++failures;
          return EvalStatus{1, "log of non-positive x0"};
        }
        f[0] = std::log(z[0]) - std::log(2.0);
        return EvalStatus{};
      },
      [](const double* z, double* j) { j[0] = 1.0 / z[0]; });
  std::vector<double> z = {10.0};
  NewtonSummary summary = costate::SolveNewton(NewtonOptions(), system, &z);
  INFO(summary.FullReport());
  REQUIRE(summary.Converged());
  CHECK(z[0] == Approx(2.0).epsilon(1e-12));
  CHECK(failures == 1);
  CHECK(summary.rejected_trials >= 1);
  CHECK(summary.history[0].trials == 2);
  CHECK(summary.history[0].damping == 0.5);
}

TEST_CASE("an unrecoverable failure at a trial point stops at the last accepted iterate", "[newton]") {
  DenseSystem system(
      1,
      [](const double* z, double* f) {
        if (z[0] < 5.0) return EvalStatus{-1, "table lookup out of range"};
        f[0] = z[0] - 4.0;  // root outside the domain
        return EvalStatus{};
      },
      [](const double*, double* j) { j[0] = 1.0; });
  std::vector<double> z = {7.0};
  NewtonSummary summary = costate::SolveNewton(NewtonOptions(), system, &z);
  CHECK(summary.status == NewtonStatus::kEvaluationFailed);
  CHECK_THAT(summary.message, Catch::Contains("table lookup out of range"));
  CHECK(z[0] == 7.0);
}

TEST_CASE("the last iterate is always left in Z", "[newton]") {
  BratuSystem bratu(30, 3.5);
  NewtonOptions options;
  options.max_iterations = 2;
  options.record_iterates = true;
  std::vector<double> u;
  NewtonSummary summary = costate::SolveNewton(options, bratu, &u);
  CHECK(summary.status == NewtonStatus::kIterationLimit);
  CHECK(summary.iterations == 2);
  REQUIRE(summary.iterates.size() == 3);
  CHECK(u == summary.iterates.back());
  CHECK(MaxAbs(u) > 0.1);
}

TEST_CASE("the iteration callback can interrupt", "[newton]") {
  BratuSystem bratu(30, 3.5);
  NewtonOptions options;
  int calls = 0;
  options.iteration_callback = [&calls](const costate::NewtonIterationRecord& r) {
    ++calls;
    return r.iteration < 1;
  };
  std::vector<double> u;
  NewtonSummary summary = costate::SolveNewton(options, bratu, &u);
  CHECK(summary.status == NewtonStatus::kInterrupted);
  CHECK(summary.iterations == 2);
  CHECK(calls == 2);

  options.iteration_callback = [](const costate::NewtonIterationRecord&) -> bool {
    throw std::runtime_error("user pressed Ctrl-C");
  };
  u.clear();
  summary = costate::SolveNewton(options, bratu, &u);
  CHECK(summary.status == NewtonStatus::kInterrupted);
  CHECK_THAT(summary.message, Catch::Contains("user pressed Ctrl-C"));
}

TEST_CASE("KLU refactorisation and fresh factorisation give the same Newton run", "[newton]") {
  BratuSystem bratu(80, 3.4);
  NewtonOptions reuse;
  NewtonOptions fresh;
  fresh.linear_solver_options.reuse_pivot_order = false;
  std::vector<double> u1, u2;
  NewtonSummary a = costate::SolveNewton(reuse, bratu, &u1);
  NewtonSummary b = costate::SolveNewton(fresh, bratu, &u2);
  REQUIRE(a.Converged());
  REQUIRE(b.Converged());
  CHECK(a.iterations == b.iterations);
  CHECK(a.linear_solver_statistics.refactorisations == a.jacobian_evaluations - 1);
  CHECK(a.linear_solver_statistics.factorisations == 1);
  CHECK(b.linear_solver_statistics.refactorisations == 0);
  CHECK(b.linear_solver_statistics.factorisations == b.jacobian_evaluations);
  for (size_t i = 0; i < u1.size(); ++i) CHECK(u1[i] == Approx(u2[i]).epsilon(1e-13));
}

TEST_CASE("UMFPACK and KLU reach the same solution", "[newton]") {
  BratuSystem bratu(50, 2.0);
  NewtonOptions options;
  std::vector<double> u1, u2;
  NewtonSummary a = costate::SolveNewton(options, bratu, &u1);
  options.linear_solver = costate::LinearSolverType::kUmfpack;
  NewtonSummary b = costate::SolveNewton(options, bratu, &u2);
  REQUIRE(a.Converged());
  REQUIRE(b.Converged());
  CHECK(a.linear_solver == "klu");
  CHECK(b.linear_solver == "umfpack");
  CHECK(a.iterations == b.iterations);
  for (size_t i = 0; i < u1.size(); ++i) CHECK(u1[i] == Approx(u2[i]).epsilon(1e-12));
}

TEST_CASE("a NewtonSolver analyses the pattern once across solves", "[newton]") {
  BratuSystem bratu(40, 1.0);
  NewtonSolver solver;
  std::vector<double> u;
  NewtonSummary first = solver.Solve(bratu, &u);
  bratu.set_c(2.0);
  NewtonSummary second = solver.Solve(bratu, &u);
  REQUIRE(first.Converged());
  REQUIRE(second.Converged());
  CHECK(first.linear_solver_statistics.analyses == 1);
  CHECK(second.linear_solver_statistics.analyses == 0);
  // Warm start from c = 1: converged from the start of the last iteration.
  CHECK(second.iterations <= 4);
}

TEST_CASE("an already converged start needs one correction", "[newton]") {
  BratuSystem bratu(20, 1.0);
  std::vector<double> u;
  REQUIRE(costate::SolveNewton(NewtonOptions(), bratu, &u).Converged());
  NewtonSummary again = costate::SolveNewton(NewtonOptions(), bratu, &u);
  CHECK(again.Converged());
  CHECK(again.jacobian_evaluations == 1);
  CHECK(again.history.size() == 1);
  CHECK(again.history[0].trials == 0);
}

TEST_CASE("invalid scaling thresholds and start values are rejected", "[newton]") {
  DenseSystem system = CircleExponential();
  system.thresholds_[1] = 0.0;
  std::vector<double> z = {1.0, -1.0};
  NewtonSummary summary = costate::SolveNewton(NewtonOptions(), system, &z);
  CHECK(summary.status == NewtonStatus::kInvalidInput);
  CHECK(summary.message == "scaling threshold of x1 must be positive and finite, got 0");

  system.thresholds_[1] = 1e-6;
  z = {std::nan(""), 1.0};
  summary = costate::SolveNewton(NewtonOptions(), system, &z);
  CHECK(summary.status == NewtonStatus::kInvalidInput);
  CHECK_THAT(summary.message, Catch::Contains("start value of x0"));

  z = {1.0};
  summary = costate::SolveNewton(NewtonOptions(), system, &z);
  CHECK(summary.status == NewtonStatus::kInvalidInput);
}

TEST_CASE("the iteration table has one row per iteration", "[newton]") {
  BratuSystem bratu(30, 3.0);
  std::ostringstream log;
  NewtonOptions options;
  options.log = &log;
  options.print_level = 1;
  std::vector<double> u;
  NewtonSummary summary = costate::SolveNewton(options, bratu, &u);
  REQUIRE(summary.Converged());
  std::istringstream lines(log.str());
  std::string line;
  std::vector<std::string> all;
  while (std::getline(lines, line)) all.push_back(line);
  REQUIRE(all.size() == summary.history.size() + 2);  // header, rows, brief report
  CHECK(all[0].find("iter") == 0);
  CHECK(all[0].find("damping") != std::string::npos);
  CHECK(all[0].find("contraction") != std::string::npos);
  CHECK(all[1].find("   0  ") == 0);
  CHECK(all.back() == summary.BriefReport());
  // Rows have a fixed width.
  for (size_t k = 2; k + 1 < all.size(); ++k) CHECK(all[k].size() == all[1].size());

  CHECK_THAT(summary.FullReport(), Catch::Contains("linear solver klu"));
  CHECK_THAT(summary.BriefReport(), Catch::StartsWith("Newton: Converged after"));

  // print_level 0 or no stream: silent.
  std::ostringstream quiet;
  options.log = &quiet;
  options.print_level = 0;
  u.clear();
  costate::SolveNewton(options, bratu, &u);
  CHECK(quiet.str().empty());
}

TEST_CASE("the restricted monotonicity test still converges", "[newton]") {
  ArctanSystem system(10);
  NewtonOptions options;
  options.restricted = true;
  options.relaxed_acceptance = 1.0;
  std::vector<double> z(10, 20.0);
  NewtonSummary summary = costate::SolveNewton(options, system, &z);
  INFO(summary.FullReport());
  REQUIRE(summary.Converged());
  for (const auto& r : summary.history) {
    if (!std::isnan(r.contraction)) CHECK(r.contraction <= 1.0 - r.damping / 4.0);
  }
}
