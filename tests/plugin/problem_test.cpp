#include <catch2/catch.hpp>

#include "costate/did_you_mean.hpp"
#include "costate/problem.hpp"
#include "test_support.hpp"

using costate::Block;
using costate::Problem;

namespace {
std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST_CASE("Problem exposes dimensions, names and constants", "[plugin][problem]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO);
  CHECK(p.Name() == "dadebo");
  CHECK(p.Hash() == "dadebo-fixture-1");
  CHECK(p.Independent() == "t");
  CHECK(p.NumStates() == 1);
  CHECK(p.NumY() == 2);
  CHECK(p.NumControls() == 1);
  CHECK(p.NumParams() == 0);
  CHECK(p.NumBoundaryRows() == 2);
  CHECK(p.NumData() == 0);
  CHECK_FALSE(p.FreeFinal());
  CHECK(p.MeshBegin() == 0.0);
  CHECK(p.MeshEnd() == 1.0);
  CHECK(p.GetControlMode() == costate::ControlMode::kClosedForm);
  CHECK(std::string(costate::ToString(p.GetControlMode())) == "closed_form");
  CHECK(p.StateNames() == std::vector<std::string>{"x"});
  CHECK(p.CostateNames() == std::vector<std::string>{"lambda_x"});
  CHECK(p.ControlNames() == std::vector<std::string>{"u"});
  CHECK(p.EquationNames() == std::vector<std::string>{"costate x", "dynamics x"});
  CHECK(p.BoundaryNames() == std::vector<std::string>{"initial x", "final x"});

  REQUIRE(p.NumConstants() == 7);
  CHECK(p.Constants()[2].name == "u_weight");
  CHECK(p.Constants()[2].kind == costate::ConstantKind::kPenalty);
  CHECK(p.Constants()[6].kind == costate::ConstantKind::kSwitch);
  CHECK(p.Constants()[0].kind == costate::ConstantKind::kUser);
  CHECK(p.Constants()[5].default_value == 1e6);
  CHECK(p.DefaultConstants() == std::vector<double>{1.0, 1.0, 1.0, 1.0, 0.0, 1e6, 1.0});
  CHECK(p.ConstantIndex("mass") == 3);
  CHECK(p.FindConstant("nope") == -1);
}

TEST_CASE("unknown names get a did-you-mean suggestion", "[plugin][problem]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO);
  CHECK(Message([&] { p.ConstantIndex("masss"); }) == "unknown constant 'masss' (did you mean 'mass'?)");
  CHECK(Message([&] { p.ConstantIndex("uweight"); }) == "unknown constant 'uweight' (did you mean 'u_weight'?)");
  CHECK(Message([&] { p.ConstantIndex("completely_different"); }) ==
        "unknown constant 'completely_different' (known: x_initial, x_final, u_weight, mass, mass_x2, nan_threshold, "
        "fixed_final)");
  const Problem pd = Problem::Load(COSTATE_FIXTURE_DADEBO_DATA);
  CHECK(pd.DataNames() == std::vector<std::string>{"target"});
  CHECK(pd.DataIndex("target") == 0);
  CHECK(Message([&] { pd.DataIndex("targte"); }) == "unknown data function 'targte' (did you mean 'target'?)");
  CHECK_THROWS_AS(p.ConstantIndex("masss"), costate::InputError);
}

TEST_CASE("edit distance", "[plugin][problem]") {
  CHECK(costate::EditDistance("", "") == 0);
  CHECK(costate::EditDistance("mass", "masss") == 1);
  CHECK(costate::EditDistance("kitten", "sitting") == 3);
  CHECK(costate::EditDistance("abc", "") == 3);
  CHECK(costate::Suggestion("x", {}) == "");
}

TEST_CASE("patterns are converted with column pointers", "[plugin][problem]") {
  const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO_FREE_INITIAL);
  CHECK(p.NumParams() == 1);
  CHECK(p.ParamNames() == std::vector<std::string>{"x0"});
  CHECK(p.NumBoundaryRows() == 3);
  const costate::BlockPattern& m = p.Pattern(Block::kM);
  CHECK(m.rows == 2);
  CHECK(m.cols == 2);
  CHECK(m.row == std::vector<int>{1, 0});
  CHECK(m.col == std::vector<int>{0, 1});
  CHECK(m.col_ptr == std::vector<int>{0, 1, 2});
  const costate::BlockPattern& b0 = p.Pattern(Block::kBcY0);
  CHECK(b0.rows == 3);
  CHECK(b0.col_ptr == std::vector<int>{0, 2, 3});
  const costate::SparsePattern s = b0.ToSparsePattern();
  CHECK(s.nnz() == 3);
  CHECK(s.row_index == std::vector<int>{0, 2, 2});
  CHECK(p.Pattern(Block::kBcRho).nnz() == 1);
  CHECK(std::string(costate::ToString(Block::kDMvDy)) == "dMv_dy");
}

TEST_CASE("a Problem keeps its plugin loaded", "[plugin][problem]") {
  std::unique_ptr<Problem> copy;
  {
    const Problem p = Problem::Load(COSTATE_FIXTURE_DADEBO);
    copy = std::make_unique<Problem>(p);
  }
  // The original is gone; the copy shares the plugin, so the table is still mapped.
  CHECK(std::string(copy->Model().name) == "dadebo");
  CHECK(copy->GetPlugin().use_count() == 1);
}
