// der() of expressions and the lagrangian: section give the equations one would expand by hand.
#include <catch2/catch.hpp>

#include <cmath>
#include <Eigen/Dense>
#include <algorithm>
#include <fstream>
#include <functional>

#include "costate/discretisation.hpp"
#include "costate/continuation/continuation.hpp"
#include "costate/newton/newton_solver.hpp"
#include "costate/run/run.hpp"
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


// A solution of a planar chain of pendulums in absolute angles th_i (rates w_i), mapped to natural
// coordinates: body b at pos_b = sum_{i <= b} l_i n_i with n_i = (sin, cos)(th_i) (y downward), velocity
// v = J w with J_bi = l_i t_i (i <= b), t_i = (cos, -sin)(th_i). The costates follow the momenta
// P = A(x)^T lambda of both models (indexed by state; lambda_i belongs to dynamics row i, which need
// not be the row of state i) under this point transformation: p_w = J^T P_vel and
// p_th = J^T P_pos + (d(J w)/d th)^T P_vel. P_vel = M J (J^T M J)^{-1} p_w (M the point masses) and the
// least-norm P_pos solve them; the natural costates are A_nat^{-T} P_nat. What belongs to the
// constraint forces (normal to the rods) is not in the minimal solution and starts at 0: Newton
// supplies it.
struct Chain {
  std::vector<double> lengths, masses;
  std::vector<std::string> angles, rates;      // minimal state names, per body
  std::vector<std::string> x, y, vx, vy;       // natural state names, per body
};

Eigen::MatrixXd MassMatrixAt(const costate::Discretisation& d, int node, const double* y) {
  const costate::Problem& p = d.GetProblem();
  const costate::BlockPattern& pa = p.Pattern(costate::Block::kA);
  std::vector<double> out(pa.nnz()), u(std::max(1, p.NumControls()), 0.0);
  costate_point q{};
  q.z = d.GetMesh().Node(node);
  q.y = y;
  q.u = u.data();
  q.c = d.Constants().data();
  REQUIRE(p.Model().eval_A(&q, out.data()) == 0);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(p.NumStates(), p.NumStates());
  for (int e = 0; e < pa.nnz(); ++e) a(pa.row[e], pa.col[e]) = out[e];
  return a;
}

std::vector<double> NaturalFromMinimal(const Chain& chain, const costate::Discretisation& minimal,
                                       const std::vector<double>& zm, const costate::Discretisation& natural) {
  const int k = static_cast<int>(chain.lengths.size());
  auto index = [](const costate::Discretisation& d, const std::string& name) {
    const auto& names = d.GetProblem().StateNames();
    const int i = static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin());
    REQUIRE(i < static_cast<int>(names.size()));
    return i;
  };
  const int nm = minimal.GetProblem().NumStates(), nn = natural.GetProblem().NumStates();
  std::vector<int> i_th(k), i_w(k), i_x(k), i_y(k), i_vx(k), i_vy(k);
  for (int b = 0; b < k; ++b) {
    i_th[b] = index(minimal, chain.angles[b]);
    i_w[b] = index(minimal, chain.rates[b]);
    i_x[b] = index(natural, chain.x[b]);
    i_y[b] = index(natural, chain.y[b]);
    i_vx[b] = index(natural, chain.vx[b]);
    i_vy[b] = index(natural, chain.vy[b]);
  }
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(2 * k, 2 * k);
  for (int b = 0; b < k; ++b) M(2 * b, 2 * b) = M(2 * b + 1, 2 * b + 1) = chain.masses[b];
  std::vector<double> zn(natural.Size(), 0.0);
  for (int node = 0; node <= minimal.NumIntervals(); ++node) {
    const double* ym = zm.data() + minimal.NodeOffset(node);
    double* yn = zn.data() + natural.NodeOffset(node);
    const Eigen::VectorXd p_min =
        MassMatrixAt(minimal, node, ym).transpose() * Eigen::Map<const Eigen::VectorXd>(ym + nm, nm);
    Eigen::VectorXd th(k), w(k), p_th(k), p_w(k);
    for (int i = 0; i < k; ++i) {
      th(i) = ym[i_th[i]];
      w(i) = ym[i_w[i]];
      p_th(i) = p_min(i_th[i]);
      p_w(i) = p_min(i_w[i]);
    }
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(2 * k, k);
    Eigen::VectorXd pos = Eigen::VectorXd::Zero(2 * k), cross = Eigen::VectorXd::Zero(k);
    for (int b = 0; b < k; ++b)
      for (int i = 0; i <= b; ++i) {
        pos(2 * b) += chain.lengths[i] * std::sin(th(i));
        pos(2 * b + 1) += chain.lengths[i] * std::cos(th(i));
        J(2 * b, i) = chain.lengths[i] * std::cos(th(i));
        J(2 * b + 1, i) = -chain.lengths[i] * std::sin(th(i));
      }
    const Eigen::VectorXd vel = J * w;
    const Eigen::VectorXd p_vel = M * J * (J.transpose() * M * J).ldlt().solve(p_w);
    for (int b = 0; b < k; ++b)
      for (int i = 0; i <= b; ++i)  // P_vel_b . d v_b / d th_i, d v_b / d th_i = -l_i w_i n_i
        cross(i) -= chain.lengths[i] * w(i) * (p_vel(2 * b) * std::sin(th(i)) + p_vel(2 * b + 1) * std::cos(th(i)));
    const Eigen::VectorXd p_pos = J * (J.transpose() * J).ldlt().solve(p_th - cross);
    Eigen::VectorXd p_nat = Eigen::VectorXd::Zero(nn);
    for (int b = 0; b < k; ++b) {
      yn[i_x[b]] = pos(2 * b);
      yn[i_y[b]] = pos(2 * b + 1);
      yn[i_vx[b]] = vel(2 * b);
      yn[i_vy[b]] = vel(2 * b + 1);
      p_nat(i_x[b]) = p_pos(2 * b);
      p_nat(i_y[b]) = p_pos(2 * b + 1);
      p_nat(i_vx[b]) = p_vel(2 * b);
      p_nat(i_vy[b]) = p_vel(2 * b + 1);
    }
    Eigen::Map<Eigen::VectorXd>(yn + nn, nn) = MassMatrixAt(natural, node, yn).transpose().lu().solve(p_nat);
  }
  return zn;
}

