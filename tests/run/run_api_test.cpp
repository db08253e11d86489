// The run API (run/run.hpp, run/output.hpp): what `costate solve` and `costate verify` are built on.
#include <catch2/catch.hpp>

#include <atomic>
#include <filesystem>
#include <sstream>
#include <string>

#include "costate/errors.hpp"
#include "costate/newton/newton_backend.hpp"
#include "costate/run/output.hpp"
#include "costate/run/run.hpp"

namespace {

namespace fs = std::filesystem;

costate::Model Example(const std::string& name) {
  costate::symbolic::BuildOptions build;
  build.cache_dir = COSTATE_TEST_CACHE_DIR;
  return costate::Model::FromFile(std::string(COSTATE_EXAMPLES_DIR) + "/" + name + ".yaml", build);
}

std::string Folder(const std::string& name) {
  const fs::path dir = fs::path(COSTATE_TEST_TMP_DIR) / name;
  fs::remove_all(dir);
  return dir.string();
}

}  // namespace

TEST_CASE("a run's folder loads back with its constants, parameters and solution, and restarts converged", "[run]") {
  const costate::Model model = Example("pendulum_theta");  // a free final angle: one boundary parameter
  costate::RunOptions options;
  options.constants = {{"tau_epsilon", 2e-3}};
  const costate::RunResult result = costate::Solve(model, options);
  REQUIRE(result.summary.Converged());
  REQUIRE(result.summary.parameters.size() == 1);
  const std::string folder = Folder("pendulum");
  costate::CheckOutputFolder(folder, false);
  costate::PrepareOutputFolder(folder);
  costate::WriteResults(result, folder);
  CHECK_THROWS_WITH(costate::CheckOutputFolder(folder, false),
                    folder + " already holds results; choose another -o OUTDIR or pass --force to overwrite");

  const costate::SolvedOutput solved = costate::LoadOutput(folder, {"", {COSTATE_TEST_CACHE_DIR}, {}, "linear"});
  CHECK(solved.status == "converged");
  CHECK(solved.summary_hash == model.Build().hash);
  CHECK(solved.constants[model.GetProblem().ConstantIndex("tau_epsilon")] == 2e-3);
  REQUIRE(solved.solution.rho.size() == 1);
  CHECK(solved.solution.rho[0] == result.summary.parameters[0].second);  // 17 digits round trip exactly
  CHECK(solved.solution.y == result.solution.y);
  CHECK(solved.solution.nodes == result.solution.nodes);

  // The converged folder as a start: its parameters come from the summary beside the CSV.
  std::vector<std::string> notes;
  options.guess = costate::ReadGuess(solved.solution_path, model.GetProblem(), &notes);
  const costate::RunResult again = costate::Solve(model, options);
  REQUIRE(again.summary.Converged());
  CHECK(again.summary.start_used == "file");
  CHECK(again.summary.total_iterations <= 1);
  CHECK(again.summary.objective.total == Approx(result.summary.objective.total).epsilon(1e-12));
}

TEST_CASE("a backend configured through its typed options runs as the same backend by name", "[run]") {
  const costate::Model model = Example("pendulum_theta");
  costate::RunOptions by_name;
  by_name.solver_options = {{"tolerance", "1e-12"}};
  const costate::RunResult named = costate::Solve(model, by_name);
  auto newton = std::make_shared<costate::NewtonBackend>();
  newton->options().tolerance = 1e-12;
  costate::RunOptions typed;
  typed.backend = newton;
  const costate::RunResult result = costate::Solve(model, typed);
  REQUIRE(result.summary.Converged());
  CHECK(result.summary.objective.total == named.summary.objective.total);  // the same solve, bit for bit
  CHECK(result.summary.total_iterations == named.summary.total_iterations);
  CHECK(newton->LastSummary().iterations == result.summary.last_solve.iterations);  // the caller keeps it
  bool listed = false;
  for (const auto& [name, value] : result.summary.solver_options) listed = listed || (name == "tolerance" && value == "1e-12");
  CHECK(listed);
}

TEST_CASE("bad input to a run is an InputError before anything is solved", "[run]") {
  const costate::Model model = Example("pendulum_theta");
  costate::RunOptions options;
  options.constants = {{"tau_epsilo", 1e-3}};
  CHECK_THROWS_WITH(costate::Run(model, options), "unknown constant 'tau_epsilo' (did you mean 'tau_epsilon'?)");
  options.constants.clear();
  options.solver = "kinsl";
  CHECK_THROWS_WITH(costate::Run(model, options), "unknown solver 'kinsl' (did you mean 'kinsol'?)");
  options.solver = "newton";
  options.solver_options = {{"tolerance", "-1"}};
  CHECK_THROWS_AS(costate::Run(model, options), costate::InputError);
  CHECK_THROWS_WITH(costate::Model::FromFile("no/such/model.yaml"), "no/such/model.yaml: error: no such model file");
}

