#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "costate/discretisation.hpp"
#include "costate/errors.hpp"
#include "test_support.hpp"

using costate::DataTable;
using costate::Discretisation;
using costate::EvalStatus;
using costate::Mesh;
using costate::MeshSpec;
using costate::Problem;
using costate_test::AnalyticZ;
using costate_test::MaxAbs;
using Catch::Detail::Approx;

namespace {

Mesh Graded(int n, double g = 0.4) {
  MeshSpec spec;
  spec.intervals = n;
  spec.grading = g;
  return Mesh::Build(spec, 0.0, 1.0);
}

std::vector<double> Perturbed(std::vector<double> z, unsigned seed, double amplitude = 0.3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (double& v : z) v += u(rng);
  return z;
}

void CheckJacobian(Discretisation& d, const std::vector<double>& z) {
  const Eigen::MatrixXd j = costate_test::DenseJacobian(d, z);
  const Eigen::MatrixXd fd = costate_test::FiniteDifferenceJacobian(d, z);
  int bad = 0;
  for (int r = 0; r < j.rows(); ++r) {
    for (int c = 0; c < j.cols(); ++c) {
      if (std::fabs(j(r, c) - fd(r, c)) > 1e-6 * std::max(1.0, std::fabs(j(r, c)))) {
        if (++bad <= 5) UNSCOPED_INFO(d.EquationName(r) << " by " << d.UnknownName(c) << ": " << j(r, c) << " vs " << fd(r, c));
      }
    }
  }
  CHECK(bad == 0);
}

DataTable Table(double slope, double begin = 0.0, double end = 1.0) {
  return DataTable({begin, end}, {slope * begin, slope * end});
}

}  // namespace

TEST_CASE("layout, Jacobian pattern and names", "[plugin][discretisation]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO);
  Discretisation d(p, Mesh::Uniform(4, 0.0, 1.0));
  CHECK(d.Size() == 10);
  CHECK(d.NumIntervals() == 4);
  CHECK(d.NodeOffset(2) == 4);
  CHECK(d.ParamOffset() == 10);
  const costate::SparsePattern& pat = d.JacobianPattern();
  CHECK(pat.rows == 10);
  CHECK(pat.cols == 10);
  REQUIRE(pat.col_ptr.size() == 11u);
  // The 2 x 2 block is full (M, d(Mv)/dy, dn/dy and the fill dn/du du/dy = (1, 1)): 4 intervals x
  // 2 blocks x 4, plus bc_y0 (1) and bc_yN (2).
  CHECK(pat.nnz() == 35);
  for (int c = 0; c < pat.cols; ++c)
    for (int e = pat.col_ptr[c] + 1; e < pat.col_ptr[c + 1]; ++e) CHECK(pat.row_index[e] > pat.row_index[e - 1]);

  CHECK(d.UnknownName(0) == "x at node 0 (t = 0)");
  CHECK(d.UnknownName(3) == "lambda_x at node 1 (t = 0.25)");
  CHECK(d.EquationName(2) == "costate x, interval 1 (t = 0.375)");
  CHECK(d.EquationName(3) == "dynamics x, interval 1 (t = 0.375)");
  CHECK(d.EquationName(8) == "boundary condition 'initial x'");
  CHECK(d.EquationName(9) == "boundary condition 'final x'");
  CHECK_THROWS_AS(d.UnknownName(10), std::out_of_range);

  std::vector<double> w(d.Size());
  d.ScalingThresholds(w.data());
  CHECK(w == std::vector<double>(10, 1e-6));
  d.SetScalingThresholds({1.0, 2.0}, {});
  d.ScalingThresholds(w.data());
  CHECK(w[8] == 1.0);
  CHECK(w[9] == 2.0);

  const Problem pf = Problem::Load(COSTATE_FIXTURE_DADEBO_FREE_INITIAL);
  Discretisation df(pf, Mesh::Uniform(4, 0.0, 1.0));
  CHECK(df.Size() == 11);
  CHECK(df.UnknownName(10) == "rho x0");
  CHECK(df.EquationName(10) == "boundary condition 'transversality x0'");
  CHECK_THROWS_WITH(Discretisation(p, Mesh::Uniform(4, 0.0, 2.0)),
                    "the mesh spans [0, 2] but model 'dadebo' is posed on [0, 1]");
}

