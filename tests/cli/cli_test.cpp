// `costate solve` failure paths and outputs: exit codes 0/1/2, the last iterate written
// on failure, NaN reported with equation and mesh point, clear errors for bad input, no overwrite.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

struct Run {
  int code = -1;
  std::string output;  // stdout and stderr
};

// A shell command in the test directory with the test cache; stdout and stderr collected.
Run Shell(const std::string& line) {
  fs::create_directories(COSTATE_TEST_TMP_DIR);
  const std::string command = std::string("cd '") + COSTATE_TEST_TMP_DIR + "' && export COSTATE_CACHE_DIR='" +
                              COSTATE_TEST_CACHE_DIR + "' && { " + line + "; } 2>&1";
  Run r;
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  char buf[4096];
  size_t got;
  while ((got = fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, got);
  int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

Run Costate(const std::string& args) { return Shell("'" + std::string(COSTATE_EXE) + "' " + args); }

std::string Example(const std::string& name) { return std::string(COSTATE_EXAMPLES_DIR) + "/" + name + ".yaml"; }

std::string WriteModel(const std::string& name, const std::string& text) {
  fs::create_directories(COSTATE_TEST_TMP_DIR);
  std::string path = std::string(COSTATE_TEST_TMP_DIR) + "/" + name + ".yaml";
  std::ofstream(path) << text;
  return path;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Out(const std::string& name) { return (fs::path(COSTATE_TEST_TMP_DIR) / name).string(); }

// The point-mass lap of the embedded circuit (long enough to be stopped): the model file and its
// data tables (the road and its quasi-steady speed), exported into `work`/ring.
std::string PointMassLap(const std::string& work) {
  fs::remove_all(work);
  REQUIRE(Costate("track export embedded:costate_ring -o " + work +
                  "/ring --qss grip=9.81 --qss power=191.667 --qss drag=6.25e-4")
              .code == 0);
  return std::string(COSTATE_EXAMPLES_DIR) + "/laps/point_mass_ring.yaml --data " + work + "/ring";
}

}  // namespace

TEST_CASE("solve: converged run writes solution, midpoints, summary and log (exit 0)", "[cli]") {
  fs::remove_all(Out("dadebo"));
  Run r = Costate("solve " + Example("dadebo") + " -o " + Out("dadebo") + " --quiet");
  INFO(r.output);
  REQUIRE(r.code == 0);
  for (const char* f : {"solution.csv", "solution_midpoints.csv", "summary.json", "iterations.log"})
    CHECK(fs::exists(fs::path(Out("dadebo")) / f));
  std::string header = Slurp(fs::path(Out("dadebo")) / "solution.csv").substr(0, 14);
  CHECK(header == "t,x,lambda_x,u");
  std::string summary = Slurp(fs::path(Out("dadebo")) / "summary.json");
  CHECK(summary.find("\"status\": \"converged\"") != std::string::npos);
  CHECK(summary.find("\"hash\": \"") != std::string::npos);
  // The peak memory of the solve's process: at least the size of the loaded program, below the machine's.
  const std::string key = "\"peak_memory_mb\": ";
  const size_t at = summary.find(key);
  REQUIRE(at != std::string::npos);
  const double peak_mb = std::stod(summary.substr(at + key.size()));
  CHECK(peak_mb > 5.0);
  CHECK(peak_mb < 4096.0);
  // Where the solve's time went, summed over every solve of the run: the Newton's factorisations
  // and triangular solves are parts of the time outside the evaluation.
  auto seconds = [&](const std::string& name) {
    const std::string field = "\"" + name + "\": ";
    const size_t timings = summary.find("\"timings_seconds\"");
    REQUIRE(timings != std::string::npos);
    const size_t where = summary.find(field, timings);
    REQUIRE(where != std::string::npos);
    return std::stod(summary.substr(where + field.size()));
  };
  CHECK(seconds("evaluation") > 0.0);
  CHECK(seconds("factorisation") > 0.0);
  CHECK(seconds("linear_solve") > 0.0);
  CHECK(seconds("factorisation") + seconds("linear_solve") <= seconds("solver"));
  CHECK(seconds("evaluation") + seconds("solver") <= seconds("solve"));

  SECTION("an existing OUTDIR is not overwritten without --force (exit 2), and is with it") {
    Run again = Costate("solve " + Example("dadebo") + " -o " + Out("dadebo") + " --quiet");
    CHECK(again.code == 2);
    CHECK(again.output.find("already holds results; choose another -o OUTDIR or pass --force to overwrite") != std::string::npos);
    CHECK(Costate("solve " + Example("dadebo") + " -o " + Out("dadebo") + " --quiet --force").code == 0);
  }
  SECTION("plot draws PNG files of the states, costates and controls") {
    Run plot = Costate("plot " + Out("dadebo"));
    INFO(plot.output);
    REQUIRE(plot.code == 0);
    for (const char* f : {"states.png", "costates.png", "controls.png"}) {
      std::string png = Slurp(fs::path(Out("dadebo")) / f);
      CHECK(png.size() > 1000);
      CHECK(png.substr(1, 3) == "PNG");
    }
  }
  SECTION("a warm start from the solution on another mesh converges in one or two iterations") {
    fs::remove_all(Out("dadebo_warm"));
    Run warm = Costate("solve " + Example("dadebo") + " --mesh 300 --guess " + Out("dadebo") + "/solution.csv -o " +
                       Out("dadebo_warm"));
    INFO(warm.output);
    CHECK(warm.code == 0);
  }
}

TEST_CASE("solve --start: auto recovers from a guess whose zero costates make dg/du singular, guess does not", "[cli]") {
  // Maximum final velocity in fixed time with a thrust angle (Bryson & Ho 2.4 with a = 1): H is
  // lambda . b only, so the default guess (zero costates) has dg/dtheta = 0 on every interval.
  const std::string model = WriteModel("thrust_angle", R"(name: thrust_angle
independent: t
domain: [0, 2]
states: [x, y, u, v]
controls: [theta]
dynamics:
  ode:
    x: u
    y: v
    u: cos(theta)
    v: sin(theta)
cost: {final: -u}
boundary:
  initial: {x: 0, y: 0, u: 0, v: 0}
  final: {y: 0.2, v: 0}
mesh: {intervals: 100}
)");
  fs::remove_all(Out("thrust_guess"));
  Run pinned = Costate("solve " + model + " --start guess -o " + Out("thrust_guess") + " --quiet");
  CHECK(pinned.code == 1);
  CHECK(pinned.output.find("singular dg/du in the control equations on interval 0") != std::string::npos);
  const std::string pinned_summary = Slurp(fs::path(Out("thrust_guess")) / "summary.json");
  CHECK(pinned_summary.find("\"used\": \"guess\"") != std::string::npos);

  fs::remove_all(Out("thrust_auto"));
  Run automatic = Costate("solve " + model + " -o " + Out("thrust_auto") + " --quiet");
  INFO(automatic.output);
  CHECK(automatic.code == 0);
  const std::string summary = Slurp(fs::path(Out("thrust_auto")) / "summary.json");
  CHECK(summary.find("\"status\": \"converged\"") != std::string::npos);
  CHECK(summary.find("\"requested\": \"auto\"") != std::string::npos);
  CHECK(summary.find("the solve from the model's guess failed (NonFiniteResidual after 0 iterations") != std::string::npos);
  CHECK(summary.find("\"satisfied\": true") != std::string::npos);
  CHECK(summary.find("\"control\": \"theta\"") != std::string::npos);
  // The start that worked is named: the costates fitted to the guess by least squares.
  CHECK(summary.find("\"used\": \"guess (least-squares costates)\"") != std::string::npos);
  const std::string log = Slurp(fs::path(Out("thrust_auto")) / "iterations.log");
  CHECK(log.find("start: the solve from the model's guess failed") != std::string::npos);

  SECTION("--start and --guess FILE exclude each other (exit 2)") {
    Run both = Costate("solve " + model + " --start direct --guess " + Out("thrust_auto") + "/solution.csv -o " + Out("thrust_both"));
    CHECK(both.code == 2);
    CHECK(both.output.find("--start and --guess FILE exclude each other") != std::string::npos);
  }
}

TEST_CASE("solve: a cached plugin truncated on disk is rebuilt, not loaded (exit 0)", "[cli]") {
  // Its own model (a comment makes the hash unique), so that no other test shares the cached file.
  const std::string model = WriteModel("truncated_cache", Slurp(Example("lqr_scalar")) + "# cli test: truncated cache\n");
  Run build = Costate("build " + model);
  REQUIRE(build.code == 0);
  std::string plugin;  // the line of `costate build` naming the library
  std::istringstream lines(build.output);
  for (std::string line; std::getline(lines, line);)
    if (line.size() > 3 && line.compare(line.size() - 3, 3, ".so") == 0) plugin = line;
  REQUIRE(fs::exists(plugin));
  fs::resize_file(plugin, fs::file_size(plugin) / 3);
  fs::remove_all(Out("truncated_cache"));
  Run solve = Costate("solve " + model + " -o " + Out("truncated_cache") + " --quiet");
  INFO(solve.output);
  CHECK(solve.code == 0);
  CHECK(solve.output.find("costate solve: the cached plugin " + plugin + " is damaged or foreign") != std::string::npos);
  CHECK(solve.output.find("rebuilt") != std::string::npos);
}

TEST_CASE("solve: SIGTERM during a solve writes the last iterate with status interrupted (exit 1)", "[cli]") {
  // A lap of the point mass on the embedded circuit at 6000 intervals: long enough to be interrupted
  // (about 4 s on an idle machine; at 1500 intervals the lap now takes about a second). The plugin
  // is built first, and the signal is sent once iterations.log shows Newton iterations.
  const std::string work = Out("interrupted");
  const std::string lap = PointMassLap(work);
  REQUIRE(Costate("build " + std::string(COSTATE_EXAMPLES_DIR) + "/laps/point_mass_ring.yaml").code == 0);
  const std::string out = work + "/solve";
  const std::string script = "'" + std::string(COSTATE_EXE) + "' solve " + lap + " --mesh 6000 -o " + out +
                             " --quiet & pid=$!; for i in $(seq 600); do grep -q '^ *3 ' " + out +
                             "/iterations.log 2>/dev/null && break; sleep 0.1; done; kill -TERM $pid; wait $pid; echo exit=$?";
  std::ofstream(work + "/interrupt.sh") << script << "\n";
  Run run = Shell("sh " + work + "/interrupt.sh");
  INFO(run.output);
  CHECK(run.output.find("exit=1") != std::string::npos);
  CHECK(run.output.find("costate solve: interrupted: interrupted by a signal (SIGINT or SIGTERM)") != std::string::npos);
  const std::string summary = Slurp(fs::path(out) / "summary.json");
  CHECK(summary.find("\"status\": \"interrupted\"") != std::string::npos);
  // The last iterate: a complete solution.csv on the 6000 intervals, no temporary files left.
  std::ifstream csv(fs::path(out) / "solution.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  CHECK(lines == 1 + 6001);
  for (const auto& entry : fs::directory_iterator(out)) CHECK(entry.path().filename().string().find(".tmp-") == std::string::npos);
}

TEST_CASE("solve: a mesh the machine cannot hold is refused before allocating, with the estimate (exit 2)", "[cli]") {
  fs::remove_all(Out("huge_mesh"));
  Run huge = Costate("solve " + Example("dadebo") + " --mesh 200000000 -o " + Out("huge_mesh") + " --quiet");
  INFO(huge.output);
  CHECK(huge.code == 2);
  CHECK(huge.output.find("a mesh of 200000000 intervals (400000002 unknowns, about") != std::string::npos);
  CHECK(huge.output.find("GiB (estimate), more than the") != std::string::npos);
  CHECK_FALSE(fs::exists(fs::path(Out("huge_mesh")) / "summary.json"));
  Run indices = Costate("solve " + Example("dadebo") + " --mesh 1000000000 -o " + Out("huge_mesh") + " --quiet");
  CHECK(indices.code == 2);
  CHECK(indices.output.find("a mesh of 1000000000 intervals (2000000002 unknowns, about 8000000008 Jacobian entries) "
                            "exceeds the 32-bit index range of the sparse Jacobian") != std::string::npos);
  Run overflow = Costate("solve " + Example("dadebo") + " --mesh 3000000000 -o " + Out("huge_mesh") + " --quiet");
  CHECK(overflow.code == 2);
  CHECK(overflow.output.find("--mesh 3000000000 exceeds the 32-bit index range") != std::string::npos);
}

TEST_CASE("solve --time-limit ends a long solve cleanly with its last iterate (exit 1)", "[cli]") {
  // The point-mass lap at 12000 intervals takes about 8 s on an idle machine (at 1500 intervals
  // it now converges within a second or two, under a 2 s limit).
  const std::string work = Out("time_limit");
  Run run = Costate("solve " + PointMassLap(work) + " --mesh 12000 --time-limit 1 -o " + work + "/solve --quiet");
  INFO(run.output);
  CHECK(run.code == 1);
  CHECK(run.output.find("costate solve: time limit reached: the time limit of 1 s was reached after") != std::string::npos);
  const std::string summary = Slurp(fs::path(work) / "solve" / "summary.json");
  CHECK(summary.find("\"status\": \"time limit reached\"") != std::string::npos);
  CHECK(fs::file_size(fs::path(work) / "solve" / "solution.csv") > 1000);
}

TEST_CASE("solve: two runs of one new model started at once both succeed", "[cli]") {
  // A model no other run has compiled (its hash is new on every run of the test): both processes
  // generate and compile it; each writes its own library and the cache stays consistent.
  const std::string model = WriteModel("concurrent_build", Slurp(Example("lqr_scalar")) + "# concurrent build " +
                                                               std::to_string(::getpid()) + " " + std::to_string(std::time(nullptr)) + "\n");
  fs::remove_all(Out("concurrent_a"));
  fs::remove_all(Out("concurrent_b"));
  const std::string exe = "'" + std::string(COSTATE_EXE) + "'";
  Run both = Shell("(" + exe + " solve " + model + " -o " + Out("concurrent_a") + " --quiet; echo a=$?) & (" + exe + " solve " + model +
                   " -o " + Out("concurrent_b") + " --quiet; echo b=$?) & wait");
  INFO(both.output);
  CHECK(both.output.find("a=0") != std::string::npos);
  CHECK(both.output.find("b=0") != std::string::npos);
  CHECK(Slurp(fs::path(Out("concurrent_a")) / "summary.json") .find("\"status\": \"converged\"") != std::string::npos);
  // A third run takes the cached plugin.
  Run third = Costate("solve " + model + " -o " + Out("concurrent_a") + " --force");
  CHECK(third.code == 0);
  CHECK(third.output.find("plugin from cache") != std::string::npos);
}

TEST_CASE("solve --guess takes the boundary parameters from the summary.json beside the CSV", "[cli]") {
  // The free final value p of x has the guess 0.3; the optimum is elsewhere. A restart from the
  // written solution must start converged: the CSV has the states, summary.json the parameter.
  const std::string model = WriteModel("named_parameter", R"(name: named_parameter
independent: t
domain: [0, 1]
states: [x]
controls: [u]
dynamics:
  ode: {x: u}
cost: {lagrange: (x^2 + u^2)/2, final: 2*(x - 2)^2}
boundary:
  parameters: {p: 0.3}
  initial: {x: 1}
  final: {x: p}
mesh: {intervals: 50}
)");
  fs::remove_all(Out("named_parameter"));
  fs::remove_all(Out("named_parameter_again"));
  Run first = Costate("solve " + model + " -o " + Out("named_parameter") + " --quiet");
  INFO(first.output);
  REQUIRE(first.code == 0);
  Run again = Costate("solve " + model + " --guess " + Out("named_parameter") + "/solution.csv -o " + Out("named_parameter_again"));
  INFO(again.output);
  REQUIRE(again.code == 0);
  CHECK(again.output.find("guess: boundary parameters from " + Out("named_parameter") + "/summary.json") != std::string::npos);
  // Converged at the first correction: one Jacobian, the correction already below the tolerance.
  CHECK(again.output.find("Newton: Converged after 1 iterations (1 Jacobians") != std::string::npos);
}

TEST_CASE("solve --verify shooting and direct run both checks on the written files (exit 0)", "[cli]") {
  fs::remove_all(Out("verified"));
  Run r = Costate("solve " + Example("hager") + " -o " + Out("verified") + " --quiet --verify shooting --verify direct");
  INFO(r.output);
  CHECK(r.code == 0);
  CHECK(fs::exists(fs::path(Out("verified")) / "verify_shooting.json"));
  CHECK(fs::exists(fs::path(Out("verified")) / "verify_direct.json"));
  CHECK(Costate("solve " + Example("hager") + " -o " + Out("verified") + " --force --verify sideways").code == 2);
}

TEST_CASE("solve: a domain ending at a constant L takes its length from L at run time", "[cli]") {
  // min 1/2 integral (x^2 + u^2), x' = u, x(0) = 1, x(L) free: J = tanh(L) / 2 (Riccati P = tanh(L - t)).
  const std::string model = WriteModel("domain_constant", R"(name: domain_constant
independent: t
domain: [0, L]
constants: {L: 1}
states: [x]
controls: [u]
dynamics:
  ode: {x: u}
cost: {lagrange: (x^2 + u^2)/2}
boundary:
  initial: {x: 1}
mesh: {intervals: 200}
)");
  fs::remove_all(Out("domain_constant"));
  Run r = Costate("solve " + model + " --set L=2 -o " + Out("domain_constant") + " --quiet --verify shooting --verify direct");
  INFO(r.output);
  REQUIRE(r.code == 0);
  const std::string summary = Slurp(fs::path(Out("domain_constant")) / "summary.json");
  const auto at = summary.find("\"total\": ");
  REQUIRE(at != std::string::npos);
  CHECK(std::stod(summary.substr(at + 9)) == Approx(std::tanh(2.0) / 2).epsilon(1e-4));
  const std::string csv = Slurp(fs::path(Out("domain_constant")) / "solution.csv");
  const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  CHECK(std::stod(last) == 2.0);  // the mesh ends at L's value, not at its default
  CHECK(summary.find("\"L\": null") != std::string::npos);  // no dJ/dL: the length moves the mesh
  // L cannot move once the mesh is built: a continuation of it is refused, with the way to set it.
  Run moved = Costate("solve " + model + " --continuation L=1:2 -o " + Out("domain_constant_moved") + " --quiet --force");
  CHECK(moved.code != 0);
  CHECK(moved.output.find("constant 'L' is the end of the domain, 1 on this mesh: it is set before the mesh is built "
                          "(costate solve --set L=") != std::string::npos);
  std::string typo = Slurp(model);
  typo.replace(typo.find("[0, L]"), 6, "[0, Lx]");
  Run bad = Costate("solve " + WriteModel("domain_typo", typo) + " -o " + Out("domain_typo") + " --quiet --force");
  CHECK(bad.code == 2);
  CHECK(bad.output.find("domain_typo.yaml:3:13: error: the final value of the domain 'Lx' is neither a number nor a "
                        "constant declared under 'constants:'") != std::string::npos);
}

TEST_CASE("solve: constraints_at_ends keeps a free initial node inside a path constraint", "[cli]") {
  // A reward for a high start (-3 x(0)), x(1) = 0, x <= 1. The integral sees the constraint at the
  // midpoints only, so without the end term x(0) rises above 1 by about 3 h / 4 (a steep first
  // interval costs little); with it, the node obeys the constraint like the rest of the path.
  const std::string text = R"(name: ends
independent: t
domain: [0, 1]
constants: {ends: 0}
states: [x]
controls: [u]
dynamics:
  ode: {x: u}
cost: {lagrange: u^2/2, initial: -3*x, constraints_at_ends: ends}
constraints:
  cap: {expr: x - 1, penalty: exterior, epsilon: 1, tolerance: 1e-3}
boundary:
  final: {x: 0}
mesh: {intervals: 50}
)";
  const std::string model = WriteModel("constraints_at_ends", text);
  auto start = [&](const std::string& out, const std::string& extra) {
    fs::remove_all(Out(out));
    Run r = Costate("solve " + model + " -o " + Out(out) + " --quiet " + extra);
    INFO(r.output);
    REQUIRE(r.code == 0);
    const std::string csv = Slurp(fs::path(Out(out)) / "solution.csv");
    const size_t first = csv.find('\n') + 1;
    return std::stod(csv.substr(csv.find(',', first) + 1));  // x at node 0
  };
  const double loose = start("ends_off", ""), kept = start("ends_on", "--set ends=0.02");
  CHECK(loose - 1 > 0.01);  // 3 h / 4 = 0.015
  CHECK(kept - 1 < 1e-3);   // the penalty tolerance
}

TEST_CASE("solve: --set of an unknown constant is a clear error (exit 2)", "[cli]") {
  Run r = Costate("solve " + Example("pendulum_theta") + " --set masss=2 -o " + Out("bad_set") + " --quiet --force");
  CHECK(r.code == 2);
  CHECK(r.output.find("unknown constant 'masss' (did you mean 'm'") == std::string::npos);  // too far for a suggestion
  CHECK(r.output.find("unknown constant 'masss'") != std::string::npos);
}

TEST_CASE("solve: a missing data file is a clear error (exit 2)", "[cli]") {
  std::string model = WriteModel("with_data", R"(name: with_data
independent: s
domain: [0, 1]
data: [kappa]
states: [x]
controls: [u]
dynamics:
  ode: {x: u + kappa(s)}
cost: {lagrange: x^2 + u^2}
boundary: {initial: {x: 1}}
)");
  Run r = Costate("solve " + model + " --data kappa=no_such_file.csv -o " + Out("no_data") + " --quiet --force");
  CHECK(r.code == 2);
  CHECK(r.output.find("data file no_such_file.csv for data function 'kappa' does not exist") != std::string::npos);
  Run missing = Costate("solve " + model + " -o " + Out("no_data") + " --quiet --force");
  CHECK(missing.code == 2);
  CHECK(missing.output.find("no table for data function 'kappa' of " + model +
                            " (--data kappa=FILE, or --data DIR with kappa.csv in DIR)") != std::string::npos);
}

TEST_CASE("solve: --data DIR reads every data function of the model from DIR/NAME.csv", "[cli]") {
  const std::string model = WriteModel("data_dir", R"(name: data_dir
independent: s
domain: [0, 1]
data: [kappa, offset]
states: [x]
controls: [u]
dynamics:
  ode: {x: u + kappa(s)}
cost: {lagrange: (x - offset(s))^2 + u^2}
boundary: {initial: {x: 1}}
)");
  const fs::path dir = Out("data_dir_tables");
  fs::create_directories(dir);
  std::ofstream(dir / "kappa.csv") << "s,kappa\n0,0.5\n1,0.5\n";
  std::ofstream(dir / "offset.csv") << "s,offset\n0,0\n1,2\n";
  std::ofstream(dir / "unused.csv") << "s,unused\n0,0\n1,1\n";
  const fs::path other = Out("data_dir_other.csv");
  std::ofstream(other) << "s,kappa\n0,-0.5\n1,-0.5\n";
  Run by_dir = Costate("solve " + model + " --data " + dir.string() + " -o " + Out("data_dir") + " --quiet --force");
  INFO(by_dir.output);
  REQUIRE(by_dir.code == 0);
  Run by_name = Costate("solve " + model + " --data kappa=" + (dir / "kappa.csv").string() + " --data offset=" +
                        (dir / "offset.csv").string() + " -o " + Out("data_dir_named") + " --quiet --force");
  REQUIRE(by_name.code == 0);
  CHECK(Slurp(Out("data_dir") + "/solution.csv") == Slurp(Out("data_dir_named") + "/solution.csv"));
  // A later --data NAME=FILE wins over the folder's table.
  Run later = Costate("solve " + model + " --data " + dir.string() + " --data kappa=" + other.string() + " -o " +
                      Out("data_dir_later") + " --quiet --force");
  REQUIRE(later.code == 0);
  CHECK(Slurp(Out("data_dir") + "/solution.csv") != Slurp(Out("data_dir_later") + "/solution.csv"));
  // A folder without any of the model's tables, and an argument that is neither form.
  const fs::path empty = Out("data_dir_empty");
  fs::create_directories(empty);
  Run none = Costate("solve " + model + " --data " + empty.string() + " -o " + Out("data_dir_none") + " --quiet --force");
  CHECK(none.code == 2);
  CHECK(none.output.find("--data " + empty.string() +
                         ": the folder holds none of the model's data tables (kappa.csv, offset.csv)") != std::string::npos);
  Run neither = Costate("solve " + model + " --data no_such_folder -o " + Out("data_dir_none") + " --quiet --force");
  CHECK(neither.code == 2);
  CHECK(neither.output.find("--data expects NAME=FILE or a folder, got 'no_such_folder'") != std::string::npos);
}

TEST_CASE("track export --qss: the quasi-steady speed tables, and their errors", "[cli]") {
  const std::string dir = Out("qss_ring");
  fs::remove_all(dir);
  Run r = Costate("track export embedded:costate_ring -o " + dir + " --qss grip=9.81 --qss power=191.667 --qss drag=6.25e-4");
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK(r.output.find("quasi-steady lap on the reference line (periodic): ") != std::string::npos);
  // One row per kappa row, on the same s; V^2 |kappa| within the grip.
  const std::string kappa = Slurp(dir + "/kappa.csv"), speed = Slurp(dir + "/V_qss.csv");
  std::istringstream k(kappa), v(speed);
  std::string kline, vline;
  std::getline(k, kline);
  std::getline(v, vline);
  CHECK(vline == "s,V_qss");
  int rows = 0;
  while (std::getline(k, kline) && std::getline(v, vline)) {
    const auto kc = kline.find(','), vc = vline.find(',');
    REQUIRE(kline.substr(0, kc) == vline.substr(0, vc));
    const double curvature = std::stod(kline.substr(kc + 1)), velocity = std::stod(vline.substr(vc + 1));
    REQUIRE(velocity * velocity * std::fabs(curvature) <= 9.81 * (1 + 1e-12));
    ++rows;
  }
  CHECK(rows > 3000);
  CHECK(!std::getline(v, vline));
  CHECK(fs::exists(dir + "/ax_qss.csv"));
  CHECK(fs::exists(dir + "/ay_qss.csv"));

  Run no_grip = Costate("track export embedded:costate_ring -o " + dir + " --force --qss power=100");
  CHECK(no_grip.code == 2);
  CHECK(no_grip.output.find("--qss: grip is 0, it must be positive and finite (m/s^2)") != std::string::npos);
  Run unknown = Costate("track export embedded:costate_ring -o " + dir + " --force --qss grpi=9.81");
  CHECK(unknown.code == 2);
  CHECK(unknown.output.find("--qss: unknown limit 'grpi' (grip, power, drag, top, start)") != std::string::npos);
  Run open = Costate("track export embedded:u_curve -o " + Out("qss_u_curve") + " --force --qss grip=9.81");
  CHECK(open.code == 2);
  CHECK(open.output.find("--qss: the road is open, so the lap needs its start speed (--qss start=V)") != std::string::npos);
  Run started = Costate("track export embedded:u_curve -o " + Out("qss_u_curve") + " --force --qss grip=9.81 --qss start=20");
  CHECK(started.code == 0);
}

TEST_CASE("solve: a model error names the file and line (exit 2)", "[cli]") {
  std::string model = WriteModel("typo", "name: typo\nindependent: t\ndomain: [0, 1]\nstates: [x]\ndynamics:\n  ode: {x: y}\ncost: {lagrange: x^2}\n");
  Run r = Costate("solve " + model + " -o " + Out("typo") + " --quiet --force");
  CHECK(r.code == 2);
  CHECK(r.output.find(model + ":6:12: error: unknown symbol 'y' in the equation of 'x'") != std::string::npos);
}

TEST_CASE("solve: a diverging Newton is 'not converged' with a reason (exit 1) and still writes the last iterate", "[cli]") {
  // The brachistochrone from its own guess with one iteration allowed (--start guess: under auto, the
  // fall-back through regularised controls converges one iteration per step).
  fs::remove_all(Out("diverge"));
  Run r = Costate("solve " + Example("brachistochrone") + " --max-iterations 1 --start guess -o " + Out("diverge") + " --quiet");
  INFO(r.output);
  CHECK(r.code == 1);
  CHECK(r.output.find("not converged") != std::string::npos);
  CHECK(fs::exists(fs::path(Out("diverge")) / "solution.csv"));
  std::string summary = Slurp(fs::path(Out("diverge")) / "summary.json");
  CHECK(summary.find("\"status\": \"not converged\"") != std::string::npos);
  CHECK(summary.find("IterationLimit") != std::string::npos);
}

TEST_CASE("solve --trace logs every trial step of the Newton iterations", "[cli]") {
  fs::remove_all(Out("traced"));
  Run r = Costate("solve " + Example("brachistochrone") + " --trace -o " + Out("traced") + " --quiet");
  INFO(r.output);
  REQUIRE(r.code == 0);
  const std::string traced = Slurp(fs::path(Out("traced")) / "iterations.log");
  CHECK(traced.find("      trial lambda 1.000e+00") != std::string::npos);
  CHECK(traced.find("accepted") != std::string::npos);
  fs::remove_all(Out("untraced"));
  REQUIRE(Costate("solve " + Example("brachistochrone") + " -o " + Out("untraced") + " --quiet").code == 0);
  CHECK(Slurp(fs::path(Out("untraced")) / "iterations.log").find("trial lambda") == std::string::npos);
}

TEST_CASE("solve: a model producing NaN reports the equation and the mesh point (exit 1)", "[cli]") {
  // sqrt(x - 2) is undefined on the whole guess x = 1: the first residual evaluation fails.
  std::string model = WriteModel("nan_model", R"(name: nan_model
independent: t
domain: [0, 1]
states: [x]
controls: [u]
dynamics:
  ode: {x: u + sqrt(x - 2)}
cost: {lagrange: u^2}
boundary: {initial: {x: 1}, final: {x: 1}}
)");
  fs::remove_all(Out("nan"));
  Run r = Costate("solve " + model + " --mesh 10 -o " + Out("nan") + " --quiet");
  INFO(r.output);
  CHECK(r.code == 1);
  CHECK(r.output.find("non-finite") != std::string::npos);
  CHECK(r.output.find("interval 0 (t = 0.05)") != std::string::npos);
  CHECK(fs::exists(fs::path(Out("nan")) / "summary.json"));
}

TEST_CASE("solve: a mass matrix singular at the guess names the node and the dependent rows (exit 2)", "[cli]") {
  std::string model = WriteModel("singular_mass", R"(name: singular_mass
independent: t
domain: [0, 1]
states: [x, v]
controls: [u]
dynamics:
  implicit:
    - der(x) - v
    - x*der(v) - u
cost: {lagrange: u^2}
boundary: {initial: {x: 0, v: 0}, final: {x: 0, v: 0}}
)");
  Run r = Costate("solve " + model + " -o " + Out("singular") + " --quiet --force");
  CHECK(r.code == 2);
  CHECK(r.output.find("the mass matrix A is singular at node 0 (t = 0): rank 1 of 2; dependent rows 'dynamics 2 (line 9)' "
                      "(states involved: v)") != std::string::npos);
}

TEST_CASE("gen writes deterministic sources and --help documents the exit codes", "[cli]") {
  fs::remove_all(Out("gen_a"));
  fs::remove_all(Out("gen_b"));
  REQUIRE(Costate("gen " + Example("pendulum_theta") + " -o " + Out("gen_a")).code == 0);
  REQUIRE(Costate("gen " + Example("pendulum_theta") + " -o " + Out("gen_b")).code == 0);
  for (const auto& entry : fs::directory_iterator(Out("gen_a")))
    CHECK(Slurp(entry.path()) == Slurp(fs::path(Out("gen_b")) / entry.path().filename()));
  Run help = Costate("--help");
  CHECK(help.code == 0);
  CHECK(help.output.find("  0  converged (the necessary conditions hold, the minimum principle on every interval included)\n"
                         "  1  not converged, or a root where the controls do not minimise H (status \"minimum principle\n"
                         "     violated\", naming the intervals and the control), \"interrupted\" by SIGINT/SIGTERM or\n"
                         "     \"time limit reached\" (the solve stops at its next evaluation); the last iterate is written\n"
                         "  2  bad input, or a result file that cannot be written") != std::string::npos);
}

#include "costate/problem.hpp"
#include "costate/symbolic/generator.hpp"

TEST_CASE("costate_add_model builds a loadable plugin at build time with the model's hash", "[cli]") {
  const std::string model = Example("dadebo");
  costate::Problem problem = costate::Problem::Load(COSTATE_CMAKE_PLUGIN, costate::symbolic::ModelHash(model));
  CHECK(problem.Name() == "dadebo");
  CHECK(problem.NumStates() == 1);
  CHECK(problem.NumControls() == 1);
}
