// [newton] KLU and UMFPACK behind the LinearSolver interface (method.md section 4).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "costate/newton/klu_solver.hpp"
#include "costate/newton/linear_solver.hpp"
#include "costate/newton/umfpack_solver.hpp"

using costate::LinearSolver;
using costate::LinearSolverOptions;
using costate::LinearSolverStatus;
using costate::LinearSolverType;
using costate::SparsePattern;

namespace {

// Deterministic pseudo-random numbers in [-1, 1].
struct Lcg {
  uint64_t state = 12345;
  double Next() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / static_cast<double>(1ULL << 53) * 2.0 - 1.0;
  }
};

// A non-symmetric sparse matrix: diagonal, a few random off-diagonals per column, and a border
// row and column (like the boundary rows of the BABD Newton matrix).
struct TestMatrix {
  SparsePattern pattern;
  std::vector<double> values;
  int n = 0;

  explicit TestMatrix(int size, uint64_t seed = 1) : n(size) {
    Lcg rng;
    rng.state = seed;
    pattern.rows = pattern.cols = n;
    pattern.col_ptr.push_back(0);
    for (int j = 0; j < n; ++j) {
      std::vector<int> rows = {j};
      if (j > 0) rows.push_back(j - 1);
      if (j + 3 < n) rows.push_back(j + 3);
      if (j != n - 1 && n - 1 != j + 3 && n - 1 != j - 1) rows.push_back(n - 1);  // border row
      if (j == n - 1) {
        for (int i = 0; i < n - 1; i += 5) {
          if (i != j - 1) rows.push_back(i);  // border column
        }
      }
      std::sort(rows.begin(), rows.end());
      rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
      for (int i : rows) {
        pattern.row_index.push_back(i);
        values.push_back(i == j ? 4.0 + rng.Next() : rng.Next());
      }
      pattern.col_ptr.push_back(static_cast<int>(pattern.row_index.size()));
    }
  }
  // y = A x
  std::vector<double> Multiply(const std::vector<double>& x, const std::vector<double>& v) const {
    std::vector<double> y(n, 0.0);
    for (int j = 0; j < n; ++j) {
      for (int p = pattern.col_ptr[j]; p < pattern.col_ptr[j + 1]; ++p) y[pattern.row_index[p]] += v[p] * x[j];
    }
    return y;
  }
  std::vector<double> Multiply(const std::vector<double>& x) const { return Multiply(x, values); }
};

double MaxDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, std::fabs(a[i] - b[i]));
  return d;
}

}  // namespace

TEST_CASE("linear solver enums round-trip through strings", "[newton]") {
  for (LinearSolverStatus s : {LinearSolverStatus::kOk, LinearSolverStatus::kSingular,
                               LinearSolverStatus::kInvalidInput, LinearSolverStatus::kOutOfMemory,
                               LinearSolverStatus::kFailed}) {
    LinearSolverStatus back = LinearSolverStatus::kOk;
    REQUIRE(costate::FromString(costate::ToString(s), &back));
    CHECK(back == s);
  }
  LinearSolverType type = LinearSolverType::kKlu;
  REQUIRE(costate::FromString("UMFPACK", &type));
  CHECK(type == LinearSolverType::kUmfpack);
  CHECK_FALSE(costate::FromString("mumps", &type));
  CHECK(type == LinearSolverType::kUmfpack);
}

TEST_CASE("sparse LU solves with one and several right-hand sides", "[newton]") {
  const LinearSolverType type = GENERATE(LinearSolverType::kKlu, LinearSolverType::kUmfpack);
  CAPTURE(costate::ToString(type));
  TestMatrix a(40);
  auto solver = costate::MakeLinearSolver(type);
  REQUIRE(solver->Analyse(a.pattern) == LinearSolverStatus::kOk);
  CHECK(solver->Size() == 40);
  REQUIRE(solver->Factorise(a.values.data()) == LinearSolverStatus::kOk);

  std::vector<double> x1(40), x2(40);
  for (int i = 0; i < 40; ++i) {
    x1[i] = std::sin(1.0 + i);
    x2[i] = 1.0 / (1.0 + i);
  }
  std::vector<double> b1 = a.Multiply(x1), b2 = a.Multiply(x2);
  std::vector<double> rhs = b1;
  REQUIRE(solver->Solve(rhs.data()) == LinearSolverStatus::kOk);
  CHECK(MaxDifference(rhs, x1) < 1e-12);

  std::vector<double> two(80);
  std::copy(b1.begin(), b1.end(), two.begin());
  std::copy(b2.begin(), b2.end(), two.begin() + 40);
  REQUIRE(solver->Solve(two.data(), 2) == LinearSolverStatus::kOk);
  CHECK(MaxDifference(std::vector<double>(two.begin(), two.begin() + 40), x1) < 1e-12);
  CHECK(MaxDifference(std::vector<double>(two.begin() + 40, two.end()), x2) < 1e-12);
  CHECK(solver->statistics().analyses == 1);
  CHECK(solver->statistics().solves == 2);
  CHECK(solver->statistics().last_rcond > 0.0);
}

