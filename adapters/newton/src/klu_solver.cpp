#include "costate/newton/klu_solver.hpp"

#include <klu.h>

#include <algorithm>
#include <cmath>
#include <future>
#include <sstream>
#include <system_error>
#include <vector>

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
  // The pivot growth of a refactorisation is checked on a second thread while the first Solve runs
  // (klu_rgrowth only reads the factors; klu_solve writes only Numeric->Xwork): O(|A| + |U|), about
  // a third of a refactorisation's time on the laps. Solve redoes its work after a full
  // factorisation when the check fails.
  std::future<double> pending_rgrowth;
  double* gathered = nullptr;  // the values of the last Factorise (the caller's array when sorted)
  std::vector<double> rhs_copy;

  // Before the factors it reads change or go.
  void DiscardPendingCheck() {
    if (pending_rgrowth.valid()) pending_rgrowth.wait();
    pending_rgrowth = std::future<double>();
  }
  void FreeNumeric() {
    DiscardPendingCheck();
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
  double Rgrowth(double* values) { return Rgrowth(values, &common); }
  double Rgrowth(double* values, klu_common* with) {
    if (!numeric || !klu_rgrowth(pattern.col_ptr(), pattern.row_index(), values, symbolic, numeric, with))
      return 0.0;
    return with->rgrowth;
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
  m.DiscardPendingCheck();
  double* x = const_cast<double*>(m.pattern.Gather(values));  // KLU's API is not const-correct
  m.gathered = x;

  // Cheap path: same pivot order as the last full factorisation.
  if (m.numeric && m.options.reuse_pivot_order) {
    const int ok = klu_refactor(m.pattern.col_ptr(), m.pattern.row_index(), x, m.symbolic, m.numeric,
                                &m.common);
    if (ok && m.common.status == KLU_OK) {
      const double rcond = m.Rcond();
      if (rcond > 0.0 && rcond >= m.options.refactor_quality_ratio * m.full_rcond) {
        ++statistics_.refactorisations;
        statistics_.last_rcond = rcond;
        // The pivot growth is judged in Solve, computed meanwhile (Impl::pending_rgrowth); here
        // only when no thread can be started.
        try {
          m.pending_rgrowth = std::async(std::launch::async, [&m, x, common = m.common]() mutable {
            return m.Rgrowth(x, &common);
          });
          return SetStatus(LinearSolverStatus::kOk);
        } catch (const std::system_error&) {
          if (m.Rgrowth(x) >= m.options.refactor_quality_ratio * m.full_rgrowth) return SetStatus(LinearSolverStatus::kOk);
          --statistics_.refactorisations;
        }
      }
    }
    // A failed refactorisation leaves the values partially defined: pivot afresh.
    ++statistics_.refactor_fallbacks;
  }
  return FactoriseWithPivoting(x);
}

LinearSolverStatus KluSolver::FactoriseWithPivoting(double* x) {
  Impl& m = *impl_;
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
  const bool checking = m.pending_rgrowth.valid();
  if (checking) m.rhs_copy.assign(rhs, rhs + static_cast<size_t>(size_) * num_rhs);
  ++statistics_.solves;
  const bool solved = klu_solve(m.symbolic, m.numeric, size_, num_rhs, rhs, &m.common);
  if (checking) {
    const double rgrowth = m.pending_rgrowth.get();
    if (!(rgrowth >= m.options.refactor_quality_ratio * m.full_rgrowth)) {
      // The kept pivot order let the entries of U grow: pivot afresh and solve again.
      --statistics_.refactorisations;
      ++statistics_.refactor_fallbacks;
      const LinearSolverStatus refactored = FactoriseWithPivoting(m.gathered);
      if (refactored != LinearSolverStatus::kOk) return refactored;
      std::copy(m.rhs_copy.begin(), m.rhs_copy.end(), rhs);
      return Solve(rhs, num_rhs);
    }
  }
  if (!solved) {
    std::ostringstream out;
    out << "klu_solve failed (KLU status " << m.common.status << ")";
    return SetStatus(LinearSolverStatus::kFailed, out.str());
  }
  return SetStatus(LinearSolverStatus::kOk);
}

}  // namespace costate
