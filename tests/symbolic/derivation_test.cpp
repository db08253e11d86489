// The derived necessary conditions against conditions derived by hand (method.md sections 1, 2, 5).
//
// Each case parses and derives a model, then writes down A, b, H, T, the costate rows of
// M y' + n, g, the closed-form controls and the boundary rows by hand, with GiNaC symbols looked up
// from the Ocp by their model-file names, and asserts that the differences are zero.
#include <catch2/catch.hpp>

#include <cmath>

#include "test_support.hpp"

using namespace costate::symbolic;
using namespace costate::symbolic::test;
using GiNaC::ex;

namespace {

#define CHECK_SAME(o, generated, expected)              \
  do {                                                  \
    std::string why_;                                   \
    bool same_ = Same((o), (generated), (expected), &why_); \
    INFO(#generated << " vs " << #expected << ": " << why_); \
    CHECK(same_);                                       \
  } while (0)

// The costate rows of M y' + n (the first n rows) with y' = (v_x, v_lambda): T v_x - A^T v_lambda + grad_x H.
std::vector<ex> GeneratedCostateRows(const Ocp& o) {
  std::vector<ex> rows;
  for (int j = 0; j < o.n(); ++j) {
    ex row = o.n_vec[j];
    for (int k = 0; k < 2 * o.n(); ++k) row += o.M(j, k) * o.v[k];
    rows.push_back(row);
  }
  return rows;
}

// The state rows of M y' + n: A v_x + b.
std::vector<ex> GeneratedStateRows(const Ocp& o) {
  std::vector<ex> rows;
  for (int j = 0; j < o.n(); ++j) {
    ex row = o.n_vec[o.n() + j];
    for (int k = 0; k < 2 * o.n(); ++k) row += o.M(o.n() + j, k) * o.v[k];
    rows.push_back(row);
  }
  return rows;
}

int Row(const Ocp& o, const std::string& param) { return 2 * o.n() + ParamIndex(o, param); }

// The cosine-log barrier of method.md section 5, written out independently of model_file.cpp.
ex CosLog(const ex& u, const ex& a, const ex& b, const ex& eps, const ex& tol) {
  ex c = -eps / GiNaC::log(GiNaC::sin(GiNaC::Pi * tol / 2));
  ex xi = (2 * u - (a + b)) / (b - a);
  return -c * GiNaC::log(GiNaC::cos(GiNaC::Pi * xi / 2));
}
ex CosLogPrime(const ex& u, const ex& a, const ex& b, const ex& eps, const ex& tol) {
  ex c = -eps / GiNaC::log(GiNaC::sin(GiNaC::Pi * tol / 2));
  ex xi = (2 * u - (a + b)) / (b - a);
  return c * GiNaC::Pi / (b - a) * GiNaC::tan(GiNaC::Pi * xi / 2);
}
ex CosLogControl(const ex& r, const ex& a, const ex& b, const ex& eps, const ex& tol) {
  ex c = -eps / GiNaC::log(GiNaC::sin(GiNaC::Pi * tol / 2));
  ex xi = 2 / GiNaC::Pi * GiNaC::atan(r * (b - a) / (c * GiNaC::Pi));
  return (a + b) / 2 + (b - a) / 2 * xi;
}

const char* kMethodFixed = R"(name: method_check
domain: [0, 1]
states: [x]
controls: [u]
dynamics: {ode: {x: u}}
cost: {lagrange: u^2/2}
boundary:
  initial: {x: 0}
  final: {x: 1}
)";

}  // namespace

// ---------------------------------------------------------------------------------------------
// The checks of method.md section 2 ("checks that any derivation must pass").

TEST_CASE("method.md check: x' = u, u^2/2, x(0)=0, x(1)=1 gives u = lambda = 1", "[symbolic]") {
  TempDir dir;
  Ocp o = Derived(dir.Write("m.yaml", kMethodFixed));
  const ex x = X(o, "x"), l = Lam(o, "x"), u = U(o, "u");
  REQUIRE(o.n() == 1);
  REQUIRE(o.m() == 1);
  REQUIRE(o.r() == 0);
  CHECK_SAME(o, o.A(0, 0), 1);
  CHECK_SAME(o, o.b[0], -u);
  CHECK_SAME(o, o.H, u * u / 2 - l * u);
  CHECK_SAME(o, o.g[0], u - l);
  REQUIRE(o.control_mode == ControlMode::kClosedForm);
  CHECK_SAME(o, o.u_closed[0], l);
  CHECK_SAME(o, o.bc[0], X0(o, "x"));
  CHECK_SAME(o, o.bc[1], XN(o, "x") - 1);
  // x = t, lambda = 1, u = lambda = 1 satisfies M y' + n = 0 with y' = (1, 0).
  GiNaC::exmap at{{x, 0.3}, {l, 1}, {u, 1}, {V(o, "x"), 1}, {VLam(o, "x"), 0}};
  for (const ex& row : GeneratedCostateRows(o)) CHECK(row.subs(at).is_zero());
  for (const ex& row : GeneratedStateRows(o)) CHECK(row.subs(at).is_zero());
  CHECK(o.u_closed[0].subs(at).is_equal(1));
  // J = integral of u^2/2 = 1/2 along it.
  CHECK(o.lagrange.subs(at).is_equal(GiNaC::numeric(1, 2)));
}

TEST_CASE("method.md check: free x(1) gives the transversality row -lambda_N", "[symbolic]") {
  TempDir dir;
  std::string text = kMethodFixed;
  text.replace(text.find("  final: {x: 1}\n"), 16, "");
  Ocp o = Derived(dir.Write("m.yaml", text));
  REQUIRE(o.r() == 1);
  REQUIRE(o.param_names[0] == "x_final");
  CHECK_SAME(o, o.bc[0], X0(o, "x"));
  CHECK_SAME(o, o.bc[1], XN(o, "x") - Rho(o, "x_final"));
  CHECK_SAME(o, o.bc[2], -LN(o, "x"));  // lambda(1) = 0, so u = lambda = 0
  CHECK(o.boundary_names[2] == "transversality x_final");
  CHECK_SAME(o, o.bc_yN(2, 1), -1);
  CHECK_SAME(o, o.bc_rho(1, 0), -1);
  CHECK(o.param_guess[0].is_equal(XN(o, "x")));
}

TEST_CASE("method.md check: cyclic x gives lambda(0) - lambda(1)", "[symbolic]") {
  TempDir dir;
  std::string text = kMethodFixed;
  text.replace(text.find("  initial: {x: 0}\n  final: {x: 1}\n"), 33, "  cyclic: [x]\n");
  Ocp o = Derived(dir.Write("m.yaml", text));
  REQUIRE(o.r() == 1);
  const ex rho = Rho(o, "x_cyclic");
  CHECK_SAME(o, o.bc[0], X0(o, "x") - rho);
  CHECK_SAME(o, o.bc[1], XN(o, "x") - rho);
  CHECK_SAME(o, o.bc[2], L0(o, "x") - LN(o, "x"));
}

// ---------------------------------------------------------------------------------------------