TEST_CASE("the residual at the analytic optimum is O(h^2)", "[plugin][discretisation]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO);
  double previous = 0.0;
  for (int n : {10, 20, 40, 80}) {
    Discretisation d(p, Mesh::Uniform(n, 0.0, 1.0));
    const std::vector<double> z = AnalyticZ(d);
    std::vector<double> f(d.Size());
    REQUIRE(d.Residual(z.data(), f.data()).ok());
    CHECK(f[d.Size() - 2] == 0.0);  // boundary rows
    CHECK(f[d.Size() - 1] == Approx(0.0).margin(1e-15));
    const double err = MaxAbs(f);
    INFO("N = " << n << ", max |F| = " << err);
    if (previous > 0.0) {
      CHECK(previous / err > 3.8);
      CHECK(previous / err < 4.2);
    }
    previous = err;
  }
}

TEST_CASE("the assembled Jacobian equals central differences", "[plugin][discretisation]") {
  SECTION("closed-form controls, state-dependent mass matrix, graded mesh") {
    const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO);
    Discretisation d(p, Graded(6));
    d.SetConstant("mass_x2", 0.3);
    d.SetConstant("u_weight", 1.7);
    d.SetConstant("fixed_final", 0.25);
    CheckJacobian(d, Perturbed(AnalyticZ(d), 1));
  }
  SECTION("Newton controls") {
    const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO_NEWTON);
    Discretisation d(p, Graded(5));
    d.SetConstant("mass_x2", -0.2);
    CheckJacobian(d, Perturbed(AnalyticZ(d), 2, 0.8));
  }
  SECTION("a boundary parameter") {
    const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO_FREE_INITIAL);
    Discretisation d(p, Mesh::Uniform(4, 0.0, 1.0));
    d.SetConstant("mass_x2", 0.5);
    std::vector<double> z = Perturbed(AnalyticZ(d), 3);
    z.back() = 0.7;
    CheckJacobian(d, z);
  }
  SECTION("a data function") {
    const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO_DATA);
    costate::DataTableOptions spline;
    spline.interpolation = costate::Interpolation::kSpline;
    Discretisation::DataTables tables;
    tables.emplace("target", DataTable({0.0, 0.3, 0.6, 1.0}, {0.0, 0.5, -0.2, 0.1}, spline));
    Discretisation d(p, Mesh::Uniform(5, 0.0, 1.0), tables);
    CheckJacobian(d, Perturbed(AnalyticZ(d), 4));
  }
}

TEST_CASE("the objective at the analytic optimum converges to J*", "[plugin][discretisation]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO);
  double previous = 0.0;
  for (int n : {20, 40, 80, 160}) {
    Discretisation d(p, Mesh::Uniform(n, 0.0, 1.0));
    const std::vector<double> z = AnalyticZ(d);
    costate::ObjectiveValue j;
    REQUIRE(d.Objective(z.data(), &j).ok());
    CHECK(j.total == Approx(j.integral + j.initial + j.final_value));
    CHECK(j.initial == 0.0);
    CHECK(j.penalty > 0.0);
    CHECK(j.penalty < j.integral);
    const double err = std::fabs(j.total - costate_test::kJStar);
    INFO("N = " << n << ", |J - J*| = " << err);
    if (previous > 0.0) CHECK(previous / err == Approx(4.0).epsilon(0.05));
    previous = err;
  }
  CHECK(previous < 1e-5);
}

