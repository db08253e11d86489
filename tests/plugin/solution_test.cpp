#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "costate/discretisation.hpp"
#include "costate/errors.hpp"
#include "costate/output_file.hpp"
#include "costate/solution.hpp"
#include "test_support.hpp"

using costate::Discretisation;
using costate::Mesh;
using costate::MeshSpec;
using costate::Problem;
using costate::Solution;
using Catch::Detail::Approx;

namespace {

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

Mesh Graded(int n, double g) {
  MeshSpec spec;
  spec.intervals = n;
  spec.grading = g;
  return Mesh::Build(spec, 0.0, 1.0);
}

Solution Solved(Discretisation& d) {
  std::vector<double> z = d.InitialGuess();
  REQUIRE(costate_test::NewtonSolve(d, &z) < 1e-10);
  Solution s;
  REQUIRE(d.MakeSolution(z.data(), &s).ok());
  return s;
}

bool Contains(const std::vector<std::string>& notes, const std::string& text) {
  for (const std::string& n : notes)
    if (n.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("a solution carries nodes, y, rho and controls", "[plugin][solution]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO);
  Discretisation d(p, Graded(10, 0.5));
  const Solution s = Solved(d);
  CHECK(s.model_name == "dadebo");
  CHECK(s.independent == "t");
  CHECK(s.nodes == d.GetMesh().Nodes());
  CHECK(s.Intervals() == 10);
  CHECK(s.rho.empty());
  REQUIRE(s.u_midpoints.size() == 10u);
  REQUIRE(s.u_nodes.size() == 11u);
  for (int k = 0; k < 10; ++k) CHECK(s.ControlAtMidpoint(k, 0) == Approx(0.25 * (s.Costate(k, 0) + s.Costate(k + 1, 0))));
  CHECK(s.ControlAtNode(0, 0) == s.ControlAtMidpoint(0, 0));
  CHECK(s.ControlAtNode(10, 0) == s.ControlAtMidpoint(9, 0));
  // Interior nodes: linear between the adjacent midpoints.
  const Mesh& m = d.GetMesh();
  const double w = (m.Node(3) - m.Midpoint(2)) / (m.Midpoint(3) - m.Midpoint(2));
  CHECK(s.ControlAtNode(3, 0) == Approx((1 - w) * s.ControlAtMidpoint(2, 0) + w * s.ControlAtMidpoint(3, 0)));
  CHECK(s.PhysicalNodes() == s.nodes);
}

TEST_CASE("CSV round trip", "[plugin][solution]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO);
  Discretisation d(p, Graded(12, 0.3));
  const Solution s = Solved(d);
  const std::string path = costate_test::TmpPath("solution.csv");
  s.WriteCsv(path);
  CHECK(Solution::MidpointPath(path) == costate_test::TmpPath("solution_midpoints.csv"));
  CHECK(Solution::MidpointPath("dir.v2/out") == "dir.v2/out_midpoints");

  const std::vector<std::string> lines = Lines(path);
  REQUIRE(lines.size() == 14u);
  CHECK(lines[0] == "t,x,lambda_x,u");
  CHECK(lines[1].rfind("0,1,", 0) == 0);
  const std::vector<std::string> mid = Lines(Solution::MidpointPath(path));
  REQUIRE(mid.size() == 13u);
  CHECK(mid[0] == "t,u");

  std::vector<std::string> notes;
  const Solution r = Solution::ReadCsv(path, p, &notes);
  CHECK(notes.empty());
  CHECK(r.nodes == s.nodes);  // 17 significant digits: exact
  CHECK(r.y == s.y);
  CHECK(r.u_midpoints == s.u_midpoints);
  CHECK(r.u_nodes == s.u_nodes);
  CHECK(r.rho.empty());

  SECTION("a subnormal value (written by an earlier solve) reads back as itself; an overflow is an error") {
    Solution tiny = s;
    tiny.y[1] = -4.9406564584124654e-324;  // the smallest subnormal: strtod reports ERANGE for it
    tiny.WriteCsv(path);
    CHECK(Solution::ReadCsv(path, p).y[1] == tiny.y[1]);
    std::ofstream(path) << "t,x,lambda_x,u\n0,1e999,0,0\n1,1,0,0\n";
    CHECK_THROWS_WITH(Solution::ReadCsv(path, p), Catch::Contains("cannot parse '1e999' as a number (column 2)"));
  }
}

TEST_CASE("reading a partial or foreign CSV", "[plugin][solution]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO);
  const std::string partial = costate_test::TmpPath("partial.csv");
  std::ofstream(partial) << "t,x,extra\n0,1,7\n0.5,0.9,7\n1,1,7\n";
  std::vector<std::string> notes;
  const Solution s = Solution::ReadCsv(partial, p, &notes);
  CHECK(Contains(notes, "no column 'lambda_x', the costate starts at 0"));
  CHECK(Contains(notes, "no column for control 'u', it starts from the model's guess"));
  CHECK(Contains(notes, "ignored column(s) extra"));
  CHECK(s.Costate(1, 0) == 0.0);
  CHECK(s.State(1, 0) == 0.9);
  CHECK(std::isnan(s.ControlAtMidpoint(0, 0)));

  // Controls only at the nodes: the midpoints take the average.
  const std::string nodes_only = costate_test::TmpPath("nodes_only.csv");
  std::ofstream(nodes_only) << "t,x,lambda_x,u\n0,1,0,1\n0.5,1,0,2\n1,1,0,4\n";
  const Solution n = Solution::ReadCsv(nodes_only, p);
  CHECK(n.u_midpoints == std::vector<double>{1.5, 3.0});

  const std::string no_state = costate_test::TmpPath("no_state.csv");
  std::ofstream(no_state) << "t,lambda_x\n0,1\n1,1\n";
  CHECK_THROWS_WITH(Solution::ReadCsv(no_state, p), no_state + ": no column for state 'x'");
  const std::string bad = costate_test::TmpPath("bad_solution.csv");
  std::ofstream(bad) << "t,x\n0,1\n0.5,oops\n";
  CHECK_THROWS_WITH(Solution::ReadCsv(bad, p), bad + ":3: cannot parse 'oops' as a number (column 2)");
}

TEST_CASE("interpolation onto another mesh and warm starts", "[plugin][solution]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO);
  Discretisation coarse(p, Mesh::Uniform(20, 0.0, 1.0));
  const Solution s = Solved(coarse);

  const Solution fine = s.InterpolateOnto(Mesh::Uniform(37, 0.0, 1.0));
  CHECK(fine.Intervals() == 37);
  REQUIRE(fine.u_midpoints.size() == 37u);
  for (int k = 0; k <= 37; ++k) {
    const double t = fine.nodes[k];
    // Discretisation error of N = 20 plus interpolation error, both about 3e-4.
    CHECK(fine.State(k, 0) == Approx(costate_test::XStar(t)).margin(1e-3));
    CHECK(fine.Costate(k, 0) == Approx(costate_test::LambdaStar(t)).margin(3e-3));
  }
  for (int k = 1; k < 36; ++k)
    CHECK(fine.ControlAtMidpoint(k, 0) == Approx(0.5 * costate_test::LambdaStar(0.5 * (fine.nodes[k] + fine.nodes[k + 1]))).margin(3e-3));
  // The first and last new midpoints lie beyond the old ones: held constant.
  CHECK(fine.ControlAtMidpoint(0, 0) == s.ControlAtMidpoint(0, 0));
  CHECK(fine.ControlAtMidpoint(36, 0) == s.ControlAtMidpoint(19, 0));
  CHECK_THROWS_WITH(s.InterpolateOnto(Mesh::Uniform(5, 0.0, 2.0)),
                    "the solution covers [0, 1] but the new mesh spans [0, 2]");

  // A warm start from a file written on another mesh converges at once (the problem is linear).
  const std::string path = costate_test::TmpPath("coarse.csv");
  s.WriteCsv(path);
  Discretisation d(p, Graded(50, 0.4));
  std::vector<std::string> notes;
  std::vector<double> z = d.UnknownsFrom(Solution::ReadCsv(path, p, &notes), &notes);
  CHECK(Contains(notes, "interpolated the guess from 20 to 50 intervals"));
  CHECK(z[d.NodeOffset(10)] == Approx(costate_test::XStar(d.GetMesh().Node(10))).margin(1e-3));
  CHECK(costate_test::NewtonSolve(d, &z, 2) < 1e-10);

  Solution foreign = s;
  foreign.state_names = {"y"};
  CHECK_THROWS_WITH(d.UnknownsFrom(foreign), "the solution has states (y) but model 'dadebo' has (x)");
}

TEST_CASE("boundary parameters of a read solution are guessed from its ends", "[plugin][solution]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO_FREE_INITIAL);
  Discretisation d(p, Mesh::Uniform(30, 0.0, 1.0));
  const Solution s = Solved(d);
  REQUIRE(s.rho.size() == 1u);
  const std::string path = costate_test::TmpPath("free_initial.csv");
  s.WriteCsv(path);
  const Solution r = Solution::ReadCsv(path, p);
  CHECK(r.rho.empty());
  Discretisation e(p, Mesh::Uniform(45, 0.0, 1.0));
  std::vector<std::string> notes;
  const std::vector<double> z = e.UnknownsFrom(r, &notes);
  CHECK(Contains(notes, "boundary parameters guessed from the ends of the solution (eval_param_guess)"));
  CHECK(z.back() == s.State(0, 0));  // rho = x(0)
  // An in-memory solution keeps its rho.
  Solution with_rho = s;
  with_rho.rho = {0.123};
  CHECK(e.UnknownsFrom(with_rho).back() == 0.123);
}

TEST_CASE("free final time: normalised and physical columns", "[plugin][solution]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_MIN_TIME);
  Discretisation d(p, Mesh::Uniform(4, 0.0, 1.0));
  const std::vector<double> guess = d.InitialGuess();  // t_f = 2
  Solution s;
  REQUIRE(d.MakeSolution(guess.data(), &s).ok());
  CHECK(s.free_final);
  CHECK(s.PhysicalNodes() == std::vector<double>{0.0, 0.5, 1.0, 1.5, 2.0});
  const std::string path = costate_test::TmpPath("min_time.csv");
  s.WriteCsv(path);
  const std::vector<std::string> lines = Lines(path);
  REQUIRE(lines.size() == 6u);
  CHECK(lines[0] == "t_normalised,t,x,t_f,lambda_x,lambda_t_f,u");
  CHECK(lines[3] == "0.5,1,0.5,2,1,0,0.5");
  const std::vector<std::string> mid = Lines(Solution::MidpointPath(path));
  CHECK(mid[0] == "t_normalised,t,u");
  CHECK(mid[1] == "0.125,0.25,0.5");
  const Solution r = Solution::ReadCsv(path, p);
  CHECK(r.nodes == s.nodes);
  CHECK(r.y == s.y);

  // Without the normalised column the physical time is normalised by its own range.
  const std::string physical = costate_test::TmpPath("min_time_physical.csv");
  std::ofstream(physical) << "t,x,t_f,lambda_x,lambda_t_f,u\n0,0,1.5,1,0,1\n0.75,0.5,1.5,1,0,1\n1.5,1,1.5,1,0,1\n";
  const Solution q = Solution::ReadCsv(physical, p);
  CHECK(q.nodes == std::vector<double>{0.0, 0.5, 1.0});
  std::vector<double> z = d.UnknownsFrom(q);
  CHECK(z[d.NodeOffset(1) + 1] == 1.5);
  REQUIRE(costate_test::NewtonSolve(d, &z) < 1e-12);
  CHECK(z[d.NodeOffset(4) + 1] == Approx(1.0));
}

TEST_CASE("result files are replaced whole or not at all", "[plugin][solution]") {
  const std::string dir = std::string(COSTATE_TEST_TMP) + "/atomic";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/summary.json";
  costate::WriteFileAtomically(path, "old");
  costate::WriteFileAtomically(path, "new contents");
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(text == "new contents");
  int leftovers = 0;  // no temporary file stays behind
  for (const auto& entry : std::filesystem::directory_iterator(dir)) leftovers += entry.path().filename() != "summary.json";
  CHECK(leftovers == 0);
  // A directory that cannot hold the file (here: its parent is a regular file): the path and the
  // system's reason, and the old file is untouched.
  CHECK_THROWS_WITH(costate::WriteFileAtomically(path + "/inside", "x"),
                    Catch::Contains("cannot write " + path + "/inside") && Catch::Contains("Not a directory"));
  std::ifstream again(path);
  CHECK(std::string((std::istreambuf_iterator<char>(again)), std::istreambuf_iterator<char>()) == "new contents");
}
