// [adapter] IDAS shooting verification (adapters/idas, method.md section 7):
// the defect of converged midpoint solutions of the smooth examples is small and falls like h^2;
// a perturbed node is found; integration failures are reported with their window.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "costate/discretisation.hpp"
#include "costate/errors.hpp"
#include "costate/idas/shooting_verification.hpp"
#include "costate/newton/newton_solver.hpp"
#include "costate/symbolic/generator.hpp"

namespace {

costate::Problem LoadModel(const std::string& path) {
  costate::symbolic::BuildOptions options;
  options.cache_dir = COSTATE_TEST_CACHE_DIR;
  auto build = costate::symbolic::BuildPlugin(path, options);
  return costate::Problem::Load(build.plugin_path, build.hash);
}

costate::Problem LoadExample(const std::string& name) {
  return LoadModel(std::string(COSTATE_EXAMPLES_DIR) + "/" + name + ".yaml");
}

struct Solved {
  costate::Solution solution;
  std::vector<double> constants;
  bool converged = false;
};

// As tests/examples/examples_test.cpp: uniform mesh, the model's guess, Newton to 1e-11.
Solved Solve(const costate::Problem& problem, int intervals) {
  costate::Discretisation disc(problem, costate::Mesh::Uniform(intervals, problem.MeshBegin(), problem.MeshEnd()));
  std::vector<double> z = disc.InitialGuess();
  costate::NewtonOptions options;
  options.tolerance = 1e-11;
  Solved s;
  s.converged = costate::SolveNewton(options, disc, &z).Converged();
  REQUIRE(disc.MakeSolution(z.data(), &s.solution).ok());
  s.constants = disc.Constants();
  return s;
}

// COSTATE_TEST_VERBOSE=1 prints the tables.
void Show(const std::string& title, const costate::ShootingReport& r) {
  if (std::getenv("COSTATE_TEST_VERBOSE")) std::cout << "---- " << title << "\n" << r.Table();
}

costate::ShootingReport Verify(const costate::Problem& problem, const Solved& s, int window, bool frozen = false) {
  costate::ShootingOptions options;
  options.window = window;
  options.frozen_controls = frozen;
  costate::ShootingVerification check(problem, s.constants, {}, options);
  return check.Run(s.solution);
}

}  // namespace

TEST_CASE("shooting defect of the smooth examples: below 1e-6 on the fine mesh, ratio 4 under refinement",
          "[adapter][idas]") {
  // The defect of a window of length L is about L h^2 C: at a fixed window length (the window in
  // intervals doubles with N) it falls like h^2.
  struct Case { const char* name; int intervals; int window; };
  const Case cases[] = {
      {"dadebo", 100, 4},           // fine: N = 200, window 8 (length 0.04)
      {"hager", 100, 4},
      {"lqr_scalar", 100, 4},
      {"oscillator", 1600, 4},      // 20 time units: h = 1/80 .. 1/160, window length 0.05
      {"brachistochrone", 200, 4},  // normalised time
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const costate::Problem problem = LoadExample(c.name);
    const Solved coarse = Solve(problem, c.intervals), fine = Solve(problem, 2 * c.intervals);
    REQUIRE(coarse.converged);
    REQUIRE(fine.converged);
    const costate::ShootingReport rc = Verify(problem, coarse, c.window), rf = Verify(problem, fine, 2 * c.window);
    Show(std::string(c.name) + " N = " + std::to_string(c.intervals), rc);
    Show(std::string(c.name) + " N = " + std::to_string(2 * c.intervals), rf);
    INFO("coarse (N = " << c.intervals << ", window " << c.window << "): " << rc.message);
    INFO("fine (N = " << 2 * c.intervals << ", window " << 2 * c.window << "): " << rf.message);
    REQUIRE(rc.ok);
    REQUIRE(rf.ok);
    REQUIRE(rc.windows.size() == rf.windows.size());
    CHECK(rf.max_defect < 1e-6);
    CHECK(rf.Passed());
    // The max, and the RMS of the defects at the window ends (the nodes both meshes share; the
    // RMS over all compared nodes weights the window's start differently on the two meshes).
    double sc = 0.0, sf = 0.0;
    for (size_t w = 0; w < rc.windows.size(); ++w) {
      CHECK(rc.windows[w].z_end == Approx(rf.windows[w].z_end));
      sc += rc.windows[w].end_defect * rc.windows[w].end_defect;
      sf += rf.windows[w].end_defect * rf.windows[w].end_defect;
    }
    const double ratio = rc.max_defect / rf.max_defect, end_ratio = std::sqrt(sc / sf);
    INFO("max defect ratio " << ratio << ", RMS ratio of the window-end defects " << end_ratio);
    CHECK(ratio > 3.5);
    CHECK(ratio < 4.5);
    CHECK(end_ratio > 3.5);
    CHECK(end_ratio < 4.5);
  }
}

