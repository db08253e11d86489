// der() of expressions and the lagrangian: section give the equations one would expand by hand.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include "costate/discretisation.hpp"
#include "costate/newton/newton_solver.hpp"
#include "costate/symbolic/ocp.hpp"

using costate::symbolic::Ocp;
using GiNaC::ex;

namespace {

std::string Example(const std::string& name) { return std::string(COSTATE_EXAMPLES_DIR) + "/" + name + ".yaml"; }

std::string WriteModel(const std::string& name, const std::string& text) {
  std::string path = std::string(COSTATE_TEST_TMP_DIR) + "/" + name + ".yaml";
  std::ofstream(path) << text;
  return path;
}

// Substitution taking the symbols of `from` to the symbols of the same name in `to`.
GiNaC::exmap SameNames(const Ocp& from, const Ocp& to) {
  GiNaC::exmap m;
  auto map = [&](const std::vector<GiNaC::realsymbol>& a, const std::vector<GiNaC::realsymbol>& b) {
    for (const auto& s : a)
      for (const auto& t : b)
        if (s.get_name() == t.get_name()) m[s] = t;
  };
  map(from.x, to.x);
  map(from.u, to.u);
  map(from.c, to.c);
  return m;
}

void RequireSameDynamics(const Ocp& a, const Ocp& b) {
  REQUIRE(a.n() == b.n());
  GiNaC::exmap m = SameNames(a, b);
  for (int i = 0; i < a.n(); ++i) {
    for (int j = 0; j < a.n(); ++j) {
      INFO("A(" << i << ", " << j << "): " << a.A(i, j) << " vs " << b.A(i, j));
      CHECK(GiNaC::normal(GiNaC::expand(a.A(i, j).subs(m) - b.A(i, j))).is_zero());
    }
    INFO("b(" << i << "): " << a.b[i] << " vs " << b.b[i]);
    CHECK(GiNaC::normal(GiNaC::expand(a.b[i].subs(m) - b.b[i])).is_zero());
  }
}

ex Sym(const Ocp& ocp, const std::string& name) {
  for (const auto& s : ocp.x) if (s.get_name() == name) return s;
  for (const auto& s : ocp.u) if (s.get_name() == name) return s;
  for (const auto& s : ocp.c) if (s.get_name() == name) return s;
  FAIL("no symbol " << name);
  return 0;
}

}  // namespace

TEST_CASE("the pendulum through lagrangian: equals the hand-expanded natural-coordinate residuals", "[multibody]") {
  Ocp hand = costate::symbolic::ParseModel(Example("pendulum_natural"));
  Ocp lagrange = costate::symbolic::ParseModel(Example("pendulum_lagrangian"));
  RequireSameDynamics(lagrange, hand);
  // ... and so the same necessary conditions (the costate rows of M y' + n).
  costate::symbolic::DeriveConditions(hand);
  costate::symbolic::DeriveConditions(lagrange);
  GiNaC::exmap m = SameNames(lagrange, hand);
  for (int i = 0; i < hand.n(); ++i) m[lagrange.lambda[i]] = hand.lambda[i];
  for (int i = 0; i < 2 * hand.n(); ++i)
    CHECK(GiNaC::normal(GiNaC::expand(lagrange.n_vec[i].subs(m) - hand.n_vec[i])).is_zero());
}

TEST_CASE("double pendulum through lagrangian: textbook mass matrix, Coriolis and gravity terms", "[multibody]") {
  Ocp o = costate::symbolic::ParseModel(Example("double_pendulum"));
  // States in order: th1, w1, th2, w2 (each coordinate with its rate); rows: kinematics, then Lagrange.
  REQUIRE(o.state_names == std::vector<std::string>{"th1", "w1", "th2", "w2"});
  ex th1 = Sym(o, "th1"), th2 = Sym(o, "th2"), w1 = Sym(o, "w1"), w2 = Sym(o, "w2"), tau = Sym(o, "tau");
  ex m1 = Sym(o, "m1"), m2 = Sym(o, "m2"), l1 = Sym(o, "l1"), l2 = Sym(o, "l2"), g = Sym(o, "g");
  const int r1 = 2, r2 = 3, c_w1 = 1, c_w2 = 3;  // Lagrange rows and rate columns
  auto zero = [](const ex& e) { return GiNaC::normal(GiNaC::expand(e)).is_zero(); };
  CHECK(zero(o.A(r1, c_w1) - (m1 + m2) * l1 * l1));
  CHECK(zero(o.A(r1, c_w2) - m2 * l1 * l2 * GiNaC::cos(th1 - th2)));
  CHECK(zero(o.A(r2, c_w1) - m2 * l1 * l2 * GiNaC::cos(th1 - th2)));
  CHECK(zero(o.A(r2, c_w2) - m2 * l2 * l2));
  CHECK(zero(o.A(r1, 0)));  // no der(th) in the Lagrange rows: q' = qdot is substituted
  CHECK(zero(o.b[r1] - (m2 * l1 * l2 * GiNaC::sin(th1 - th2) * w2 * w2 + (m1 + m2) * g * l1 * GiNaC::sin(th1) - tau)));
  CHECK(zero(o.b[r2] - (-m2 * l1 * l2 * GiNaC::sin(th1 - th2) * w1 * w1 + m2 * g * l2 * GiNaC::sin(th2))));
  CHECK(zero(o.A(0, 0) - 1));  // kinematics th1' - w1 = 0
  CHECK(zero(o.b[0] + w1));
}

