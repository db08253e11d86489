#include "costate/discretisation.hpp"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SPQRSupport>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <utility>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "costate/control_solver.hpp"
#include "costate/did_you_mean.hpp"
#include "costate/local_pattern.hpp"
#include "costate/mesh_data.hpp"
#include "costate/plugin_output.hpp"
#include "costate/errors.hpp"

namespace costate {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();


// EstimateCostates: the weight of the costate rows and boundary conditions against the control
// equations (large: those hold almost exactly, only the fit of g is traded), and of the Tikhonov term
// that fixes what neither determines to the costates given.
constexpr double kCostateRowWeight = 1e3;
constexpr double kCostateTikhonov = 1e-9;


}  // namespace

// Per-evaluation buffers, sized once (a per-thread copy will make interval evaluation parallel).
struct Discretisation::Workspace {
  std::vector<double> ybar, delta, u, u_trial, u_best, g, zeros_u, guess;
  std::optional<ControlSolver> controls;  // g(ybar, u) = 0 within the bounds
  std::vector<double> mv, dmv, dndy, dndu, dgdy, dgdu, block_m, block_d, out;
  Eigen::MatrixXd G;  // dg/du, for d2H/du2
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> dudy;
  // d2H/du2 (the symmetric part of dg/du), its eigen-decomposition and its lowest eigenvector.
  Eigen::MatrixXd hessian;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen;
  Eigen::LLT<Eigen::MatrixXd> cholesky;
  Eigen::VectorXd curvature_direction;
  costate_point point{};
  double zbar = 0.0, h = 0.0;
  // The momentum form of a state-dependent A (method.md section 3): A and W = d(A^T lambda)/dx at
  // the two nodes (0, 1) and at the midpoint (Abar, Wt, with the midpoint costate lambda~), the
  // node momenta P = A^T lambda, the LU of Abar, and the plugin outputs they are read from.
  Eigen::MatrixXd A0, A1, Abar, W0, W1, Wt;
  Eigen::VectorXd P0, P1, rhs_n, product_n;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_abar;
  std::vector<double> a_out, w_out, sxx_out;
  // MomentumJacobian's blocks, sized once: no allocation per interval (D, d/d delta_x, the
  // transposed D_lambda and Q, the interval's two blocks, a difference and a product; the
  // arithmetic is that of the expressions they replace, in the same order).
  Eigen::MatrixXd D, Ddelta, DlambdaT, Qt, left, right, dW, product;
};

Discretisation::Discretisation(Problem problem, Mesh mesh, DataTables data, DiscretisationOptions options)
    : problem_(std::move(problem)), mesh_(std::move(mesh)), data_(std::move(data)), options_(options) {
  n_ = problem_.NumStates();
  ny_ = 2 * n_;
  m_ = problem_.NumControls();
  r_ = problem_.NumParams();
  nd_ = problem_.NumData();
  nc_ = problem_.NumConstants();
  const int intervals = mesh_.Intervals();
  size_ = ny_ * (intervals + 1) + r_;
  ResetConstants();

  if (options_.control_max_iterations < 1 || !(options_.control_tolerance > 0.0) || !(options_.scaling_threshold > 0.0) ||
      options_.threads < 0 || options_.angle_samples < 2)
    throw std::invalid_argument("DiscretisationOptions: control_max_iterations >= 1, control_tolerance > 0, "
                                "scaling_threshold > 0, angle_samples >= 2 and threads >= 0 are required");
  CheckMeshAndTables(problem_, mesh_, constants_, data_);
  EvaluateData();
  warm_u_.assign(static_cast<size_t>(intervals) * m_, kNaN);
  curvature_.assign(intervals, kNaN);
  curvature_control_.assign(intervals, 0);
  sample_below_.assign(intervals, 0);
  for (bool periodic : problem_.ControlPeriodic()) has_periodic_ = has_periodic_ || periodic;
  threshold_y_.assign(ny_, options_.scaling_threshold);
  threshold_rho_.assign(r_, options_.scaling_threshold);

  momentum_form_ = problem_.Model().W.nnz > 0;
  BuildPattern();
  ws_ = MakeWorkspace();
}

Discretisation::~Discretisation() = default;

Discretisation::SizeEstimate Discretisation::Estimate(const Problem& problem, double intervals) {
  const double ny = 2.0 * problem.NumStates(), m = problem.NumControls();
  // The local block: the union of M, d(Mv)/dy, dn/dy and the fill dn/du du/dy, at most ny^2.
  const double block = std::min(ny * ny, static_cast<double>(problem.Pattern(Block::kM).nnz() + problem.Pattern(Block::kDMvDy).nnz() +
                                                              problem.Pattern(Block::kDnDy).nnz()) +
                                             problem.Pattern(Block::kDnDu).nnz() * (m > 0 ? ny : 0.0));
  SizeEstimate e;
  e.unknowns = ny * (intervals + 1.0) + problem.NumParams();
  e.jacobian_nonzeros = 2.0 * block * intervals + 2.0 * ny * ny;
  // Per Jacobian entry: value and row index, two scatter maps, the LU's factors at a fill of 4;
  // per unknown: the Newton's and the backends' work vectors.
  e.bytes = e.jacobian_nonzeros * (8.0 + 4.0 + 8.0 + 4.0 * 12.0) + e.unknowns * 8.0 * 30.0;
  return e;
}

// Sized for this problem; after BuildPattern (the block buffers need nnz_block_).
std::unique_ptr<Discretisation::Workspace> Discretisation::MakeWorkspace() const {
  auto owned = std::make_unique<Workspace>();
  Workspace& ws = *owned;
  ws.ybar.resize(ny_);
  ws.delta.resize(ny_);
  ws.u.resize(m_);
  ws.u_trial.resize(m_);
  ws.u_best.resize(m_);
  ws.curvature_direction = Eigen::VectorXd::Zero(m_);
  ws.g.resize(m_);
  ws.zeros_u.assign(m_, 0.0);
  ws.guess.resize(ny_ + m_);
  ws.mv.resize(problem_.Pattern(Block::kM).nnz());
  ws.dmv.resize(problem_.Pattern(Block::kDMvDy).nnz());
  ws.dndy.resize(problem_.Pattern(Block::kDnDy).nnz());
  ws.dndu.resize(problem_.Pattern(Block::kDnDu).nnz());
  ws.dgdy.resize(problem_.Pattern(Block::kDgDy).nnz());
  ws.dgdu.resize(problem_.Pattern(Block::kDgDu).nnz());
  const int bc_nnz = std::max({problem_.Pattern(Block::kBcY0).nnz(), problem_.Pattern(Block::kBcYN).nnz(),
                               problem_.Pattern(Block::kBcRho).nnz(), problem_.Pattern(Block::kA).nnz()});
  ws.out.resize(std::max({bc_nnz, nc_, 2, ny_ + r_}));
  ws.G.resize(m_, m_);
  ws.controls.emplace(problem_, ControlSolverOptions{options_.control_max_iterations, options_.control_tolerance, false});
  ws.dudy.resize(m_, ny_);
  if (momentum_form_) {
    ws.A0.resize(n_, n_);
    ws.A1.resize(n_, n_);
    ws.Abar.resize(n_, n_);
    ws.W0.resize(n_, n_);
    ws.W1.resize(n_, n_);
    ws.Wt.resize(n_, n_);
    ws.a_out.resize(problem_.Pattern(Block::kA).nnz());
    ws.w_out.resize(problem_.Model().W.nnz);
    ws.sxx_out.resize(problem_.Model().S_xx.nnz);
    ws.rhs_n.resize(n_);
    ws.product_n.resize(n_);
    ws.product.resize(ny_, n_);
    ws.D.resize(ny_, ny_);
    ws.Ddelta.resize(ny_, n_);
    ws.DlambdaT.resize(n_, ny_);
    ws.Qt.resize(n_, ny_);
    ws.left.resize(ny_, ny_);
    ws.right.resize(ny_, ny_);
    ws.dW.resize(n_, n_);
  }
  ws.block_m.resize(nnz_block_);
  ws.block_d.resize(nnz_block_);
  return owned;
}

EvalStatus Discretisation::ForEachInterval(const std::function<EvalStatus(int k, Workspace& ws)>& body) {
  const int intervals = mesh_.Intervals();
  int threads = 1;
#ifdef _OPENMP
  // Below a few hundred intervals per thread the fork costs more than it saves.
  threads = std::max(1, std::min(options_.threads > 0 ? options_.threads : omp_get_max_threads(), intervals / 256));
#endif
  if (threads == 1) {
    for (int k = 0; k < intervals; ++k) {
      EvalStatus st = body(k, *ws_);
      if (!st.ok()) return st;
    }
    return {};
  }
  while (static_cast<int>(thread_ws_.size()) < threads - 1) thread_ws_.push_back(MakeWorkspace());
  // Contiguous chunks in mesh order; each thread stops at its first failure, and the failure of
  // the lowest interval wins (the serial loop's answer, whatever the thread count).
  std::vector<EvalStatus> status(threads);
  std::vector<int> failed_at(threads, intervals);
#ifdef _OPENMP
#pragma omp parallel for num_threads(threads) schedule(static, 1)
#endif
  for (int t = 0; t < threads; ++t) {
    Workspace& ws = t == 0 ? *ws_ : *thread_ws_[t - 1];
    const int first = static_cast<int>(static_cast<long>(intervals) * t / threads);
    const int last = static_cast<int>(static_cast<long>(intervals) * (t + 1) / threads);
    for (int k = first; k < last; ++k) {
      EvalStatus st;
      try {
        st = body(k, ws);
      } catch (const std::exception& e) {  // an exception must not leave an OpenMP region
        st = EvalFailure(COSTATE_NONFINITE, std::string("evaluation threw on interval ") + std::to_string(k) + ": " + e.what());
      }
      if (!st.ok()) {
        status[t] = st;
        failed_at[t] = k;
        break;
      }
    }
  }
  for (int t = 0; t < threads; ++t)
    if (failed_at[t] < intervals) return status[t];
  return {};
}

// ---------------------------------------------------------------------------------------------
// Setup.

void Discretisation::EvaluateData() {
  MeshData values = EvaluateMeshData(problem_, mesh_, data_);
  d_node_ = std::move(values.d_node);
  dd_node_ = std::move(values.dd_node);
  d_mid_ = std::move(values.d_mid);
  dd_mid_ = std::move(values.dd_mid);
}