TEST_CASE("scalar LQ (examples/lqr_scalar.yaml): every block by hand", "[symbolic]") {
  Ocp o = Derived(ExamplePath("lqr_scalar.yaml"));
  const ex x = X(o, "x"), l = Lam(o, "x"), u = U(o, "u");
  const ex a = C(o, "a"), q = C(o, "q"), r = C(o, "r"), s = C(o, "s"), x_init = C(o, "x_init");
  REQUIRE(o.n() == 1);
  REQUIRE(o.r() == 1);
  // x' = a x + u  ->  A = 1, b = -(a x + u); H = q x^2 + r u^2 + lambda b.
  CHECK_SAME(o, o.A(0, 0), 1);
  CHECK_SAME(o, o.b[0], -(a * x + u));
  CHECK_SAME(o, o.lagrange, q * x * x + r * u * u);
  CHECK_SAME(o, o.H, q * x * x + r * u * u - l * (a * x + u));
  // A constant: T = 0 and M = [[0, -1], [1, 0]].
  CHECK_SAME(o, o.T(0, 0), 0);
  CHECK_SAME(o, o.M(0, 0), 0);
  CHECK_SAME(o, o.M(0, 1), -1);
  CHECK_SAME(o, o.M(1, 0), 1);
  CHECK_SAME(o, o.M(1, 1), 0);
  // costate row: -lambda' + 2 q x - a lambda (textbook: p' = -(2 q x + a p) with p = -lambda).
  CHECK_SAME(o, GeneratedCostateRows(o)[0], -VLam(o, "x") + 2 * q * x - a * l);
  CHECK_SAME(o, GeneratedStateRows(o)[0], V(o, "x") - a * x - u);
  CHECK_SAME(o, o.g[0], 2 * r * u - l);
  REQUIRE(o.control_mode == ControlMode::kClosedForm);
  CHECK_SAME(o, o.u_closed[0], l / (2 * r));
  // Jacobians.
  CHECK_SAME(o, o.dn_dy(0, 0), 2 * q);
  CHECK_SAME(o, o.dn_dy(0, 1), -a);
  CHECK_SAME(o, o.dn_dy(1, 0), -a);
  CHECK_SAME(o, o.dn_dy(1, 1), 0);
  CHECK_SAME(o, o.dn_du(0, 0), 0);
  CHECK_SAME(o, o.dn_du(1, 0), -1);
  CHECK_SAME(o, o.dg_dy(0, 0), 0);
  CHECK_SAME(o, o.dg_dy(0, 1), -1);
  CHECK_SAME(o, o.dg_du(0, 0), 2 * r);
  for (unsigned i = 0; i < 2; ++i)
    for (unsigned k = 0; k < 2; ++k) CHECK_SAME(o, o.dMv_dy(i, k), 0);
  // Boundary: x(0) = x_init, x(1) = rho free with the endpoint cost s x(1)^2:
  // -(lambda_N + 2 s x_N) = 0.
  const ex rho = Rho(o, "x_final");
  CHECK_SAME(o, o.q_final, s * XN(o, "x") * XN(o, "x"));
  CHECK_SAME(o, o.q_initial, 0);
  CHECK_SAME(o, o.bc[0], X0(o, "x") - x_init);
  CHECK_SAME(o, o.bc[1], XN(o, "x") - rho);
  CHECK_SAME(o, o.bc[2], -LN(o, "x") - 2 * s * XN(o, "x"));
  CHECK_SAME(o, o.bc_y0(0, 0), 1);
  CHECK_SAME(o, o.bc_yN(2, 0), -2 * s);
  CHECK_SAME(o, o.bc_yN(2, 1), -1);
  CHECK_SAME(o, o.bc_rho(1, 0), -1);
  CHECK_SAME(o, o.bc_rho(2, 0), 0);
  // Sensitivities: dH/dq = x^2, dH/da = -lambda x; dq/ds = x_N^2, dq/dx_init = -lambda_0 (= -dJ/dx0 p).
  CHECK_SAME(o, o.dH_dc[0], -l * x);
  CHECK_SAME(o, o.dH_dc[1], x * x);
  CHECK_SAME(o, o.dH_dc[2], u * u);
  CHECK_SAME(o, o.dq_dc[3], XN(o, "x") * XN(o, "x"));
  CHECK_SAME(o, o.dq_dc[4], -L0(o, "x"));
}

TEST_CASE("angle controls: H 2 pi-periodic in an unbounded control (integer multiples in sin, cos, tan)", "[symbolic]") {
  TempDir dir;
  // a: sin(2a + x) and cos(a): periodic. b: sin(b/2) has period 4 pi. c: c^2 outside a sine.
  // d: periodic in H but bounded. e: tan(3e) with a shift.
  const std::string text = R"(name: angles
independent: t
domain: [0, 1]
states: [x]
controls: [a, b, c, d, e]
dynamics:
  ode:
    x: sin(2*a + x) + cos(a) + sin(b/2) + sin(c) + c^2 + cos(d) + tan(3*e - 1)
cost: {final: x}
controls_bounds:
  d: {min: -1, max: 1, penalty: cos_log, epsilon: 1e-2, tolerance: 1e-2}
boundary:
  initial: {x: 0}
)";
  Ocp o = Derived(dir.Write("angles.yaml", text));
  CHECK(o.u_periodic == std::vector<int>{1, 0, 0, 0, 1});
}

TEST_CASE("brachistochrone (free final time): scaled dynamics, Newton controls, T rows", "[symbolic]") {
  Ocp o = Derived(ExamplePath("brachistochrone.yaml"));
  REQUIRE(o.free_final);
  REQUIRE(o.n() == 4);
  REQUIRE(o.state_names.back() == "T");
  CHECK(o.z_final == Approx(1.3));
  const ex x = X(o, "x"), y = X(o, "y"), v = X(o, "v"), T = X(o, "T"), th = U(o, "theta"), g = C(o, "g");
  const ex lx = Lam(o, "x"), ly = Lam(o, "y"), lv = Lam(o, "v"), lT = Lam(o, "T");
  // x' = v sin, y' = v cos, v' = g cos on [0, T] -> d/dz = T * (...) on [0, 1], T' = 0.
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) CHECK_SAME(o, o.A(i, k), i == k ? 1 : 0);
  CHECK_SAME(o, o.b[0], -T * v * GiNaC::sin(th));
  CHECK_SAME(o, o.b[1], -T * v * GiNaC::cos(th));
  CHECK_SAME(o, o.b[2], -T * g * GiNaC::cos(th));
  CHECK_SAME(o, o.b[3], 0);
  CHECK_SAME(o, o.lagrange, 0);
  const ex H = -T * (lx * v * GiNaC::sin(th) + ly * v * GiNaC::cos(th) + lv * g * GiNaC::cos(th));
  CHECK_SAME(o, o.H, H);
  const std::vector<ex> costate = GeneratedCostateRows(o);
  CHECK_SAME(o, costate[0], -VLam(o, "x"));
  CHECK_SAME(o, costate[1], -VLam(o, "y"));
  CHECK_SAME(o, costate[2], -VLam(o, "v") - T * (lx * GiNaC::sin(th) + ly * GiNaC::cos(th)));
  CHECK_SAME(o, costate[3], -VLam(o, "T") - (lx * v * GiNaC::sin(th) + ly * v * GiNaC::cos(th) + lv * g * GiNaC::cos(th)));
  CHECK_SAME(o, o.g[0], -T * (lx * v * GiNaC::cos(th) - ly * v * GiNaC::sin(th) - lv * g * GiNaC::sin(th)));
  CHECK_SAME(o, o.dg_du(0, 0), T * (lx * v * GiNaC::sin(th) + ly * v * GiNaC::cos(th) + lv * g * GiNaC::cos(th)));
  CHECK(o.control_mode == ControlMode::kNewton);
  CHECK(o.u_closed.empty());
  // Boundary: T free at both ends (implicit parameters), v free at the end, cost T_N:
  //   lambda_T(0) = 0, -(lambda_T(1) + 1) = 0, -lambda_v(1) = 0.
  REQUIRE(o.r() == 3);
  CHECK_SAME(o, o.q_final, XN(o, "T"));
  CHECK_SAME(o, o.bc[0], X0(o, "x"));
  CHECK_SAME(o, o.bc[1], X0(o, "y"));
  CHECK_SAME(o, o.bc[2], X0(o, "v"));
  CHECK_SAME(o, o.bc[3], X0(o, "T") - Rho(o, "T_initial"));
  CHECK_SAME(o, o.bc[4], XN(o, "x") - C(o, "x_f"));
  CHECK_SAME(o, o.bc[5], XN(o, "y") - C(o, "y_f"));
  CHECK_SAME(o, o.bc[6], XN(o, "v") - Rho(o, "v_final"));
  CHECK_SAME(o, o.bc[7], XN(o, "T") - Rho(o, "T_final"));
  CHECK_SAME(o, o.bc[Row(o, "v_final")], -LN(o, "v"));
  CHECK_SAME(o, o.bc[Row(o, "T_initial")], L0(o, "T"));
  CHECK_SAME(o, o.bc[Row(o, "T_final")], -LN(o, "T") - 1);
  (void)x;
  (void)y;
}