TEST_CASE("unsorted row indices give the same solution as sorted ones", "[newton]") {
  const LinearSolverType type = GENERATE(LinearSolverType::kKlu, LinearSolverType::kUmfpack);
  CAPTURE(costate::ToString(type));
  TestMatrix a(25);
  // Reverse every column's entries (and values) of a copy.
  SparsePattern reversed = a.pattern;
  std::vector<double> reversed_values = a.values;
  for (int j = 0; j < a.n; ++j) {
    std::reverse(reversed.row_index.begin() + reversed.col_ptr[j], reversed.row_index.begin() + reversed.col_ptr[j + 1]);
    std::reverse(reversed_values.begin() + reversed.col_ptr[j], reversed_values.begin() + reversed.col_ptr[j + 1]);
  }
  std::vector<double> x(25);
  for (int i = 0; i < 25; ++i) x[i] = i - 12.0;
  std::vector<double> rhs = a.Multiply(x);
  auto solver = costate::MakeLinearSolver(type);
  REQUIRE(solver->Analyse(reversed) == LinearSolverStatus::kOk);
  REQUIRE(solver->Factorise(reversed_values.data()) == LinearSolverStatus::kOk);
  REQUIRE(solver->Solve(rhs.data()) == LinearSolverStatus::kOk);
  CHECK(MaxDifference(rhs, x) < 1e-11);
}

TEST_CASE("a zero column is reported as singular with its column index", "[newton]") {
  const LinearSolverType type = GENERATE(LinearSolverType::kKlu, LinearSolverType::kUmfpack);
  CAPTURE(costate::ToString(type));
  TestMatrix a(30);
  for (int p = a.pattern.col_ptr[7]; p < a.pattern.col_ptr[8]; ++p) a.values[p] = 0.0;
  auto solver = costate::MakeLinearSolver(type);
  REQUIRE(solver->Analyse(a.pattern) == LinearSolverStatus::kOk);
  CHECK(solver->Factorise(a.values.data()) == LinearSolverStatus::kSingular);
  CHECK(solver->status() == LinearSolverStatus::kSingular);
  CHECK(solver->singular_column() == 7);
  CHECK_FALSE(solver->message().empty());
  // No factors: solving must refuse rather than divide by zero.
  std::vector<double> rhs(30, 1.0);
  CHECK(solver->Solve(rhs.data()) == LinearSolverStatus::kInvalidInput);
}

TEST_CASE("a structurally empty column is reported as singular", "[newton]") {
  const LinearSolverType type = GENERATE(LinearSolverType::kKlu, LinearSolverType::kUmfpack);
  CAPTURE(costate::ToString(type));
  // 3 x 3 with column 1 empty.
  SparsePattern p;
  p.rows = p.cols = 3;
  p.col_ptr = {0, 2, 2, 4};
  p.row_index = {0, 1, 1, 2};
  std::vector<double> v = {1.0, 2.0, 3.0, 4.0};
  auto solver = costate::MakeLinearSolver(type);
  REQUIRE(solver->Analyse(p) == LinearSolverStatus::kOk);
  CHECK(solver->Factorise(v.data()) == LinearSolverStatus::kSingular);
  CHECK(solver->singular_column() == 1);
}