TEST_CASE("double pendulum in minimal coordinates: the swing converges and holds the final position", "[multibody]") {
  costate::symbolic::BuildOptions options;
  options.cache_dir = COSTATE_TEST_CACHE_DIR;
  auto build = costate::symbolic::BuildPlugin(Example("double_pendulum"), options);
  costate::Problem problem = costate::Problem::Load(build.plugin_path, build.hash);
  costate::Discretisation disc(problem, costate::Mesh::Uniform(300, 0.0, 3.0));
  std::vector<double> z = disc.InitialGuess();
  costate::NewtonSummary s = costate::SolveNewton({}, disc, &z);
  REQUIRE(s.Converged());
  std::vector<double> u;
  REQUIRE(disc.Controls(z.data(), &u).ok());
  // The boundary maps hold exactly at the final node; the barrier keeps the torque inside its bounds.
  const int n = problem.NumStates();
  const int last = disc.NodeOffset(disc.NumIntervals());
  CHECK(z[last + 0] == Approx(0.6).margin(1e-12));
  CHECK(z[last + 2] == Approx(0.9).margin(1e-12));
  for (double tau : u) CHECK(std::fabs(tau) < 30.0);
  (void)n;
}

TEST_CASE("der() of definitions: a planar body written Newton-Euler style equals its hand expansion", "[multibody]") {
  // Body velocities (u, v, r) of a point P at distance a ahead of the centre of mass: vPx = u,
  // vPy = v + a r; the balance m (der(vPx) - r vPy) = Fx, m (der(vPy) + r vPx) = Fy, Iz der(r) = Mz.
  const std::string common = R"(
independent: t
domain: [0, 1]
constants: {m: 1200, Iz: 1500, a: 1.2, k: 3e4}
states: [X, Y, psi, u, v, r]
controls: [delta]
cost: {lagrange: delta^2}
boundary: {initial: {X: 0, Y: 0, psi: 0, u: 20, v: 0, r: 0}}
)";
  std::string written = WriteModel("ne_written", "name: ne_written" + common + R"(
definitions:
  vPx: u
  vPy: v + a*r
  Fy: -k*(vPy/u - delta)
dynamics:
  implicit:
    - der(X) - (u*cos(psi) - v*sin(psi))
    - der(Y) - (u*sin(psi) + v*cos(psi))
    - der(psi) - r
    - m*(der(vPx) - r*vPy)
    - m*(der(vPy) + r*vPx) - Fy
    - Iz*der(r) - a*Fy
)");
  std::string expanded = WriteModel("ne_expanded", "name: ne_expanded" + common + R"(
dynamics:
  implicit:
    - der(X) - (u*cos(psi) - v*sin(psi))
    - der(Y) - (u*sin(psi) + v*cos(psi))
    - der(psi) - r
    - m*der(u) - m*r*(v + a*r)
    - m*der(v) + m*a*der(r) + m*r*u + k*((v + a*r)/u - delta)
    - Iz*der(r) + a*k*((v + a*r)/u - delta)
)");
  RequireSameDynamics(costate::symbolic::ParseModel(written), costate::symbolic::ParseModel(expanded));
}

TEST_CASE("lagrangian: and der() errors name the file, the line and the problem", "[multibody]") {
  const std::string head = "name: bad\nindependent: t\ndomain: [0, 1]\nconstants: {m: 1}\ncontrols: [f]\n";
  struct Case { const char* name; std::string body; std::string message; };
  const Case cases[] = {
      {"energy_control", "lagrangian:\n  coordinates: [q]\n  kinetic: m*q_dot^2/2 + f\ncost: {lagrange: f^2}\n",
       ":8:12: error: the kinetic energy depends on the control 'f': energies and constraints may depend on the coordinates and rates only"},
      {"constraint_no_coordinate",
       "lagrangian:\n  coordinates: [q]\n  kinetic: m*q_dot^2/2\n  forces: {q: f}\n  constraints: [m - 1]\ncost: {lagrange: f^2}\n",
       ":10:17: error: holonomic constraint 1 contains no generalised coordinate"},
      {"der_control", "states: [x, v]\ndefinitions:\n  p: v*f\ndynamics:\n  implicit:\n    - der(x) - v\n    - der(p)\ncost: {lagrange: f^2}\n",
       ":12:7: error: der() of an expression containing the control 'f' in implicit residual 2: the dynamics must be linear in the derivatives"},
      {"nested_der", "states: [x, v]\ndynamics:\n  implicit:\n    - der(x) - v\n    - der(der(x))\ncost: {lagrange: f^2}\n",
       ":10:7: error: nested der() in implicit residual 2: second derivatives are not allowed; introduce a state for the rate"},
      {"force_unknown", "lagrangian:\n  coordinates: [q]\n  kinetic: m*q_dot^2/2\n  forces: {qq: f}\ncost: {lagrange: f^2}\n",
       ":9:12: error: 'qq' in 'forces' is not a generalised coordinate (did you mean 'q'?)"},
  };
  for (const auto& c : cases) {
    std::string path = WriteModel(c.name, head + c.body);
    INFO(c.name);
    try {
      costate::symbolic::ParseModel(path);
      FAIL("no error");
    } catch (const costate::symbolic::ModelError& e) {
      CHECK(std::string(e.what()) == path + c.message);
    }
  }
}
