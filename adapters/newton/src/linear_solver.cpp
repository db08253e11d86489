#include "costate/newton/linear_solver.hpp"

#include <algorithm>
#include <cctype>
#include <numeric>
#include <sstream>

#include "costate/newton/klu_solver.hpp"
#include "costate/newton/umfpack_solver.hpp"
#include "sorted_pattern.hpp"

namespace costate {
namespace {

bool EqualsIgnoringCase(const std::string& a, const char* b) {
  std::string lower_b(b);
  if (a.size() != lower_b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(lower_b[i])))
      return false;
  }
  return true;
}

}  // namespace

const char* ToString(LinearSolverStatus status) {
  switch (status) {
    case LinearSolverStatus::kOk: return "Ok";
    case LinearSolverStatus::kSingular: return "Singular";
    case LinearSolverStatus::kInvalidInput: return "InvalidInput";
    case LinearSolverStatus::kOutOfMemory: return "OutOfMemory";
    case LinearSolverStatus::kFailed: return "Failed";
  }
  return "Unknown";
}

bool FromString(const std::string& name, LinearSolverStatus* status) {
  for (LinearSolverStatus s :
       {LinearSolverStatus::kOk, LinearSolverStatus::kSingular, LinearSolverStatus::kInvalidInput,
        LinearSolverStatus::kOutOfMemory, LinearSolverStatus::kFailed}) {
    if (EqualsIgnoringCase(name, ToString(s))) {
      *status = s;
      return true;
    }
  }
  return false;
}

const char* ToString(LinearSolverType type) {
  switch (type) {
    case LinearSolverType::kKlu: return "klu";
    case LinearSolverType::kUmfpack: return "umfpack";
  }
  return "unknown";
}

bool FromString(const std::string& name, LinearSolverType* type) {
  for (LinearSolverType t : {LinearSolverType::kKlu, LinearSolverType::kUmfpack}) {
    if (EqualsIgnoringCase(name, ToString(t))) {
      *type = t;
      return true;
    }
  }
  return false;
}

bool LinearSolverOptions::IsValid(std::string* why) const {
  std::ostringstream out;
  if (!(refactor_quality_ratio >= 0.0 && refactor_quality_ratio <= 1.0)) {
    out << "LinearSolverOptions::refactor_quality_ratio must be in [0, 1], got "
        << refactor_quality_ratio;
  } else if (!(pivot_tolerance > 0.0 && pivot_tolerance <= 1.0)) {
    out << "LinearSolverOptions::pivot_tolerance must be in (0, 1], got " << pivot_tolerance;
  } else if (!(singular_rcond >= 0.0 && singular_rcond < 1.0)) {
    out << "LinearSolverOptions::singular_rcond must be in [0, 1), got " << singular_rcond;
  } else {
    return true;
  }
  if (why) *why = out.str();
  return false;
}

LinearSolverStatus LinearSolver::SetStatus(LinearSolverStatus status, std::string message,
                                           int singular_column) {
  status_ = status;
  message_ = std::move(message);
  singular_column_ = status == LinearSolverStatus::kSingular ? singular_column : -1;
  return status_;
}

bool CheckSquarePattern(const SparsePattern& pattern, std::string* why) {
  std::ostringstream out;
  const int n = pattern.cols;
  if (pattern.rows != pattern.cols || n < 0) {
    out << "pattern is " << pattern.rows << " x " << pattern.cols << ", not square";
  } else if (static_cast<int>(pattern.col_ptr.size()) != n + 1 || pattern.col_ptr.front() != 0) {
    out << "pattern has " << pattern.col_ptr.size() << " column pointers (expected " << n + 1
        << ", starting at 0)";
  } else if (static_cast<int>(pattern.row_index.size()) != pattern.col_ptr.back()) {
    out << "pattern has " << pattern.row_index.size() << " row indices but col_ptr ends at "
        << pattern.col_ptr.back();
  } else {
    std::vector<int> last_seen(n, -1);
    for (int j = 0; j < n; ++j) {
      if (pattern.col_ptr[j + 1] < pattern.col_ptr[j]) {
        out << "column pointers decrease at column " << j;
        break;
      }
      for (int p = pattern.col_ptr[j]; p < pattern.col_ptr[j + 1]; ++p) {
        const int i = pattern.row_index[p];
        if (i < 0 || i >= n) {
          out << "row index " << i << " out of range in column " << j;
          break;
        }
        if (last_seen[i] == j) {
          out << "duplicate entry (" << i << ", " << j << ")";
          break;
        }
        last_seen[i] = j;
      }
      if (out.tellp() > 0) break;
    }
    if (out.tellp() == 0) return true;
  }
  if (why) *why = out.str();
  return false;
}

namespace internal {

bool SortedPattern::Build(const SparsePattern& pattern, std::string* why) {
  if (!CheckSquarePattern(pattern, why)) return false;
  size_ = pattern.cols;
  col_ptr_ = pattern.col_ptr;
  original_col_ptr_ = pattern.col_ptr;
  row_index_ = pattern.row_index;
  permutation_.clear();
  bool sorted = true;
  for (int j = 0; j < size_ && sorted; ++j) {
    sorted = std::is_sorted(row_index_.begin() + col_ptr_[j], row_index_.begin() + col_ptr_[j + 1]);
  }
  if (!sorted) {
    permutation_.resize(row_index_.size());
    std::iota(permutation_.begin(), permutation_.end(), 0);
    for (int j = 0; j < size_; ++j) {
      std::sort(permutation_.begin() + col_ptr_[j], permutation_.begin() + col_ptr_[j + 1],
                [&](int a, int b) { return pattern.row_index[a] < pattern.row_index[b]; });
    }
    for (size_t k = 0; k < permutation_.size(); ++k) row_index_[k] = pattern.row_index[permutation_[k]];
    values_.resize(row_index_.size());
  }
  return true;
}

const double* SortedPattern::Gather(const double* values) {
  if (permutation_.empty()) return values;
  for (size_t k = 0; k < permutation_.size(); ++k) values_[k] = values[permutation_[k]];
  return values_.data();
}

}  // namespace internal

std::unique_ptr<LinearSolver> MakeLinearSolver(LinearSolverType type,
                                               const LinearSolverOptions& options) {
  switch (type) {
    case LinearSolverType::kKlu: return std::make_unique<KluSolver>(options);
    case LinearSolverType::kUmfpack: return std::make_unique<UmfpackSolver>(options);
  }
  return nullptr;
}

}  // namespace costate
