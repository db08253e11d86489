// `costate verify --direct OUTDIR`, `costate solve --guess direct` and `--solver ipopt` end to end
// (exit codes, files, messages).
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdio>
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

Run Costate(const std::string& args) {
  fs::create_directories(COSTATE_TEST_TMP_DIR);
  const std::string command = std::string("cd '") + COSTATE_TEST_TMP_DIR + "' && COSTATE_CACHE_DIR='" + COSTATE_TEST_CACHE_DIR +
                              "' '" + COSTATE_EXE + "' " + args + " 2>&1";
  Run r;
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  char buf[4096];
  size_t got;
  while ((got = fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, got);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string Example(const std::string& name) { return std::string(COSTATE_EXAMPLES_DIR) + "/" + name + ".yaml"; }
std::string Out(const std::string& name) { return (fs::path(COSTATE_TEST_TMP_DIR) / name).string(); }
std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("verify --direct passes on a converged solve and maps failures to exit codes", "[adapter][cli]") {
  fs::remove_all(Out("pendulum"));
  Run r = Costate("solve " + Example("pendulum_theta") + " --mesh 60 -o " + Out("pendulum") + " --quiet");
  INFO(r.output);
  REQUIRE(r.code == 0);

  r = Costate("verify --direct " + Out("pendulum"));
  INFO(r.output);
  CHECK(r.code == 0);
  CHECK(r.output.find("passed: relative objective gap") != std::string::npos);
  CHECK(r.output.find("Solve_Succeeded") != std::string::npos);
  const std::string json = Slurp(fs::path(Out("pendulum")) / "verify_direct.json");
  CHECK(json.find("\"status\": \"passed\"") != std::string::npos);
  CHECK(json.find("\"ipopt_status_name\": \"Solve_Succeeded\"") != std::string::npos);
  CHECK(fs::exists(fs::path(Out("pendulum")) / "direct_solution.csv"));

  // From the model's guess: the same optimum.
  r = Costate("verify --direct " + Out("pendulum") + " --start guess --quiet");
  INFO(r.output);
  CHECK(r.code == 0);

  // Ipopt stopped early: exit 1 with Ipopt's status name.
  r = Costate("verify --direct " + Out("pendulum") + " --start guess --max-iterations 1 --quiet");
  INFO(r.output);
  CHECK(r.code == 1);
  CHECK(r.output.find("Maximum_Iterations_Exceeded") != std::string::npos);

  // A linear solver this Ipopt lacks (ma97 would make it exit(1)): exit 2 before Ipopt runs.
  r = Costate("verify --direct " + Out("pendulum") + " --linear-solver ma97");
  INFO(r.output);
  CHECK(r.code == 2);
  CHECK(r.output.find("linear solver 'ma97' is not available") != std::string::npos);

  r = Costate("verify --direct " + Out("pendulum") + " --hesian exact");
  CHECK(r.code == 2);
  CHECK(r.output.find("did you mean '--hessian'") != std::string::npos);

  r = Costate("verify --direct " + Out("no_such_dir"));
  CHECK(r.code == 2);
  CHECK(r.output.find("does not exist") != std::string::npos);
}

TEST_CASE("solve --guess direct and --solver ipopt", "[adapter][cli]") {
  fs::remove_all(Out("brach_direct"));
  Run r = Costate("solve " + Example("brachistochrone") + " --mesh 200 --guess direct -o " + Out("brach_direct"));
  INFO(r.output);
  CHECK(r.code == 0);
  CHECK(r.output.find("guess: direct guess on 50 intervals: ipopt: Converged (Solve_Succeeded)") != std::string::npos);

  fs::remove_all(Out("dadebo_ipopt"));
  r = Costate("solve " + Example("dadebo") + " --solver ipopt -o " + Out("dadebo_ipopt") + " --quiet");
  INFO(r.output);
  CHECK(r.code == 0);
  const std::string json = Slurp(fs::path(Out("dadebo_ipopt")) / "summary.json");
  CHECK(json.find("\"backend_code_name\": \"Solve_Succeeded\"") != std::string::npos);

  r = Costate("solve " + Example("dadebo") + " --solver ipopt --solver-option linear_solver=ma86 -o " + Out("dadebo_ma86"));
  INFO(r.output);
  CHECK(r.code == 2);
  CHECK(r.output.find("MUMPS only") != std::string::npos);
}
