// [newton] Parameter continuation (method.md section 5).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "costate/continuation/continuation.hpp"
#include "costate/newton/newton_solver.hpp"
#include "test_systems.hpp"

using costate::Blend;
using costate::ContinuationCallbacks;
using costate::ContinuationOptions;
using costate::ContinuationParameter;
using costate::ContinuationPhase;
using costate::ContinuationStatus;
using costate::ContinuationSummary;
using costate::EvalStatus;
using costate::NewtonOptions;
using costate::NewtonSolver;
using costate::SolveOutcome;
using costate::testing::BratuSystem;

namespace {

// A stand-in backend with exactly known behaviour: the "solution" of parameter p is z = {p}, and a
// solve succeeds only when the warm start is within max_jump of it (a Newton basin of attraction).
// A failed solve scribbles on z, so the test sees whether the driver restores it.
struct BasinTarget {
  double p = 0.0;
  double max_jump = 0.07;
  double max_p = 1e300;  // no solution above this
  // Newton iterations of a successful solve, from the distance of the warm start to the solution.
  std::function<int(double jump)> iterations = [](double) { return 3; };
  std::vector<double> solved_at;

  ContinuationCallbacks Callbacks() {
    ContinuationCallbacks callbacks;
    callbacks.set_parameter = [this](const std::string& name, double value, std::string* why) {
      if (name != "p") {
        *why = "no parameter named '" + name + "'";
        return false;
      }
      p = value;
      return true;
    };
    callbacks.solve_from = [this](std::vector<double>* z) {
      if (const double jump = std::fabs((*z)[0] - p); jump <= max_jump + 1e-12 && p <= max_p) {
        (*z)[0] = p;
        solved_at.push_back(p);
        return SolveOutcome{true, iterations(jump), ""};
      }
      (*z)[0] = std::nan("");
      return SolveOutcome{false, 10, "outside the basin"};
    };
    return callbacks;
  }
};

// F_i = x_i^3 + (1 - s) x_i - 8 s a_i, a_i = 1 + i/n. For s < 1 the root is unique and moves
// continuously from 0 to x_i = 2 a_i^(1/3); at s = 1 the Jacobian 3 x_i^2 is exactly singular at
// the natural start x = 0, so the target problem is reachable only by continuation from there.
class CubicHomotopy : public costate::NonlinearSystem {
 public:
  explicit CubicHomotopy(int n) : n_(n) {
    pattern_.rows = pattern_.cols = n;
    for (int j = 0; j <= n; ++j) pattern_.col_ptr.push_back(j);
    for (int j = 0; j < n; ++j) pattern_.row_index.push_back(j);
  }
  double s = 1.0;
  double a(int i) const { return 1.0 + static_cast<double>(i) / n_; }
  int Size() const override { return n_; }
  const costate::SparsePattern& JacobianPattern() const override { return pattern_; }
  EvalStatus Residual(const double* x, double* f) override {
    for (int i = 0; i < n_; ++i) f[i] = x[i] * x[i] * x[i] + (1.0 - s) * x[i] - 8.0 * s * a(i);
    return {};
  }
  EvalStatus Jacobian(const double* x, double* v) override {
    for (int i = 0; i < n_; ++i) v[i] = 3.0 * x[i] * x[i] + (1.0 - s);
    return {};
  }
  std::string UnknownName(int i) const override { return "x" + std::to_string(i); }
  std::string EquationName(int i) const override { return "cubic " + std::to_string(i); }
  void ScalingThresholds(double* t) const override {
    for (int i = 0; i < n_; ++i) t[i] = 1e-3;
  }

 private:
  int n_;
  costate::SparsePattern pattern_;
};

}  // namespace