TEST_CASE("a run stops at its interrupt flag or time limit with its own status and the last iterate", "[run]") {
  // The natural-coordinate swing-up through its stiffening continuation: about 200 iterations.
  const costate::Model model = Example("multibody/pendulum");
  costate::RunOptions options;
  options.intervals = 400;
  std::atomic<bool> stop{true};
  options.interrupt = &stop;
  costate::RunResult result = costate::Solve(model, options);
  CHECK(result.summary.status == costate::RunStatus::kInterrupted);
  CHECK(result.summary.message == "interrupted by a signal (SIGINT or SIGTERM) after 0 iterations");
  CHECK(result.solution.Intervals() == 400);

  options.interrupt = nullptr;
  options.time_limit = 0.05;
  std::ostringstream progress;
  options.progress = &progress;
  result = costate::Solve(model, options);
  CHECK(result.summary.status == costate::RunStatus::kTimeLimitReached);
  CHECK(std::string(costate::ToString(result.summary.status)) == "time limit reached");
  CHECK(result.summary.message.rfind("the time limit of 0.05 s was reached after ", 0) == 0);
  CHECK(result.summary.sensitivity.empty());  // only a converged run has them
}

TEST_CASE("progress has one line per continuation step, and the summary lists the same steps", "[run]") {
  const costate::Model model = Example("multibody/pendulum");
  costate::RunOptions options;
  options.intervals = 100;
  std::ostringstream progress, log;
  options.progress = &progress;
  options.log = &log;
  const costate::RunResult result = costate::Solve(model, options);
  REQUIRE(result.summary.Converged());
  int step_lines = 0;
  std::istringstream lines(progress.str());
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("continuation phase 0 (stiffen the rod)", 0) == 0) ++step_lines;
  CHECK(step_lines == static_cast<int>(result.summary.continuation_steps.size()));
  CHECK(step_lines >= 2);
  // The log has the iterations too; the progress none of them.
  CHECK(log.str().size() > progress.str().size());
  CHECK(progress.str().find("newton:") == std::string::npos);
}

TEST_CASE("a warm start continues from the guess's constants to the run's", "[run]") {
  using costate::ContinuationFromGuess;
  CHECK(ContinuationFromGuess({{"m", 1.0}, {"g", 9.81}}, {{"m", 1.0}, {"g", 9.81}}).empty());
  const auto phases = ContinuationFromGuess({{"m", 1.0}, {"eps", 1e-1}, {"g", 9.81}}, {{"m", 1.5}, {"eps", 1e-4}, {"g", 9.81}});
  REQUIRE(phases.size() == 1);
  CHECK(phases[0].initial_step == 1.0);
  REQUIRE(phases[0].parameters.size() == 2);  // g did not change
  CHECK(phases[0].parameters[0].name == "m");
  CHECK(phases[0].parameters[0].blend == costate::Blend::kLinear);
  CHECK(phases[0].parameters[1].name == "eps");
  CHECK(phases[0].parameters[1].blend == costate::Blend::kGeometric);  // a factor 1000
  CHECK(phases[0].parameters[1].start == 1e-1);
  CHECK(phases[0].parameters[1].end == 1e-4);

  // The pendulum solved at m = 1, then at m = 2 from that solution through the phase: the same
  // solution as a solve of its own at m = 2.
  const costate::Model model = Example("pendulum_theta");
  const costate::RunResult light = costate::Solve(model, {});
  REQUIRE(light.summary.Converged());
  costate::RunOptions heavy;
  heavy.constants = {{"m", 2.0}};
  const costate::RunResult cold = costate::Solve(model, heavy);
  heavy.guess = light.solution;
  heavy.continuation = ContinuationFromGuess(light.summary.constants, {{"m", 2.0}});
  const costate::RunResult warm = costate::Solve(model, heavy);
  REQUIRE(cold.summary.Converged());
  REQUIRE(warm.summary.Converged());
  CHECK(warm.summary.continuation_phase_names == std::vector<std::string>{"from the guess's constants"});
  CHECK(std::abs(warm.summary.objective.total - cold.summary.objective.total) <= 1e-9 * std::abs(cold.summary.objective.total));
}

