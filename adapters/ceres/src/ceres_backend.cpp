// Ceres Solver (2.1) behind SolverBackend: F(Z) = 0 as min 1/2 ||S F(Z)||^2 with interval residual
// blocks (method.md sections 3, 4) and analytic Jacobians from the system's sparse Jacobian.
// Ceres headers stay in this file (glog's CHECK collides with Catch2's, docs/architecture.md "Toolchain facts").
#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <sstream>

#include "costate/ceres/ceres_backend.hpp"
#include "costate/discretisation.hpp"

namespace costate {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Format(double v, const char* format = "%.3e") {
  char buf[40];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// Parameter blocks (ranges of unknowns) and residual blocks (ranges of equations).
struct BlockStructure {
  std::vector<int> param_offset, param_size;
  std::vector<int> row_offset, row_count;
  std::string description;
};

// A Discretisation gets the structure of method.md section 4: y_0 .. y_N and rho as parameter
// blocks, Psi_0 .. Psi_{N-1} and the boundary rows as residual blocks. Any other system (or
// scalar_blocks) gets one block per unknown and one per equation.
BlockStructure MakeBlocks(const NonlinearSystem& system, bool scalar) {
  BlockStructure b;
  const int n = system.Size();
  const auto* disc = scalar ? nullptr : dynamic_cast<const Discretisation*>(&system);
  if (disc && disc->NumIntervals() >= 1) {
    const int intervals = disc->NumIntervals();
    const int ny = disc->NodeOffset(1);
    for (int k = 0; k <= intervals; ++k) {
      b.param_offset.push_back(disc->NodeOffset(k));
      b.param_size.push_back(ny);
    }
    if (n > disc->ParamOffset()) {
      b.param_offset.push_back(disc->ParamOffset());
      b.param_size.push_back(n - disc->ParamOffset());
    }
    for (int k = 0; k < intervals; ++k) {
      b.row_offset.push_back(k * ny);
      b.row_count.push_back(ny);
    }
    if (n > intervals * ny) {
      b.row_offset.push_back(intervals * ny);
      b.row_count.push_back(n - intervals * ny);
    }
    b.description = std::to_string(intervals) + " interval blocks + 1 boundary block over " +
                    std::to_string(b.param_offset.size()) + " parameter blocks";
    return b;
  }
  for (int i = 0; i < n; ++i) {
    b.param_offset.push_back(i);
    b.param_size.push_back(1);
    b.row_offset.push_back(i);
    b.row_count.push_back(1);
  }
  b.description = std::to_string(n) + " scalar residual blocks over " + std::to_string(n) + " scalar parameter blocks";
  return b;
}

// The system evaluated once per point and shared by every residual block (a cache keyed on the
// parameter values). With an EvaluationCallback, Ceres copies its state into the user's memory
// (z, which the parameter blocks point into) before PrepareForEvaluation; each cost function still
// checks its parameter values against the point the cache was computed at.
class SharedEvaluation final : public ceres::EvaluationCallback {
 public:
  SharedEvaluation(NonlinearSystem* system, std::vector<double>* z) : system_(system), z_(z) {
    const int n = system->Size();
    f_.assign(n, 0.0);
    values_.assign(system->JacobianPattern().nnz(), 0.0);
    scale_.assign(n, 1.0);
  }

  void PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) override {
    try {
      if (new_evaluation_point) Invalidate();
      Ensure(evaluate_jacobians);
    } catch (...) {  // never out of a Ceres callback
      Invalidate();
    }
  }

  void Invalidate() { have_f_ = have_j_ = false; }

  // True when the parameters of these blocks are those of the cached point.
  bool Matches(double const* const* parameters, const std::vector<int>& blocks, const BlockStructure& s) const {
    if (!have_f_) return false;
    for (size_t b = 0; b < blocks.size(); ++b) {
      const int off = s.param_offset[blocks[b]], size = s.param_size[blocks[b]];
      for (int i = 0; i < size; ++i)
        if (parameters[b][i] != key_[off + i]) return false;
    }
    return true;
  }
  // Without the callback's guarantee: take these blocks' values into z and re-evaluate. The rows of
  // a residual block depend only on its parameter blocks, so they are right whatever the rest of z.
  void Adopt(double const* const* parameters, const std::vector<int>& blocks, const BlockStructure& s) {
    for (size_t b = 0; b < blocks.size(); ++b)
      std::copy(parameters[b], parameters[b] + s.param_size[blocks[b]], z_->data() + s.param_offset[blocks[b]]);
    Invalidate();
    ++cache_misses_;
  }