TEST_CASE("a few plain Newton steps solve Dadebo to J* within 1e-6", "[plugin][discretisation]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO);
  Discretisation d(p, Graded(400, 0.3));
  std::vector<double> z = d.InitialGuess();
  CHECK(z[0] == 1.0);
  CHECK(z[1] == 0.0);
  CHECK(costate_test::NewtonSolve(d, &z) < 1e-10);
  costate::ObjectiveValue j;
  REQUIRE(d.Objective(z.data(), &j).ok());
  CHECK(j.total == Approx(costate_test::kJStar).margin(1e-6));
  double state_error = 0.0;
  for (int k = 0; k < d.GetMesh().NumNodes(); ++k)
    state_error = std::max(state_error, std::fabs(z[d.NodeOffset(k)] - costate_test::XStar(d.GetMesh().Node(k))));
  CHECK(state_error < 1e-5);

  SECTION("the switch frees x(1): lambda(1) = 0") {
    d.SetConstant("fixed_final", 0.0);
    CHECK(costate_test::NewtonSolve(d, &z) < 1e-10);
    CHECK(z[d.NodeOffset(d.NumIntervals()) + 1] == Approx(0.0).margin(1e-12));
    REQUIRE(d.Objective(z.data(), &j).ok());
    CHECK(j.total < costate_test::kJStar);
  }
}

TEST_CASE("Newton controls solve g = 0 on every interval", "[plugin][discretisation]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO_NEWTON);
  Discretisation d(p, Mesh::Uniform(20, 0.0, 1.0));
  std::vector<double> z = d.InitialGuess();
  REQUIRE(costate_test::NewtonSolve(d, &z) < 1e-10);
  std::vector<double> u;
  REQUIRE(d.Controls(z.data(), &u).ok());
  REQUIRE(u.size() == 20u);
  for (int k = 0; k < 20; ++k) {
    const double lambda_bar = 0.5 * (z[d.NodeOffset(k) + 1] + z[d.NodeOffset(k + 1) + 1]);
    CHECK(2.0 * u[k] + u[k] * u[k] * u[k] - lambda_bar == Approx(0.0).margin(1e-13));
  }
  CHECK(d.ControlWarmStart() == u);
  costate::ObjectiveValue j;
  REQUIRE(d.Objective(z.data(), &j).ok());
  CHECK(j.total < costate_test::kJStar + 0.01);  // the quartic term costs little here
  CHECK(j.total > costate_test::kJStar - 0.01);
}

TEST_CASE("bounded Newton controls stay inside the bounds", "[plugin][discretisation]") {
  // The fixture's barrier: g = 2 u + c k tan(k u) - lambda, |u| < 0.5, k = pi, c = 0.01; tan gives
  // g further roots in every interval (n - 1/2, n + 1/2), e.g. one near the bad start 1.7.
  const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO_BARRIER);
  const double pi = 3.14159265358979323846;
  Discretisation d(p, Mesh::Uniform(20, 0.0, 1.0));
  const std::vector<double> z = AnalyticZ(d);
  for (double start : {1.7, 0.5, -3.0}) {
    d.SetControlWarmStart(std::vector<double>(20, start));
    std::vector<double> u;
    REQUIRE(d.Controls(z.data(), &u).ok());
    for (int k = 0; k < 20; ++k) {
      const double lambda_bar = 0.5 * (z[d.NodeOffset(k) + 1] + z[d.NodeOffset(k + 1) + 1]);
      CHECK(std::fabs(u[k]) < 0.5);
      CHECK(2.0 * u[k] + 0.01 * pi * std::tan(pi * u[k]) - lambda_bar == Approx(0.0).margin(1e-12));
    }
  }
  CheckJacobian(d, Perturbed(z, 5, 0.2));

  std::vector<double> zs = d.InitialGuess();
  REQUIRE(costate_test::NewtonSolve(d, &zs) < 1e-10);
  costate::ObjectiveValue j;
  REQUIRE(d.Objective(zs.data(), &j).ok());
  CHECK(j.total > costate_test::kJStar);  // the barrier costs a little
  CHECK(j.total < costate_test::kJStar + 0.02);
}