void Discretisation::BuildPattern() {
  const BlockPattern& pm = problem_.Pattern(Block::kM);
  const BlockPattern& pdmv = problem_.Pattern(Block::kDMvDy);
  const BlockPattern& pdndy = problem_.Pattern(Block::kDnDy);
  const BlockPattern& pdndu = problem_.Pattern(Block::kDnDu);

  // The local block pattern P: the union of M and D = d(Mv)/dy + dn/dy + dn/du du/dy, both blocks
  // of an interval share it (method.md section 3). Marked densely at setup only.
  const std::vector<std::vector<int>> dudy_cols = ControlDependence(problem_);
  std::vector<int> mark(static_cast<size_t>(ny_) * ny_, -1);
  {
    const std::vector<char> mask = PointJacobianMask(problem_, dudy_cols);
    for (size_t i = 0; i < mask.size(); ++i)
      if (mask[i]) mark[i] = 1;
  }
  auto add = [&](int r, int c) { mark[static_cast<size_t>(c) * ny_ + r] = 1; };

  if (momentum_form_) {
    // The momentum form couples more (MomentumJacobian): mark a superset of its structure.
    // D = dR/d(xbar, lambda~): dn/dy, dn/du du/dy, d(A delta_x)/dx in the state rows and, in
    // the costate rows, S_xx and the transpose of d(A delta_x)/dx.
    const int n = n_;
    const costate_pattern& pw = problem_.Model().W;
    const costate_pattern& psxx = problem_.Model().S_xx;
    const BlockPattern& pa = problem_.Pattern(Block::kA);
    std::vector<char> D(static_cast<size_t>(ny_) * ny_, 0), A(static_cast<size_t>(n) * n, 0), W(A);
    auto at = [](std::vector<char>& v, int rows, int r, int c) -> char& { return v[static_cast<size_t>(c) * rows + r]; };
    for (int e = 0; e < pdndy.nnz(); ++e) at(D, ny_, pdndy.row[e], pdndy.col[e]) = 1;
    for (int e = 0; e < pdndu.nnz(); ++e)
      for (int j : dudy_cols[pdndu.col[e]]) at(D, ny_, pdndu.row[e], j) = 1;
    for (int e = 0; e < pdmv.nnz(); ++e) {
      if (pdmv.row[e] < n) continue;
      at(D, ny_, pdmv.row[e], pdmv.col[e]) = 1;
      if (pdmv.col[e] < n) at(D, ny_, pdmv.col[e], pdmv.row[e]) = 1;  // costate row col, lambda column row - n + n
    }
    for (int e = 0; e < psxx.nnz; ++e) at(D, ny_, psxx.row[e], psxx.col[e]) = 1;
    for (int e = 0; e < pa.nnz(); ++e) at(A, n, pa.row[e], pa.col[e]) = 1;
    for (int e = 0; e < pw.nnz; ++e) at(W, n, pw.row[e], pw.col[e]) = 1;
    // Abar^{-T}(i, j) can be non-zero only when row i and column j of A are connected in its
    // bipartite graph (the argument made for du/dy above).
    std::vector<int> parent(2 * n);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int a) {
      while (parent[a] != a) a = parent[a] = parent[parent[a]];
      return a;
    };
    for (int e = 0; e < pa.nnz(); ++e) parent[find(pa.row[e])] = find(n + pa.col[e]);
    // Q = D_lambda Abar^{-T} (2n x n).
    std::vector<char> Q(static_cast<size_t>(ny_) * n, 0);
    for (int r = 0; r < ny_; ++r)
      for (int i = 0; i < n; ++i) {
        if (!at(D, ny_, r, n + i)) continue;
        for (int j = 0; j < n; ++j)
          if (find(i) == find(n + j)) at(Q, ny_, r, j) = 1;
      }
    for (int r = 0; r < ny_; ++r) {
      for (int j = 0; j < n; ++j) {  // x columns: D_x, d/d delta_x (A; W^T), Q W, W / h
        bool nz = at(D, ny_, r, j) || (r >= n ? at(A, n, r - n, j) : at(W, n, j, r)) || (r < n && at(W, n, r, j));
        for (int l = 0; l < n && !nz; ++l) nz = at(Q, ny_, r, l) && at(W, n, l, j);
        if (nz) add(r, j);
      }
      for (int i = 0; i < n; ++i) {  // lambda columns: Q A^T, A^T / h
        bool nz = r < n && at(A, n, i, r);
        for (int l = 0; l < n && !nz; ++l) nz = at(Q, ny_, r, l) && at(A, n, i, l);
        if (nz) add(r, n + i);
      }
    }
  }

  nnz_block_ = 0;
  block_row_.clear();
  block_col_.clear();
  std::vector<int> block_col_ptr(ny_ + 1, 0);
  for (int c = 0; c < ny_; ++c) {
    for (int r = 0; r < ny_; ++r) {
      int& slot = mark[static_cast<size_t>(c) * ny_ + r];
      if (slot < 0) continue;
      slot = nnz_block_++;
      block_row_.push_back(r);
      block_col_.push_back(c);
    }
    block_col_ptr[c + 1] = nnz_block_;
  }
  auto local = [&](int r, int c) { return mark[static_cast<size_t>(c) * ny_ + r]; };
  m_to_block_.resize(pm.nnz());
  for (int e = 0; e < pm.nnz(); ++e) m_to_block_[e] = local(pm.row[e], pm.col[e]);
  dmv_to_block_.resize(pdmv.nnz());
  for (int e = 0; e < pdmv.nnz(); ++e) dmv_to_block_[e] = local(pdmv.row[e], pdmv.col[e]);
  dndy_to_block_.resize(pdndy.nnz());
  for (int e = 0; e < pdndy.nnz(); ++e) dndy_to_block_[e] = local(pdndy.row[e], pdndy.col[e]);
  prod_entry_.clear();
  prod_dudy_.clear();
  prod_pos_.clear();
  for (int e = 0; e < pdndu.nnz(); ++e) {
    const int l = pdndu.col[e];
    for (int j : dudy_cols[l]) {
      prod_entry_.push_back(e);
      prod_dudy_.push_back(l * ny_ + j);
      prod_pos_.push_back(local(pdndu.row[e], j));
    }
  }

  // Global CSC. Column j of y_k holds, in increasing row order: the right block of interval k-1,
  // the left block of interval k, then the boundary rows (y_0 and y_N only); rho columns hold
  // boundary rows only. Rows of interval k start at k * 2n, boundary rows at N * 2n.
  const BlockPattern& pb0 = problem_.Pattern(Block::kBcY0);
  const BlockPattern& pbN = problem_.Pattern(Block::kBcYN);
  const BlockPattern& pbr = problem_.Pattern(Block::kBcRho);
  const int intervals = mesh_.Intervals();
  const int bc_row0 = intervals * ny_;
  pattern_ = SparsePattern();
  pattern_.rows = pattern_.cols = size_;
  pattern_.col_ptr.reserve(size_ + 1);
  pattern_.col_ptr.push_back(0);
  left_to_global_.assign(static_cast<size_t>(intervals) * nnz_block_, -1);
  right_to_global_.assign(static_cast<size_t>(intervals) * nnz_block_, -1);
  bc_y0_to_global_.assign(pb0.nnz(), -1);
  bc_yN_to_global_.assign(pbN.nnz(), -1);
  bc_rho_to_global_.assign(pbr.nnz(), -1);
  int pos = 0;
  for (int k = 0; k <= intervals; ++k) {
    for (int j = 0; j < ny_; ++j) {
      if (k >= 1) {
        for (int p = block_col_ptr[j]; p < block_col_ptr[j + 1]; ++p) {
          pattern_.row_index.push_back((k - 1) * ny_ + block_row_[p]);
          right_to_global_[static_cast<size_t>(k - 1) * nnz_block_ + p] = pos++;
        }
      }
      if (k < intervals) {
        for (int p = block_col_ptr[j]; p < block_col_ptr[j + 1]; ++p) {
          pattern_.row_index.push_back(k * ny_ + block_row_[p]);
          left_to_global_[static_cast<size_t>(k) * nnz_block_ + p] = pos++;
        }
      }
      if (k == 0) {
        for (int e = pb0.col_ptr[j]; e < pb0.col_ptr[j + 1]; ++e) {
          pattern_.row_index.push_back(bc_row0 + pb0.row[e]);
          bc_y0_to_global_[e] = pos++;
        }
      }
      if (k == intervals) {
        for (int e = pbN.col_ptr[j]; e < pbN.col_ptr[j + 1]; ++e) {
          pattern_.row_index.push_back(bc_row0 + pbN.row[e]);
          bc_yN_to_global_[e] = pos++;
        }
      }
      pattern_.col_ptr.push_back(pos);
    }
  }
  for (int j = 0; j < r_; ++j) {
    for (int e = pbr.col_ptr[j]; e < pbr.col_ptr[j + 1]; ++e) {
      pattern_.row_index.push_back(bc_row0 + pbr.row[e]);
      bc_rho_to_global_[e] = pos++;
    }
    pattern_.col_ptr.push_back(pos);
  }
}

// ---------------------------------------------------------------------------------------------
// Names.

std::string Discretisation::PointLabel(double z) const {
  return (problem_.FreeFinal() ? "normalised " : "") + problem_.Independent() + " = " + ShortNumber(z);
}

namespace {
std::string YName(const Problem& p, int j) {
  return j < p.NumStates() ? p.StateNames()[j] : p.CostateNames()[j - p.NumStates()];
}
}  // namespace

std::string Discretisation::UnknownName(int i) const {
  if (i < 0 || i >= size_) throw std::out_of_range("UnknownName: index " + std::to_string(i) + " of " + std::to_string(size_));
  if (i >= ParamOffset()) return "rho " + problem_.ParamNames()[i - ParamOffset()];
  const int k = i / ny_, j = i % ny_;
  return YName(problem_, j) + " at node " + std::to_string(k) + " (" + PointLabel(mesh_.Node(k)) + ")";
}

std::string Discretisation::EquationName(int i) const {
  if (i < 0 || i >= size_) throw std::out_of_range("EquationName: index " + std::to_string(i) + " of " + std::to_string(size_));
  const int bc_row0 = mesh_.Intervals() * ny_;
  if (i >= bc_row0) return "boundary condition '" + problem_.BoundaryNames()[i - bc_row0] + "'";
  const int k = i / ny_, j = i % ny_;
  return problem_.EquationNames()[j] + ", interval " + std::to_string(k) + " (" + PointLabel(mesh_.Midpoint(k)) + ")";
}