TEST_CASE("malformed patterns and calls out of order are rejected with a message", "[newton]") {
  const LinearSolverType type = GENERATE(LinearSolverType::kKlu, LinearSolverType::kUmfpack);
  CAPTURE(costate::ToString(type));
  auto solver = costate::MakeLinearSolver(type);
  std::vector<double> v = {1.0, 2.0, 3.0};
  CHECK(solver->Factorise(v.data()) == LinearSolverStatus::kInvalidInput);

  SparsePattern duplicate;
  duplicate.rows = duplicate.cols = 2;
  duplicate.col_ptr = {0, 2, 3};
  duplicate.row_index = {0, 0, 1};
  CHECK(solver->Analyse(duplicate) == LinearSolverStatus::kInvalidInput);
  CHECK_THAT(solver->message(), Catch::Contains("duplicate entry (0, 0)"));

  SparsePattern rectangular;
  rectangular.rows = 3;
  rectangular.cols = 2;
  rectangular.col_ptr = {0, 1, 2};
  rectangular.row_index = {0, 1};
  CHECK(solver->Analyse(rectangular) == LinearSolverStatus::kInvalidInput);
  CHECK_THAT(solver->message(), Catch::Contains("not square"));

  std::string why;
  LinearSolverOptions bad;
  bad.pivot_tolerance = 0.0;
  CHECK_FALSE(bad.IsValid(&why));
  CHECK(why == "LinearSolverOptions::pivot_tolerance must be in (0, 1], got 0");
}

TEST_CASE("KLU refactorisation gives the same solution as a fresh factorisation", "[newton]") {
  TestMatrix a(60);
  std::vector<double> changed = a.values;
  for (size_t k = 0; k < changed.size(); ++k) changed[k] *= 1.0 + 0.1 * std::sin(3.0 * k);  // same pattern

  std::vector<double> x(60);
  for (int i = 0; i < 60; ++i) x[i] = std::cos(0.3 * i);
  const std::vector<double> b = a.Multiply(x, changed);

  costate::KluSolver reused;
  REQUIRE(reused.Analyse(a.pattern) == LinearSolverStatus::kOk);
  REQUIRE(reused.Factorise(a.values.data()) == LinearSolverStatus::kOk);
  REQUIRE(reused.Factorise(changed.data()) == LinearSolverStatus::kOk);
  CHECK(reused.statistics().factorisations == 1);
  CHECK(reused.statistics().refactorisations == 1);
  CHECK(reused.statistics().refactor_fallbacks == 0);
  std::vector<double> x_reused = b;
  REQUIRE(reused.Solve(x_reused.data()) == LinearSolverStatus::kOk);

  costate::KluSolver fresh;
  REQUIRE(fresh.Analyse(a.pattern) == LinearSolverStatus::kOk);
  REQUIRE(fresh.Factorise(changed.data()) == LinearSolverStatus::kOk);
  std::vector<double> x_fresh = b;
  REQUIRE(fresh.Solve(x_fresh.data()) == LinearSolverStatus::kOk);

  CHECK(MaxDifference(x_reused, x_fresh) < 1e-13);
  CHECK(MaxDifference(x_reused, x) < 1e-12);

  LinearSolverOptions no_reuse;
  no_reuse.reuse_pivot_order = false;
  costate::KluSolver always_fresh(no_reuse);
  REQUIRE(always_fresh.Analyse(a.pattern) == LinearSolverStatus::kOk);
  REQUIRE(always_fresh.Factorise(a.values.data()) == LinearSolverStatus::kOk);
  REQUIRE(always_fresh.Factorise(changed.data()) == LinearSolverStatus::kOk);
  CHECK(always_fresh.statistics().factorisations == 2);
  CHECK(always_fresh.statistics().refactorisations == 0);
}