TEST_CASE("free final value with a non-zero start: z = z_i + s (T - z_i), scaled cost", "[symbolic]") {
  TempDir dir;
  Ocp o = Derived(dir.Write("m.yaml", R"(name: shifted
domain: [1, {free: T, guess: 3}]
states: [x]
controls: [u]
dynamics: {ode: {x: t*x + u}}
cost: {lagrange: 1 + u^2 + t, initial: x^2, final: t*x^2}
boundary: {initial: {x: 1}, final: {x: 2}}
)"));
  const ex x = X(o, "x"), T = X(o, "T"), u = U(o, "u"), z = o.z;
  const ex t = 1 + z * (T - 1);
  CHECK_SAME(o, o.b[0], -(T - 1) * (t * x + u));
  CHECK_SAME(o, o.lagrange, (T - 1) * (1 + u * u + t));
  CHECK_SAME(o, o.q_initial, X0(o, "x") * X0(o, "x"));
  CHECK_SAME(o, o.q_final, XN(o, "T") * XN(o, "x") * XN(o, "x"));
  // lambda_T(1) + dq/dT = 0 with q_f = T x^2.
  CHECK_SAME(o, o.bc[Row(o, "T_final")], -(LN(o, "T") + XN(o, "x") * XN(o, "x")));
  CHECK_SAME(o, o.u_closed[0], Lam(o, "x") / 2);
  // The guess is written in t: the default straight line from x = 1 to x = 2 over [1, 3].
  CHECK_SAME(o, o.y_guess[0], 1 + ((1 + 2 * z) - 1) / 2);
  CHECK_SAME(o, o.y_guess[1], 3);
}

TEST_CASE("pendulum in natural coordinates: A(x), T = W^T - W, the rho map", "[symbolic]") {
  Ocp o = Derived(ExamplePath("pendulum_natural.yaml"));
  REQUIRE(o.n() == 4);
  const ex x1 = X(o, "x1"), y1 = X(o, "y1"), vx = X(o, "vx"), vy = X(o, "vy"), tau = U(o, "tau");
  const ex lx1 = Lam(o, "x1"), ly1 = Lam(o, "y1"), lvx = Lam(o, "vx"), lvy = Lam(o, "vy");
  const ex L = C(o, "L"), g = C(o, "g"), m = C(o, "m"), al = C(o, "alpha"), xi = C(o, "xi"), w = C(o, "w");
  // The residual m vx' + 2 x1 alpha (Phi'' + 2 xi w Phi' + w^2 Phi) - ..., Phi'' = 2|v|^2 + 2 (x1 vx' + y1 vy').
  const ex A22 = m + 4 * al * x1 * x1, A23 = 4 * al * x1 * y1, A33 = m + 4 * al * y1 * y1;
  const ex expected_A[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, A22, A23}, {0, 0, A23, A33}};
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) CHECK_SAME(o, o.A(i, k), expected_A[i][k]);
  const ex Phi = x1 * x1 + y1 * y1 - L * L, dPhi = 2 * (x1 * vx + y1 * vy);
  const ex rest = al * (2 * (vx * vx + vy * vy) + 2 * xi * w * dPhi + w * w * Phi);  // pen without the rates
  const ex b[4] = {-vx, -vy, 2 * x1 * rest - tau * y1 / (L * L), 2 * y1 * rest - m * g + tau * x1 / (L * L)};
  for (int i = 0; i < 4; ++i) CHECK_SAME(o, o.b[i], b[i]);
  // W_jk = d(A^T lambda)_j / dx_k, by hand: only rows vx, vy and columns x1, y1 are non-zero.
  //   (A^T l)_vx = A22 lvx + A23 lvy,  (A^T l)_vy = A23 lvx + A33 lvy.
  const ex W20 = 8 * al * x1 * lvx + 4 * al * y1 * lvy, W21 = 4 * al * x1 * lvy;
  const ex W30 = 4 * al * y1 * lvx, W31 = 4 * al * x1 * lvx + 8 * al * y1 * lvy;
  const ex T_hand[4][4] = {{0, 0, W20, W30}, {0, 0, W21, W31}, {-W20, -W21, 0, 0}, {-W30, -W31, 0, 0}};
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) {
      CHECK_SAME(o, o.T(i, k), T_hand[i][k]);
      CHECK_SAME(o, o.M(i, k), T_hand[i][k]);
      CHECK_SAME(o, o.M(i, 4 + k), -expected_A[k][i]);
      CHECK_SAME(o, o.M(4 + i, k), expected_A[i][k]);
      CHECK_SAME(o, o.M(4 + i, 4 + k), 0);
    }
  // H and the costate rows T x' - A^T lambda' + grad_x H.
  const ex P = CosLog(tau, -5, 5, C(o, "tau_epsilon"), C(o, "tau_tolerance"));
  const ex H = tau * tau / 2 + P + lx1 * b[0] + ly1 * b[1] + lvx * b[2] + lvy * b[3];
  CHECK_SAME(o, o.lagrange, tau * tau / 2 + P);
  CHECK_SAME(o, o.H, H);
  const std::vector<GiNaC::realsymbol> xs = {X(o, "x1"), X(o, "y1"), X(o, "vx"), X(o, "vy")};
  const std::vector<std::string> names = {"x1", "y1", "vx", "vy"};
  const std::vector<ex> costate = GeneratedCostateRows(o);
  for (int j = 0; j < 4; ++j) {
    ex row = H.diff(xs[j]);
    for (int k = 0; k < 4; ++k) row += T_hand[j][k] * V(o, names[k]) - expected_A[k][j] * VLam(o, names[k]);
    CHECK_SAME(o, costate[j], row);
  }
  // g = tau + P'(tau) + (-lvx y1 + lvy x1) / L^2; no closed form (tau^2/2 and P together).
  CHECK_SAME(o, o.g[0], tau + CosLogPrime(tau, -5, 5, C(o, "tau_epsilon"), C(o, "tau_tolerance")) +
                            (-lvx * y1 + lvy * x1) / (L * L));
  CHECK(o.control_mode == ControlMode::kNewton);
  // Boundary maps from the physical coordinates (theta_f, r_f, rdot_f) at the final end:
  //   x1 = r sin(th), y1 = r cos(th), vx = rdot sin(th), vy = rdot cos(th), q_f = 10 y1.
  // Each parameter's row is -dL_f/drho . (A(x_N)^T lambda_N + grad q_f): the velocity rows of A
  // are not the identity, so A(x_N)^T lambda_N mixes lambda_vx and lambda_vy.
  REQUIRE(o.r() == 3);
  const ex thf = Rho(o, "theta_f"), rf = Rho(o, "r_f"), rdf = Rho(o, "rdot_f");
  const ex S = GiNaC::sin(thf), Co = GiNaC::cos(thf);
  CHECK_SAME(o, o.bc[4], XN(o, "x1") - rf * S);
  CHECK_SAME(o, o.bc[5], XN(o, "y1") - rf * Co);
  CHECK_SAME(o, o.bc[6], XN(o, "vx") - rdf * S);
  CHECK_SAME(o, o.bc[7], XN(o, "vy") - rdf * Co);
  const ex x1N = XN(o, "x1"), y1N = XN(o, "y1");
  const ex A22N = m + 4 * al * x1N * x1N, A23N = 4 * al * x1N * y1N, A33N = m + 4 * al * y1N * y1N;
  const ex nu[4] = {LN(o, "x1"), LN(o, "y1") + 10, A22N * LN(o, "vx") + A23N * LN(o, "vy"),
                    A23N * LN(o, "vx") + A33N * LN(o, "vy")};
  CHECK_SAME(o, o.bc[Row(o, "theta_f")], -(rf * Co * nu[0] - rf * S * nu[1] + rdf * Co * nu[2] - rdf * S * nu[3]));
  CHECK_SAME(o, o.bc[Row(o, "r_f")], -(S * nu[0] + Co * nu[1]));
  CHECK_SAME(o, o.bc[Row(o, "rdot_f")], -(S * nu[2] + Co * nu[3]));
  CHECK_SAME(o, o.bc_rho(4, ParamIndex(o, "theta_f")), -rf * Co);
  CHECK_SAME(o, o.bc_rho(5, ParamIndex(o, "theta_f")), rf * S);
  CHECK_SAME(o, o.bc_rho(4, ParamIndex(o, "r_f")), -S);
  CHECK_SAME(o, o.bc_yN(Row(o, "rdot_f"), 4 + StateIndex(o, "vx")), -(S * A22N + Co * A23N));
  // The named parameters' guesses.
  CHECK_SAME(o, o.param_guess[ParamIndex(o, "theta_f")], 2.3);
  CHECK_SAME(o, o.param_guess[ParamIndex(o, "r_f")], 1);
}