void Discretisation::ScalingThresholds(double* threshold) const {
  for (int k = 0; k <= mesh_.Intervals(); ++k) std::copy(threshold_y_.begin(), threshold_y_.end(), threshold + k * ny_);
  std::copy(threshold_rho_.begin(), threshold_rho_.end(), threshold + ParamOffset());
}

void Discretisation::ScalingGroups(int* group) const {
  for (int k = 0; k <= mesh_.Intervals(); ++k)
    for (int j = 0; j < ny_; ++j) group[k * ny_ + j] = j;
  for (int p = 0; p < r_; ++p) group[ParamOffset() + p] = ny_ + p;
}

void Discretisation::SetScalingThreshold(double threshold) {
  if (!(threshold > 0.0) || !std::isfinite(threshold)) throw std::invalid_argument("SetScalingThreshold: must be > 0");
  threshold_y_.assign(ny_, threshold);
  threshold_rho_.assign(r_, threshold);
}

void Discretisation::SetScalingThresholds(const std::vector<double>& y, const std::vector<double>& rho) {
  if (static_cast<int>(y.size()) != ny_ || static_cast<int>(rho.size()) != r_)
    throw std::invalid_argument("SetScalingThresholds: expected " + std::to_string(ny_) + " + " + std::to_string(r_) + " values");
  for (double t : y)
    if (!(t > 0.0)) throw std::invalid_argument("SetScalingThresholds: thresholds must be > 0");
  for (double t : rho)
    if (!(t > 0.0)) throw std::invalid_argument("SetScalingThresholds: thresholds must be > 0");
  threshold_y_ = y;
  threshold_rho_ = rho;
}

// ---------------------------------------------------------------------------------------------
// Inputs.

void Discretisation::SetConstant(const std::string& name, double value) { SetConstant(problem_.ConstantIndex(name), value); }

void Discretisation::SetConstant(int index, double value) {
  if (index < 0 || index >= nc_)
    throw std::out_of_range("SetConstant: index " + std::to_string(index) + " of " + std::to_string(nc_) + " constants");
  if (!std::isfinite(value))
    throw InputError("constant '" + problem_.Constants()[index].name + "' must be finite (got " + ShortNumber(value) + ")");
  if (index == problem_.DomainConstant() &&
      std::fabs(value - mesh_.End()) > 1e-12 * std::max(std::fabs(value), std::fabs(mesh_.End())))
    throw InputError("constant '" + problem_.Constants()[index].name + "' is the end of the domain, " + ShortNumber(mesh_.End()) +
                     " on this mesh: it is set before the mesh is built (costate solve --set " +
                     problem_.Constants()[index].name + "=" + ShortNumber(value) + "), not afterwards (got " + ShortNumber(value) + ")");
  constants_[index] = value;
}

double Discretisation::Constant(const std::string& name) const { return constants_[problem_.ConstantIndex(name)]; }

void Discretisation::SetConstants(const std::vector<double>& values) {
  if (static_cast<int>(values.size()) != nc_)
    throw std::invalid_argument("SetConstants: expected " + std::to_string(nc_) + " values, got " + std::to_string(values.size()));
  for (int i = 0; i < nc_; ++i) SetConstant(i, values[i]);
}

void Discretisation::ResetConstants() {
  constants_ = problem_.DefaultConstants();
  // With `domain: [0, L]` the mesh says how long the domain is, and L takes its end.
  if (problem_.DomainConstant() >= 0) constants_[problem_.DomainConstant()] = mesh_.End();
}

void Discretisation::SetData(const std::string& name, DataTable table) {
  problem_.DataIndex(name);  // throws with "did you mean"
  DataTables updated = data_;
  updated.erase(name);
  updated.emplace(name, std::move(table));
  std::swap(data_, updated);
  try {
    CheckMeshAndTables(problem_, mesh_, constants_, data_);
  } catch (...) {
    std::swap(data_, updated);
    throw;
  }
  EvaluateData();
}

void Discretisation::SetControlWarmStart(const std::vector<double>& u) {
  if (u.size() != warm_u_.size())
    throw std::invalid_argument("SetControlWarmStart: expected " + std::to_string(warm_u_.size()) + " values");
  warm_u_ = u;
}

// ---------------------------------------------------------------------------------------------
// Evaluation.

costate_boundary_point Discretisation::BoundaryPoint(const double* y0, const double* yN, const double* rho) const {
  costate_boundary_point bp{};
  bp.y0 = y0;
  bp.yN = yN;
  bp.rho = rho;
  bp.c = constants_.data();
  // Data at both ends (abi.h: A(x) and the endpoint costs may read them).
  bp.d0 = d_node_.data();
  bp.dN = d_node_.data() + static_cast<size_t>(mesh_.Intervals()) * nd_;
  return bp;
}

EvalStatus Discretisation::GuessAt(double z, const double* d, const double* dd, double* out, const std::string& where) {
  costate_point p{};
  p.z = z;
  p.c = constants_.data();
  p.d = d;
  p.dd = dd;
  const int rc = problem_.Model().eval_guess(&p, out);
  return CheckPluginOutput(
      rc, out, ny_ + m_, "eval_guess",
      [&](int e) {
        return std::make_pair(e < ny_ ? "the guess of " + YName(problem_, e)
                                      : "the guess of control '" + problem_.ControlNames()[e - ny_] + "'",
                              std::string());
      },
      [&] { return where; });
}

EvalStatus Discretisation::ParamGuess(const double* y0, const double* yN, double* rho) {
  if (r_ == 0) return {};
  const costate_boundary_point bp = BoundaryPoint(y0, yN, nullptr);
  const int rc = problem_.Model().eval_param_guess(&bp, rho);
  return CheckPluginOutput(
      rc, rho, r_, "eval_param_guess",
      [&](int e) { return std::make_pair("the guess of rho '" + problem_.ParamNames()[e] + "'", std::string()); },
      [] { return std::string(); });
}

EvalStatus Discretisation::SolveControls(int k, Workspace& ws) {
  const costate_model& model = problem_.Model();
  costate_point& p = ws.point;
  double* warm = warm_u_.data() + static_cast<size_t>(k) * m_;
  auto where = [&] { return " on interval " + std::to_string(k) + " (" + PointLabel(ws.zbar) + ")"; };
  auto control_name = [&](int e) {
    return std::make_pair("control '" + problem_.ControlNames()[e] + "'", std::string("eval_u_closed"));
  };

  if (problem_.GetControlMode() == ControlMode::kClosedForm) {
    p.u = nullptr;
    const int rc = model.eval_u_closed(&p, ws.u.data());
    EvalStatus st = CheckPluginOutput(rc, ws.u.data(), m_, "eval_u_closed", control_name, where);
    p.u = ws.u.data();
    if (!st.ok()) return st;
    std::copy(ws.u.begin(), ws.u.end(), warm);
    // The closed form is the only root: the minimum principle is checked (CheckMinimumPrinciple),
    // there is no other branch to move to.
    return record_curvature_ ? RecordMinimum(k, ws, CurvatureAt(ws, ws.u.data()), false) : EvalStatus{};
  }

  // COSTATE_CONTROLS_NEWTON: a small dense damped Newton on g(ybar, u) = 0 (method.md section 3),
  // warm-started from this interval's last converged value, first from the model's guess.
  bool bounded = false;
  EvalStatus st = ControlStart(k, ws, &bounded);
  if (!st.ok()) return st;
  st = ControlNewton(k, ws, bounded);
  if (!st.ok()) return st;
  // The eigenvalue itself only when it is recorded (CheckMinimumPrinciple) or the root is not a
  // strict minimum; otherwise a Cholesky factorisation decides (1: positive definite).
  double curvature = record_curvature_ || !ConvexAt(ws, ws.u.data()) ? CurvatureAt(ws, ws.u.data()) : 1.0;
  bool below = false;  // an angle sample has a lower H than the root
  if (options_.enforce_minimum || has_periodic_) {
    st = MinimisingBranch(k, ws, bounded, &curvature, &below);
    if (!st.ok()) return st;
  }
  // Angles in the principal range (-pi, pi]: H is 2 pi-periodic in them, so this changes nothing
  // but the number, and warm starts cannot drift by multiples of 2 pi.
  for (int i = 0; i < m_; ++i)
    if (problem_.ControlPeriodic()[i]) {
      ws.u[i] = std::remainder(ws.u[i], 2.0 * M_PI);
      if (ws.u[i] <= -M_PI) ws.u[i] += 2.0 * M_PI;
    }
  p.u = ws.u.data();
  std::copy(ws.u.begin(), ws.u.end(), warm);
  return RecordMinimum(k, ws, curvature, below);
}

// The start of the inner Newton into ws.u (the bounds into ws.controls): the interval's warm start, the
// model's guess where there is none yet, moved strictly inside the control bounds.
EvalStatus Discretisation::ControlStart(int k, Workspace& ws, bool* bounded) {
  costate_point& p = ws.point;
  double* warm = warm_u_.data() + static_cast<size_t>(k) * m_;
  auto where = [&] { return " on interval " + std::to_string(k) + " (" + PointLabel(ws.zbar) + ")"; };
  if (FirstNonFinite(warm, m_) >= 0) {
    EvalStatus st = GuessAt(ws.zbar, d_mid_.data() + static_cast<size_t>(k) * nd_,
                            dd_mid_.data() + static_cast<size_t>(k) * nd_, ws.guess.data(), where());
    if (!st.ok()) return st;
    for (int i = 0; i < m_; ++i)
      if (!std::isfinite(warm[i])) warm[i] = ws.guess[ny_ + i];
  }
  // Bounded controls (abi.h eval_u_bounds; NULL: unbounded): the iteration starts strictly inside.
  EvalStatus st = ws.controls->StartInside(&p, warm, bounded, where);
  if (!st.ok()) return st;
  std::copy(warm, warm + m_, ws.u.begin());
  p.u = ws.u.data();
  return {};
}

// The damped Newton on g(ybar, u) = 0 from ws.u (inside the bounds); the root is left in ws.u.
EvalStatus Discretisation::ControlNewton(int k, Workspace& ws, bool bounded) {
  auto where = [&] { return " on interval " + std::to_string(k) + " (" + PointLabel(ws.zbar) + ")"; };
  return ws.controls->Solve(&ws.point, ws.u.data(), bounded, where);
}