  // Evaluates F (and J) at z if not done yet; false when the system cannot.
  bool Ensure(bool jacobian) {
    if (!have_f_) {
      key_ = *z_;
      const auto t0 = Clock::now();
      f_status_ = SafeResidual(*system_, z_->data(), f_.data());
      seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
      ++residual_evaluations_;
      have_f_ = true;
      have_j_ = false;
      Note(f_status_);
    }
    if (!f_status_.ok()) return false;
    if (jacobian && !have_j_) {
      const auto t0 = Clock::now();
      j_status_ = SafeJacobian(*system_, z_->data(), values_.data());
      seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
      ++jacobian_evaluations_;
      have_j_ = true;
      Note(j_status_);
    }
    return !jacobian || j_status_.ok();
  }

  const std::vector<double>& f() const { return f_; }
  const std::vector<double>& values() const { return values_; }
  std::vector<double>& scale() { return scale_; }
  const std::vector<double>& scale() const { return scale_; }
  bool fatal() const { return fatal_; }
  const EvalStatus& last_failure() const { return last_failure_; }
  int failures() const { return failures_; }
  double seconds() const { return seconds_; }
  int residual_evaluations() const { return residual_evaluations_; }
  int jacobian_evaluations() const { return jacobian_evaluations_; }
  int cache_misses() const { return cache_misses_; }

 private:
  void Note(const EvalStatus& st) {
    if (st.ok()) return;
    last_failure_ = st;
    ++failures_;
    if (!st.recoverable()) fatal_ = true;
  }

  NonlinearSystem* system_;
  std::vector<double>* z_;
  std::vector<double> key_, f_, values_, scale_;
  bool have_f_ = false, have_j_ = false;
  EvalStatus f_status_, j_status_, last_failure_;
  bool fatal_ = false;
  int failures_ = 0, residual_evaluations_ = 0, jacobian_evaluations_ = 0, cache_misses_ = 0;
  double seconds_ = 0.0;
};

// One residual block: rows [row0, row0 + rows) of S F, over the parameter blocks its rows touch.
class RowBlockCost final : public ceres::CostFunction {
 public:
  struct Entry {
    int value;  // index into the Jacobian values (pattern order)
    int row;    // local row
    int block;  // local parameter block
    int col;    // column within that block
  };

  RowBlockCost(SharedEvaluation* shared, const BlockStructure* s, int row0, int rows, std::vector<int> blocks,
               std::vector<Entry> entries)
      : shared_(shared), s_(s), row0_(row0), blocks_(std::move(blocks)), entries_(std::move(entries)) {
    set_num_residuals(rows);
    for (int b : blocks_) mutable_parameter_block_sizes()->push_back(s->param_size[b]);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    try {
      if (!shared_->Matches(parameters, blocks_, *s_)) shared_->Adopt(parameters, blocks_, *s_);
      // A failed evaluation returns false: Ceres treats the trial as invalid and shrinks the step.
      if (!shared_->Ensure(jacobians != nullptr)) return false;
      const std::vector<double>& f = shared_->f();
      const std::vector<double>& scale = shared_->scale();
      const int rows = num_residuals();
      for (int r = 0; r < rows; ++r) residuals[r] = scale[row0_ + r] * f[row0_ + r];
      if (jacobians) {
        for (size_t b = 0; b < blocks_.size(); ++b)
          if (jacobians[b]) std::fill(jacobians[b], jacobians[b] + rows * s_->param_size[blocks_[b]], 0.0);
        const std::vector<double>& values = shared_->values();
        for (const Entry& e : entries_)
          if (double* jb = jacobians[e.block])
            jb[e.row * s_->param_size[blocks_[e.block]] + e.col] = scale[row0_ + e.row] * values[e.value];
      }
      return true;
    } catch (...) {
      return false;
    }
  }

