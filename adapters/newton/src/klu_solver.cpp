#include "costate/newton/klu_solver.hpp"

#include <klu.h>

#include <cmath>
#include <sstream>

#include "sorted_pattern.hpp"

namespace costate {

struct KluSolver::Impl {
  LinearSolverOptions options;
  klu_common common;
  klu_symbolic* symbolic = nullptr;
  klu_numeric* numeric = nullptr;  // null when the last factorisation failed or none happened yet
  internal::SortedPattern pattern;
  // Quality of the last full factorisation: the yardstick for accepting a refactorisation.
  double full_rcond = 0.0;
  double full_rgrowth = 0.0;

  void FreeNumeric() {
    if (numeric) klu_free_numeric(&numeric, &common);
    numeric = nullptr;
  }
  void FreeAll() {
    FreeNumeric();
    if (symbolic) klu_free_symbolic(&symbolic, &common);
    symbolic = nullptr;
  }
  double Rcond() {
    if (!numeric || !klu_rcond(symbolic, numeric, &common)) return 0.0;
    return common.rcond;
  }
  double Rgrowth(double* values) {
    if (!numeric ||
        !klu_rgrowth(pattern.col_ptr(), pattern.row_index(), values, symbolic, numeric, &common))
      return 0.0;
    return common.rgrowth;
  }
  // Column (of the original matrix) whose U diagonal entry is smallest in magnitude: the unknown
  // to name when the factorisation is numerically, not exactly, singular.
  int SmallestPivotColumn() const {
    if (!numeric || !numeric->Udiag) return -1;
    const double* udiag = static_cast<const double*>(numeric->Udiag);
    int best = 0;
    for (int k = 1; k < symbolic->n; ++k) {
      if (std::fabs(udiag[k]) < std::fabs(udiag[best])) best = k;
    }
    return symbolic->Q ? symbolic->Q[best] : best;
  }
};

KluSolver::KluSolver(const LinearSolverOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  klu_defaults(&impl_->common);
  impl_->common.tol = options.pivot_tolerance;
  impl_->common.ordering = options.ordering == LinearSolverOptions::Ordering::kAmd ? 0 : 1;
  // Stop at the first zero pivot: the factors would be useless and Common.singular_col is what
  // the caller wants to know.
  impl_->common.halt_if_singular = 1;
}

KluSolver::~KluSolver() { impl_->FreeAll(); }

LinearSolverStatus KluSolver::Analyse(const SparsePattern& pattern) {
  impl_->FreeAll();
  size_ = 0;
  std::string why;
  if (!impl_->options.IsValid(&why)) return SetStatus(LinearSolverStatus::kInvalidInput, why);
  if (!impl_->pattern.Build(pattern, &why))
    return SetStatus(LinearSolverStatus::kInvalidInput, "klu: " + why);
  impl_->symbolic = klu_analyze(impl_->pattern.size(), impl_->pattern.col_ptr(),
                                impl_->pattern.row_index(), &impl_->common);
  ++statistics_.analyses;
  if (!impl_->symbolic) {
    std::ostringstream out;
    out << "klu_analyze failed (KLU status " << impl_->common.status << ")";
    return SetStatus(impl_->common.status == KLU_OUT_OF_MEMORY ? LinearSolverStatus::kOutOfMemory
                                                               : LinearSolverStatus::kFailed,
                     out.str());
  }
  size_ = impl_->pattern.size();
  return SetStatus(LinearSolverStatus::kOk);
}

LinearSolverStatus KluSolver::Factorise(const double* values) {
  Impl& m = *impl_;
  if (!m.symbolic) return SetStatus(LinearSolverStatus::kInvalidInput, "klu: Factorise before Analyse");
  double* x = const_cast<double*>(m.pattern.Gather(values));  // KLU's API is not const-correct

  // Cheap path: same pivot order as the last full factorisation.
  if (m.numeric && m.options.reuse_pivot_order) {
    const int ok = klu_refactor(m.pattern.col_ptr(), m.pattern.row_index(), x, m.symbolic, m.numeric,
                                &m.common);
    if (ok && m.common.status == KLU_OK) {
      const double rcond = m.Rcond();
      const double rgrowth = m.Rgrowth(x);
      const double ratio = m.options.refactor_quality_ratio;
      if (rcond > 0.0 && rcond >= ratio * m.full_rcond && rgrowth >= ratio * m.full_rgrowth) {
        ++statistics_.refactorisations;
        statistics_.last_rcond = rcond;
        return SetStatus(LinearSolverStatus::kOk);
      }
    }
    // A failed refactorisation leaves the values partially defined: pivot afresh.
    ++statistics_.refactor_fallbacks;
  }

  m.FreeNumeric();
  m.numeric = klu_factor(m.pattern.col_ptr(), m.pattern.row_index(), x, m.symbolic, &m.common);
  ++statistics_.factorisations;
  if (m.common.status == KLU_SINGULAR || (!m.numeric && m.common.status == KLU_OK)) {
    m.FreeNumeric();
    statistics_.last_rcond = 0.0;
    const int column = m.common.singular_col;
    std::ostringstream out;
    out << "klu: matrix is singular (zero pivot in column " << column << ", numerical rank "
        << m.common.numerical_rank << " of " << size_ << ")";
    return SetStatus(LinearSolverStatus::kSingular, out.str(), column);
  }
  if (!m.numeric) {
    std::ostringstream out;
    out << "klu_factor failed (KLU status " << m.common.status << ")";
    return SetStatus(m.common.status == KLU_OUT_OF_MEMORY ? LinearSolverStatus::kOutOfMemory
                                                          : LinearSolverStatus::kFailed,
                     out.str());
  }
  m.full_rcond = m.Rcond();
  m.full_rgrowth = m.Rgrowth(x);
  statistics_.last_rcond = m.full_rcond;
  if (m.full_rcond < m.options.singular_rcond) {
    const int column = m.SmallestPivotColumn();
    std::ostringstream out;
    out << "klu: matrix is numerically singular (rcond " << m.full_rcond << " below "
        << m.options.singular_rcond << ", smallest pivot in column " << column << ")";
    m.FreeNumeric();
    return SetStatus(LinearSolverStatus::kSingular, out.str(), column);
  }
  return SetStatus(LinearSolverStatus::kOk);
}

LinearSolverStatus KluSolver::Solve(double* rhs, int num_rhs) {
  Impl& m = *impl_;
  if (!m.numeric) return SetStatus(LinearSolverStatus::kInvalidInput, "klu: Solve without a valid factorisation");
  if (num_rhs < 1) return SetStatus(LinearSolverStatus::kInvalidInput, "klu: num_rhs must be >= 1");
  ++statistics_.solves;
  if (!klu_solve(m.symbolic, m.numeric, size_, num_rhs, rhs, &m.common)) {
    std::ostringstream out;
    out << "klu_solve failed (KLU status " << m.common.status << ")";
    return SetStatus(LinearSolverStatus::kFailed, out.str());
  }
  return SetStatus(LinearSolverStatus::kOk);
}

}  // namespace costate