// d2H/du2 at u into ws.hessian: the symmetric part of dg/du (symmetric already for a Hamiltonian,
// up to round-off); false when dg/du cannot be evaluated there.
bool Discretisation::HessianAt(Workspace& ws, const double* u) {
  const costate_model& model = problem_.Model();
  costate_point& p = ws.point;
  const double* saved = p.u;
  p.u = u;
  const int rc = model.eval_dg_du(&p, ws.dgdu.data());
  p.u = saved;
  if (rc != 0 || FirstNonFinite(ws.dgdu.data(), static_cast<int>(ws.dgdu.size())) >= 0) return false;
  const BlockPattern& pat = problem_.Pattern(Block::kDgDu);
  ws.G.setZero();
  for (int e = 0; e < pat.nnz(); ++e) ws.G(pat.row[e], pat.col[e]) = ws.dgdu[e];
  ws.hessian = 0.5 * (ws.G + ws.G.transpose());
  return true;
}

// The smallest eigenvalue of d2H/du2 at u (the Legendre-Clebsch condition: positive at a strict
// minimum of H); NaN when dg/du cannot be evaluated. Its eigenvector is left in
// ws.curvature_direction.
double Discretisation::CurvatureAt(Workspace& ws, const double* u) {
  if (!HessianAt(ws, u)) return kNaN;
  ws.eigen.compute(ws.hessian);
  ws.curvature_direction = ws.eigen.eigenvectors().col(0);
  return ws.eigen.eigenvalues()(0);
}

// d2H/du2 positive definite at u: its Cholesky factorisation succeeds (cheaper than the eigenvalue).
bool Discretisation::ConvexAt(Workspace& ws, const double* u) {
  if (!HessianAt(ws, u)) return false;
  ws.cholesky.compute(ws.hessian);
  return ws.cholesky.info() == Eigen::Success;
}

// H at u; NaN when it cannot be evaluated (or the plugin has no eval_H).
double Discretisation::HamiltonianAt(Workspace& ws, const double* u) {
  const costate_model& model = problem_.Model();
  if (!model.eval_H) return kNaN;
  costate_point& p = ws.point;
  const double* saved = p.u;
  p.u = u;
  double h = kNaN;
  const int rc = model.eval_H(&p, &h);
  p.u = saved;
  return rc == 0 && std::isfinite(h) ? h : kNaN;
}

// The minimum principle at the root in ws.u (method.md section 3, "the minimising branch"): H must
// be minimal over u, not merely stationary. For angle controls (abi.h control_periodic) H is
// sampled over a period around the root; a sample lower than the root, or a root where d2H/du2 is
// not positive definite, restarts the control Newton from the lowest sample or along the negative
// curvature, and the lower root is kept. With enforce_minimum off nothing moves: the root is only
// checked (*below: a sample is lower).
EvalStatus Discretisation::MinimisingBranch(int k, Workspace& ws, bool bounded, double* curvature, bool* below) {
  const std::vector<bool>& periodic = problem_.ControlPeriodic();
  const std::vector<double>& bounds = ws.controls->Bounds();
  *below = false;
  if (!has_periodic_ && *curvature > 0.0) return {};
  double h_root = HamiltonianAt(ws, ws.u.data());
  auto tolerance = [](double h) { return 1e-9 * (1.0 + std::fabs(h)); };
  // Candidate starts: the lowest sample of each angle over its period, then along the curvature.
  auto lowest_sample = [&](double* h_best) {
    ws.u_best = ws.u;
    *h_best = h_root;
    const int samples = options_.angle_samples;
    for (int i = 0; i < m_; ++i) {
      if (!periodic[i]) continue;
      for (int s = 1; s < samples; ++s) {
        ws.u_trial = ws.u;
        ws.u_trial[i] += 2.0 * M_PI * s / samples;
        const double h = HamiltonianAt(ws, ws.u_trial.data());
        if (std::isfinite(h) && h < *h_best) {
          *h_best = h;
          ws.u_best = ws.u_trial;
        }
      }
    }
  };
  if (!std::isfinite(h_root)) return {};
  for (int moves = 0;; ++moves) {
    double h_sample = h_root;
    if (has_periodic_) lowest_sample(&h_sample);
    const bool sample_lower = h_sample < h_root - tolerance(h_root);
    const bool not_convex = !(*curvature > 0.0);
    *below = sample_lower;
    if (!options_.enforce_minimum || (!sample_lower && !not_convex) || moves == 3) return {};
    // Starts: the lowest sample, else a step along the direction of negative curvature both ways.
    std::vector<std::vector<double>> starts;
    if (sample_lower) starts.push_back(ws.u_best);
    if (not_convex && std::isfinite(*curvature)) {
      const Eigen::VectorXd v = ws.curvature_direction;
      for (double t : {1.0, -1.0, 0.25, -0.25, 4.0, -4.0}) {
        std::vector<double> u0(ws.u);
        bool inside = true;
        for (int i = 0; i < m_; ++i) {
          u0[i] += t * (1.0 + std::fabs(ws.u[i])) * v(i);
          inside = inside && (!bounded || (u0[i] > bounds[i] && u0[i] < bounds[m_ + i]));
        }
        if (inside) starts.push_back(u0);
      }
    }
    const std::vector<double> root = ws.u;
    bool moved = false;
    for (const std::vector<double>& u0 : starts) {
      ws.u = u0;
      if (!ControlNewton(k, ws, bounded).ok()) continue;
      const double h = HamiltonianAt(ws, ws.u.data());
      const double c = CurvatureAt(ws, ws.u.data());
      if (std::isfinite(h) && h < h_root - tolerance(h_root) && c > 0.0) {
        h_root = h;
        *curvature = c;
        moved = true;
        break;
      }
    }
    if (!moved) {  // no lower minimum found: the root stays, with what its checks said
      ws.u = root;
      *curvature = CurvatureAt(ws, ws.u.data());
      return {};
    }
  }
}

// Records the minimum-principle figures of interval k (CheckMinimumPrinciple reads them).
EvalStatus Discretisation::RecordMinimum(int k, Workspace& ws, double curvature, bool below) {
  curvature_[k] = curvature;
  int heaviest = 0;
  if (m_ > 0 && std::isfinite(curvature))
    for (int i = 1; i < m_; ++i)
      if (std::fabs(ws.curvature_direction(i)) > std::fabs(ws.curvature_direction(heaviest))) heaviest = i;
  curvature_control_[k] = heaviest;
  sample_below_[k] = below ? 1 : 0;
  return {};
}

EvalStatus Discretisation::PrepareInterval(int k, const double* z, Workspace& ws) {
  const double* y0 = z + static_cast<size_t>(k) * ny_;
  const double* y1 = y0 + ny_;
  ws.h = mesh_.Step(k);
  ws.zbar = mesh_.Midpoint(k);
  for (int j = 0; j < ny_; ++j) {
    ws.ybar[j] = 0.5 * (y0[j] + y1[j]);
    ws.delta[j] = (y1[j] - y0[j]) / ws.h;
  }
  costate_point& p = ws.point;
  p = costate_point{};
  p.z = ws.zbar;
  p.y = ws.ybar.data();
  p.u = ws.u.data();
  p.c = constants_.data();
  p.d = d_mid_.data() + static_cast<size_t>(k) * nd_;
  p.dd = dd_mid_.data() + static_cast<size_t>(k) * nd_;
  p.v = nullptr;
  if (momentum_form_) {
    EvalStatus st = MomentumMidpoint(k, y0, y1, ws);
    if (!st.ok()) return st;
  }
  if (m_ == 0) return {};
  if (fixed_controls_) {  // EstimateCostates: the warm starts, inside the bounds
    bool bounded = false;
    return ControlStart(k, ws, &bounded);
  }
  return SolveControls(k, ws);
}