 private:
  SharedEvaluation* shared_;
  const BlockStructure* s_;
  int row0_;
  std::vector<int> blocks_;
  std::vector<Entry> entries_;
};

// Stops on an unrecoverable evaluation failure, applies the root test, prints the iteration line.
class Monitor final : public ceres::IterationCallback {
 public:
  Monitor(const SharedEvaluation* shared, double residual_tolerance, std::ostream* log, int print_level,
          Clock::time_point start)
      : shared_(shared), residual_tolerance_(residual_tolerance), log_(log), print_level_(print_level), start_(start) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    try {
      if (log_ && print_level_ >= 1)
        *log_ << "ceres " << Format(s.iteration, "%5.0f") << "  cost " << Format(s.cost) << "  |gradient| "
              << Format(s.gradient_max_norm) << "  |step| " << Format(s.step_norm) << "  radius "
              << Format(s.trust_region_radius) << (s.step_is_successful ? "  accepted" : "  rejected") << "  "
              << Format(std::chrono::duration<double>(Clock::now() - start_).count(), "%.3f") << " s\n";
    } catch (...) {
    }
    if (shared_->fatal()) return ceres::SOLVER_ABORT;
    if (residual_tolerance_ > 0.0 && std::sqrt(2.0 * s.cost) <= residual_tolerance_) {
      root_test_passed_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }
  bool root_test_passed() const { return root_test_passed_; }

 private:
  const SharedEvaluation* shared_;
  double residual_tolerance_;
  std::ostream* log_;
  int print_level_;
  Clock::time_point start_;
  bool root_test_passed_ = false;
};

bool Contains(const std::string& text, const char* part) { return text.find(part) != std::string::npos; }

// Per residual block: the parameter blocks it touches (sorted) and the Jacobian entries it copies.
void RowBlockEntries(const SparsePattern& pattern, const BlockStructure& blocks, std::vector<std::vector<int>>* touched_out,
                     std::vector<std::vector<RowBlockCost::Entry>>* entries_out) {
  const int n = pattern.cols;
  std::vector<int> param_of(n), col_in(n), block_of_row(n), row_in(n);
  for (size_t b = 0; b < blocks.param_offset.size(); ++b)
    for (int i = 0; i < blocks.param_size[b]; ++i) {
      param_of[blocks.param_offset[b] + i] = static_cast<int>(b);
      col_in[blocks.param_offset[b] + i] = i;
    }
  for (size_t b = 0; b < blocks.row_offset.size(); ++b)
    for (int i = 0; i < blocks.row_count[b]; ++i) {
      block_of_row[blocks.row_offset[b] + i] = static_cast<int>(b);
      row_in[blocks.row_offset[b] + i] = i;
    }
  const size_t num_row_blocks = blocks.row_offset.size();
  std::vector<std::vector<int>>& touched = *touched_out;
  touched.assign(num_row_blocks, {});
  for (int j = 0; j < n; ++j)
    for (int p = pattern.col_ptr[j]; p < pattern.col_ptr[j + 1]; ++p) {
      std::vector<int>& t = touched[block_of_row[pattern.row_index[p]]];
      const int pb = param_of[j];
      if (std::find(t.begin(), t.end(), pb) == t.end()) t.push_back(pb);
    }
  for (auto& t : touched) std::sort(t.begin(), t.end());
  std::vector<std::vector<RowBlockCost::Entry>>& entries = *entries_out;
  entries.assign(num_row_blocks, {});
  for (int j = 0; j < n; ++j)
    for (int p = pattern.col_ptr[j]; p < pattern.col_ptr[j + 1]; ++p) {
      const int i = pattern.row_index[p];
      const int rb = block_of_row[i];
      const std::vector<int>& t = touched[rb];
      const int local_block = static_cast<int>(std::lower_bound(t.begin(), t.end(), param_of[j]) - t.begin());
      entries[rb].push_back({p, row_in[i], local_block, col_in[j]});
    }

}

// Ceres' options from ours: trust region, linear solver, tolerances, invalid-step patience.
ceres::Solver::Options SolverOptions(const CeresOptions& options) {
  ceres::Solver::Options opts;
  opts.minimizer_type = ceres::TRUST_REGION;
  opts.trust_region_strategy_type =
      options.trust_region_strategy == "dogleg" ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
  opts.linear_solver_type =
      options.linear_solver == "dense_qr" ? ceres::DENSE_QR : ceres::SPARSE_NORMAL_CHOLESKY;
  opts.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  opts.max_num_iterations = options.max_iterations;
  opts.function_tolerance = options.function_tolerance;
  opts.gradient_tolerance = options.gradient_tolerance;
  opts.parameter_tolerance = options.parameter_tolerance;
  opts.initial_trust_region_radius = options.initial_trust_region_radius;
  opts.max_trust_region_radius = std::max(opts.max_trust_region_radius, options.initial_trust_region_radius);
  opts.jacobi_scaling = options.jacobi_scaling;
  opts.use_nonmonotonic_steps = options.nonmonotonic_steps;
  // Trial points the system cannot evaluate (non-finite, domain errors) shrink the region; allow
  // more of them in a row than Ceres' default 5 before FAILURE.
  opts.max_num_consecutive_invalid_steps = 20;
  opts.num_threads = 1;  // the discretisation is not thread-safe (its control warm starts)
  opts.logging_type = ceres::SILENT;
  opts.minimizer_progress_to_stdout = false;
  return opts;
}

}  // namespace

