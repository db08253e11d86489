// Internal: a private copy of a CSC pattern with row indices sorted within each column.
// UMFPACK needs sorted columns; sorting once here keeps that requirement away from NonlinearSystem.
#pragma once

#include <string>
#include <vector>

#include "costate/nonlinear_system.hpp"

namespace costate {
namespace internal {

class SortedPattern {
 public:
  // False with a message when the pattern is not valid square CSC (see CheckSquarePattern).
  bool Build(const SparsePattern& pattern, std::string* why);
  // Values in sorted order: the caller's array itself when it was already sorted.
  const double* Gather(const double* values);

  int size() const { return size_; }
  int nnz() const { return static_cast<int>(row_index_.size()); }
  int* col_ptr() { return col_ptr_.data(); }
  int* row_index() { return row_index_.data(); }
  const std::vector<int>& original_col_ptr() const { return original_col_ptr_; }

 private:
  int size_ = 0;
  std::vector<int> col_ptr_;
  std::vector<int> row_index_;
  std::vector<int> original_col_ptr_;
  std::vector<int> permutation_;  // empty when sorted; sorted entry k is original entry permutation_[k]
  std::vector<double> values_;
};

}  // namespace internal
}  // namespace costate