// The momentum form of the costate rows when A depends on the states (method.md section 3).
// With the node momenta P_k = A(x_k)^T lambda_k, the midpoint costate
//     lambda~ = A(xbar)^{-T} (P_k + P_{k+1}) / 2   and   Wt = W(xbar, lambda~),
// the costate rows of interval k are
//     Wt^T delta_x + grad_x H(xbar, lambda~, u) - (P_{k+1} - P_k) / h = 0,
// consistent with T x' - A^T lambda' + grad_x H = 0 because (A^T lambda)' = A^T lambda' + W x' and
// T = W^T - W. This is the midpoint rule of the explicit form x' = -A^{-1} b in its own costates
// -A^T lambda, so it is the exact discrete adjoint of the direct midpoint transcription
// (adapters/ipopt); M(ybar) delta + n(ybar) differs from it by O(h^2) terms that grow with dA/dx
// (a stiff constraint penalty alpha drove the pendulum in natural coordinates to another optimum).
// Residual and objective keep their form M(y~) delta~ + n(y~, u) with y~ = (xbar, lambda~) and the
// costate part of delta~ = A(xbar)^{-T} ((P_{k+1} - P_k) / h - Wt delta_x): then
// T delta_x - A(xbar)^T delta~_lambda = Wt^T delta_x - (P_{k+1} - P_k) / h.
EvalStatus Discretisation::MomentumMidpoint(int k, const double* y0, const double* y1, Workspace& ws) {
  const costate_model& model = problem_.Model();
  const BlockPattern& pa = problem_.Pattern(Block::kA);
  const costate_pattern& pw = model.W;
  const std::vector<std::string>& eq = problem_.EquationNames();
  auto evaluate = [&](costate_point_fn fn, const char* fn_name, const costate_point& p, const int32_t* row,
                      const int32_t* col, std::vector<double>& out, Eigen::MatrixXd* dense,
                      const auto& where) -> EvalStatus {
    const int nnz = static_cast<int>(out.size());
    EvalStatus st = CheckPluginOutput(
        fn(&p, out.data()), out.data(), nnz, fn_name,
        // A's rows are the dynamics equations, W's the costate equations (W_jk = d(A^T lambda)_j/dx_k).
        [&](int e) { return std::make_pair("equation '" + eq[(fn == model.eval_A ? n_ : 0) + row[e]] + "'", std::string(fn_name)); },
        where);
    if (!st.ok()) return st;
    dense->setZero();
    for (int e = 0; e < nnz; ++e) (*dense)(row[e], col[e]) = out[e];
    return {};
  };
  const double* ends[2] = {y0, y1};
  Eigen::MatrixXd* node_a[2] = {&ws.A0, &ws.A1};
  Eigen::MatrixXd* node_w[2] = {&ws.W0, &ws.W1};
  Eigen::VectorXd* node_p[2] = {&ws.P0, &ws.P1};
  for (int side = 0; side < 2; ++side) {
    const int node = k + side;
    // Built only for a message: a label per interval and evaluation cost more than A itself.
    auto where = [&] { return " at node " + std::to_string(node) + " (" + PointLabel(mesh_.Node(node)) + ")"; };
    costate_point q{};
    q.z = mesh_.Node(node);
    q.y = ends[side];
    q.u = ws.zeros_u.data();
    q.c = constants_.data();
    q.d = d_node_.data() + static_cast<size_t>(node) * nd_;
    q.dd = dd_node_.data() + static_cast<size_t>(node) * nd_;
    EvalStatus st = evaluate(model.eval_A, "eval_A", q, pa.row.data(), pa.col.data(), ws.a_out, node_a[side], where);
    if (st.ok()) st = evaluate(model.eval_W, "eval_W", q, pw.row, pw.col, ws.w_out, node_w[side], where);
    if (!st.ok()) return st;
    *node_p[side] = node_a[side]->transpose() * Eigen::Map<const Eigen::VectorXd>(ends[side] + n_, n_);
  }
  auto where = [&] { return " on interval " + std::to_string(k) + " (" + PointLabel(ws.zbar) + ")"; };
  EvalStatus st = evaluate(model.eval_A, "eval_A", ws.point, pa.row.data(), pa.col.data(), ws.a_out, &ws.Abar, where);
  if (!st.ok()) return st;
  ws.lu_abar.compute(ws.Abar);
  if (const double rcond = ws.lu_abar.rcond(); !(rcond > 1e-14))
    return EvalFailure(COSTATE_NONFINITE, "the mass matrix A is singular" + where() + " (reciprocal condition " +
                                          ShortNumber(rcond) + ")");
  Eigen::Map<Eigen::VectorXd> lambda_mid(ws.ybar.data() + n_, n_);
  ws.rhs_n = 0.5 * (ws.P0 + ws.P1);
  lambda_mid = ws.lu_abar.transpose().solve(ws.rhs_n);
  st = evaluate(model.eval_W, "eval_W", ws.point, pw.row, pw.col, ws.w_out, &ws.Wt, where);
  if (!st.ok()) return st;
  const Eigen::Map<const Eigen::VectorXd> delta_x(ws.delta.data(), n_);
  ws.product_n.noalias() = ws.Wt * delta_x;
  ws.rhs_n = (ws.P1 - ws.P0) / ws.h - ws.product_n;
  Eigen::Map<Eigen::VectorXd>(ws.delta.data() + n_, n_) = ws.lu_abar.transpose().solve(ws.rhs_n);
  return {};
}

// The Jacobian of the momentum form (MomentumMidpoint) on interval k, after PrepareInterval and
// the plugin blocks of Jacobian (dmv with v = delta~, dndy, dndu, du/dy) at y~. R depends on the
// unknowns through xbar, lambda~, delta_x and P_k, P_{k+1}:
//   dlambda~ = Abar^{-T} (dPbar - Wt dxbar),   dP_k = W_k dx_k + A_k^T dlambda_k.
EvalStatus Discretisation::MomentumJacobian(int k, double* values, Workspace& ws) {
  const costate_model& model = problem_.Model();
  const int n = n_;
  const BlockPattern& pdmv = problem_.Pattern(Block::kDMvDy);
  const BlockPattern& pdndy = problem_.Pattern(Block::kDnDy);
  const BlockPattern& pdndu = problem_.Pattern(Block::kDnDu);
  const costate_pattern& psxx = model.S_xx;
  auto where = [&] { return " on interval " + std::to_string(k) + " (" + PointLabel(ws.zbar) + ")"; };
  costate_point& p = ws.point;
  p.v = ws.delta.data();
  const int rc = model.eval_S_xx(&p, ws.sxx_out.data());
  p.v = nullptr;
  EvalStatus st = CheckPluginOutput(
      rc, ws.sxx_out.data(), psxx.nnz, "eval_S_xx",
      [&](int e) { return std::make_pair("costate row '" + problem_.EquationNames()[psxx.row[e]] + "'", std::string("eval_S_xx")); },
      where);
  if (!st.ok()) return st;

  // D = dR/d(xbar, lambda~) at fixed delta_x and P.
  Eigen::MatrixXd& D = ws.D;
  D.setZero();
  for (int e = 0; e < pdndy.nnz(); ++e) D(pdndy.row[e], pdndy.col[e]) += ws.dndy[e];
  for (int e = 0; e < pdndu.nnz() && m_ > 0; ++e)
    for (int j = 0; j < ny_; ++j) D(pdndu.row[e], j) += ws.dndu[e] * ws.dudy(pdndu.col[e], j);
  for (int e = 0; e < pdmv.nnz(); ++e) {
    const int r = pdmv.row[e], c = pdmv.col[e];
    if (r < n) continue;  // the costate rows of M delta are replaced (MomentumMidpoint)
    D(r, c) += ws.dmv[e];                  // d(A(x) delta_x)/dx in the state rows
    if (c < n) D(c, r) += ws.dmv[e];       // d(Wt^T delta_x)/dlambda~ = its transpose
  }
  for (int e = 0; e < psxx.nnz; ++e) D(psxx.row[e], psxx.col[e]) += ws.sxx_out[e];  // d(Wt^T delta_x)/dxbar
  // d/d delta_x: Abar in the state rows, Wt^T in the costate rows.
  Eigen::MatrixXd& Ddelta = ws.Ddelta;
  Ddelta.topRows(n) = ws.Wt.transpose();
  Ddelta.bottomRows(n) = ws.Abar;
  // Q = D_lambda Abar^{-T}, through Q^T = Abar^{-1} D_lambda^T.
  ws.DlambdaT = D.rightCols(n).transpose();
  ws.Qt = ws.lu_abar.solve(ws.DlambdaT);
  const auto Q = ws.Qt.transpose();
  const double inv_h = 1.0 / ws.h;
  Eigen::MatrixXd& left = ws.left;
  Eigen::MatrixXd& right = ws.right;
  ws.dW = ws.W0 - ws.Wt;
  ws.product.noalias() = 0.5 * Q * ws.dW;
  left.leftCols(n) = 0.5 * D.leftCols(n) - inv_h * Ddelta + ws.product;
  left.rightCols(n).noalias() = 0.5 * Q * ws.A0.transpose();
  ws.dW = ws.W1 - ws.Wt;
  ws.product.noalias() = 0.5 * Q * ws.dW;
  right.leftCols(n) = 0.5 * D.leftCols(n) + inv_h * Ddelta + ws.product;
  right.rightCols(n).noalias() = 0.5 * Q * ws.A1.transpose();
  left.topLeftCorner(n, n) += inv_h * ws.W0;
  left.topRightCorner(n, n) += inv_h * ws.A0.transpose();
  right.topLeftCorner(n, n) -= inv_h * ws.W1;
  right.topRightCorner(n, n) -= inv_h * ws.A1.transpose();

  const int* left_global = left_to_global_.data() + static_cast<size_t>(k) * nnz_block_;
  const int* right_global = right_to_global_.data() + static_cast<size_t>(k) * nnz_block_;
  for (int q = 0; q < nnz_block_; ++q) {
    const double a = left(block_row_[q], block_col_[q]), b = right(block_row_[q], block_col_[q]);
    if (!std::isfinite(a) || !std::isfinite(b))
      return EvalFailure(COSTATE_NONFINITE, "non-finite value in equation '" + problem_.EquationNames()[block_row_[q]] + "'" +
                                            where() + " (Jacobian, d/d " + YName(problem_, block_col_[q]) + ")");
    values[left_global[q]] = a;
    values[right_global[q]] = b;
  }
  return {};
}

EvalStatus Discretisation::Interrupted() const {
  return interrupt_ && interrupt_->load() ? EvalFailure(-1, "interrupted (a signal or the time limit)") : EvalStatus{};
}

EvalStatus Discretisation::Residual(const double* z, double* f) {
  if (EvalStatus st = Interrupted(); !st.ok()) return st;
  const costate_model& model = problem_.Model();
  const BlockPattern& pm = problem_.Pattern(Block::kM);
  const std::vector<std::string>& eq = problem_.EquationNames();
  const int intervals = mesh_.Intervals();
  EvalStatus intervals_status = ForEachInterval([&](int k, Workspace& ws) -> EvalStatus {
    EvalStatus st = PrepareInterval(k, z, ws);
    if (!st.ok()) return st;
    auto where = [&] { return " on interval " + std::to_string(k) + " (" + PointLabel(ws.zbar) + ")"; };
    int rc = model.eval_M(&ws.point, ws.mv.data());
    st = CheckPluginOutput(
        rc, ws.mv.data(), pm.nnz(), "eval_M",
        [&](int e) { return std::make_pair("equation '" + eq[pm.row[e]] + "'", std::string("eval_M")); }, where);
    if (!st.ok()) return st;
    double* psi = f + static_cast<size_t>(k) * ny_;
    rc = model.eval_n(&ws.point, psi);
    st = CheckPluginOutput(
        rc, psi, ny_, "eval_n", [&](int e) { return std::make_pair("equation '" + eq[e] + "'", std::string()); }, where);
    if (!st.ok()) return st;
    // Psi_k = M(ybar) delta + n(ybar, u, zbar)   (method.md section 3)
    for (int e = 0; e < pm.nnz(); ++e) psi[pm.row[e]] += ws.mv[e] * ws.delta[pm.col[e]];
    st = CheckPluginOutput(
        0, psi, ny_, "residual", [&](int e) { return std::make_pair("equation '" + eq[e] + "'", std::string()); },
        where);
    return st;
  });
  if (!intervals_status.ok()) return intervals_status;
  const costate_boundary_point bp = BoundaryPoint(z, z + static_cast<size_t>(intervals) * ny_, z + ParamOffset());
  double* fb = f + static_cast<size_t>(intervals) * ny_;
  const int rc = model.eval_bc(&bp, fb);
  return CheckPluginOutput(
      rc, fb, ny_ + r_, "eval_bc",
      [&](int e) { return std::make_pair("boundary condition '" + problem_.BoundaryNames()[e] + "'", std::string()); },
      [] { return std::string(); });
}

