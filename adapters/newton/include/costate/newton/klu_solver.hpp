// LinearSolver on SuiteSparse KLU (int version, 32-bit indices), method.md section 4.
//
// The symbolic analysis (BTF + AMD ordering) is done once per pattern. Each Factorise first tries
// klu_refactor, which reuses the pivot sequence of the last full factorisation and is several times
// cheaper; the result is kept only when klu_refactor succeeds and neither the crude condition estimate
// (klu_rcond) nor the reciprocal pivot growth (klu_rgrowth) has degraded by more than
// LinearSolverOptions::refactor_quality_ratio. Otherwise klu_factor pivots afresh (a "fallback").
// The pivot growth is computed on a second thread during the first Solve after the refactorisation,
// which pivots afresh and solves again when it fails: a fallback may thus happen in Solve, which
// then reports what a Factorise would have (kSingular and singular_column() included).
// A singular matrix gives kSingular and singular_column() = Common.singular_col, a column of the
// original matrix, so the Newton solver can name the unknown.
#pragma once

#include <memory>

#include "costate/newton/linear_solver.hpp"

namespace costate {

class KluSolver final : public LinearSolver {
 public:
  explicit KluSolver(const LinearSolverOptions& options = {});
  ~KluSolver() override;
  KluSolver(const KluSolver&) = delete;
  KluSolver& operator=(const KluSolver&) = delete;

  const char* Name() const override { return "klu"; }
  LinearSolverStatus Analyse(const SparsePattern& pattern) override;
  LinearSolverStatus Factorise(const double* values) override;
  LinearSolverStatus Solve(double* rhs, int num_rhs = 1) override;

 private:
  // klu_factor on the gathered values, with the checks of a full factorisation.
  LinearSolverStatus FactoriseWithPivoting(double* gathered_values);
  struct Impl;  // keeps klu.h out of the public headers
  std::unique_ptr<Impl> impl_;
};

}  // namespace costate