TEST_CASE("failures name the equation and the mesh point", "[plugin][discretisation]") {
  std::vector<double> f;
  SECTION("a NaN in the residual") {
    const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO);
    Discretisation d(p, Mesh::Uniform(10, 0.0, 1.0));
    std::vector<double> z = AnalyticZ(d);
    z[d.NodeOffset(4)] = 1e7;  // x at node 4: xbar > 1e6 on intervals 3 and 4
    f.resize(d.Size());
    const EvalStatus st = d.Residual(z.data(), f.data());
    CHECK(st.code == 1);
    CHECK(st.recoverable());
    CHECK(st.message == "non-finite value in equation 'costate x' on interval 3 (t = 0.35)");
  }
  SECTION("a NaN in the Newton control equation") {
    const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO_NEWTON);
    Discretisation d(p, Mesh::Uniform(10, 0.0, 1.0));
    d.SetConstant("nan_threshold", 5.0);
    std::vector<double> z = AnalyticZ(d);
    z[d.NodeOffset(7) + 1] = 20.0;
    f.resize(d.Size());
    const EvalStatus st = d.Residual(z.data(), f.data());
    CHECK(st.code == 1);
    CHECK(st.message == "non-finite value in the control equation of 'u' on interval 6 (t = 0.65) (eval_g)");
    std::vector<double> values(d.JacobianPattern().nnz());
    CHECK(d.Jacobian(z.data(), values.data()).message == st.message);
  }
  SECTION("an infinite closed-form control") {
    const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO);
    Discretisation d(p, Mesh::Uniform(10, 0.0, 1.0));
    d.SetConstant("u_weight", 0.0);
    std::vector<double> z = AnalyticZ(d);
    f.resize(d.Size());
    CHECK(d.Residual(z.data(), f.data()).message == "non-finite value in control 'u' on interval 0 (t = 0.05) (eval_u_closed)");
  }
  SECTION("singular dg/du") {
    const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO_NEWTON);
    Discretisation d(p, Mesh::Uniform(4, 0.0, 1.0));
    d.SetConstant("u_weight", 0.0);
    std::vector<double> z = AnalyticZ(d);
    for (int k = 0; k <= 4; ++k) z[d.NodeOffset(k) + 1] = 0.0;  // lambda = 0: the root u = 0 has dg/du = 0
    d.SetControlWarmStart({0.0, 0.0, 0.0, 0.0});
    f.resize(d.Size());
    CHECK(d.Residual(z.data(), f.data()).message ==
          "singular dg/du in the control equations on interval 0 (t = 0.125) (Newton iteration 0)");
  }
}

TEST_CASE("two threads evaluate exactly what one does, and report the same first failure", "[plugin][discretisation]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO_NEWTON);  // controls by Newton: warm starts per interval
  costate::DiscretisationOptions serial, parallel;
  serial.threads = 1;
  parallel.threads = 2;
  Discretisation one(p, Graded(1024), {}, serial), two(p, Graded(1024), {}, parallel);
  const std::vector<double> z = Perturbed(AnalyticZ(one), 7, 0.1);
  std::vector<double> f1(one.Size()), f2(two.Size());
  REQUIRE(one.Residual(z.data(), f1.data()).ok());
  REQUIRE(two.Residual(z.data(), f2.data()).ok());
  CHECK(f1 == f2);
  std::vector<double> j1(one.JacobianPattern().nnz()), j2(two.JacobianPattern().nnz());
  REQUIRE(one.Jacobian(z.data(), j1.data()).ok());
  REQUIRE(two.Jacobian(z.data(), j2.data()).ok());
  CHECK(j1 == j2);
  // NaNs on both halves of the mesh (intervals 299/300 and 799/800): the lower one is reported.
  one.SetConstant("nan_threshold", 5.0);
  two.SetConstant("nan_threshold", 5.0);
  std::vector<double> bad = z;
  bad[one.NodeOffset(800) + 1] = 20.0;
  bad[one.NodeOffset(300) + 1] = 20.0;
  const EvalStatus s1 = one.Residual(bad.data(), f1.data()), s2 = two.Residual(bad.data(), f2.data());
  CHECK_THAT(s1.message, Catch::StartsWith("non-finite value in the control equation of 'u' on interval 299 "));
  CHECK(s2.message == s1.message);
  CHECK(two.Jacobian(bad.data(), j2.data()).message == s1.message);
  costate::DiscretisationOptions negative;
  negative.threads = -1;
  CHECK_THROWS_WITH(Discretisation(p, Graded(8), {}, negative),
                    Catch::Contains("threads >= 0 are required"));
}