EvalStatus Discretisation::Jacobian(const double* z, double* values) {
  if (EvalStatus st = Interrupted(); !st.ok()) return st;
  const costate_model& model = problem_.Model();
  const std::vector<std::string>& eq = problem_.EquationNames();
  const int intervals = mesh_.Intervals();
  auto block_namer = [&](Block b, const char* fn, bool u_columns) {
    return [this, b, fn, u_columns, &eq](int e) {
      const BlockPattern& pat = problem_.Pattern(b);
      const std::string col = u_columns ? problem_.ControlNames()[pat.col[e]] : YName(problem_, pat.col[e]);
      return std::make_pair("equation '" + eq[pat.row[e]] + "'", std::string(fn) + ", d/d " + col);
    };
  };
  auto g_namer = [&](Block b, const char* fn, bool u_columns) {
    return [this, b, fn, u_columns](int e) {
      const BlockPattern& pat = problem_.Pattern(b);
      const std::string col = u_columns ? problem_.ControlNames()[pat.col[e]] : YName(problem_, pat.col[e]);
      return std::make_pair("the control equation of '" + problem_.ControlNames()[pat.row[e]] + "'",
                            std::string(fn) + ", d/d " + col);
    };
  };

  EvalStatus intervals_status = ForEachInterval([&](int k, Workspace& ws) -> EvalStatus {
    EvalStatus st = PrepareInterval(k, z, ws);
    if (!st.ok()) return st;
    auto where = [&] { return " on interval " + std::to_string(k) + " (" + PointLabel(ws.zbar) + ")"; };
    costate_point& p = ws.point;
    int rc = model.eval_M(&p, ws.mv.data());
    if (!(st = CheckPluginOutput(rc, ws.mv.data(), static_cast<int>(ws.mv.size()), "eval_M", block_namer(Block::kM, "eval_M", false), where)).ok())
      return st;
    // d(M(y) v)/dy with v = delta held fixed (method.md section 3).
    p.v = ws.delta.data();
    rc = model.eval_dMv_dy(&p, ws.dmv.data());
    p.v = nullptr;
    if (!(st = CheckPluginOutput(rc, ws.dmv.data(), static_cast<int>(ws.dmv.size()), "eval_dMv_dy",
                           block_namer(Block::kDMvDy, "eval_dMv_dy", false), where)).ok())
      return st;
    rc = model.eval_dn_dy(&p, ws.dndy.data());
    if (!(st = CheckPluginOutput(rc, ws.dndy.data(), static_cast<int>(ws.dndy.size()), "eval_dn_dy",
                           block_namer(Block::kDnDy, "eval_dn_dy", false), where)).ok())
      return st;

    std::fill(ws.block_d.begin(), ws.block_d.end(), 0.0);
    std::fill(ws.block_m.begin(), ws.block_m.end(), 0.0);
    if (m_ > 0) {
      rc = model.eval_dn_du(&p, ws.dndu.data());
      if (!(st = CheckPluginOutput(rc, ws.dndu.data(), static_cast<int>(ws.dndu.size()), "eval_dn_du",
                             block_namer(Block::kDnDu, "eval_dn_du", true), where)).ok())
        return st;
      rc = model.eval_dg_dy(&p, ws.dgdy.data());
      if (!(st = CheckPluginOutput(rc, ws.dgdy.data(), static_cast<int>(ws.dgdy.size()), "eval_dg_dy",
                             g_namer(Block::kDgDy, "eval_dg_dy", false), where)).ok())
        return st;
      if (fixed_controls_) {  // EstimateCostates: the controls are held
        ws.dudy.setZero();
      } else {
        rc = model.eval_dg_du(&p, ws.dgdu.data());
        if (!(st = CheckPluginOutput(rc, ws.dgdu.data(), static_cast<int>(ws.dgdu.size()), "eval_dg_du",
                               g_namer(Block::kDgDu, "eval_dg_du", true), where)).ok())
          return st;
        // Implicit function theorem: du/dy = -(dg/du)^{-1} dg/dy.
        if (!ws.controls->Derivatives(ws.dgdu.data(), ws.dgdy.data(), ws.dudy.data()))
          return EvalFailure(COSTATE_NONFINITE, "singular dg/du in the control equations" + where() +
                                                ": the controls are not locally unique functions of y");
      }
      if (momentum_form_) {
        return MomentumJacobian(k, values, ws);
      }
      const double* dudy = ws.dudy.data();
      for (size_t q = 0; q < prod_pos_.size(); ++q) ws.block_d[prod_pos_[q]] += ws.dndu[prod_entry_[q]] * dudy[prod_dudy_[q]];
    }
    if (momentum_form_) {
      return MomentumJacobian(k, values, ws);
    }
    for (size_t e = 0; e < dmv_to_block_.size(); ++e) ws.block_d[dmv_to_block_[e]] += ws.dmv[e];
    for (size_t e = 0; e < dndy_to_block_.size(); ++e) ws.block_d[dndy_to_block_[e]] += ws.dndy[e];
    for (size_t e = 0; e < m_to_block_.size(); ++e) ws.block_m[m_to_block_[e]] = ws.mv[e];
    // dPsi_k/dy_k = -M/h + D/2, dPsi_k/dy_{k+1} = M/h + D/2   (method.md section 3)
    const double inv_h = 1.0 / ws.h;
    const int* left = left_to_global_.data() + static_cast<size_t>(k) * nnz_block_;
    const int* right = right_to_global_.data() + static_cast<size_t>(k) * nnz_block_;
    for (int q = 0; q < nnz_block_; ++q) {
      const double a = ws.block_m[q] * inv_h, b = 0.5 * ws.block_d[q];
      values[left[q]] = b - a;
      values[right[q]] = b + a;
    }
    const int bad = FirstNonFinite(ws.block_d.data(), nnz_block_);
    if (bad >= 0)
      return EvalFailure(COSTATE_NONFINITE, "non-finite value in equation '" + eq[block_row_[bad]] + "'" + where() +
                                            " (Jacobian, d/d " + YName(problem_, block_col_[bad]) + ")");
    return {};
  });
  if (!intervals_status.ok()) return intervals_status;

  Workspace& ws = *ws_;
  const costate_boundary_point bp = BoundaryPoint(z, z + static_cast<size_t>(intervals) * ny_, z + ParamOffset());
  struct BcBlock {
    Block block;
    costate_boundary_fn fn;
    const char* name;
    const std::vector<int>* map;
  };
  const BcBlock blocks[] = {{Block::kBcY0, model.eval_bc_y0, "eval_bc_y0", &bc_y0_to_global_},
                            {Block::kBcYN, model.eval_bc_yN, "eval_bc_yN", &bc_yN_to_global_},
                            {Block::kBcRho, model.eval_bc_rho, "eval_bc_rho", &bc_rho_to_global_}};
  for (const BcBlock& b : blocks) {
    const BlockPattern& pat = problem_.Pattern(b.block);
    if (pat.nnz() == 0) continue;
    const int rc = b.fn(&bp, ws.out.data());
    EvalStatus st = CheckPluginOutput(
        rc, ws.out.data(), pat.nnz(), b.name,
        [&](int e) {
          const std::string col = b.block == Block::kBcRho ? "rho " + problem_.ParamNames()[pat.col[e]]
                                                           : YName(problem_, pat.col[e]);
          return std::make_pair("boundary condition '" + problem_.BoundaryNames()[pat.row[e]] + "'",
                                std::string(b.name) + ", d/d " + col);
        },
        [] { return std::string(); });
    if (!st.ok()) return st;
    for (int e = 0; e < pat.nnz(); ++e) values[(*b.map)[e]] = ws.out[e];
  }
  return {};
}

// ---------------------------------------------------------------------------------------------
// Guesses and post-processing.

EvalStatus Discretisation::InitialGuess(std::vector<double>* z) {
  const int intervals = mesh_.Intervals();
  z->assign(size_, 0.0);
  Workspace& ws = *ws_;
  for (int k = 0; k <= intervals; ++k) {
    EvalStatus st = GuessAt(mesh_.Node(k), d_node_.data() + static_cast<size_t>(k) * nd_,
                            dd_node_.data() + static_cast<size_t>(k) * nd_, ws.guess.data(),
                            " at node " + std::to_string(k) + " (" + PointLabel(mesh_.Node(k)) + ")");
    if (!st.ok()) return st;
    std::copy(ws.guess.begin(), ws.guess.begin() + ny_, z->begin() + static_cast<size_t>(k) * ny_);
  }
  for (int k = 0; k < intervals && m_ > 0; ++k) {
    EvalStatus st = GuessAt(mesh_.Midpoint(k), d_mid_.data() + static_cast<size_t>(k) * nd_,
                            dd_mid_.data() + static_cast<size_t>(k) * nd_, ws.guess.data(),
                            " on interval " + std::to_string(k) + " (" + PointLabel(mesh_.Midpoint(k)) + ")");
    if (!st.ok()) return st;
    std::copy(ws.guess.begin() + ny_, ws.guess.end(), warm_u_.begin() + static_cast<size_t>(k) * m_);
  }
  return ParamGuess(z->data(), z->data() + static_cast<size_t>(intervals) * ny_, z->data() + ParamOffset());
}