TEST_CASE("state-dependent mass matrix (double pendulum, Lagrange's equations) with a barrier-bounded torque: ratio 4, "
          "also with the controls frozen", "[adapter][idas]") {
  // A(x) carries the pendulum's mass matrix, so T = W^T - W and d(M v)/dy are not zero here.
  const costate::Problem problem = LoadExample("double_pendulum");
  const Solved coarse = Solve(problem, 300), fine = Solve(problem, 600);
  REQUIRE(coarse.converged);
  REQUIRE(fine.converged);
  const costate::ShootingReport rc = Verify(problem, coarse, 4), rf = Verify(problem, fine, 8);
  Show("double_pendulum N = 300", rc);
  Show("double_pendulum N = 600", rf);
  INFO(rc.message << "\n" << rf.message);
  REQUIRE(rc.ok);
  REQUIRE(rf.ok);
  CHECK(rf.max_defect < 2e-4);
  const double ratio = rc.max_defect / rf.max_defect;
  INFO("ratio " << ratio);
  CHECK(ratio > 3.5);
  CHECK(ratio < 4.5);

  // Frozen controls (the solution's own, held on each interval): the same h^2 under refinement.
  const costate::ShootingReport fc = Verify(problem, coarse, 4, true), ff = Verify(problem, fine, 8, true);
  Show("double_pendulum frozen N = 300", fc);
  Show("double_pendulum frozen N = 600", ff);
  INFO(fc.message << "\n" << ff.message);
  REQUIRE(fc.ok);
  REQUIRE(ff.ok);
  CHECK(ff.max_defect < 1e-3);
  const double frozen_ratio = fc.max_defect / ff.max_defect;
  INFO("frozen ratio " << frozen_ratio);
  CHECK(frozen_ratio > 3.5);
  CHECK(frozen_ratio < 4.5);
  // The controls come from the solution, not from g = 0: 1 % more torque on every interval shows.
  Solved tampered = fine;
  for (double& u : tampered.solution.u_midpoints) u *= 1.01;
  const costate::ShootingReport rt = Verify(problem, tampered, 8, true);
  INFO(rt.message);
  CHECK(rt.max_defect > 10 * ff.max_defect);
  CHECK(Verify(problem, tampered, 8).max_defect == Approx(rf.max_defect));
  // Without the controls there is nothing to freeze.
  Solved without = fine;
  without.solution.u_midpoints.clear();
  CHECK_THROWS_WITH(Verify(problem, without, 8, true), Catch::Contains("frozen controls need the solution's midpoint values of control"));
}

TEST_CASE("at a fixed number of intervals per window the defect falls like h^3 (window length shrinks with h)",
          "[adapter][idas]") {
  const costate::Problem problem = LoadExample("dadebo");
  const costate::ShootingReport rc = Verify(problem, Solve(problem, 100), 4), rf = Verify(problem, Solve(problem, 200), 4);
  REQUIRE(rc.ok);
  REQUIRE(rf.ok);
  const double ratio = rc.max_defect / rf.max_defect;
  INFO("ratio " << ratio);
  CHECK(ratio > 7.0);
  CHECK(ratio < 9.0);
}

TEST_CASE("a perturbed costate at one node gives a large defect in the windows containing it", "[adapter][idas]") {
  const costate::Problem problem = LoadExample("dadebo");
  const int intervals = 200, window = 8;
  Solved s = Solve(problem, intervals);
  REQUIRE(s.converged);
  const int n = problem.NumStates();
  for (int node : {50, 52}) {  // a window's last node (and the next one's start), and an inner node
    INFO("perturbed node " << node);
    Solved p = s;
    p.solution.y[static_cast<size_t>(node) * 2 * n + n] += 1e-3;  // lambda_x
    const costate::ShootingReport r = Verify(problem, p, window);
    Show("dadebo, lambda_x + 1e-3 at node " + std::to_string(node), r);
    INFO(r.Table());
    REQUIRE(r.ok);
    CHECK_FALSE(r.Passed());
    CHECK(r.max_defect > 1e-4);
    const std::vector<int> containing = r.WindowsContaining(node);
    CHECK(containing.size() == (node % window == 0 ? 2u : 1u));
    for (const costate::ShootingWindow& w : r.windows) {
      const bool contains = std::find(containing.begin(), containing.end(), w.index) != containing.end();
      INFO("window " << w.index << " nodes " << w.first_node << "-" << w.last_node << ": " << w.max_defect);
      if (contains) {
        CHECK(w.max_defect > 1e-4);
        CHECK(w.worst_name == "lambda_x");
      } else {
        CHECK(w.max_defect < 1e-6);
      }
    }
    CHECK(std::find(containing.begin(), containing.end(), r.worst_window) != containing.end());
  }
}