TEST_CASE("pendulum in theta: constant non-identity A, transversality of the free angle", "[symbolic]") {
  Ocp o = Derived(ExamplePath("pendulum_theta.yaml"));
  const ex th = X(o, "theta"), om = X(o, "omega"), tau = U(o, "tau");
  const ex lth = Lam(o, "theta"), lom = Lam(o, "omega");
  const ex L = C(o, "L"), g = C(o, "g"), m = C(o, "m");
  CHECK_SAME(o, o.A(0, 0), 1);
  CHECK_SAME(o, o.A(1, 1), m * L * L);
  CHECK_SAME(o, o.A(0, 1), 0);
  CHECK_SAME(o, o.A(1, 0), 0);
  CHECK_SAME(o, o.b[0], -om);
  CHECK_SAME(o, o.b[1], m * g * L * GiNaC::sin(th) - tau);
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 2; ++k) CHECK_SAME(o, o.T(i, k), 0);
  const std::vector<ex> costate = GeneratedCostateRows(o);
  CHECK_SAME(o, costate[0], -VLam(o, "theta") + lom * m * g * L * GiNaC::cos(th));
  CHECK_SAME(o, costate[1], -m * L * L * VLam(o, "omega") - lth);
  CHECK_SAME(o, o.g[0], tau + CosLogPrime(tau, -5, 5, C(o, "tau_epsilon"), C(o, "tau_tolerance")) - lom);
  CHECK_SAME(o, o.q_final, 10 * L * GiNaC::cos(XN(o, "theta")));
  // theta(3) free: -(lambda_theta_N + dq/dtheta) = -(lambda_theta_N - 10 L sin(theta_N)).
  CHECK_SAME(o, o.bc[Row(o, "theta_final")], -(LN(o, "theta") - 10 * L * GiNaC::sin(XN(o, "theta"))));
  CHECK_SAME(o, o.bc[3], XN(o, "omega"));
}