TEST_CASE("a warm start that fails falls back to the model's own start under --start auto only", "[run]") {
  const costate::Model model = Example("pendulum_theta");
  costate::RunOptions options;
  options.intervals = 100;
  const costate::RunResult good = costate::Solve(model, options);
  REQUIRE(good.summary.Converged());
  // A guess far from any solution: omega and its costate at 1000 (the control equations cannot be
  // solved at the first trial point).
  costate::Solution bad = good.solution;
  const int n = bad.NumStates();
  for (int k = 0; k <= bad.Intervals(); ++k) {
    bad.y[k * 2 * n + 1] = 1000.0 * bad.y[k * 2 * n + 1] + 1000.0;
    bad.y[k * 2 * n + n + 1] = 1000.0;
  }
  options.guess = bad;
  const costate::RunResult fell_back = costate::Solve(model, options);
  REQUIRE(fell_back.summary.Converged());
  CHECK(fell_back.summary.start_requested == "file");
  CHECK(fell_back.summary.start_used == "guess");
  REQUIRE(!fell_back.summary.start_notes.empty());
  CHECK(fell_back.summary.start_notes[0].rfind("the solve from the file failed (", 0) == 0);
  CHECK(fell_back.summary.objective.total == Approx(good.summary.objective.total).epsilon(1e-12));
  options.start = costate::Start::kGuess;
  const costate::RunResult pinned = costate::Solve(model, options);
  CHECK_FALSE(pinned.summary.Converged());
  CHECK(pinned.summary.start_used == "file");
}

TEST_CASE("the model's guess is evaluated at the constants of the first problem its continuation solves", "[run]") {
  // The guess x = target t solves the first problem (target = 0: x = 0 with zero costates) exactly,
  // so that solve needs at most one iteration; at the final target (x = 2 t, zero costates) the x^4
  // term needs several.
  costate::symbolic::BuildOptions build;
  build.cache_dir = COSTATE_TEST_CACHE_DIR;
  const costate::Model model = costate::Model::FromText(R"(name: reach_guess
independent: t
domain: [0, 1]
constants: {target: 2}
states: [x]
controls: [u]
dynamics:
  ode: {x: u}
cost: {lagrange: u^2/2 + x^4}
boundary:
  initial: {x: 0}
  final: {x: target}
guess:
  states: {x: target*t}
mesh: {intervals: 50}
continuation:
  - name: reach
    blend: {target: [0, 2]}
)",
                                                        "reach_guess.yaml", ".", build);
  const costate::RunResult reached = costate::Solve(model, {});
  REQUIRE(reached.summary.Converged());
  REQUIRE(!reached.summary.continuation_steps.empty());
  CHECK(reached.summary.continuation_steps[0].s == 0.0);
  CHECK(reached.summary.continuation_steps[0].iterations <= 1);
  // Without the continuation the same guess is evaluated at target = 2 and is not the solution.
  costate::RunOptions direct;
  direct.continuation = std::vector<costate::ContinuationPhase>{};
  const costate::RunResult at_once = costate::Solve(model, direct);
  REQUIRE(at_once.summary.Converged());
  CHECK(at_once.summary.total_iterations >= 3);
  CHECK(at_once.summary.objective.total == Approx(reached.summary.objective.total).epsilon(1e-10));
}

TEST_CASE("the continuation's path is solved to path_tolerance, its final problem to the solver's tolerance", "[run]") {
  // The natural-coordinate swing-up through its stiffening continuation (10 solves).
  const costate::Model model = Example("multibody/pendulum");
  costate::RunOptions exact, loose;
  exact.intervals = loose.intervals = 100;
  exact.continuation_options.path_tolerance = 0.0;
  REQUIRE(loose.continuation_options.path_tolerance == 1e-4);  // the default
  const costate::RunResult every = costate::Solve(model, exact);
  const costate::RunResult path = costate::Solve(model, loose);
  REQUIRE(every.summary.Converged());
  REQUIRE(path.summary.Converged());
  REQUIRE(path.summary.continuation_steps.size() >= 2);
  // The newton backend's tolerance is back at its own value after the run, and the last solve met it.
  CHECK(path.summary.last_solve.Detail("final_scaled_correction") <= 1e-10);
  for (const auto& [name, value] : path.summary.solver_options)
    if (name == "tolerance") CHECK(std::stod(value) == 1e-10);
  CHECK(path.summary.objective.total == Approx(every.summary.objective.total).epsilon(1e-10));
  // The path's solves stop earlier: fewer iterations on the path and in all.
  int path_iterations = 0, exact_iterations = 0;
  for (size_t i = 0; i + 1 < path.summary.continuation_steps.size(); ++i)
    path_iterations += path.summary.continuation_steps[i].iterations;
  for (size_t i = 0; i + 1 < every.summary.continuation_steps.size(); ++i)
    exact_iterations += every.summary.continuation_steps[i].iterations;
  CHECK(path_iterations < exact_iterations);
  CHECK(path.summary.total_iterations < every.summary.total_iterations);
}