EvalStatus Discretisation::EstimateCostates(std::vector<double>* z) {
  if (m_ == 0) return EvalFailure(COSTATE_NONFINITE, "the model has no controls: there are no control equations to fit costates to");
  if (static_cast<int>(z->size()) != size_)
    throw std::invalid_argument("EstimateCostates: z has " + std::to_string(z->size()) + " entries, the system " + std::to_string(size_));
  const costate_model& model = problem_.Model();
  const int intervals = mesh_.Intervals();
  const int cols = n_ * (intervals + 1);  // lambda_j at node k is column k n + j
  struct Hold {
    bool& flag;
    ~Hold() { flag = false; }
  } hold{fixed_controls_};
  fixed_controls_ = true;
  std::vector<double> f(size_), values(pattern_.nnz());
  EvalStatus st = Residual(z->data(), f.data());
  if (st.ok()) st = Jacobian(z->data(), values.data());
  if (!st.ok()) return st;

  // Rows: the costate rows of every interval (weighted by w sqrt(h_k): a quadrature of their
  // integral), the boundary conditions (w), the control equations (sqrt(h_k)), mu I.
  std::vector<int> ls_row(size_, -1);
  std::vector<double> weight(size_, 0.0);
  int rows = 0;
  for (int k = 0; k < intervals; ++k)
    for (int i = 0; i < n_; ++i) {
      ls_row[k * ny_ + i] = rows++;
      weight[k * ny_ + i] = kCostateRowWeight * std::sqrt(mesh_.Step(k));
    }
  for (int i = intervals * ny_; i < size_; ++i) {
    ls_row[i] = rows++;
    weight[i] = kCostateRowWeight;
  }
  const int g_rows = rows;
  rows += intervals * m_;
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(rows + cols);
  for (int i = 0; i < size_; ++i)
    if (ls_row[i] >= 0) rhs[ls_row[i]] = -weight[i] * f[i];
  for (int c = 0; c < ParamOffset(); ++c) {
    if (c % ny_ < n_) continue;  // a state
    const int col = (c / ny_) * n_ + c % ny_ - n_;
    for (int e = pattern_.col_ptr[c]; e < pattern_.col_ptr[c + 1]; ++e) {
      const int r = pattern_.row_index[e];
      if (ls_row[r] >= 0 && values[e] != 0.0) entries.emplace_back(ls_row[r], col, weight[r] * values[e]);
    }
  }
  Workspace& ws = *ws_;
  const BlockPattern& pgy = problem_.Pattern(Block::kDgDy);
  Eigen::MatrixXd g_lambda(m_, n_), left(m_, n_), right(m_, n_);
  for (int k = 0; k < intervals; ++k) {
    auto where = [&] { return " on interval " + std::to_string(k) + " (" + PointLabel(ws.zbar) + ")"; };
    if (!(st = PrepareInterval(k, z->data(), ws)).ok()) return st;
    int rc = model.eval_g(&ws.point, ws.g.data());
    st = CheckPluginOutput(
        rc, ws.g.data(), m_, "eval_g",
        [&](int e) { return std::make_pair("the control equation of '" + problem_.ControlNames()[e] + "'", std::string("eval_g")); },
        where);
    if (!st.ok()) return st;
    rc = model.eval_dg_dy(&ws.point, ws.dgdy.data());
    st = CheckPluginOutput(
        rc, ws.dgdy.data(), pgy.nnz(), "eval_dg_dy",
        [&](int e) { return std::make_pair("the control equation of '" + problem_.ControlNames()[pgy.row[e]] + "'", std::string("eval_dg_dy")); },
        where);
    if (!st.ok()) return st;
    g_lambda.setZero();
    for (int e = 0; e < pgy.nnz(); ++e)
      if (pgy.col[e] >= n_) g_lambda(pgy.row[e], pgy.col[e] - n_) = ws.dgdy[e];
    // The midpoint costate: (lambda_k + lambda_{k+1}) / 2, or in the momentum form
    // A(xbar)^{-T} (A_k^T lambda_k + A_{k+1}^T lambda_{k+1}) / 2 (MomentumMidpoint).
    if (momentum_form_) {
      const Eigen::MatrixXd to_left = ws.lu_abar.transpose().solve(Eigen::MatrixXd(ws.A0.transpose()));
      const Eigen::MatrixXd to_right = ws.lu_abar.transpose().solve(Eigen::MatrixXd(ws.A1.transpose()));
      left = 0.5 * g_lambda * to_left;
      right = 0.5 * g_lambda * to_right;
    } else {
      left = right = 0.5 * g_lambda;
    }
    const double w = std::sqrt(ws.h);
    for (int i = 0; i < m_; ++i) {
      const int row = g_rows + k * m_ + i;
      rhs[row] = -w * ws.g[i];
      for (int j = 0; j < n_; ++j) {
        if (left(i, j) != 0.0) entries.emplace_back(row, k * n_ + j, w * left(i, j));
        if (right(i, j) != 0.0) entries.emplace_back(row, (k + 1) * n_ + j, w * right(i, j));
      }
    }
  }
  for (int c = 0; c < cols; ++c) entries.emplace_back(rows + c, c, kCostateTikhonov);
  Eigen::SparseMatrix<double> a(rows + cols, cols);
  a.setFromTriplets(entries.begin(), entries.end());
  a.makeCompressed();
  // SuiteSparseQR: Eigen's own SparseQR took minutes and hundreds of MB on a 1000-interval lap.
  Eigen::SPQR<Eigen::SparseMatrix<double>> qr;
  qr.compute(a);
  if (qr.info() != Eigen::Success) return EvalFailure(COSTATE_NONFINITE, "the least-squares costates: the QR factorisation failed");
  const Eigen::VectorXd step = qr.solve(rhs);
  if (qr.info() != Eigen::Success || !step.allFinite())
    return EvalFailure(COSTATE_NONFINITE, "the least-squares costates are not finite");
  for (int k = 0; k <= intervals; ++k)
    for (int j = 0; j < n_; ++j) (*z)[static_cast<size_t>(k) * ny_ + n_ + j] += step[k * n_ + j];
  return {};
}

std::vector<double> Discretisation::InitialGuess() {
  std::vector<double> z;
  EvalStatus st = InitialGuess(&z);
  if (!st.ok()) throw EvalError(st.code, "initial guess of model '" + problem_.Name() + "': " + st.message);
  return z;
}

std::vector<double> Discretisation::UnknownsFrom(const Solution& solution, std::vector<std::string>* notes) {
  auto note = [&](const std::string& s) {
    if (notes) notes->push_back(s);
  };
  if (solution.state_names != problem_.StateNames()) {
    std::string have, want;
    for (const std::string& s : solution.state_names) have += (have.empty() ? "" : ", ") + s;
    for (const std::string& s : problem_.StateNames()) want += (want.empty() ? "" : ", ") + s;
    throw InputError("the solution has states (" + have + ") but model '" + problem_.Name() + "' has (" + want + ")");
  }
  if (static_cast<int>(solution.y.size()) != static_cast<int>(solution.nodes.size()) * ny_)
    throw std::invalid_argument("UnknownsFrom: the solution's y has " + std::to_string(solution.y.size()) + " values for " +
                                std::to_string(solution.nodes.size()) + " nodes");
  bool same_nodes = static_cast<int>(solution.nodes.size()) == mesh_.NumNodes();
  const double scale = std::max(std::fabs(mesh_.Begin()), std::fabs(mesh_.End()));
  for (int k = 0; same_nodes && k < mesh_.NumNodes(); ++k)
    same_nodes = std::fabs(solution.nodes[k] - mesh_.Node(k)) <= 1e-14 * scale;
  Solution local;
  const Solution* s = &solution;
  if (!same_nodes) {
    local = solution.InterpolateOnto(mesh_);
    s = &local;
    note("interpolated the guess from " + std::to_string(solution.Intervals()) + " to " +
         std::to_string(mesh_.Intervals()) + " intervals");
  }
  std::vector<double> z(size_, 0.0);
  std::copy(s->y.begin(), s->y.end(), z.begin());

  // Controls by name; unknown ones (NaN) start from the model's guess in SolveControls.
  const int intervals = mesh_.Intervals();
  std::vector<double> warm(static_cast<size_t>(intervals) * m_, kNaN);
  if (static_cast<int>(s->u_midpoints.size()) == intervals * s->NumControls()) {
    for (int i = 0; i < m_; ++i) {
      const auto it = std::find(s->control_names.begin(), s->control_names.end(), problem_.ControlNames()[i]);
      if (it == s->control_names.end()) {
        note("control '" + problem_.ControlNames()[i] + "' starts from the model's guess");
        continue;
      }
      const int src = static_cast<int>(it - s->control_names.begin());
      for (int k = 0; k < intervals; ++k) warm[static_cast<size_t>(k) * m_ + i] = s->u_midpoints[static_cast<size_t>(k) * s->NumControls() + src];
    }
  }
  warm_u_ = warm;

  if (r_ > 0) {
    if (static_cast<int>(s->rho.size()) == r_ && s->param_names == problem_.ParamNames()) {
      std::copy(s->rho.begin(), s->rho.end(), z.begin() + ParamOffset());
    } else {
      EvalStatus st = ParamGuess(z.data(), z.data() + static_cast<size_t>(intervals) * ny_, z.data() + ParamOffset());
      if (!st.ok()) throw EvalError(st.code, "guess of the boundary parameters: " + st.message);
      note("boundary parameters guessed from the ends of the solution (eval_param_guess)");
    }
  }
  return z;
}

EvalStatus Discretisation::MidpointCostates(const double* z, std::vector<double>* lambda) {
  const int intervals = mesh_.Intervals();
  lambda->assign(static_cast<size_t>(intervals) * n_, 0.0);
  Workspace& ws = *ws_;
  for (int k = 0; k < intervals; ++k) {
    EvalStatus st = PrepareInterval(k, z, ws);
    if (!st.ok()) return st;
    std::copy(ws.ybar.begin() + n_, ws.ybar.end(), lambda->begin() + static_cast<size_t>(k) * n_);
  }
  return {};
}

EvalStatus Discretisation::Controls(const double* z, std::vector<double>* u) {
  const int intervals = mesh_.Intervals();
  u->assign(static_cast<size_t>(intervals) * m_, 0.0);
  Workspace& ws = *ws_;
  for (int k = 0; k < intervals && m_ > 0; ++k) {
    EvalStatus st = PrepareInterval(k, z, ws);
    if (!st.ok()) return st;
    std::copy(ws.u.begin(), ws.u.end(), u->begin() + static_cast<size_t>(k) * m_);
  }
  return {};
}

std::string Discretisation::RootDefect(const double* z) {
  const MinimumPrincipleCheck minimum = CheckMinimumPrinciple(z);
  if (!minimum.ok) return minimum.message;
  ObjectiveValue objective;
  const EvalStatus st = Objective(z, &objective);
  if (!st.ok()) return "the objective cannot be evaluated at this root (" + st.message + "): it lies outside the domain of a barrier or a function of the model";
  return {};
}