TEST_CASE("KLU pivots afresh in the first solve when the refactorisation's pivot growth is too large", "[newton]") {
  // A = [[e, 0, 1], [a, b, 0], [0, d, c]] (irreducible: 0 -> 2 -> 1 -> 0). With a = 1e-9 the first
  // factorisation pivots on e = 1e-6; with a = 1 the same pivots give U(1, 2) = -a/e = -1e6 while
  // the diagonal of U, and so the rcond estimate, stays as it was: only the pivot growth, checked
  // during the solve, reveals it.
  SparsePattern p;
  p.rows = p.cols = 3;
  p.col_ptr = {0, 2, 4, 6};
  p.row_index = {0, 1, 1, 2, 0, 2};
  const std::vector<double> first = {1e-6, 1e-9, 1.0, 1e-12, 1.0, 1.0};
  const std::vector<double> second = {1e-6, 1.0, 1.0, 1e-12, 1.0, 1.0};
  costate::KluSolver klu;
  REQUIRE(klu.Analyse(p) == LinearSolverStatus::kOk);
  REQUIRE(klu.Factorise(first.data()) == LinearSolverStatus::kOk);
  REQUIRE(klu.Factorise(second.data()) == LinearSolverStatus::kOk);
  CHECK(klu.statistics().refactorisations == 1);  // kept for now: the growth check is pending
  // x = (1, 2, 3): b = A x
  const std::vector<double> x = {1.0, 2.0, 3.0};
  std::vector<double> rhs = {1e-6 * x[0] + x[2], x[0] + x[1], 1e-12 * x[1] + x[2]};
  REQUIRE(klu.Solve(rhs.data()) == LinearSolverStatus::kOk);
  CHECK(klu.statistics().refactorisations == 0);
  CHECK(klu.statistics().refactor_fallbacks == 1);
  CHECK(klu.statistics().factorisations == 2);
  // The same answer as a solver that factorises the second matrix afresh (A's condition is 1e6).
  costate::KluSolver fresh;
  REQUIRE(fresh.Analyse(p) == LinearSolverStatus::kOk);
  REQUIRE(fresh.Factorise(second.data()) == LinearSolverStatus::kOk);
  std::vector<double> expected = {1e-6 * x[0] + x[2], x[0] + x[1], 1e-12 * x[1] + x[2]};
  REQUIRE(fresh.Solve(expected.data()) == LinearSolverStatus::kOk);
  CHECK(MaxDifference(rhs, expected) < 1e-15);
  CHECK(MaxDifference(rhs, x) < 1e-8);
  // The next solve uses the fresh factors directly.
  std::vector<double> again = {1e-6 * x[0] + x[2], x[0] + x[1], 1e-12 * x[1] + x[2]};
  REQUIRE(klu.Solve(again.data()) == LinearSolverStatus::kOk);
  CHECK(klu.statistics().factorisations == 2);
  CHECK(MaxDifference(again, expected) < 1e-15);
}

TEST_CASE("KLU falls back to a full factorisation when the old pivot becomes zero", "[newton]") {
  // [[4, 1], [1, 3]] pivots on (0, 0); with A(0, 0) = 0 the same pivot order breaks down, but the
  // matrix [[0, 1], [1, 3]] is perfectly regular with row pivoting.
  SparsePattern p;
  p.rows = p.cols = 2;
  p.col_ptr = {0, 2, 4};
  p.row_index = {0, 1, 0, 1};
  std::vector<double> first = {4.0, 1.0, 1.0, 3.0};
  std::vector<double> second = {0.0, 1.0, 1.0, 3.0};
  costate::KluSolver klu;
  REQUIRE(klu.Analyse(p) == LinearSolverStatus::kOk);
  REQUIRE(klu.Factorise(first.data()) == LinearSolverStatus::kOk);
  REQUIRE(klu.Factorise(second.data()) == LinearSolverStatus::kOk);
  CHECK(klu.statistics().refactor_fallbacks == 1);
  CHECK(klu.statistics().factorisations == 2);
  // [[0, 1], [1, 3]] x = (2, 7): x = (1, 2)
  std::vector<double> rhs = {2.0, 7.0};
  REQUIRE(klu.Solve(rhs.data()) == LinearSolverStatus::kOk);
  CHECK(rhs[0] == Approx(1.0).margin(1e-14));
  CHECK(rhs[1] == Approx(2.0).margin(1e-14));
}

TEST_CASE("singular_rcond turns a nearly singular matrix into kSingular", "[newton]") {
  const LinearSolverType type = GENERATE(LinearSolverType::kKlu, LinearSolverType::kUmfpack);
  CAPTURE(costate::ToString(type));
  // [[1, 1], [1, 1 + 1e-13]]: row scaling cannot hide this one (a diagonal would become I).
  SparsePattern p;
  p.rows = p.cols = 2;
  p.col_ptr = {0, 2, 4};
  p.row_index = {0, 1, 0, 1};
  std::vector<double> v = {1.0, 1.0, 1.0, 1.0 + 1e-13};
  LinearSolverOptions options;
  auto tolerant = costate::MakeLinearSolver(type, options);
  REQUIRE(tolerant->Analyse(p) == LinearSolverStatus::kOk);
  CHECK(tolerant->Factorise(v.data()) == LinearSolverStatus::kOk);
  options.singular_rcond = 1e-12;
  auto strict = costate::MakeLinearSolver(type, options);
  REQUIRE(strict->Analyse(p) == LinearSolverStatus::kOk);
  CHECK(strict->Factorise(v.data()) == LinearSolverStatus::kSingular);
  CHECK((strict->singular_column() == 0 || strict->singular_column() == 1));
}