TEST_CASE("pendulum in theta and in natural coordinates agree: same accelerations on the rod, same cost",
          "[symbolic]") {
  Ocp nat = Derived(ExamplePath("pendulum_natural.yaml"));
  Ocp th = Derived(ExamplePath("pendulum_theta.yaml"));
  // Same constants (L, g, m), same bound on tau, same cost.
  for (const std::string c : {"L", "g", "m", "tau_epsilon", "tau_tolerance"}) {
    auto a = std::find(nat.constant_names.begin(), nat.constant_names.end(), c) - nat.constant_names.begin();
    auto b = std::find(th.constant_names.begin(), th.constant_names.end(), c) - th.constant_names.begin();
    REQUIRE(a < static_cast<long>(nat.constant_names.size()));
    REQUIRE(b < static_cast<long>(th.constant_names.size()));
    CHECK(nat.constant_defaults[a] == th.constant_defaults[b]);
  }
  CHECK(nat.z_final == th.z_final);
  const double L = 1, g = 9.81, m = 1, alpha = 1e8;  // the rigid limit: alpha -> infinity
  for (double theta : {0.3, 1.7, -2.5}) {
    for (double omega : {0.0, 1.3}) {
      const double tau = 2.1;
      // theta model: m L^2 omega' = -m g L sin(theta) + tau, from A y' = -b.
      GiNaC::exmap at_th{{X(th, "theta"), theta}, {X(th, "omega"), omega}, {U(th, "tau"), tau},
                         {C(th, "L"), L}, {C(th, "g"), g}, {C(th, "m"), m}};
      const double domega =
          -GiNaC::ex_to<GiNaC::numeric>(th.b[1].subs(at_th).evalf()).to_double() /
          GiNaC::ex_to<GiNaC::numeric>(th.A(1, 1).subs(at_th).evalf()).to_double();
      // The natural model at the same point of the rod: x1 = L sin, y1 = L cos, v = d/dt of it.
      GiNaC::exmap at{{X(nat, "x1"), L * std::sin(theta)}, {X(nat, "y1"), L * std::cos(theta)},
                      {X(nat, "vx"), L * std::cos(theta) * omega}, {X(nat, "vy"), -L * std::sin(theta) * omega},
                      {U(nat, "tau"), tau}, {C(nat, "L"), L}, {C(nat, "g"), g}, {C(nat, "m"), m},
                      {C(nat, "alpha"), alpha}, {C(nat, "xi"), 1}, {C(nat, "w"), 10}};
      auto num = [&](const ex& e) { return GiNaC::ex_to<GiNaC::numeric>(e.subs(at).evalf()).to_double(); };
      // Solve the 2x2 velocity block A(x) (vx', vy') = -(b_vx, b_vy).
      const double a11 = num(nat.A(2, 2)), a12 = num(nat.A(2, 3)), a22 = num(nat.A(3, 3));
      const double r1 = -num(nat.b[2]), r2 = -num(nat.b[3]);
      const double det = a11 * a22 - a12 * a12;
      const double ax = (a22 * r1 - a12 * r2) / det, ay = (a11 * r2 - a12 * r1) / det;
      const double ax_th = -L * std::sin(theta) * omega * omega + L * std::cos(theta) * domega;
      const double ay_th = -L * std::cos(theta) * omega * omega - L * std::sin(theta) * domega;
      INFO("theta " << theta << " omega " << omega);
      CHECK(ax == Approx(ax_th).margin(1e-5));
      CHECK(ay == Approx(ay_th).margin(1e-5));
      // The final costs 10 y1 and 10 L cos(theta) coincide on the rod.
      GiNaC::exmap endN{{XN(nat, "y1"), L * std::cos(theta)}, {C(nat, "L"), L}};
      GiNaC::exmap endT{{XN(th, "theta"), theta}, {C(th, "L"), L}};
      CHECK(GiNaC::ex_to<GiNaC::numeric>(nat.q_final.subs(endN).evalf()).to_double() ==
            Approx(GiNaC::ex_to<GiNaC::numeric>(th.q_final.subs(endT).evalf()).to_double()));
    }
  }
}

TEST_CASE("periodic (examples/periodic.yaml): cyclic x2, phase pinned by x1(0) = x1(1) = 0", "[symbolic]") {
  Ocp o = Derived(ExamplePath("periodic.yaml"));
  const ex x1 = X(o, "x1"), x2 = X(o, "x2"), u = U(o, "u"), b = C(o, "b");
  const ex l1 = Lam(o, "x1"), l2 = Lam(o, "x2");
  REQUIRE(o.r() == 1);
  CHECK_SAME(o, o.lagrange, (x1 * x1 + GiNaC::pow(x2, 4)) / 4 - x2 * x2 / 2 + b * u * u / 2);
  CHECK_SAME(o, o.n_vec[0], x1 / 2);
  CHECK_SAME(o, o.n_vec[1], GiNaC::pow(x2, 3) - x2 - l1);
  CHECK_SAME(o, o.g[0], b * u - l2);
  CHECK_SAME(o, o.u_closed[0], l2 / b);
  const ex r2 = Rho(o, "x2_cyclic");
  CHECK_SAME(o, o.bc[0], X0(o, "x1"));
  CHECK_SAME(o, o.bc[1], X0(o, "x2") - r2);
  CHECK_SAME(o, o.bc[2], XN(o, "x1"));
  CHECK_SAME(o, o.bc[3], XN(o, "x2") - r2);
  CHECK_SAME(o, o.bc[Row(o, "x2_cyclic")], L0(o, "x2") - LN(o, "x2"));
  // The guess of the model file, not the trivial x = 0.
  CHECK_SAME(o, o.y_guess[0], GiNaC::numeric(1, 10) * GiNaC::sin(2 * GiNaC::Pi * o.z));
  CHECK(o.param_guess[0].is_equal(X0(o, "x2")));
}

TEST_CASE("periodic, fully cyclic (cyclic: [x1, x2]): rows lambda(0) - lambda(1) for both", "[symbolic]") {
  TempDir dir;
  std::string text = ReadFile(ExamplePath("periodic.yaml"));
  const auto begin = text.find("boundary:"), end = text.find("guess:");
  REQUIRE(begin != std::string::npos);
  REQUIRE(end > begin);
  text.replace(begin, end - begin, "boundary:\n  cyclic: [x1, x2]\n");
  Ocp o = Derived(dir.Write("periodic_cyclic.yaml", text));
  REQUIRE(o.r() == 2);
  const ex r1 = Rho(o, "x1_cyclic"), r2 = Rho(o, "x2_cyclic");
  CHECK_SAME(o, o.bc[0], X0(o, "x1") - r1);
  CHECK_SAME(o, o.bc[1], X0(o, "x2") - r2);
  CHECK_SAME(o, o.bc[2], XN(o, "x1") - r1);
  CHECK_SAME(o, o.bc[3], XN(o, "x2") - r2);
  CHECK_SAME(o, o.bc[Row(o, "x1_cyclic")], L0(o, "x1") - LN(o, "x1"));
  CHECK_SAME(o, o.bc[Row(o, "x2_cyclic")], L0(o, "x2") - LN(o, "x2"));
  CHECK(o.boundary_names[4] == "transversality x1_cyclic");
  CHECK(o.param_guess[0].is_equal(X0(o, "x1")));
  CHECK(o.param_guess[1].is_equal(X0(o, "x2")));
}

TEST_CASE("cosine-log bound, closed form (examples/bounded_control.yaml)", "[symbolic]") {
  Ocp o = Derived(ExamplePath("bounded_control.yaml"));
  const ex u = U(o, "u"), lv = Lam(o, "v"), umax = C(o, "u_max");
  const ex eps = C(o, "u_epsilon"), tol = C(o, "u_tolerance");
  CHECK(o.constant_kinds[1] == COSTATE_CONSTANT_PENALTY);
  CHECK(o.constant_names[1] == "u_epsilon");
  CHECK(o.constant_names[2] == "u_tolerance");
  CHECK(o.constant_defaults[1] == 1e-2);
  CHECK_SAME(o, o.lagrange, CosLog(u, -umax, umax, eps, tol));
  CHECK_SAME(o, o.penalty, CosLog(u, -umax, umax, eps, tol));
  CHECK_SAME(o, o.g[0], CosLogPrime(u, -umax, umax, eps, tol) - lv);
  REQUIRE(o.control_mode == ControlMode::kClosedForm);
  CHECK_SAME(o, o.u_closed[0], CosLogControl(lv, -umax, umax, eps, tol));
  // g(y, u_closed(y)) = 0 identically.
  CHECK_SAME(o, o.g[0].subs(GiNaC::exmap{{u, o.u_closed[0]}}), 0);
  // P(b - delta) = epsilon, delta = tolerance (b - a)/2 (method.md section 5).
  GiNaC::exmap at{{umax, 2}, {eps, 0.01}, {tol, 0.05}, {u, 2 - 0.05 * 2}};
  CHECK(GiNaC::ex_to<GiNaC::numeric>(o.lagrange.subs(at).evalf()).to_double() == Approx(0.01));
  CHECK_SAME(o, o.bc[Row(o, "x_final")], 1 - LN(o, "x"));  // q_f = -x
  CHECK_SAME(o, o.u_guess[0], 0);                           // the middle of the bound
}