TEST_CASE("data functions are required, checked and evaluated at the midpoints", "[plugin][discretisation]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO_DATA);
  const Mesh mesh = Mesh::Uniform(8, 0.0, 1.0);
  CHECK_THROWS_WITH(Discretisation(p, mesh), "no table for data function 'target' of model 'dadebo'");
  Discretisation::DataTables misspelt;
  misspelt.emplace("targt", Table(0.0));
  CHECK_THROWS_WITH(Discretisation(p, mesh, misspelt),
                    "a table is given for unknown data function 'targt' of model 'dadebo' (did you mean 'target'?)");
  Discretisation::DataTables short_table;
  short_table.emplace("target", Table(1.0, 0.0, 0.5));
  CHECK_THROWS_WITH(Discretisation(p, mesh, short_table),
                    "the table for data function 'target' (data table) covers [0, 0.5] but the mesh spans [0, 1]");

  Discretisation::DataTables tables;
  tables.emplace("target", Table(0.0));
  Discretisation d(p, mesh, tables);
  Discretisation plain(Problem::Load(COSTATE_FIXTURE_DADEBO), mesh);
  const std::vector<double> z = Perturbed(AnalyticZ(d), 7);
  std::vector<double> f(d.Size()), g(d.Size());
  REQUIRE(d.Residual(z.data(), f.data()).ok());
  REQUIRE(plain.Residual(z.data(), g.data()).ok());
  CHECK(f == g);
  // target(t) = t enters the costate row as -2 target(zbar).
  d.SetData("target", Table(1.0));
  REQUIRE(d.Residual(z.data(), f.data()).ok());
  for (int k = 0; k < 8; ++k) {
    CHECK(f[2 * k] == Approx(g[2 * k] - 2.0 * mesh.Midpoint(k)));
    CHECK(f[2 * k + 1] == g[2 * k + 1]);
  }
  // The data at the ends reach the boundary evaluators (the fixture's q_i = d(0), q_f = d(1)).
  d.SetData("target", DataTable({0.0, 1.0}, {0.25, 0.75}));
  costate::ObjectiveValue j;
  REQUIRE(d.Objective(z.data(), &j).ok());
  CHECK(j.initial == 0.25);
  CHECK(j.final_value == 0.75);
  d.SetData("target", Table(1.0));
  CHECK_THROWS_WITH(d.SetData("targte", Table(1.0)), "unknown data function 'targte' (did you mean 'target'?)");
  CHECK_THROWS_AS(d.SetData("target", Table(1.0, 0.2, 1.0)), costate::InputError);
  REQUIRE(d.Residual(z.data(), f.data()).ok());  // the previous table is still in place
  CHECK(f[0] == Approx(g[0] - 2.0 * mesh.Midpoint(0)));
}

TEST_CASE("constants are inputs that change between evaluations", "[plugin][discretisation]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO);
  Discretisation d(p, Mesh::Uniform(4, 0.0, 1.0));
  const std::vector<double> z = AnalyticZ(d);
  std::vector<double> u1, u2;
  REQUIRE(d.Controls(z.data(), &u1).ok());
  d.SetConstant("u_weight", 2.0);
  CHECK(d.Constant("u_weight") == 2.0);
  REQUIRE(d.Controls(z.data(), &u2).ok());
  for (int k = 0; k < 4; ++k) CHECK(u2[k] == Approx(0.5 * u1[k]));
  CHECK_THROWS_WITH(d.SetConstant("masss", 1.0), "unknown constant 'masss' (did you mean 'mass'?)");
  CHECK_THROWS_AS(d.SetConstant(99, 1.0), std::out_of_range);
  CHECK_THROWS_AS(d.SetConstants({1.0}), std::invalid_argument);
  CHECK_THROWS_WITH(d.SetConstant("mass", NAN), "constant 'mass' must be finite (got nan)");
  d.ResetConstants();
  CHECK(d.Constants() == p.DefaultConstants());
}

