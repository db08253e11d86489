// `costate verify --shooting OUTDIR` end to end (tag [adapter][cli]): exit 0 on a converged solve,
// 1 when the defect is above the threshold or a node was tampered with, 2 for bad input; the
// table and OUTDIR/verify_shooting.json.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Run {
  int code = -1;
  std::string output;  // stdout and stderr
};

Run Costate(const std::string& args) {
  fs::create_directories(COSTATE_TEST_TMP);
  const std::string command = std::string("cd '") + COSTATE_TEST_TMP + "' && COSTATE_CACHE_DIR='" + COSTATE_TEST_CACHE_DIR +
                              "' '" + COSTATE_EXECUTABLE + "' " + args + " 2>&1";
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
std::string Out(const std::string& name) { return (fs::path(COSTATE_TEST_TMP) / name).string(); }

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Each test case solves into its own directory (ctest -j runs them in parallel).
void SolveInto(const std::string& model, const std::string& dir, const std::string& extra = "") {
  const Run r = Costate("solve " + Example(model) + " -o " + Out(dir) + " --quiet --force " + extra);
  INFO(r.output);
  REQUIRE(r.code == 0);
}

}  // namespace

TEST_CASE("verify --shooting on a converged solve: table, verify_shooting.json, exit 0", "[adapter][idas][cli]") {
  SolveInto("dadebo", "verify_dadebo", "--mesh 100");
  fs::remove(fs::path(Out("verify_dadebo")) / "verify_shooting.json");
  const Run r = Costate("verify --shooting " + Out("verify_dadebo"));
  INFO(r.output);
  CHECK(r.code == 0);
  CHECK_THAT(r.output, Catch::Contains("shooting verification of"));
  CHECK_THAT(r.output, Catch::Contains("window  nodes"));
  CHECK_THAT(r.output, Catch::Contains("overall: passed: max scaled defect"));
  CHECK_THAT(r.output, Catch::Contains("over 25 windows"));
  const std::string json = Slurp(fs::path(Out("verify_dadebo")) / "verify_shooting.json");
  CHECK_THAT(json, Catch::Contains("\"status\": \"passed\""));
  CHECK_THAT(json, Catch::Contains("\"window\": 4"));
  CHECK_THAT(json, Catch::Contains("\"flag\": \"IDA_SUCCESS\""));
  std::smatch m;
  REQUIRE(std::regex_search(json, m, std::regex("\"max_defect\": ([0-9.eE+-]+)")));
  CHECK(std::stod(m[1]) < 1e-6);

  // Options: a longer window, a threshold below the defect (exit 1), --quiet prints one line.
  const Run longer = Costate("verify --shooting " + Out("verify_dadebo") + " --window 10 --rtol 1e-9 --quiet");
  INFO(longer.output);
  CHECK(longer.code == 0);
  CHECK_THAT(longer.output, Catch::Contains("over 10 windows"));
  const Run strict = Costate("verify --shooting " + Out("verify_dadebo") + " --threshold 1e-8 --quiet");
  INFO(strict.output);
  CHECK(strict.code == 1);
  CHECK_THAT(strict.output, Catch::Contains("FAILED: max scaled defect"));
  CHECK_THAT(Slurp(fs::path(Out("verify_dadebo")) / "verify_shooting.json"), Catch::Contains("\"status\": \"failed\""));
}

TEST_CASE("verify --shooting finds a tampered node of solution.csv: exit 1", "[adapter][idas][cli]") {
  SolveInto("dadebo", "verify_dadebo_t", "--mesh 100");
  const fs::path dir = Out("verify_tampered");
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* f : {"summary.json", "solution_midpoints.csv"}) fs::copy_file(fs::path(Out("verify_dadebo_t")) / f, dir / f);
  // Add 1e-3 to lambda_x (column 3: t, x, lambda_x, u) on node 50 (line 52 with the header).
  std::ifstream in(fs::path(Out("verify_dadebo_t")) / "solution.csv");
  std::ofstream out(dir / "solution.csv");
  std::string line;
  for (int k = 0; std::getline(in, line); ++k) {
    if (k == 51) {
      std::vector<std::string> cells;
      std::stringstream s(line);
      for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
      REQUIRE(cells.size() == 4);
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.17g", std::stod(cells[2]) + 1e-3);
      cells[2] = buf;
      line = cells[0] + "," + cells[1] + "," + cells[2] + "," + cells[3];
    }
    out << line << "\n";
  }
  out.close();
  const Run r = Costate("verify --shooting " + dir.string());
  INFO(r.output);
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Catch::Contains("lambda_x at node 50"));
}

TEST_CASE("verify: bad input exits 2 with a clear message", "[adapter][idas][cli]") {
  SolveInto("dadebo", "verify_dadebo_b", "--mesh 100");
  Run r = Costate("verify --shooting " + Out("no_such_dir"));
  CHECK(r.code == 2);
  CHECK_THAT(r.output, Catch::Contains("summary.json does not exist"));
  r = Costate("verify " + Out("verify_dadebo_b"));
  CHECK(r.code == 2);
  CHECK_THAT(r.output, Catch::Contains("unexpected argument"));
  r = Costate("verify --shooting " + Out("verify_dadebo_b") + " --windw 3");
  CHECK(r.code == 2);
  CHECK_THAT(r.output, Catch::Contains("did you mean '--window'?"));
  r = Costate("verify --shooting " + Out("verify_dadebo_b") + " --window 0");
  CHECK(r.code == 2);
  // Another model with the same state names runs (with a note on the hash) and fails on the defect.
  r = Costate("verify --shooting " + Out("verify_dadebo_b") + " --model " + Example("lqr_scalar"));
  INFO(r.output);
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Catch::Contains("differs from the solve's"));
  // A summary that is not JSON.
  const fs::path dir = Out("verify_bad_summary");
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(fs::path(Out("verify_dadebo_b")) / "solution.csv", dir / "solution.csv");
  std::ofstream(dir / "summary.json") << "{\"model\": {\"file\": ";
  r = Costate("verify --shooting " + dir.string());
  INFO(r.output);
  CHECK(r.code == 2);
  CHECK_THAT(r.output, Catch::Contains("invalid JSON"));
  // A raw NUL inside a string (JSON allows no raw control characters): refused at its line, in the
  // file's name, not cut short at the NUL.
  {
    std::ofstream bad(dir / "summary.json", std::ios::binary);
    bad << "{\n\"model\": {\"file\": \"ex" << '\0' << "s.yaml\"}}";
  }
  r = Costate("verify --shooting " + dir.string());
  INFO(r.output);
  CHECK(r.code == 2);
  CHECK_THAT(r.output, Catch::Contains((dir / "summary.json").string() + ":2: invalid JSON: control character in a string (it must be escaped)"));
  // A constant the model does not have.
  std::ofstream(dir / "summary.json") << "{\"model\": {\"file\": \"" << Example("dadebo") << "\"}, \"constants\": {\"masss\": 1}}";
  r = Costate("verify --shooting " + dir.string());
  INFO(r.output);
  CHECK(r.code == 2);
  CHECK_THAT(r.output, Catch::Contains("unknown constant 'masss'"));
}