bool CeresBackend::Available(std::string* reason) const {
  if (!ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    if (reason) *reason = "this Ceres was built without SuiteSparse (SPARSE_NORMAL_CHOLESKY needs it)";
    return false;
  }
  if (reason) reason->clear();
  return true;
}

SolveResult CeresBackend::DoSolve(NonlinearSystem& system, std::vector<double>* z) {
  const auto start = Clock::now();
  SolveResult result;
  result.backend = Name();
  result.initial_scaled_residual = result.final_scaled_residual = kNaN;
  auto finish = [&](SolveStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.timings.total = std::chrono::duration<double>(Clock::now() - start).count();
    result.timings.solver = std::max(0.0, result.timings.total - result.timings.evaluation);
    return result;
  };
  std::string why;
  const int n = system.Size();
  const SparsePattern& pattern = system.JacobianPattern();
  if (options_.linear_solver == "sparse_normal_cholesky" && !Available(&why))
    return finish(SolveStatus::kUnavailable, why);

  // Row scaling S (method.md section 6 weights) from the Jacobian at the start.
  SharedEvaluation shared(&system, z);
  if (!shared.Ensure(true)) {
    const EvalStatus& st = shared.last_failure();
    result.timings.evaluation = shared.seconds();
    return finish(st.recoverable() ? SolveStatus::kNonFiniteResidual : SolveStatus::kEvaluationFailed,
                  "at the start point: " + st.message);
  }
  std::vector<double> w;
  if (!ScalingWeights(system, z->data(), &w, &why)) return finish(SolveStatus::kInvalidInput, why);
  std::vector<double> row_scale, row_norm;
  RowScales(pattern, shared.values().data(), w, &row_scale);
  RowScales(pattern, shared.values().data(), std::vector<double>(n, 1.0), &row_norm);
  double initial = 0.0;
  for (int i = 0; i < n; ++i) {
    const double s = row_scale[i] > 0.0 ? row_scale[i] : 1.0;
    initial = std::max(initial, std::fabs(shared.f()[i]) / s);
    shared.scale()[i] = options_.row_scaling == "rows"        ? 1.0 / s
                        : options_.row_scaling == "row_norms" ? 1.0 / (row_norm[i] > 0.0 ? row_norm[i] : 1.0)
                                                              : 1.0;
  }
  result.initial_scaled_residual = initial;

  // Blocks and, per residual block, the Jacobian entries it copies.
  const BlockStructure blocks = MakeBlocks(system, options_.scalar_blocks);
  std::vector<std::vector<int>> touched;  // per row block: its parameter blocks, sorted
  std::vector<std::vector<RowBlockCost::Entry>> entries;
  RowBlockEntries(pattern, blocks, &touched, &entries);
  const size_t num_row_blocks = touched.size();

  ceres::Problem::Options problem_options;
  problem_options.evaluation_callback = &shared;
  ceres::Problem problem(problem_options);  // owns the cost functions
  for (size_t b = 0; b < blocks.param_offset.size(); ++b)
    problem.AddParameterBlock(z->data() + blocks.param_offset[b], blocks.param_size[b]);
  for (size_t rb = 0; rb < num_row_blocks; ++rb) {
    if (touched[rb].empty()) {  // a row without entries: no parameter block to attach it to
      return finish(SolveStatus::kSingularJacobian, "equation " + system.EquationName(blocks.row_offset[rb]) +
                                                        " has no Jacobian entry: the Jacobian is structurally singular");
    }
    std::vector<double*> params;
    for (int pb : touched[rb]) params.push_back(z->data() + blocks.param_offset[pb]);
    problem.AddResidualBlock(new RowBlockCost(&shared, &blocks, blocks.row_offset[rb], blocks.row_count[rb], touched[rb],
                                              std::move(entries[rb])),
                             nullptr, params);
  }

  Monitor monitor(&shared, options_.residual_tolerance, log_, print_level_, start);
  ceres::Solver::Options opts = SolverOptions(options_);
  opts.callbacks.push_back(&monitor);
  if (!opts.IsValid(&why)) return finish(SolveStatus::kInvalidInput, "Ceres options: " + why);

  ceres::Solver::Summary summary;
  try {
    ceres::Solve(opts, &problem, &summary);
  } catch (const std::exception& e) {
    result.timings.evaluation = shared.seconds();
    return finish(SolveStatus::kInternalError, std::string("Ceres threw: ") + e.what());
  }
  result.timings.evaluation = shared.seconds();

  const int termination = static_cast<int>(summary.termination_type);
  result.backend_code = termination;
  result.backend_code_name = ceres::TerminationTypeToString(summary.termination_type);
  result.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  result.residual_evaluations = shared.residual_evaluations();
  result.jacobian_evaluations = shared.jacobian_evaluations();
  result.final_scaled_residual = ScaledResidualAt(system, z->data());
  result.details = {{"initial_cost", summary.initial_cost},
                    {"final_cost", summary.final_cost},
                    {"successful_steps", static_cast<double>(summary.num_successful_steps)},
                    {"unsuccessful_steps", static_cast<double>(summary.num_unsuccessful_steps)},
                    {"evaluation_failures", static_cast<double>(shared.failures())},
                    {"cache_misses", static_cast<double>(shared.cache_misses())},
                    {"linear_solver_seconds", summary.linear_solver_time_in_seconds}};
  result.report = summary.FullReport() + "\nblocks: " + blocks.description + "\n";

  SolveStatus status = CeresTerminationToStatus(termination);
  std::string message = result.backend_code_name + ": " + summary.message;
  const double ratio = summary.initial_cost > 0.0 ? summary.final_cost / summary.initial_cost : 0.0;
  switch (summary.termination_type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS:
      // A minimum of ||S F|| need not be a root: demand a negligible final cost.
      if (!(monitor.root_test_passed() || summary.final_cost <= options_.max_final_cost_ratio * summary.initial_cost ||
            result.final_scaled_residual <= options_.accept_residual)) {
        status = SolveStatus::kLocalMinimum;
        message += "; but the final cost " + Format(summary.final_cost) + " is " + Format(ratio) +
                   " of the initial cost (above max_final_cost_ratio " + Format(options_.max_final_cost_ratio) +
                   ") and the scaled residual is " + Format(result.final_scaled_residual) +
                   ": a minimum of the residual norm, not a root";
      }
      break;
    case ceres::USER_FAILURE:
      status = SolveStatus::kEvaluationFailed;
      message += "; " + shared.last_failure().message;
      break;
    case ceres::FAILURE:
      if (Contains(summary.message, "invalid steps")) {
        status = SolveStatus::kNoProgress;
        message += "; last evaluation failure: " + shared.last_failure().message;
      } else if (Contains(summary.message, "inear solver") || Contains(summary.message, "actorization")) {
        status = SolveStatus::kLinearSolverFailed;
      } else if (shared.failures() > 0) {
        status = SolveStatus::kEvaluationFailed;
        message += "; " + shared.last_failure().message;
      }
      break;
    case ceres::NO_CONVERGENCE:
      break;
  }
  if (print_level_ >= 1 && log_)
    *log_ << "ceres: " << ToString(status) << " (" << result.backend_code_name << ") after " << result.iterations
          << " iterations, final cost " << Format(summary.final_cost) << ", scaled residual "
          << Format(result.final_scaled_residual) << "\n";
  return finish(status, message);
}

}  // namespace costate
