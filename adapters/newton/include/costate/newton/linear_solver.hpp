// Sparse direct linear solvers for the Newton matrix (method.md section 4).
//
// The shape follows Eigen's sparse solvers: analyse the pattern once, factorise the values at every
// Newton iteration, solve in place as often as needed with the same factors (the damped Newton of
// method.md section 6 solves twice per trial with one factorisation), and read the status.
// Nothing here throws or aborts; every call returns a LinearSolverStatus and leaves a message.
//
//   std::unique_ptr<costate::LinearSolver> lu = costate::MakeLinearSolver(costate::LinearSolverType::kKlu);
//   if (lu->Analyse(system.JacobianPattern()) != costate::LinearSolverStatus::kOk) { ... lu->message() ... }
//   lu->Factorise(jacobian_values.data());
//   if (lu->status() == costate::LinearSolverStatus::kSingular)
//     std::cerr << system.UnknownName(lu->singular_column());
//   lu->Solve(rhs.data());            // rhs is overwritten by the solution
//   lu->Solve(two_rhs.data(), 2);     // several right-hand sides, column-major n x 2
//
// A structured (bordered almost block diagonal) solver will implement the same interface later.
#pragma once

#include <memory>
#include <string>

#include "costate/nonlinear_system.hpp"

namespace costate {

enum class LinearSolverStatus {
  kOk,            // the last call succeeded
  kSingular,      // the matrix is (numerically) singular; singular_column() names a column
  kInvalidInput,  // the pattern is malformed, or calls came in the wrong order
  kOutOfMemory,
  kFailed,        // any other failure reported by the library; see message()
};
const char* ToString(LinearSolverStatus status);
// Case-insensitive; returns false (and leaves *status alone) for an unknown name.
bool FromString(const std::string& name, LinearSolverStatus* status);

enum class LinearSolverType {
  kKlu,      // SuiteSparse KLU: BTF + AMD ordering, left-looking LU, cheap refactorisation
  kUmfpack,  // SuiteSparse UMFPACK: multifrontal LU with iterative refinement
};
const char* ToString(LinearSolverType type);
bool FromString(const std::string& name, LinearSolverType* type);

struct LinearSolverOptions {
  // Reuse the pivot order of the last full factorisation (klu_refactor) while it stays good.
  // UMFPACK always refactorises fully but keeps its symbolic analysis.
  bool reuse_pivot_order = true;
  // A refactorisation is kept only while its reciprocal condition estimate (klu_rcond) and its
  // reciprocal pivot growth (klu_rgrowth) stay above this fraction of the values of the last full
  // factorisation; otherwise the solver falls back to a full factorisation with fresh pivoting.
  double refactor_quality_ratio = 1e-3;
  // Partial pivoting threshold (KLU Common.tol, UMFPACK PIVOT_TOLERANCE): a diagonal pivot is
  // preferred while it is at least this fraction of the largest entry of its column.
  double pivot_tolerance = 1e-3;
  // KLU's fill-reducing column ordering. COLAMD orders the columns for the unsymmetric matrix with
  // row pivoting; AMD orders A + A^T assuming diagonal pivots. On the Jacobian of a periodic lap
  // (boundary rows coupling both ends, weak diagonals) AMD's factors are about 15 times dearer;
  // on an open lap the two cost the same (bench figures in examples/car/README.md).
  enum class Ordering { kAmd, kColamd };
  Ordering ordering = Ordering::kColamd;
  // After a full factorisation, report kSingular when the reciprocal condition estimate is below
  // this value. 0 reports only exact zero pivots, which is what the libraries detect themselves.
  double singular_rcond = 0.0;

  // False (with *why naming the option) when an option is out of range.
  bool IsValid(std::string* why) const;
};

// Counters kept across calls, for reports and tests.
struct LinearSolverStatistics {
  int analyses = 0;
  int factorisations = 0;       // full factorisations with pivoting (klu_factor, umfpack_numeric)
  int refactorisations = 0;     // kept refactorisations with the old pivot order (klu_refactor)
  int refactor_fallbacks = 0;   // refactorisations rejected (failed or degraded), then refactored
  int solves = 0;               // calls of Solve (each may carry several right-hand sides)
  double last_rcond = 0.0;      // reciprocal condition estimate of the last factorisation
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;

  // Short name for reports: "klu", "umfpack".
  virtual const char* Name() const = 0;
  // Orders the square pattern once; the pattern is copied. Must precede Factorise.
  virtual LinearSolverStatus Analyse(const SparsePattern& pattern) = 0;
  // values: nnz entries in the order of the analysed pattern. They must stay unchanged until the
  // next Solve (KLU checks the refactorisation's pivot growth from them during that Solve).
  virtual LinearSolverStatus Factorise(const double* values) = 0;
  // Overwrites rhs (column-major, Size() x num_rhs) with the solution of A x = rhs.
  virtual LinearSolverStatus Solve(double* rhs, int num_rhs = 1) = 0;

  LinearSolverStatus status() const { return status_; }
  const std::string& message() const { return message_; }
  // Column of the analysed matrix (an unknown of the system) at which the factorisation found no
  // usable pivot; -1 unless status() is kSingular.
  int singular_column() const { return singular_column_; }
  const LinearSolverStatistics& statistics() const { return statistics_; }
  // Dimension of the analysed pattern (0 before Analyse).
  int Size() const { return size_; }

 protected:
  LinearSolverStatus SetStatus(LinearSolverStatus status, std::string message = std::string(),
                               int singular_column = -1);

  LinearSolverStatistics statistics_;
  int size_ = 0;

 private:
  LinearSolverStatus status_ = LinearSolverStatus::kOk;
  std::string message_;
  int singular_column_ = -1;
};

// Checks that a pattern is square CSC with consistent column pointers, in-range row indices and no
// duplicate entry in a column. Returns false with a message otherwise. Row indices need not be
// sorted: the solvers sort a private copy (and permute the values) when they are not.
bool CheckSquarePattern(const SparsePattern& pattern, std::string* why);

std::unique_ptr<LinearSolver> MakeLinearSolver(LinearSolverType type,
                                               const LinearSolverOptions& options = {});

}  // namespace costate