TEST_CASE("blends hit their end values exactly and geometric blends move by equal ratios", "[newton]") {
  ContinuationParameter linear{"w", 2.0, 4.0, Blend::kLinear};
  CHECK(linear.ValueAt(0.0) == 2.0);
  CHECK(linear.ValueAt(0.25) == 2.5);
  CHECK(linear.ValueAt(1.0) == 4.0);
  ContinuationParameter epsilon{"epsilon", 1e-1, 1e-5, Blend::kGeometric};
  CHECK(epsilon.ValueAt(0.0) == 1e-1);
  CHECK(epsilon.ValueAt(0.5) == Approx(1e-3).epsilon(1e-12));
  CHECK(epsilon.ValueAt(0.25) == Approx(1e-2).epsilon(1e-12));
  CHECK(epsilon.ValueAt(1.0) == 1e-5);

  Blend blend = Blend::kLinear;
  REQUIRE(costate::FromString("Geometric", &blend));
  CHECK(blend == Blend::kGeometric);
  for (ContinuationStatus s : {ContinuationStatus::kCompleted, ContinuationStatus::kStepTooSmall,
                               ContinuationStatus::kStartFailed, ContinuationStatus::kSolveLimit,
                               ContinuationStatus::kParameterRejected, ContinuationStatus::kInvalidInput}) {
    ContinuationStatus back = ContinuationStatus::kCompleted;
    REQUIRE(costate::FromString(costate::ToString(s), &back));
    CHECK(back == s);
  }
}

TEST_CASE("the step starts at 0.2, halves on failure and grows by 1.5 after quick successes", "[newton]") {
  BasinTarget target;
  std::vector<double> z = {0.0};
  ContinuationSummary summary =
      costate::RunContinuation(ContinuationOptions(), {{"ramp", {{"p", 0.0, 1.0}}}}, target.Callbacks(), &z);
  INFO(summary.FullReport());
  REQUIRE(summary.Completed());
  CHECK(z[0] == 1.0);
  // s = 0 (start), 0.2 fails, 0.1 fails, 0.05 succeeds in 3 iterations (quick: step 0.075),
  // 0.125 fails (jump 0.075 > 0.07), 0.0875 succeeds (step 0.05625), ...
  REQUIRE(summary.steps.size() >= 7);
  const double expected_s[] = {0.0, 0.2, 0.1, 0.05, 0.125, 0.0875, 0.14375};
  const bool expected_ok[] = {true, false, false, true, false, true, true};
  for (int k = 0; k < 7; ++k) {
    CAPTURE(k);
    CHECK(summary.steps[k].s == Approx(expected_s[k]).margin(1e-14));
    CHECK(summary.steps[k].converged == expected_ok[k]);
  }
  // Every accepted solve was warm-started from the last accepted solution, never from a failure.
  for (size_t k = 1; k < target.solved_at.size(); ++k) {
    CHECK(target.solved_at[k] - target.solved_at[k - 1] <= 0.07 + 1e-12);
  }
  REQUIRE(summary.phases.size() == 1);
  const costate::ContinuationPhaseReport& phase = summary.phases[0];
  CHECK(phase.completed);
  CHECK(phase.accepted_steps + phase.rejected_steps == summary.solves);
  CHECK(phase.newton_iterations == 3 * phase.accepted_steps + 10 * phase.rejected_steps);
  CHECK(summary.total_iterations == phase.newton_iterations);
}

// The accepted values of s, in order.
static std::vector<double> AcceptedS(const ContinuationSummary& summary) {
  std::vector<double> s;
  for (const costate::ContinuationStep& step : summary.steps)
    if (step.converged) s.push_back(step.s);
  return s;
}

// One phase ramping p from 0 to 1 from z = 0, every solve succeeding in target.iterations(jump).
static ContinuationSummary RampFromZero(BasinTarget* target, const ContinuationOptions& options) {
  target->p = 0.0;
  target->max_jump = 1.0;
  std::vector<double> z = {0.0};
  return costate::RunContinuation(options, {{"ramp", {{"p", 0.0, 1.0}}}}, target->Callbacks(), &z);
}