TEST_CASE("cosine-log bound with a free final time: the scale T cancels in the closed form", "[symbolic]") {
  Ocp o = Derived(ExamplePath("min_time_double_integrator.yaml"));
  const ex F = U(o, "F"), lv = Lam(o, "v"), lx = Lam(o, "x"), T = X(o, "T"), v = X(o, "v");
  const ex eps = C(o, "F_epsilon"), tol = C(o, "F_tolerance");
  const ex P = CosLog(F, -1, 1, eps, tol);
  CHECK_SAME(o, o.lagrange, T * P);
  CHECK_SAME(o, o.H, T * P - T * lx * v - T * lv * F);
  CHECK_SAME(o, o.g[0], T * (CosLogPrime(F, -1, 1, eps, tol) - lv));
  REQUIRE(o.control_mode == ControlMode::kClosedForm);
  CHECK_SAME(o, o.u_closed[0], CosLogControl(lv, -1, 1, eps, tol));
  CHECK_SAME(o, GeneratedCostateRows(o)[2], -VLam(o, "T") + P - lx * v - lv * F);
}

TEST_CASE("quadratic control penalty: P = eps (xi / (1 - tol))^2 and its closed-form inverse", "[symbolic]") {
  TempDir dir;
  Ocp o = Derived(dir.Write("m.yaml", R"(name: quad
domain: [0, 1]
states: [x]
controls: [u]
dynamics: {ode: {x: u}}
controls_bounds: {u: {min: -2, max: 4, penalty: quadratic, epsilon: 0.5, tolerance: 0.1}}
cost: {final: x}
boundary: {initial: {x: 0}}
)"));
  const ex u = U(o, "u"), l = Lam(o, "x"), eps = C(o, "u_epsilon"), tol = C(o, "u_tolerance");
  const ex xi = (2 * u - 2) / 6;
  CHECK_SAME(o, o.lagrange, eps * GiNaC::pow(xi / (1 - tol), 2));
  CHECK_SAME(o, o.g[0], 4 * eps * xi / (GiNaC::pow(1 - tol, 2) * 6) - l);
  REQUIRE(o.control_mode == ControlMode::kClosedForm);
  CHECK_SAME(o, o.g[0].subs(GiNaC::exmap{{u, o.u_closed[0]}}), 0);
  CHECK(o.u_guess[0].is_equal(1));
}

TEST_CASE("path constraints: exterior penalty (min/max sides, its bend) and log barrier", "[symbolic]") {
  TempDir dir;
  Ocp o = Derived(dir.Write("m.yaml", R"(name: pc
domain: [0, 1]
constants: {lo: -1}
states: [x, y]
controls: [u]
dynamics: {ode: {x: u, y: x}}
cost: {lagrange: u^2}
constraints:
  band: {expr: x + y, min: lo, max: 2, penalty: exterior, epsilon: 0.1, tolerance: 0.01}
  soft: {expr: x - 5, epsilon: 0.2, tolerance: 0.3, smoothing: 1.5}
  wall: {expr: y - 3, penalty: log_barrier, epsilon: 1e-4, tolerance: 0.5}
boundary: {initial: {x: 0, y: 0}}
)"));
  const ex x = X(o, "x"), y = X(o, "y"), u = U(o, "u"), lo = C(o, "lo");
  const ex be = C(o, "band_epsilon"), bt = C(o, "band_tolerance"), bh = C(o, "band_smoothing");
  const ex se = C(o, "soft_epsilon"), st = C(o, "soft_tolerance"), sh = C(o, "soft_smoothing");
  const ex we = C(o, "wall_epsilon"), wt = C(o, "wall_tolerance");
  // pos(s) = (s + sqrt(s^2 + h^2)) / 2, the bend h tolerances wide.
  auto pos = [](const ex& s, const ex& h) { return (s + GiNaC::sqrt(s * s + h * h)) / 2; };
  const ex ext_hi = be * GiNaC::pow(pos((x + y - 2) / bt, bh), 2);
  const ex ext_lo = be * GiNaC::pow(pos((lo - x - y) / bt, bh), 2);
  const ex soft = se * GiNaC::pow(pos((x - 5) / st, sh), 2);
  const ex barrier = -we * GiNaC::log(-(y - 3) / wt);
  CHECK_SAME(o, o.penalty, ext_hi + ext_lo + soft + barrier);
  CHECK_SAME(o, o.lagrange, u * u + ext_hi + ext_lo + soft + barrier);
  // b = -(u, x): grad_x H = dP/dx - lambda_y, grad_y H = dP/dy.
  CHECK_SAME(o, o.n_vec[0], (ext_hi + ext_lo + soft + barrier).diff(X(o, "x")) - Lam(o, "y"));
  CHECK_SAME(o, o.n_vec[1], (ext_hi + ext_lo + barrier).diff(X(o, "y")));
  // The generated constants, their kinds and values: the bend 1/20 unless given; none for a barrier.
  auto index = [&](const std::string& c) {
    return std::find(o.constant_names.begin(), o.constant_names.end(), c) - o.constant_names.begin();
  };
  for (const std::string c : {"band_epsilon", "band_tolerance", "band_smoothing", "soft_smoothing", "wall_epsilon",
                              "wall_tolerance"})
    CHECK(o.constant_kinds[index(c)] == COSTATE_CONSTANT_PENALTY);
  CHECK(o.constant_defaults[index("band_smoothing")] == 0.05);
  CHECK(o.constant_defaults[index("soft_smoothing")] == 1.5);
  CHECK(index("wall_smoothing") == static_cast<long>(o.constant_names.size()));
  // Control only in u^2: still closed form.
  CHECK(o.control_mode == ControlMode::kClosedForm);
  CHECK_SAME(o, o.u_closed[0], Lam(o, "x") / 2);
}

TEST_CASE("regularised functions, der() of expressions (chain rule) and data functions", "[symbolic]") {
  TempDir dir;
  Ocp o = Derived(dir.Write("m.yaml", R"(name: chain
independent: s
domain: [0, 2]
constants: {h: 0.01}
data: [kappa]
states: [x, y]
controls: [u]
definitions:
  q: x*y + kappa(s)*s
dynamics:
  implicit:
    - der(q) + der(x) - u
    - der(y) - rabs(x, h) - rsign(y, h) - rpos(x - y, h) - rmax(x, y, h) - rmin(x, kappa(s), h)
cost: {lagrange: u^2/2 + kappa(s)*x, final: kappa(s)*y}
boundary: {initial: {x: 1, y: 1}}
)"));
  const ex x = X(o, "x"), y = X(o, "y"), u = U(o, "u"), h = C(o, "h"), s = o.z;
  REQUIRE(o.d.size() == 1);
  const ex kappa = o.d[0], dkappa = o.dd[0];
  // der(x y + kappa(s) s) = y x' + x y' + kappa'(s) s + kappa.
  CHECK_SAME(o, o.A(0, 0), y + 1);
  CHECK_SAME(o, o.A(0, 1), x);
  CHECK_SAME(o, o.b[0], dkappa * s + kappa - u);
  CHECK_SAME(o, o.A(1, 0), 0);
  CHECK_SAME(o, o.A(1, 1), 1);
  auto root = [](const ex& a, const ex& e) { return GiNaC::sqrt(a * a + e * e); };
  const ex rabs = root(x, h), rsign = y / root(y, h), rpos = (x - y + root(x - y, h)) / 2;
  const ex rmax = (x + y + root(x - y, h)) / 2, rmin = (x + kappa - root(x - kappa, h)) / 2;
  CHECK_SAME(o, o.b[1], -rabs - rsign - rpos - rmax - rmin);
  CHECK_SAME(o, o.lagrange, u * u / 2 + kappa * x);
  CHECK_SAME(o, o.q_final, o.dN[0] * XN(o, "y"));
  // T = W^T - W with A^T lambda = ((y + 1) lx, x lx + ly): W = [[0, lx], [lx, 0]], symmetric -> T = 0.
  CHECK_SAME(o, o.T(0, 1), 0);
  CHECK_SAME(o, o.T(1, 0), 0);
  // The costate row of x: -(y+1) lx' + grad_x H (T = 0 here).
  const ex H = u * u / 2 + kappa * x + Lam(o, "x") * o.b[0] + Lam(o, "y") * (-rabs - rsign - rpos - rmax - rmin);
  CHECK_SAME(o, GeneratedCostateRows(o)[0], -(y + 1) * VLam(o, "x") + H.diff(X(o, "x")));
  CHECK_SAME(o, GeneratedCostateRows(o)[1], -x * VLam(o, "x") - VLam(o, "y") + H.diff(X(o, "y")));
}

TEST_CASE("a state-dependent A with a non-symmetric W gives a non-zero T", "[symbolic]") {
  TempDir dir;
  Ocp o = Derived(dir.Write("m.yaml", R"(name: skew
domain: [0, 1]
states: [x, y]
controls: [u]
dynamics:
  implicit:
    - der(x) + x^2*der(y) - u
    - der(y) - x
cost: {lagrange: u^2/2 + y^2}
boundary: {initial: {x: 1, y: 0}}
)"));
  const ex x = X(o, "x"), lx = Lam(o, "x");
  // A = [[1, x^2], [0, 1]], A^T lambda = (lx, x^2 lx + ly): W(1, 0) = 2 x lx, T(0, 1) = 2 x lx.
  CHECK_SAME(o, o.T(0, 1), 2 * x * lx);
  CHECK_SAME(o, o.T(1, 0), -2 * x * lx);
  const std::vector<ex> costate = GeneratedCostateRows(o);
  // x-row: T(0,1) y' - (A^T lambda')_x + dH/dx = 2 x lx y' - lx' - ly   (H = u^2/2 + y^2 + lx(-u) + ly(-x)).
  CHECK_SAME(o, costate[0], 2 * x * lx * V(o, "y") - VLam(o, "x") - Lam(o, "y"));
  // y-row: T(1,0) x' - (x^2 lx' + ly') + 2 y.
  CHECK_SAME(o, costate[1], -2 * x * lx * V(o, "x") - x * x * VLam(o, "x") - VLam(o, "y") + 2 * X(o, "y"));
  // d(M v)/dy, row 0 = d(2 x lx v_y - v_lx)/dy = (2 lx v_y, 0, 2 x v_y, 0).
  CHECK_SAME(o, o.dMv_dy(0, 0), 2 * lx * V(o, "y"));
  CHECK_SAME(o, o.dMv_dy(0, 2), 2 * x * V(o, "y"));
  CHECK_SAME(o, o.dMv_dy(0, 1), 0);
}

TEST_CASE("switchable initial value: sw (rho - value) - (1 - sw) lambda(0)", "[symbolic]") {
  Ocp o = Derived(ExamplePath("switchable.yaml"));
  REQUIRE(o.r() == 1);
  const ex sw = C(o, "fix_x0"), rho = Rho(o, "x_initial");
  CHECK(o.constant_kinds[0] == COSTATE_CONSTANT_SWITCH);
  CHECK(o.constant_defaults[0] == 1.0);
  CHECK(o.param_switch[0] == 0);
  CHECK_SAME(o, o.bc[0], X0(o, "x") - rho);
  CHECK_SAME(o, o.bc[1], XN(o, "x") - 2);
  CHECK_SAME(o, o.bc[2], sw * (rho - 1) - (1 - sw) * L0(o, "x"));  // dJ/drho = -lambda(0)
  CHECK(o.boundary_names[2] == "switchable x_initial");
  // The default guess runs between the switched value and the fixed end.
  CHECK_SAME(o, o.y_guess[0], 1 + o.z);
  CHECK_SAME(o, o.dq_dc[0], 0);  // d/d(switch) of the value terms is zero for a constant value
}

TEST_CASE("a switch with default free and a value depending on a constant", "[symbolic]") {
  TempDir dir;
  Ocp o = Derived(dir.Write("m.yaml", R"(name: sw
domain: [0, 1]
constants: {x_end: 3}
states: [x]
controls: [u]
dynamics: {ode: {x: u}}
cost: {lagrange: u^2/2, final: x^2}
boundary:
  initial: {x: 0}
  final: {x: {value: 2*x_end, switch: hit, default: free}}
)"));
  CHECK(o.constant_defaults[1] == 0.0);
  const ex sw = C(o, "hit"), rho = Rho(o, "x_final"), xe = C(o, "x_end");
  // transversality at the final end: -(lambda_N + 2 x_N) = -dJ/drho; the row carries dJ/drho.
  CHECK_SAME(o, o.bc[2], sw * (rho - 2 * xe) + (1 - sw) * (LN(o, "x") + 2 * XN(o, "x")));
}

TEST_CASE("named boundary parameters shared by both ends, with guesses", "[symbolic]") {
  TempDir dir;
  Ocp o = Derived(dir.Write("m.yaml", R"(name: shared
domain: [0, 1]
constants: {L: 2}
states: [x, y]
controls: [u]
dynamics: {ode: {x: y, y: u}}
cost: {lagrange: u^2/2, initial: x^2}
boundary:
  parameters: {phi: 0.5}
  initial: {x: L*cos(phi), y: L*sin(phi)}
  final: {x: L*cos(phi), y: 0}
)"));
  REQUIRE(o.r() == 1);
  const ex phi = Rho(o, "phi"), L = C(o, "L");
  // L_i'(phi) = (-L sin, L cos), L_f'(phi) = (-L sin, 0);
  // row = L_i'.(lambda_0 - grad q_i) - L_f'.(lambda_N + grad q_f), q_i = x0^2.
  const ex row = -L * GiNaC::sin(phi) * (L0(o, "x") - 2 * X0(o, "x")) + L * GiNaC::cos(phi) * L0(o, "y") -
                 (-L * GiNaC::sin(phi) * LN(o, "x"));
  CHECK_SAME(o, o.bc[4], row);
  CHECK_SAME(o, o.param_guess[0], GiNaC::numeric(1, 2));
}

TEST_CASE("the comparison helper detects differences (symbolic and numeric)", "[symbolic]") {
  Ocp o = Derived(ExamplePath("pendulum_natural.yaml"));
  const ex x1 = X(o, "x1");
  CHECK_FALSE(Same(o, x1, x1 + 1));
  CHECK_FALSE(Same(o, o.T(0, 2), -o.T(0, 2)));
  CHECK(Same(o, GiNaC::pow(GiNaC::sin(x1), 2), 1 - GiNaC::pow(GiNaC::cos(x1), 2)));  // numeric path
  CHECK_FALSE(Same(o, GiNaC::sin(x1), GiNaC::cos(x1)));
}

TEST_CASE("the complete examples of docs/model-format.md parse and derive", "[symbolic]") {
  const std::string doc = ReadFile(std::string(COSTATE_SOURCE_DIR) + "/docs/model-format.md");
  TempDir dir;
  int complete = 0;
  for (size_t at = doc.find("```yaml\n"); at != std::string::npos; at = doc.find("```yaml\n", at)) {
    const size_t begin = at + 8, end = doc.find("```", begin);
    REQUIRE(end != std::string::npos);
    const std::string block = doc.substr(begin, end - begin);
    at = end + 3;
    if (block.find("\nname: ") == std::string::npos && block.rfind("name: ", 0) != 0) continue;  // a fragment
    ++complete;
    const std::string path = dir.Write("doc" + std::to_string(complete) + ".yaml", block);
    INFO("docs/model-format.md example " << complete << ":\n" << block);
    CHECK_NOTHROW(Derived(path));
    CHECK_NOTHROW(ReadSettings(path));
  }
  CHECK(complete >= 4);
}

// Generator issue: model_file.cpp exports min/max of every bound as hard control bounds
// (Ocp::u_lower/u_upper -> eval_u_bounds), also for the quadratic family, which is a soft penalty
// whose minimiser may lie outside [min, max]; an inner Newton kept inside them cannot reach it.
TEST_CASE("a quadratic (soft) bound is not exported as a hard bound of the inner Newton", "[symbolic]") {
  TempDir dir;
  Ocp o = Derived(dir.Write("m.yaml", R"(name: soft
domain: [0, 1]
states: [x]
controls: [u]
dynamics: {ode: {x: sin(u)}}
controls_bounds: {u: {min: -1, max: 1, penalty: quadratic}}
cost: {lagrange: x^2}
boundary: {initial: {x: 1}}
)"));
  CHECK(o.control_mode == ControlMode::kNewton);
  CHECK(o.u_lower[0].is_equal(-o.infinity));
  CHECK(o.u_upper[0].is_equal(o.infinity));
}

namespace {

// A point-mass pendulum of length L in natural coordinates (x, y), posed in its angle th through
// `independent:`; `ends` adds the boundary and guess sections.
std::string IndependentPendulum(const std::string& length, const std::string& ends) {
  return "name: p\ndomain: [0, 2]\nconstants: {L: " + length + "}\nstates: [x, y, vx, vy]\ncontrols: [u]\n"
         "lagrangian:\n"
         "  coordinates: {x: vx, y: vy}\n"
         "  kinetic: (vx^2 + vy^2)/2\n"
         "  forces: {x: u*y, y: -u*x}\n"
         "  constraints: [x^2 + y^2 - L^2]\n"
         "  independent: {coordinates: {th: om}, positions: {x: L*sin(th), y: L*cos(th)}}\n"
         "cost: {lagrange: u^2}\n" + ends;
}

}  // namespace

// An end given in independent coordinates maps to every generalised coordinate and rate through
// q = Q(theta) + mu grad Phi(Q), v = Q_theta omega + nu grad Phi(Q) (docs/model-format.md): the
// initial end on the manifold (no offsets), the final end with its angle and both offsets free, and
// the guess mapped onto the manifold (omega = d theta/dt).
TEST_CASE("independent coordinates: the boundary maps and the guess of a pendulum", "[symbolic]") {
  TempDir dir;
  const std::string path = dir.Write("pendulum.yaml", IndependentPendulum("1.5", "boundary: {initial: {th: 0.5, om: 2}, final: {om: 0}}\n"
                                                                         "guess: {states: {th: 0.5 + t^2}}\n"));
  Ocp o = ParseModel(path);
  REQUIRE(o.param_names == std::vector<std::string>{"th_final", "constraint1_final", "constraint1_rate_final"});
  const GiNaC::ex L = o.c[0], th = o.rho[0], mu = o.rho[1], nu = o.rho[2];
  auto same = [](const GiNaC::ex& a, const GiNaC::ex& b) { return (a - b).expand().normal().is_zero(); };
  CHECK(same(o.L_initial[0], L * sin(GiNaC::ex(0.5))));
  CHECK(same(o.L_initial[1], L * cos(GiNaC::ex(0.5))));
  CHECK(same(o.L_initial[2], L * cos(GiNaC::ex(0.5)) * 2));
  CHECK(same(o.L_initial[3], -L * sin(GiNaC::ex(0.5)) * 2));
  // grad Phi = 2 (x, y) = 2 L (sin th, cos th) at Q(th).
  CHECK(same(o.L_final[0], L * sin(th) + mu * 2 * L * sin(th)));
  CHECK(same(o.L_final[1], L * cos(th) + mu * 2 * L * cos(th)));
  CHECK(same(o.L_final[2], nu * 2 * L * sin(th)));
  CHECK(same(o.L_final[3], nu * 2 * L * cos(th)));
  // Guesses: theta at the final end from the guess (0.5 + 2^2), the offsets 0; the states on the manifold.
  CHECK(same(o.param_guess[0], GiNaC::ex(4.5)));
  CHECK(same(o.param_guess[1], 0));
  CHECK(same(o.param_guess[2], 0));
  const GiNaC::ex angle = 0.5 + pow(o.z, 2);
  CHECK(same(o.y_guess[0], L * sin(angle)));
  CHECK(same(o.y_guess[1], L * cos(angle)));
  CHECK(same(o.y_guess[2], L * cos(angle) * 2 * o.z));
  CHECK(same(o.y_guess[3], -L * sin(angle) * 2 * o.z));
}

// Without a guess, an independent coordinate fixed at both ends gets the straight line between
// them, mapped onto the manifold; one fixed at 0 counts as fixed (an empty GiNaC ex is 0 too).
TEST_CASE("independent coordinates: the default guess is the straight line in the coordinate", "[symbolic]") {
  TempDir dir;
  const std::string path = dir.Write("pendulum.yaml", IndependentPendulum("1", "boundary: {initial: {th: 0, om: 0}, final: {th: 0.6, om: 0}}\n"));
  Ocp o = ParseModel(path);
  // th(t) = 0.3 t, compared at t = 1.3 with L = 1 (the model's numbers are parsed at CLN's precision).
  auto at = [&](const GiNaC::ex& e) {
    return GiNaC::ex_to<GiNaC::numeric>(e.subs(GiNaC::lst{o.z, o.c[0]}, GiNaC::lst{1.3, 1}).evalf()).to_double();
  };
  CAPTURE(o.y_guess[0], o.y_guess[2]);
  CHECK(at(o.y_guess[0]) == Approx(std::sin(0.39)).epsilon(1e-14));
  CHECK(at(o.y_guess[1]) == Approx(std::cos(0.39)).epsilon(1e-14));
  CHECK(at(o.y_guess[2]) == Approx(0.3 * std::cos(0.39)).epsilon(1e-14));
  CHECK(at(o.y_guess[3]) == Approx(-0.3 * std::sin(0.39)).epsilon(1e-14));
}