struct ChainComparison {
  double j_minimal[2], j_natural[2];
  double angle_error = 0.0, length_error = 0.0;  // on the finer mesh
  int natural_iterations = 0;
};

// Both models on meshes N and 2N: the minimal one from its guess, the natural one from the mapped
// minimal optimum with alpha set and the boundary parameters rho(y at the final node) (in the
// natural model's order).
ChainComparison CompareChain(const std::string& minimal_model, const std::string& natural_model, const Chain& chain,
                             int intervals, double alpha, const std::function<std::vector<double>(const double*)>& rho_of) {
  costate::symbolic::BuildOptions options;
  options.cache_dir = COSTATE_TEST_CACHE_DIR;
  auto load = [&](const std::string& name) {
    auto build = costate::symbolic::BuildPlugin(Example(name), options);
    return costate::Problem::Load(build.plugin_path, build.hash);
  };
  costate::Problem pm = load(minimal_model), pn = load(natural_model);
  ChainComparison out;
  for (int pass = 0; pass < 2; ++pass) {
    const int n = pass == 0 ? intervals : 2 * intervals;
    const costate::Mesh mesh = costate::Mesh::Uniform(n, pm.MeshBegin(), pm.MeshEnd());
    costate::Discretisation minimal(pm, mesh), natural(pn, mesh);
    std::vector<double> zm = minimal.InitialGuess();
    REQUIRE(costate::SolveNewton({}, minimal, &zm).Converged());
    std::vector<double> u;
    REQUIRE(minimal.Controls(zm.data(), &u).ok());
    natural.SetConstant("alpha", alpha);
    std::vector<double> zn = NaturalFromMinimal(chain, minimal, zm, natural);
    const std::vector<double> rho = rho_of(zn.data() + natural.NodeOffset(n));
    REQUIRE(static_cast<int>(rho.size()) == pn.NumParams());
    std::copy(rho.begin(), rho.end(), zn.begin() + natural.ParamOffset());
    natural.SetControlWarmStart(u);
    costate::NewtonSummary s = costate::SolveNewton({}, natural, &zn);
    INFO(s.FullReport());
    REQUIRE(s.Converged());
    out.natural_iterations = std::max(out.natural_iterations, s.iterations);
    costate::ObjectiveValue om, on;
    REQUIRE(minimal.Objective(zm.data(), &om).ok());
    REQUIRE(natural.Objective(zn.data(), &on).ok());
    out.j_minimal[pass] = om.total;
    out.j_natural[pass] = on.total;
    // Angle of each rod from the natural solution against the minimal one, and the rod lengths.
    const std::vector<double> zm_mapped = NaturalFromMinimal(chain, minimal, zm, natural);
    out.angle_error = out.length_error = 0.0;
    auto index = [&](const std::string& name) {
      const auto& names = pn.StateNames();
      return static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin());
    };
    for (int node = 0; node <= n; ++node) {
      const double* a = zn.data() + natural.NodeOffset(node);
      const double* b = zm_mapped.data() + natural.NodeOffset(node);
      double ax = 0, ay = 0, bx = 0, by = 0;  // the previous body's position
      for (size_t body = 0; body < chain.lengths.size(); ++body) {
        const int ix = index(chain.x[body]), iy = index(chain.y[body]);
        const double angle_a = std::atan2(a[ix] - ax, a[iy] - ay), angle_b = std::atan2(b[ix] - bx, b[iy] - by);
        out.angle_error = std::max(out.angle_error, std::fabs(std::remainder(angle_a - angle_b, 2 * M_PI)));
        out.length_error = std::max(out.length_error, std::fabs(std::hypot(a[ix] - ax, a[iy] - ay) - chain.lengths[body]));
        ax = a[ix], ay = a[iy], bx = b[ix], by = b[iy];
      }
    }
  }
  return out;
}

