// LinearSolver on SuiteSparse UMFPACK (int version), method.md section 4.
//
// umfpack_di_symbolic once per pattern, umfpack_di_numeric at every Factorise (UMFPACK has no cheap
// refactorisation with a fixed pivot order), umfpack_di_solve with its default iterative refinement
// for each right-hand side. A singular matrix gives kSingular; the singular column is recovered from
// the zero diagonal entry of U and the column permutation Q (umfpack_di_get_numeric).
#pragma once

#include <memory>

#include "costate/newton/linear_solver.hpp"

namespace costate {

class UmfpackSolver final : public LinearSolver {
 public:
  explicit UmfpackSolver(const LinearSolverOptions& options = {});
  ~UmfpackSolver() override;
  UmfpackSolver(const UmfpackSolver&) = delete;
  UmfpackSolver& operator=(const UmfpackSolver&) = delete;

  const char* Name() const override { return "umfpack"; }
  LinearSolverStatus Analyse(const SparsePattern& pattern) override;
  LinearSolverStatus Factorise(const double* values) override;
  LinearSolverStatus Solve(double* rhs, int num_rhs = 1) override;

 private:
  struct Impl;  // keeps umfpack.h out of the public headers
  std::unique_ptr<Impl> impl_;
};

}  // namespace costate