TEST_CASE("a non-finite residual during the integration is reported with its window, not a crash", "[adapter][idas]") {
  // sqrt_domain: x' = lambda, lambda' = 1/(2 sqrt(x)), NaN for x < 0. A hand-made trajectory
  // x = 1 - 2 t, lambda = -2 on 10 intervals: window 1 starts at x = 0.2 and crosses x = 0.
  const costate::Problem problem = LoadModel(std::string(COSTATE_IDAS_FIXTURES_DIR) + "/sqrt_domain.yaml");
  costate::Discretisation disc(problem, costate::Mesh::Uniform(10, 0.0, 1.0));
  const std::vector<double> z = disc.InitialGuess();  // the guess above at the nodes
  costate::Solution s;
  // The guess is defined everywhere but its controls are not (x < 0 makes n non-finite), so
  // build the solution by hand.
  s.model_name = problem.Name();
  s.independent = problem.Independent();
  s.state_names = problem.StateNames();
  s.control_names = problem.ControlNames();
  s.nodes = disc.GetMesh().Nodes();
  s.y.assign(z.begin(), z.begin() + disc.ParamOffset());
  s.u_midpoints.assign(10, -2.0);
  costate::ShootingOptions options;
  options.window = 4;
  costate::ShootingVerification check(problem, {}, {}, options);
  costate::ShootingReport r;
  REQUIRE_NOTHROW(r = check.Run(s));
  Show("sqrt_domain", r);
  INFO(r.Table());
  REQUIRE(r.windows.size() == 3);
  CHECK_FALSE(r.ok);
  CHECK_FALSE(r.Passed());
  CHECK(r.windows[0].ok);  // x from 1 to 0.2: finite
  const costate::ShootingWindow& w1 = r.windows[1];
  CHECK_FALSE(w1.ok);
  CHECK(w1.flag.rfind("IDA_", 0) == 0);
  CHECK(w1.flag != "IDA_SUCCESS");
  CHECK(w1.failed_at > 0.4);
  CHECK(w1.failed_at < 0.8);
  CHECK_THAT(w1.message, Catch::Contains("window 1 (nodes 4-8"));
  CHECK_THAT(w1.message, Catch::Contains("IDAS failed with"));
  CHECK_THAT(w1.message, Catch::Contains("non-finite value in equation"));
  // Window 2 starts at x = -0.6: the consistent y' already fails.
  const costate::ShootingWindow& w2 = r.windows[2];
  CHECK_FALSE(w2.ok);
  CHECK(w2.flag == "EVALUATION");
  CHECK_THAT(w2.message, Catch::Contains("window 2 (nodes 8-10"));
  CHECK_THAT(w2.message, Catch::Contains("cannot start"));
  CHECK(r.failed_windows == 2);
  CHECK_THAT(r.message, Catch::Contains("2 of 3 windows failed; first: window 1"));
}

TEST_CASE("shooting checks the flow only: Dadebo's solution passes for Hager, the boundary residual tells them apart",
          "[adapter][idas]") {
  // Hager with v = u + x/2 is x' = v, cost v^2 + x^2: Dadebo's Hamiltonian flow in (x, lambda).
  // Dadebo fixes x(1) = 1, Hager leaves it free (lambda(1) = 0).
  const costate::Problem dadebo = LoadExample("dadebo"), hager = LoadExample("hager");
  const Solved s = Solve(dadebo, 100);
  const costate::ShootingReport own = Verify(dadebo, s, 4), other = Verify(hager, s, 4);
  REQUIRE(own.Passed());
  CHECK(other.Passed());
  CHECK(other.max_defect == Approx(own.max_defect).epsilon(1e-3));
  CHECK(own.boundary_residual < 1e-10);
  INFO(other.boundary_worst);
  CHECK(other.boundary_residual > 0.1);
}

TEST_CASE("bad input is an InputError: another model's solution, a wrong domain, invalid options", "[adapter][idas]") {
  const costate::Problem dadebo = LoadExample("dadebo"), osc = LoadExample("oscillator");
  const Solved s = Solve(dadebo, 20);
  costate::ShootingVerification check(osc);
  CHECK_THROWS_AS(check.Run(s.solution), costate::InputError);
  costate::ShootingVerification own(dadebo);
  costate::Solution shifted = s.solution;
  for (double& z : shifted.nodes) z += 0.5;
  CHECK_THROWS_WITH(own.Run(shifted), Catch::Contains("is posed on [0, 1]"));
  costate::ShootingOptions bad;
  bad.window = 0;
  CHECK_THROWS_AS(costate::ShootingVerification(dadebo, {}, {}, bad), costate::InputError);
  CHECK_THROWS_AS(costate::ShootingVerification(dadebo, {1.0, 2.0, 3.0}), costate::InputError);
  // A window longer than the mesh is one window.
  costate::ShootingOptions whole;
  whole.window = 1000;
  own.SetOptions(whole);
  const costate::ShootingReport r = own.Run(s.solution);
  CHECK(r.windows.size() == 1);
  CHECK(r.windows[0].last_node == 20);
}