// Richardson extrapolation of a second-order quantity from meshes N and 2N.
double Extrapolate(const double* j) { return j[1] + (j[1] - j[0]) / 3.0; }
}  // namespace

TEST_CASE("the pendulum through lagrangian: and through der() of definitions equals its hand expansion", "[multibody]") {
  Ocp hand = costate::symbolic::ParseModel(Example("pendulum_natural_expanded"));
  Ocp definitions = costate::symbolic::ParseModel(Example("pendulum_natural"));
  Ocp lagrange = costate::symbolic::ParseModel(Example("pendulum_lagrangian"));
  RequireSameDynamics(definitions, hand);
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

  // A(x) depends on the angles: the least-squares costates (Discretisation::EstimateCostates) go
  // through the momentum form, and at the solution's states and controls they are its costates.
  std::vector<double> start = z;
  for (int k = 0; k <= disc.NumIntervals(); ++k)
    for (int j = 0; j < n; ++j) start[disc.NodeOffset(k) + n + j] = 0.0;
  disc.SetControlWarmStart(u);
  REQUIRE(disc.EstimateCostates(&start).ok());
  double error = 0.0, size = 0.0;
  for (size_t i = 0; i < z.size(); ++i) {
    error = std::max(error, std::fabs(start[i] - z[i]));
    size = std::max(size, std::fabs(z[i]));
  }
  CHECK(error < 1e-8 * size);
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

TEST_CASE("the pendulum in natural coordinates reaches the optimum of the minimal coordinate", "[multibody]") {
  // pendulum_natural.yaml (x1, y1, vx, vy, the rod by a penalty, alpha = 1e4 here) against
  // pendulum_theta.yaml on the same meshes, from the theta optimum mapped to natural coordinates.
  Chain chain{{1.0}, {1.0}, {"theta"}, {"omega"}, {"x1"}, {"y1"}, {"vx"}, {"vy"}};
  // Its three forms (der() of definitions, lagrangian:, expanded by hand) reach one optimum.
  // theta_f, r_f, rdot_f of the final map from the mapped final state (x1, y1, vx, vy).
  auto rho = [](const double* y) { return std::vector<double>{std::atan2(y[0], y[1]), std::hypot(y[0], y[1]), 0.0}; };
  double first = NAN;
  for (const char* form : {"pendulum_natural", "pendulum_lagrangian", "pendulum_natural_expanded"}) {
    INFO(form);
    const ChainComparison c = CompareChain("pendulum_theta", form, chain, 800, 1e4, rho);
    const double minimal = Extrapolate(c.j_minimal), natural = Extrapolate(c.j_natural);
    CAPTURE(c.j_minimal[0], c.j_minimal[1], c.j_natural[0], c.j_natural[1], minimal, natural, c.angle_error, c.length_error);
    WARN(form << ": minimal " << minimal << ", natural " << natural << ", angle error " << c.angle_error
              << ", length error " << c.length_error << ", natural iterations " << c.natural_iterations);
    CHECK(minimal == Approx(4.78351876).epsilon(1e-6));  // the reference of pendulum_theta.yaml
    // The penalty's bias at alpha = 1e4 is about 1e-4 (it falls as 1/alpha: 9.4e-4 at 1e3).
    CHECK(std::fabs(natural - minimal) / minimal < 5e-5);
    CHECK(c.angle_error < 1e-3);   // rad, on 1600 intervals
    CHECK(c.length_error < 1e-4);  // the rod's compliance at alpha = 1e4
    CHECK(c.natural_iterations <= 10);
    if (std::isnan(first)) first = c.j_natural[1];
    CHECK(c.j_natural[1] == Approx(first).epsilon(1e-10));  // the same equations: the same discrete optimum
  }
}

TEST_CASE("the double pendulum in natural coordinates reaches the optimum of the minimal angles", "[multibody]") {
  // double_pendulum_natural.yaml (two point masses, two length constraints by the penalty, alpha = 1e4
  // here) against double_pendulum.yaml (lagrangian: in th1, th2), from the minimal optimum mapped.
  Chain chain{{1.0, 1.0}, {1.0, 1.0}, {"th1", "th2"}, {"w1", "w2"}, {"x1", "x2"}, {"y1", "y2"},
              {"vx1", "vx2"}, {"vy1", "vy2"}};
  const ChainComparison c =
      CompareChain("double_pendulum", "double_pendulum_natural", chain, 300, 1e4,
                   [](const double*) { return std::vector<double>{1.0, 1.0, 0.0, 0.0}; });  // r1, r2, rd1, rd2
  const double minimal = Extrapolate(c.j_minimal), natural = Extrapolate(c.j_natural);
  CAPTURE(c.j_minimal[0], c.j_minimal[1], c.j_natural[0], c.j_natural[1], minimal, natural, c.angle_error, c.length_error);
  WARN("minimal " << minimal << ", natural " << natural << ", angle error " << c.angle_error << ", length error "
                  << c.length_error << ", natural iterations " << c.natural_iterations);
  CHECK(std::fabs(natural - minimal) / minimal < 5e-5);
  CHECK(c.angle_error < 1e-3);
  CHECK(c.length_error < 1e-4);
  CHECK(c.natural_iterations <= 15);
}


TEST_CASE("the pendulum in independent coordinates converges from its own guess to the natural optimum", "[multibody]") {
  // examples/multibody/pendulum.yaml: the problem of pendulum_natural.yaml with the boundary
  // conditions and the guess in the angle, solved from the model file's guess with its own
  // continuation (a soft rod stiffened to alpha = 1e3). Its optimum must be pendulum_natural's on
  // the same mesh (only the parametrisation of the final end differs), which is reached from the
  // mapped optimum of the minimal coordinate. Solved as `costate solve` does (run/run.hpp), with
  // default settings.
  costate::symbolic::BuildOptions build;
  build.cache_dir = COSTATE_TEST_CACHE_DIR;
  const costate::Model model = costate::Model::FromFile(std::string(COSTATE_EXAMPLES_DIR) + "/multibody/pendulum.yaml", build);
  REQUIRE(model.Settings().continuation.size() == 1);
  costate::RunOptions options;
  options.intervals = 400;
  const costate::RunResult result = costate::Solve(model, options);
  const costate::Summary& summary = result.summary;
  INFO(summary.message);
  REQUIRE(summary.Converged());
  CHECK(summary.start_used == "guess");
  // 161 to 266 measured: the count follows the bytes of the generated code (GiNaC's term order
  // differs between generator builds), mostly through the one rejected step, which may cost up to
  // the Newton's 200 iterations before the driver halves it.
  CHECK(summary.total_iterations <= 400);
  const double j = summary.objective.total;

  Chain chain{{1.0}, {1.0}, {"theta"}, {"omega"}, {"x1"}, {"y1"}, {"vx"}, {"vy"}};
  auto rho = [](const double* y) { return std::vector<double>{std::atan2(y[0], y[1]), std::hypot(y[0], y[1]), 0.0}; };
  const ChainComparison reference = CompareChain("pendulum_theta", "pendulum_natural", chain, 400, 1e3, rho);
  CHECK(j == Approx(reference.j_natural[0]).epsilon(1e-9));
  CHECK(j == Approx(4.792061).epsilon(1e-6));  // pendulum_natural.yaml's comment
  // The rod stays within the compliance of alpha = 1e3 of its length at every node.
  double drift = 0;
  for (int node = 0; node <= result.solution.Intervals(); ++node)
    drift = std::max(drift, std::fabs(std::hypot(result.solution.State(node, 0), result.solution.State(node, 1)) - 1.0));
  CHECK(drift < 1e-3);
  WARN("independent-coordinate pendulum: J = " << j << " (natural from the mapped optimum " << reference.j_natural[0]
                                               << "), " << summary.total_iterations << " iterations, rod drift " << drift);
}