MinimumPrincipleCheck Discretisation::CheckMinimumPrinciple(const double* z) {
  MinimumPrincipleCheck check;
  if (m_ == 0) return check;
  const int intervals = mesh_.Intervals();
  Workspace& ws = *ws_;
  record_curvature_ = true;
  for (int k = 0; k < intervals; ++k) {
    EvalStatus st = PrepareInterval(k, z, ws);
    if (!st.ok()) {
      record_curvature_ = false;
      check.ok = false;
      check.message = st.message;
      return check;
    }
  }
  record_curvature_ = false;
  check.min_eigenvalue = kNaN;  // NaN (dg/du not evaluable) counts as the smallest
  for (int k = 0; k < intervals; ++k) {
    const double c = curvature_[k];
    if (!(c > 0.0) || sample_below_[k]) check.violating.push_back(k);
    if (check.interval < 0 || (!std::isnan(check.min_eigenvalue) && !(c >= check.min_eigenvalue))) {
      check.min_eigenvalue = c;
      check.interval = k;
    }
  }
  check.z = mesh_.Midpoint(check.interval);
  check.control = problem_.ControlNames()[curvature_control_[check.interval]];
  check.ok = check.violating.empty();
  if (!check.ok) {
    // The intervals as ranges ("3-17, 40"), the control of the first one, and which test failed.
    std::string ranges;
    const std::vector<int>& v = check.violating;
    for (size_t i = 0; i < v.size();) {
      size_t j = i;
      while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
      if (!ranges.empty()) ranges += ", ";
      ranges += std::to_string(v[i]) + (j > i ? "-" + std::to_string(v[j]) : "");
      if (ranges.size() > 200 && j + 1 < v.size()) {
        ranges += ", ...";
        break;
      }
      i = j + 1;
    }
    const int first = v.front();
    const std::string control = problem_.ControlNames()[curvature_control_[first]];
    const std::string why = sample_below_[first]
                                ? "a lower H elsewhere on the period of angle control '" + control + "'"
                                : "d2H/du2 not positive definite (smallest eigenvalue " + ShortNumber(curvature_[first]) +
                                      ", mostly control '" + control + "')";
    check.message = "the minimum principle fails on " + std::to_string(v.size()) + " of " + std::to_string(intervals) +
                    " intervals (" + ranges + "): the controls make H stationary but not minimal there; first at interval " +
                    std::to_string(first) + " (" + PointLabel(mesh_.Midpoint(first)) + "): " + why;
  }
  return check;
}

EvalStatus Discretisation::Objective(const double* z, ObjectiveValue* out) {
  *out = ObjectiveValue();
  const costate_model& model = problem_.Model();
  Workspace& ws = *ws_;
  const int intervals = mesh_.Intervals();
  double parts[2];
  for (int k = 0; k < intervals; ++k) {
    EvalStatus st = PrepareInterval(k, z, ws);
    if (!st.ok()) return st;
    const int rc = model.eval_lagrange(&ws.point, parts);
    st = CheckPluginOutput(
        rc, parts, 2, "eval_lagrange",
        [](int e) { return std::make_pair(std::string(e == 0 ? "the integrand" : "the penalty part of the integrand"), std::string()); },
        [&] { return " on interval " + std::to_string(k) + " (" + PointLabel(ws.zbar) + ")"; });
    if (!st.ok()) return st;
    // Midpoint quadrature, consistent with the discretisation (method.md section 3).
    out->integral += ws.h * parts[0];
    out->penalty += ws.h * parts[1];
  }
  const costate_boundary_point bp = BoundaryPoint(z, z + static_cast<size_t>(intervals) * ny_, z + ParamOffset());
  const int rc = model.eval_endpoint(&bp, parts);
  EvalStatus st = CheckPluginOutput(
      rc, parts, 2, "eval_endpoint",
      [](int e) { return std::make_pair(std::string(e == 0 ? "the initial penalty q_i" : "the final penalty q_f"), std::string()); },
      [] { return std::string(); });
  if (!st.ok()) return st;
  out->initial = parts[0];
  out->final_value = parts[1];
  out->total = out->initial + out->final_value + out->integral;
  return {};
}

EvalStatus Discretisation::Sensitivity(const double* z, std::vector<double>* dj_dc) {
  dj_dc->assign(nc_, 0.0);
  if (nc_ == 0) return {};
  const costate_model& model = problem_.Model();
  Workspace& ws = *ws_;
  const int intervals = mesh_.Intervals();
  auto namer = [&](int e) { return std::make_pair("the sensitivity to '" + problem_.Constants()[e].name + "'", std::string()); };
  for (int k = 0; k < intervals; ++k) {
    EvalStatus st = PrepareInterval(k, z, ws);
    if (!st.ok()) return st;
    ws.point.v = ws.delta.data();  // y' on the interval
    const int rc = model.eval_dH_dc(&ws.point, ws.out.data());
    ws.point.v = nullptr;
    st = CheckPluginOutput(rc, ws.out.data(), nc_, "eval_dH_dc", namer,
                     [&] { return " on interval " + std::to_string(k) + " (" + PointLabel(ws.zbar) + ")"; });
    if (!st.ok()) return st;
    for (int j = 0; j < nc_; ++j) (*dj_dc)[j] += ws.h * ws.out[j];
  }
  const costate_boundary_point bp = BoundaryPoint(z, z + static_cast<size_t>(intervals) * ny_, z + ParamOffset());
  const int rc = model.eval_dq_dc(&bp, ws.out.data());
  EvalStatus st = CheckPluginOutput(rc, ws.out.data(), nc_, "eval_dq_dc", namer, [] { return std::string(" at the boundary"); });
  if (!st.ok()) return st;
  for (int j = 0; j < nc_; ++j) (*dj_dc)[j] += ws.out[j];
  // The domain's end moves the mesh, which dH/dc does not see: no value rather than a wrong one.
  if (problem_.DomainConstant() >= 0) (*dj_dc)[problem_.DomainConstant()] = kNaN;
  return {};
}

MassMatrixCheck Discretisation::CheckMassMatrix(const double* z) {
  MassMatrixCheck result;
  const costate_model& model = problem_.Model();
  const BlockPattern& pa = problem_.Pattern(Block::kA);
  Workspace& ws = *ws_;
  const std::vector<std::string>& eq = problem_.EquationNames();
  Eigen::MatrixXd a(n_, n_);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(n_, n_);
  for (int k = 0; k <= mesh_.Intervals(); ++k) {
    const std::string where = " at node " + std::to_string(k) + " (" + PointLabel(mesh_.Node(k)) + ")";
    costate_point p{};
    p.z = mesh_.Node(k);
    p.y = z + static_cast<size_t>(k) * ny_;
    p.u = ws.zeros_u.data();  // A(x, z) does not depend on u; a valid buffer all the same
    p.c = constants_.data();
    p.d = d_node_.data() + static_cast<size_t>(k) * nd_;
    p.dd = dd_node_.data() + static_cast<size_t>(k) * nd_;
    const int rc = model.eval_A(&p, ws.out.data());
    EvalStatus st = CheckPluginOutput(
        rc, ws.out.data(), pa.nnz(), "eval_A",
        [&](int e) { return std::make_pair("the mass matrix A, row '" + eq[n_ + pa.row[e]] + "'", std::string()); },
        [&] { return where; });
    if (!st.ok()) {
      if (result.ok) {
        result.ok = false;
        result.node = k;
        result.message = st.message;
      }
      ++result.singular_nodes;
      continue;
    }
    a.setZero();
    for (int e = 0; e < pa.nnz(); ++e) a(pa.row[e], pa.col[e]) = ws.out[e];
    // A full-pivoting LU is cheap and rank-revealing enough to clear the usual case; only nodes
    // it flags get the SVD, which decides and names the dependent rows (N + 1 SVDs of a model
    // with hundreds of states would take seconds).
    const double tol = 1e-12;
    lu.compute(a);
    const Eigen::VectorXd pivots = lu.matrixLU().diagonal().cwiseAbs();
    const double pivot_ratio = pivots.maxCoeff() > 0.0 ? pivots.minCoeff() / pivots.maxCoeff() : 0.0;
    if (pivot_ratio > 1e3 * tol) {
      result.min_reciprocal_condition = std::min(result.min_reciprocal_condition, pivot_ratio);
      continue;
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::VectorXd& sigma = svd.singularValues();
    const double smax = sigma(0), smin = sigma(n_ - 1);
    const double rcond = smax > 0.0 ? smin / smax : 0.0;
    result.min_reciprocal_condition = std::min(result.min_reciprocal_condition, rcond);
    if (rcond > tol) continue;
    ++result.singular_nodes;
    if (!result.ok) continue;
    // The left null vectors name the dependent state equations (rows of A), the right ones the
    // states whose derivatives the equations do not determine.
    result.ok = false;
    result.node = k;
    int rank = 0;
    for (int i = 0; i < n_; ++i)
      if (smax > 0.0 && sigma(i) > tol * smax) ++rank;
    std::vector<char> row_used(n_, 0), col_used(n_, 0);
    for (int c = rank; c < n_; ++c) {
      for (int i = 0; i < n_; ++i) {
        if (std::fabs(svd.matrixU()(i, c)) > 1e-8) row_used[i] = 1;
        if (std::fabs(svd.matrixV()(i, c)) > 1e-8) col_used[i] = 1;
      }
    }
    std::string rows, cols;
    for (int i = 0; i < n_; ++i) {
      if (row_used[i]) {
        result.dependent_equations.push_back(eq[n_ + i]);
        rows += (rows.empty() ? "'" : ", '") + eq[n_ + i] + "'";
      }
      if (col_used[i]) {
        result.dependent_states.push_back(problem_.StateNames()[i]);
        cols += (cols.empty() ? "" : ", ") + problem_.StateNames()[i];
      }
    }
    result.message = "the mass matrix A is singular" + where + ": rank " + std::to_string(rank) + " of " +
                     std::to_string(n_) + "; dependent rows " + rows + " (states involved: " + cols + ")";
  }
  if (!result.ok && result.singular_nodes > 1)
    result.message += "; " + std::to_string(result.singular_nodes) + " of " + std::to_string(mesh_.NumNodes()) +
                      " nodes fail";
  return result;
}

EvalStatus Discretisation::MakeSolution(const double* z, Solution* out) {
  Solution s = Solution::Empty(problem_, mesh_.Nodes());
  s.y.assign(z, z + ParamOffset());
  s.rho.assign(z + ParamOffset(), z + size_);
  EvalStatus st = Controls(z, &s.u_midpoints);
  // The last iterate of a failed solve must still be written (states and costates): controls that
  // cannot be solved there are NaN, and the status says why.
  if (!st.ok()) s.u_midpoints.assign(static_cast<size_t>(mesh_.Intervals()) * m_, kNaN);
  s.ComputeNodeControls();
  *out = std::move(s);
  return st;
}

}  // namespace costate