TEST_CASE("the mass matrix check names the singular node and rows", "[plugin][discretisation]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO);
  Discretisation d(p, Mesh::Uniform(4, 0.0, 1.0));
  std::vector<double> z = d.InitialGuess();
  costate::MassMatrixCheck ok = d.CheckMassMatrix(z.data());
  CHECK(ok.ok);
  CHECK(ok.min_reciprocal_condition == 1.0);

  // A = mass (1 + mass_x2 x^2) vanishes where x = 1 when mass_x2 = -1.
  d.SetConstant("mass_x2", -1.0);
  for (int k = 0; k <= 4; ++k) z[d.NodeOffset(k)] = k == 2 ? 1.0 : 0.5;
  const costate::MassMatrixCheck one = d.CheckMassMatrix(z.data());
  CHECK_FALSE(one.ok);
  CHECK(one.node == 2);
  CHECK(one.singular_nodes == 1);
  CHECK(one.dependent_equations == std::vector<std::string>{"dynamics x"});
  CHECK(one.dependent_states == std::vector<std::string>{"x"});
  CHECK(one.message == "the mass matrix A is singular at node 2 (t = 0.5): rank 0 of 1; dependent rows 'dynamics x' "
                       "(states involved: x)");
  d.SetConstant("mass", 0.0);
  const costate::MassMatrixCheck all = d.CheckMassMatrix(z.data());
  CHECK(all.node == 0);
  CHECK_THAT(all.message, Catch::EndsWith("; 5 of 5 nodes fail"));
}

TEST_CASE("guesses: the model's, and rho from the ends", "[plugin][discretisation]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO_FREE_INITIAL);
  Discretisation d(p, Mesh::Uniform(50, 0.0, 1.0));
  d.SetConstant("x_initial", 3.0);
  std::vector<double> z = d.InitialGuess();
  CHECK(z[0] == 3.0);
  CHECK(z.back() == 3.0);  // eval_param_guess: rho = x(0)
  CHECK(z[d.NodeOffset(50)] == 1.0);
  REQUIRE(costate_test::NewtonSolve(d, &z) < 1e-10);
  CHECK(z[1] == Approx(0.0).margin(1e-12));   // lambda(0) = 0 with a free start
  CHECK(z.back() == Approx(z[0]).margin(1e-14));
  // Free start: x'' = x, x'(0) = 0, x(1) = 1  =>  x = cosh(t) / cosh(1).
  CHECK(z[0] == Approx(1.0 / std::cosh(1.0)).epsilon(1e-4));
}

TEST_CASE("the sensitivity dJ/dc matches differences of solved optima", "[plugin][discretisation]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO);
  Discretisation d(p, Mesh::Uniform(200, 0.0, 1.0));
  std::vector<double> z = d.InitialGuess();
  REQUIRE(costate_test::NewtonSolve(d, &z) < 1e-10);
  std::vector<double> dj;
  REQUIRE(d.Sensitivity(z.data(), &dj).ok());
  REQUIRE(dj.size() == 7u);
  auto solved_objective = [&](const std::string& name, double value) {
    Discretisation e(p, Mesh::Uniform(200, 0.0, 1.0));
    e.SetConstant(name, value);
    std::vector<double> ze = z;
    REQUIRE(costate_test::NewtonSolve(e, &ze) < 1e-10);
    costate::ObjectiveValue j;
    REQUIRE(e.Objective(ze.data(), &j).ok());
    return j.total;
  };
  const double eps = 1e-4;
  for (const std::string name : {"x_initial", "x_final", "u_weight", "mass"}) {
    const int i = p.ConstantIndex(name);
    const double c = p.DefaultConstants()[i];
    const double fd = (solved_objective(name, c + eps) - solved_objective(name, c - eps)) / (2 * eps);
    INFO(name << ": sensitivity " << dj[i] << ", differences " << fd);
    CHECK(dj[i] == Approx(fd).epsilon(1e-4));
  }
}

