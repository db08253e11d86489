#include "costate/newton/umfpack_solver.hpp"

#include <umfpack.h>

#include <cmath>
#include <sstream>
#include <vector>

#include "sorted_pattern.hpp"

namespace costate {
namespace {

LinearSolverStatus FromUmfpack(int status) {
  if (status == UMFPACK_OK) return LinearSolverStatus::kOk;
  if (status == UMFPACK_WARNING_singular_matrix) return LinearSolverStatus::kSingular;
  if (status == UMFPACK_ERROR_out_of_memory) return LinearSolverStatus::kOutOfMemory;
  if (status == UMFPACK_ERROR_invalid_matrix || status == UMFPACK_ERROR_n_nonpositive)
    return LinearSolverStatus::kInvalidInput;
  return LinearSolverStatus::kFailed;
}

}  // namespace

struct UmfpackSolver::Impl {
  LinearSolverOptions options;
  double control[UMFPACK_CONTROL];
  double info[UMFPACK_INFO];
  void* symbolic = nullptr;
  void* numeric = nullptr;
  internal::SortedPattern pattern;
  std::vector<double> values_copy;
  std::vector<double> solution;

  void FreeNumeric() {
    if (numeric) umfpack_di_free_numeric(&numeric);
    numeric = nullptr;
  }
  void FreeAll() {
    FreeNumeric();
    if (symbolic) umfpack_di_free_symbolic(&symbolic);
    symbolic = nullptr;
  }
  // Column of the original matrix at the smallest |U(k,k)| (a zero one when exactly singular).
  int SmallestPivotColumn(int n) {
    if (!numeric) return -1;
    std::vector<int> q(n);
    std::vector<double> d(n);
    if (umfpack_di_get_numeric(nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr,
                               q.data(), d.data(), nullptr, nullptr, numeric) != UMFPACK_OK)
      return -1;
    int best = 0;
    for (int k = 1; k < n; ++k) {
      if (std::fabs(d[k]) < std::fabs(d[best])) best = k;
    }
    return q[best];
  }
};

UmfpackSolver::UmfpackSolver(const LinearSolverOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  umfpack_di_defaults(impl_->control);
  impl_->control[UMFPACK_PIVOT_TOLERANCE] = options.pivot_tolerance;
}

UmfpackSolver::~UmfpackSolver() { impl_->FreeAll(); }

LinearSolverStatus UmfpackSolver::Analyse(const SparsePattern& pattern) {
  Impl& m = *impl_;
  m.FreeAll();
  size_ = 0;
  std::string why;
  if (!m.options.IsValid(&why)) return SetStatus(LinearSolverStatus::kInvalidInput, why);
  if (!m.pattern.Build(pattern, &why)) return SetStatus(LinearSolverStatus::kInvalidInput, "umfpack: " + why);
  const int n = m.pattern.size();
  // Without values UMFPACK orders on the pattern alone, which is what "analyse once" needs.
  const int status = umfpack_di_symbolic(n, n, m.pattern.col_ptr(), m.pattern.row_index(), nullptr,
                                         &m.symbolic, m.control, m.info);
  ++statistics_.analyses;
  if (status != UMFPACK_OK) {
    std::ostringstream out;
    out << "umfpack_di_symbolic failed (UMFPACK status " << status << ")";
    m.FreeAll();
    return SetStatus(FromUmfpack(status) == LinearSolverStatus::kOk ? LinearSolverStatus::kFailed
                                                                    : FromUmfpack(status),
                     out.str());
  }
  size_ = n;
  m.solution.resize(n);
  return SetStatus(LinearSolverStatus::kOk);
}

LinearSolverStatus UmfpackSolver::Factorise(const double* values) {
  Impl& m = *impl_;
  if (!m.symbolic) return SetStatus(LinearSolverStatus::kInvalidInput, "umfpack: Factorise before Analyse");
  // Keep a copy: umfpack_di_solve's iterative refinement reads A again.
  const double* x = m.pattern.Gather(values);
  m.values_copy.assign(x, x + m.pattern.nnz());
  m.FreeNumeric();
  const int status = umfpack_di_numeric(m.pattern.col_ptr(), m.pattern.row_index(), m.values_copy.data(),
                                        m.symbolic, &m.numeric, m.control, m.info);
  ++statistics_.factorisations;
  const double rcond = m.info[UMFPACK_RCOND];
  statistics_.last_rcond = std::isfinite(rcond) ? rcond : 0.0;
  if (status == UMFPACK_WARNING_singular_matrix ||
      (status == UMFPACK_OK && statistics_.last_rcond < m.options.singular_rcond)) {
    const int column = m.SmallestPivotColumn(size_);
    std::ostringstream out;
    out << "umfpack: matrix is singular (smallest pivot in column " << column << ", rcond "
        << statistics_.last_rcond << ")";
    m.FreeNumeric();
    return SetStatus(LinearSolverStatus::kSingular, out.str(), column);
  }
  if (status != UMFPACK_OK) {
    std::ostringstream out;
    out << "umfpack_di_numeric failed (UMFPACK status " << status << ")";
    m.FreeNumeric();
    return SetStatus(FromUmfpack(status), out.str());
  }
  return SetStatus(LinearSolverStatus::kOk);
}

LinearSolverStatus UmfpackSolver::Solve(double* rhs, int num_rhs) {
  Impl& m = *impl_;
  if (!m.numeric) return SetStatus(LinearSolverStatus::kInvalidInput, "umfpack: Solve without a valid factorisation");
  if (num_rhs < 1) return SetStatus(LinearSolverStatus::kInvalidInput, "umfpack: num_rhs must be >= 1");
  ++statistics_.solves;
  for (int r = 0; r < num_rhs; ++r) {
    double* b = rhs + static_cast<size_t>(r) * size_;
    const int status = umfpack_di_solve(UMFPACK_A, m.pattern.col_ptr(), m.pattern.row_index(),
                                        m.values_copy.data(), m.solution.data(), b, m.numeric,
                                        m.control, m.info);
    if (status != UMFPACK_OK) {
      std::ostringstream out;
      out << "umfpack_di_solve failed (UMFPACK status " << status << ")";
      return SetStatus(FromUmfpack(status) == LinearSolverStatus::kOk ? LinearSolverStatus::kFailed
                                                                      : FromUmfpack(status),
                       out.str());
    }
    std::copy(m.solution.begin(), m.solution.end(), b);
  }
  return SetStatus(LinearSolverStatus::kOk);
}

}  // namespace costate
