// A backend that is not built reports itself unavailable with the reason and never links against
// the missing library: this executable compiles the stub sources of kinsol and ceres instead of the
// real ones (the same files a -DCOSTATE_WITH_KINSOL=OFF / -DCOSTATE_WITH_CERES=OFF build uses).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "costate/ceres/ceres_backend.hpp"
#include "costate/kinsol/kinsol_backend.hpp"

namespace {

class Scalar : public costate::NonlinearSystem {
 public:
  Scalar() {
    pattern_.rows = pattern_.cols = 1;
    pattern_.col_ptr = {0, 1};
    pattern_.row_index = {0};
  }
  int Size() const override { return 1; }
  const costate::SparsePattern& JacobianPattern() const override { return pattern_; }
  costate::EvalStatus Residual(const double* z, double* f) override {
    f[0] = z[0] - 1;
    return {};
  }
  costate::EvalStatus Jacobian(const double*, double* v) override {
    v[0] = 1;
    return {};
  }
  std::string UnknownName(int) const override { return "u"; }
  std::string EquationName(int) const override { return "f"; }
  void ScalingThresholds(double* t) const override { t[0] = 1e-6; }

 private:
  costate::SparsePattern pattern_;
};

}  // namespace

TEST_CASE("stub backends: unavailable with the reason, Solve returns Unavailable, options still validated", "[adapter]") {
  costate::KinsolBackend kinsol;
  costate::CeresBackend ceres;
  std::string reason;
  CHECK_FALSE(kinsol.Available(&reason));
  CHECK(reason == "costate was configured with -DCOSTATE_WITH_KINSOL=OFF");
  CHECK_FALSE(ceres.Available(&reason));
  CHECK(reason == "costate was configured with -DCOSTATE_WITH_CERES=OFF");

  Scalar system;
  std::vector<double> z = {0.0};
  costate::SolveResult r = kinsol.Solve(system, &z);
  CHECK(r.status == costate::SolveStatus::kUnavailable);
  CHECK(r.message == "solver 'kinsol' is unavailable: costate was configured with -DCOSTATE_WITH_KINSOL=OFF");
  r = ceres.Solve(system, &z);
  CHECK(r.status == costate::SolveStatus::kUnavailable);
  CHECK(r.backend == "ceres");
  CHECK(z[0] == 0.0);

  std::string why;
  CHECK_FALSE(kinsol.SetOption("max_iter", "3", &why));
  CHECK(why == "unknown option 'max_iter' of solver 'kinsol' (did you mean 'max_iterations'?)");
  CHECK(ceres.SetOption("max_iterations", "3", &why));
}