static ContinuationOptions WithSlowIterations(int slow) {
  ContinuationOptions options;
  options.slow_iterations = slow;
  return options;
}

TEST_CASE("a slow success halves the next step while halving makes the solves quicker", "[newton]") {
  BasinTarget target;
  target.iterations = [](double jump) { return 3 + static_cast<int>(std::lround(100.0 * jump)); };
  const ContinuationSummary summary = RampFromZero(&target, WithSlowIterations(12));
  INFO(summary.FullReport());
  REQUIRE(summary.Completed());
  // 0.2 takes 23 iterations (slow: step 0.1), 0.3 takes 13 (still slow and quicker: 0.05), then 8
  // each (neither quick nor slow: the step stays).
  const std::vector<double> s = AcceptedS(summary);
  const double expected[] = {0.0, 0.2, 0.3, 0.35, 0.4, 0.45};
  REQUIRE(s.size() == 17);  // 0, 0.2, 0.3, then 0.35 to 1 by 0.05
  for (int k = 0; k < 6; ++k) CHECK(s[k] == Approx(expected[k]).margin(1e-12));
  CHECK(summary.steps[1].iterations == 23);
  CHECK(summary.steps[2].iterations == 13);
  CHECK(summary.steps[3].iterations == 8);
}

TEST_CASE("a slow success keeps the step when halving did not make the solve quicker", "[newton]") {
  BasinTarget target;
  target.iterations = [](double) { return 20; };  // as slow at any step: halving again would creep
  ContinuationSummary summary = RampFromZero(&target, WithSlowIterations(12));
  INFO(summary.FullReport());
  REQUIRE(summary.Completed());
  const std::vector<double> s = AcceptedS(summary);
  const double expected[] = {0.0, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  REQUIRE(s.size() == 10);
  for (int k = 0; k < 10; ++k) CHECK(s[k] == Approx(expected[k]).margin(1e-12));

  // slow_iterations = 0 (the default): a slow success keeps the step from the start.
  summary = RampFromZero(&target, ContinuationOptions());
  REQUIRE(summary.Completed());
  CHECK(AcceptedS(summary).size() == 6);  // 0, 0.2, ..., 1
}

TEST_CASE("a phase's own first step replaces initial_step for that phase only", "[newton]") {
  BasinTarget target;
  target.max_jump = 0.6;
  std::vector<double> z = {0.0};
  ContinuationPhase first{"one step", {{"p", 0.0, 1.0}}};
  first.initial_step = 1.0;  // p = 1 from p = 0 fails (jump 1 > 0.6), then s = 0.5 and 1
  ContinuationPhase second{"default steps", {{"p", 1.0, 1.5}}};
  ContinuationSummary summary = costate::RunContinuation(ContinuationOptions(), {first, second}, target.Callbacks(), &z);
  INFO(summary.FullReport());
  REQUIRE(summary.Completed());
  CHECK(z[0] == 1.5);
  const double expected_s[] = {0.0, 1.0, 0.5, 1.0, 0.2};
  const bool expected_ok[] = {true, false, true, true, true};
  REQUIRE(summary.steps.size() >= 5);
  for (int k = 0; k < 5; ++k) {
    CAPTURE(k);
    CHECK(summary.steps[k].s == Approx(expected_s[k]).margin(1e-14));
    CHECK(summary.steps[k].converged == expected_ok[k]);
  }
  CHECK(summary.steps[4].phase == 1);  // the second phase starts with ContinuationOptions::initial_step
  CHECK(summary.steps[4].step == Approx(0.2));

  first.initial_step = 1.5;
  summary = costate::RunContinuation(ContinuationOptions(), {first}, target.Callbacks(), &z);
  CHECK(summary.status == ContinuationStatus::kInvalidInput);
  CHECK(summary.message == "phase 'one step': initial_step must be in [0, 1], got 1.5");
}

TEST_CASE("a step below the minimum stops with the phase and the s reached", "[newton]") {
  BasinTarget target;
  target.max_jump = 1.0;
  target.max_p = 0.5;  // the "fold": no solution beyond p = 0.5
  std::vector<double> z = {0.0};
  ContinuationOptions options;
  options.min_step = 1e-3;
  ContinuationSummary summary =
      costate::RunContinuation(options, {{"ramp", {{"p", 0.0, 1.0}}}}, target.Callbacks(), &z);
  INFO(summary.FullReport());
  CHECK(summary.status == ContinuationStatus::kStepTooSmall);
  CHECK_THAT(summary.message, Catch::Contains("phase 'ramp' stopped at s = 0.5"));
  CHECK_THAT(summary.message, Catch::Contains("outside the basin"));
  // The last accepted solution and its parameter value are restored.
  CHECK(z[0] == 0.5);
  CHECK(target.p == 0.5);
  CHECK(summary.phases[0].s_reached == 0.5);
  CHECK_FALSE(summary.phases[0].completed);
  CHECK(summary.phases[0].rejected_steps >= 5);
}

TEST_CASE("continuation reaches a root that Newton cannot reach directly", "[newton]") {
  CubicHomotopy system(20);
  NewtonOptions newton_options;
  NewtonSolver solver(newton_options);

  std::vector<double> direct(20, 0.0);
  system.s = 1.0;
  costate::NewtonSummary failed = solver.Solve(system, &direct);
  CHECK(failed.status == costate::NewtonStatus::kSingularJacobian);
  CHECK_THAT(failed.message, Catch::Contains("no pivot for x"));

  costate::NewtonSummary last;
  ContinuationCallbacks callbacks;
  callbacks.set_parameter = [&system](const std::string& name, double value, std::string* why) {
    if (name != "s") {
      *why = "unknown";
      return false;
    }
    system.s = value;
    return true;
  };
  callbacks.solve_from = costate::NewtonSolveFrom(&solver, &system, &last);
  std::vector<double> x(20, 0.0);
  ContinuationSummary summary =
      costate::RunContinuation(ContinuationOptions(), {{"homotopy", {{"s", 0.0, 1.0}}}}, callbacks, &x);
  INFO(summary.FullReport());
  REQUIRE(summary.Completed());
  CHECK(last.Converged());
  for (int i = 0; i < 20; ++i) CHECK(x[i] == Approx(2.0 * std::cbrt(system.a(i))).epsilon(1e-10));
  CHECK(summary.total_iterations == summary.phases[0].newton_iterations);
  int sum = 0;
  for (const auto& step : summary.steps) sum += step.iterations;
  CHECK(sum == summary.total_iterations);
}

TEST_CASE("Bratu ramped past its fold halves the step and stops near the fold", "[newton]") {
  // Discrete Bratu with n = 40 folds at c* ~ 3.51; beyond it there is no solution, so the steps in s
  // shrink until the minimum and the driver reports how far it got.
  BratuSystem bratu(40, 0.0);
  NewtonOptions newton_options;
  newton_options.max_iterations = 30;
  NewtonSolver solver(newton_options);
  ContinuationCallbacks callbacks;
  callbacks.set_parameter = [&bratu](const std::string&, double value, std::string*) {
    bratu.set_c(value);
    return true;
  };
  callbacks.solve_from = costate::NewtonSolveFrom(&solver, &bratu);
  ContinuationOptions options;
  options.min_step = 1e-3;
  std::vector<double> u(40, 0.0);
  ContinuationSummary summary =
      costate::RunContinuation(options, {{"ramp c", {{"c", 0.0, 4.0}}}}, callbacks, &u);
  INFO(summary.FullReport());
  REQUIRE(summary.status == ContinuationStatus::kStepTooSmall);
  CHECK_THAT(summary.message, Catch::Contains("phase 'ramp c' stopped at s = "));
  const double c_reached = 4.0 * summary.phases[0].s_reached;
  CHECK(c_reached < 3.52);
  CHECK(c_reached > 3.3);
  CHECK(bratu.c() == Approx(c_reached));  // parameter restored to the accepted solution
  CHECK(summary.phases[0].rejected_steps >= 3);
  // Z is the accepted solution at c_reached: Newton from it converges at once.
  costate::NewtonSummary check = solver.Solve(bratu, &u);
  CHECK(check.Converged());
  CHECK(check.iterations <= 2);
}

TEST_CASE("phases run in sequence and report iterations per phase", "[newton]") {
  BratuSystem bratu(30, 0.0);
  NewtonSolver solver;
  std::vector<std::string> set_log;
  ContinuationCallbacks callbacks;
  callbacks.set_parameter = [&](const std::string& name, double value, std::string* why) {
    set_log.push_back(name);
    if (name == "c") {
      bratu.set_c(value);
      return true;
    }
    if (name == "weight") return true;  // a parameter this problem ignores
    *why = "no such parameter";
    return false;
  };
  callbacks.solve_from = costate::NewtonSolveFrom(&solver, &bratu);
  std::vector<ContinuationPhase> phases = {
      {"warm up", {{"c", 0.0, 2.0}}},
      {"approach fold", {{"c", 2.0, 3.4}, {"weight", 1.0, 1e-3, Blend::kGeometric}}},
  };
  std::vector<double> u(30, 0.0);
  std::ostringstream log;
  ContinuationOptions options;
  options.log = &log;
  options.print_level = 1;
  ContinuationSummary summary = costate::RunContinuation(options, phases, callbacks, &u);
  INFO(summary.FullReport());
  REQUIRE(summary.Completed());
  REQUIRE(summary.phases.size() == 2);
  CHECK(bratu.c() == 3.4);
  CHECK(summary.phases[0].completed);
  CHECK(summary.phases[1].completed);
  CHECK(summary.phases[0].newton_iterations + summary.phases[1].newton_iterations == summary.total_iterations);
  // Phase 2 starts where phase 1 ended for c, but 'weight' was never set: it solves at its s = 0.
  int phase1_at_zero = 0;
  for (const auto& step : summary.steps) {
    if (step.phase == 1 && step.s == 0.0) ++phase1_at_zero;
  }
  CHECK(phase1_at_zero == 1);
  const std::string report = summary.FullReport();
  CHECK_THAT(report, Catch::Contains("warm up"));
  CHECK_THAT(report, Catch::Contains("approach fold"));
  CHECK_THAT(log.str(), Catch::Contains("continuation phase 1 (approach fold)"));
  // The solution is the lower Bratu branch at c = 3.4.
  costate::NewtonSummary check = solver.Solve(bratu, &u);
  CHECK(check.iterations <= 1);
}

TEST_CASE("only the solves at s = 1 of the last phase are told they solve the final problem", "[newton]") {
  BasinTarget target;
  ContinuationCallbacks callbacks = target.Callbacks();
  std::vector<bool> on_path;
  callbacks.before_solve = [&on_path](bool path) { on_path.push_back(path); };
  std::vector<double> z = {0.0};
  ContinuationSummary summary = costate::RunContinuation(
      ContinuationOptions(), {{"first half", {{"p", 0.0, 0.5}}}, {"second half", {{"p", 0.5, 1.0}}}}, callbacks, &z);
  INFO(summary.FullReport());
  REQUIRE(summary.Completed());
  REQUIRE(on_path.size() == summary.steps.size());
  int final_solves = 0;
  for (size_t i = 0; i < summary.steps.size(); ++i) {
    const bool final_problem = summary.steps[i].phase == 1 && summary.steps[i].s == 1.0;
    CHECK(on_path[i] == !final_problem);
    final_solves += final_problem;
  }
  CHECK(final_solves >= 1);
  // The end of the first phase (p = 0.5) was solved, and on the path.
  CHECK(std::count(target.solved_at.begin(), target.solved_at.end(), 0.5) == 1);
}

TEST_CASE("continuation input errors are reported before any solve", "[newton]") {
  BasinTarget target;
  std::vector<double> z = {0.0};
  SECTION("geometric blend through zero") {
    ContinuationSummary summary = costate::RunContinuation(
        ContinuationOptions(), {{"bad", {{"p", 0.0, 1.0, Blend::kGeometric}}}}, target.Callbacks(), &z);
    CHECK(summary.status == ContinuationStatus::kInvalidInput);
    CHECK_THAT(summary.message, Catch::Contains("phase 'bad', parameter 'p'"));
    CHECK(summary.solves == 0);
  }
  SECTION("unknown parameter") {
    ContinuationSummary summary = costate::RunContinuation(
        ContinuationOptions(), {{"phase", {{"grip", 0.5, 1.0}}}}, target.Callbacks(), &z);
    CHECK(summary.status == ContinuationStatus::kParameterRejected);
    CHECK_THAT(summary.message, Catch::Contains("parameter 'grip'"));
    CHECK_THAT(summary.message, Catch::Contains("no parameter named 'grip'"));
  }
  SECTION("invalid options") {
    ContinuationOptions options;
    options.initial_step = 0.0;
    std::string why;
    CHECK_FALSE(options.IsValid(&why));
    CHECK(why == "ContinuationOptions::initial_step must be in (0, 1], got 0");
    ContinuationSummary summary =
        costate::RunContinuation(options, {{"ramp", {{"p", 0.0, 1.0}}}}, target.Callbacks(), &z);
    CHECK(summary.status == ContinuationStatus::kInvalidInput);
  }
  SECTION("a start that cannot be solved") {
    z = {5.0};
    ContinuationSummary summary = costate::RunContinuation(
        ContinuationOptions(), {{"ramp", {{"p", 0.0, 1.0}}}}, target.Callbacks(), &z);
    CHECK(summary.status == ContinuationStatus::kStartFailed);
    CHECK_THAT(summary.message, Catch::Contains("phase 'ramp': the solve at s = 0 failed"));
    CHECK(z[0] == 5.0);
  }
}

TEST_CASE("step-control options are set by name and refused with the reason", "[newton]") {
  costate::ContinuationOptions options;
  std::string why;
  CHECK(options.Set("quick_iterations", 8, &why));
  CHECK(options.quick_iterations == 8);
  CHECK(options.Set("initial_step", 0.5, &why));
  CHECK(options.initial_step == 0.5);
  CHECK_FALSE(options.Set("quick_iterations", 2.5, &why));
  CHECK(why == "continuation option 'quick_iterations' needs an integer, got 2.5");
  CHECK_FALSE(options.Set("quick", 3, &why));
  CHECK(why.rfind("unknown continuation option 'quick' (one of: ", 0) == 0);
  CHECK_FALSE(options.Set("initial_step", 2.0, &why));  // IsValid: (0, 1]
  CHECK(why.find("initial_step must be in (0, 1]") != std::string::npos);
  CHECK(options.initial_step == 0.5);  // unchanged by a refused value
  CHECK(options.quick_iterations == 8);
  CHECK(options.path_tolerance == 1e-4);
  CHECK(options.slow_iterations == 0);
  CHECK(options.Set("slow_iterations", 12, &why));
  CHECK(options.slow_iterations == 12);
  CHECK_FALSE(options.Set("slow_iterations", -1, &why));
  CHECK(why == "ContinuationOptions::slow_iterations must be non-negative, got -1");
  CHECK(options.Set("path_tolerance", 0, &why));
  CHECK_FALSE(options.Set("path_tolerance", 1, &why));
  CHECK(why == "ContinuationOptions::path_tolerance must be in [0, 1), got 1");
}