TEST_CASE("free final time: the mesh is normalised, the last state is t_f", "[plugin][discretisation]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_MIN_TIME);
  CHECK(p.FreeFinal());
  CHECK(p.MeshBegin() == 0.0);
  CHECK(p.MeshEnd() == 1.0);
  CHECK(p.ZFinal() == 2.0);
  CHECK_THROWS_WITH(Discretisation(p, Mesh::Uniform(4, 0.0, 2.0)),
                    "the mesh spans [0, 2] but model 'min_time' is posed on [0, 1] (free final value: the normalised domain)");
  Discretisation d(p, Mesh::Uniform(4, 0.0, 1.0));
  CHECK(d.UnknownName(d.NodeOffset(2) + 1) == "t_f at node 2 (normalised t = 0.5)");
  CHECK(d.PointLabel(0.25) == "normalised t = 0.25");

  Discretisation graded(p, Graded(9, 0.5));
  std::vector<double> z = graded.InitialGuess();
  CheckJacobian(graded, Perturbed(z, 6, 0.2));
  REQUIRE(costate_test::NewtonSolve(graded, &z, 20) < 1e-12);
  // x' = u with u = 1, T* = 1: linear in z, which the midpoint rule reproduces exactly.
  for (int k = 0; k <= 9; ++k) {
    CHECK(z[graded.NodeOffset(k) + 1] == Approx(1.0).epsilon(1e-12));
    CHECK(z[graded.NodeOffset(k)] == Approx(graded.GetMesh().Node(k)).margin(1e-12));
    CHECK(z[graded.NodeOffset(k) + 2] == Approx(2.0).epsilon(1e-12));
  }
  costate::ObjectiveValue j;
  REQUIRE(graded.Objective(z.data(), &j).ok());
  CHECK(j.total == Approx(2.0).epsilon(1e-12));
}

// EstimateCostates at a solution's states and controls: the costate rows, the boundary conditions
// and g are then satisfied exactly by the solution's costates, so the least squares must return
// them, whatever costates it starts from (only the Tikhonov term biases it, by far less than 1e-8).
TEST_CASE("least-squares costates at a solution's states and controls are its costates", "[plugin][discretisation]") {
  const char* fixture = GENERATE(COSTATE_FIXTURE_DADEBO, COSTATE_FIXTURE_DADEBO_NEWTON);
  INFO(fixture);
  const Problem p = Problem::Load(fixture);
  Discretisation d(p, Graded(60));
  d.SetConstant("mass", 1.3);
  std::vector<double> z = d.InitialGuess();
  REQUIRE(costate_test::NewtonSolve(d, &z) < 1e-10);
  std::vector<double> u;
  REQUIRE(d.Controls(z.data(), &u).ok());
  std::vector<double> start = z;
  const int n = p.NumStates();
  for (int k = 0; k < d.GetMesh().NumNodes(); ++k)
    for (int j = 0; j < n; ++j) start[d.NodeOffset(k) + n + j] = 0.0;
  d.SetControlWarmStart(u);
  REQUIRE(d.EstimateCostates(&start).ok());
  double error = 0.0, size = 0.0;
  for (int i = 0; i < d.Size(); ++i) {
    error = std::max(error, std::fabs(start[i] - z[i]));
    size = std::max(size, std::fabs(z[i]));
  }
  CHECK(error < 1e-8 * size);
  int moved = 0;  // states changed
  for (int k = 0; k < d.GetMesh().NumNodes(); ++k)
    for (int j = 0; j < n; ++j) moved += start[d.NodeOffset(k) + j] != z[d.NodeOffset(k) + j];
  CHECK(moved == 0);
}
