// The direct transcription NLP (direct_transcription.hpp): values, first and second derivatives
// from the plugin, no Ipopt. Derivations are in the header comment; method.md sections 2, 3 and 7.
#include "costate/ipopt/direct_transcription.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <unordered_map>

#include "costate/did_you_mean.hpp"
#include "costate/errors.hpp"
#include "costate/mesh_data.hpp"
#include "costate/plugin_output.hpp"

namespace costate {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// CheckPluginOutput with the entry named by its index in the evaluator's output.
template <class Where>
EvalStatus Check(int rc, const double* out, int count, const char* fn, const Where& where) {
  return CheckPluginOutput(
      rc, out, count, fn, [&](int e) { return std::make_pair(std::string(fn) + " (entry " + std::to_string(e) + ")", std::string()); },
      where);
}

// A dense mask turned into a list of (row, col) pairs in column-major order.
std::vector<std::pair<int, int>> MaskToList(const std::vector<char>& mask, int rows, int cols) {
  std::vector<std::pair<int, int>> list;
  for (int c = 0; c < cols; ++c)
    for (int r = 0; r < rows; ++r)
      if (mask[static_cast<size_t>(c) * rows + r]) list.emplace_back(r, c);
  return list;
}

// Index of a global lower-triangle entry, assigned on first use.
class TripletIndex {
 public:
  int Get(int row, int col) {
    if (row < col) std::swap(row, col);
    const long long key = static_cast<long long>(row) * (1LL << 31) + col;
    auto it = index_.find(key);
    if (it != index_.end()) return it->second;
    const int id = static_cast<int>(rows_.size());
    index_.emplace(key, id);
    rows_.push_back(row);
    cols_.push_back(col);
    return id;
  }
  std::vector<int> rows_, cols_;

 private:
  std::unordered_map<long long, int> index_;
};

// Finite-difference steps (the endpoint costs and boundary maps have no second derivatives in the
// ABI): central first differences with h ~ eps^(1/3), second differences with h ~ eps^(1/4),
// relative to max(1, |x|). Exact (up to rounding) for the linear and quadratic costs of the
// examples; about 1e-8 relative otherwise.
double StepFirst(double x) { return 6e-6 * std::max(1.0, std::fabs(x)); }
double StepSecond(double x) { return 1.2e-4 * std::max(1.0, std::fabs(x)); }

}  // namespace

const char* ToString(DirectHessian h) { return h == DirectHessian::kExact ? "exact" : "limited-memory"; }
const char* ToString(DirectControlBounds b) { return b == DirectControlBounds::kPenalised ? "penalised" : "inequality"; }
const char* ToString(CostateRecovery c) {
  return c == CostateRecovery::kMidpointAverage ? "midpoint-average" : "interpolation";
}

// Buffers of one interval evaluation.
struct DirectTranscription::IntervalPoint {
  std::vector<double> y, v, u;
  costate_point p{};
  double h = 0.0, zbar = 0.0;
};

DirectTranscription::DirectTranscription(Problem problem, Mesh mesh, DataTables data, std::vector<double> constants,
                                         DirectControlBounds control_bounds, double bound_margin)
    : problem_(std::move(problem)),
      mesh_(std::move(mesh)),
      data_(std::move(data)),
      constants_(std::move(constants)),
      bounds_mode_(control_bounds),
      bound_margin_(bound_margin) {
  n_ = problem_.NumStates();
  m_ = problem_.NumControls();
  r_ = problem_.NumParams();
  nd_ = problem_.NumData();
  if (constants_.empty()) constants_ = problem_.DefaultConstants();
  if (static_cast<int>(constants_.size()) != problem_.NumConstants())
    throw std::invalid_argument("DirectTranscription: expected " + std::to_string(problem_.NumConstants()) +
                                " constants, got " + std::to_string(constants_.size()));
  if (!(bound_margin_ >= 0.0 && bound_margin_ < 0.5))
    throw std::invalid_argument("DirectTranscription: bound_margin must be in [0, 0.5)");
  const costate_model& model = problem_.Model();
  if (!model.eval_W || !model.eval_S_xx || !model.eval_lagrange || !model.eval_endpoint)
    throw PluginError("plugin of model '" + problem_.Name() + "' lacks eval_W/eval_S_xx/eval_lagrange/eval_endpoint");

  // The same checks and data values as the Discretisation (plugin/mesh_data.hpp).
  const int intervals = mesh_.Intervals();
  CheckMeshAndTables(problem_, mesh_, constants_, data_);
  MeshData values = EvaluateMeshData(problem_, mesh_, data_);
  d_node_ = std::move(values.d_node);
  dd_node_ = std::move(values.dd_node);
  d_mid_ = std::move(values.d_mid);
  dd_mid_ = std::move(values.dd_mid);

  zeros_y_.assign(2 * n_, 0.0);
  zeros_u_.assign(std::max(m_, 1), 0.0);
  size_t biggest = static_cast<size_t>(std::max({2 * n_ + r_, 2, problem_.NumConstants(), 4 * n_ * n_ + 2 * m_}));
  for (Block b : {Block::kM, Block::kDMvDy, Block::kDnDy, Block::kDnDu, Block::kDgDy, Block::kDgDu, Block::kA,
                  Block::kBcY0, Block::kBcYN, Block::kBcRho})
    biggest = std::max(biggest, static_cast<size_t>(problem_.Pattern(b).nnz()));
  biggest = std::max({biggest, static_cast<size_t>(model.W.nnz), static_cast<size_t>(model.S_xx.nnz)});
  buf_.assign(biggest, 0.0);

  // kInequality: the control-bound penalties off (their epsilon 0: both families of method.md
  // section 5 then vanish identically inside the bounds).
  if (bounds_mode_ == DirectControlBounds::kInequality) {
    std::vector<double> bounds(2 * std::max(m_, 1));
    costate_point p{};
    p.z = mesh_.Midpoint(0);
    p.y = zeros_y_.data();
    p.u = zeros_u_.data();
    p.c = constants_.data();
    p.d = d_mid_.data();
    p.dd = dd_mid_.data();
    if (m_ > 0 && model.eval_u_bounds && model.eval_u_bounds(&p, bounds.data()) == 0) {
      for (int j = 0; j < m_; ++j) {
        if (!std::isfinite(bounds[j]) && !std::isfinite(bounds[m_ + j])) continue;
        const std::string name = problem_.ControlNames()[j] + "_epsilon";
        const int c = problem_.FindConstant(name);
        if (c < 0)
          throw InputError("control bounds as inequalities: control '" + problem_.ControlNames()[j] +
                           "' is bounded but has no penalty constant '" + name + "' to switch off");
        constants_[c] = 0.0;
      }
    }
  }

  const int nodes = mesh_.NumNodes();
  num_vars_ = n_ * nodes + m_ * intervals + r_;
  DetectBoundaryStructure();
  num_cons_ = n_ * intervals + 2 * n_ + static_cast<int>(fixed_rows_.size());
  BuildPatterns();
}

std::string DirectTranscription::PointLabel(double z) const {
  return (problem_.FreeFinal() ? "normalised " : "") + problem_.Independent() + " = " + ShortNumber(z);
}

std::string DirectTranscription::VariableName(int i) const {
  const int nodes = mesh_.NumNodes();
  if (i < 0 || i >= num_vars_) return "variable " + std::to_string(i);
  if (i < n_ * nodes)
    return problem_.StateNames()[i % n_] + " at node " + std::to_string(i / n_) + " (" + PointLabel(mesh_.Node(i / n_)) + ")";
  if (i < ParamOffset()) {
    const int j = i - n_ * nodes, k = j / m_;
    return problem_.ControlNames()[j % m_] + " on interval " + std::to_string(k) + " (" + PointLabel(mesh_.Midpoint(k)) + ")";
  }
  return "rho " + problem_.ParamNames()[i - ParamOffset()];
}

std::string DirectTranscription::ConstraintName(int i) const {
  if (i < 0 || i >= num_cons_) return "constraint " + std::to_string(i);
  if (i < BoundaryRow()) {
    const int k = i / n_;
    return problem_.EquationNames()[n_ + i % n_] + ", interval " + std::to_string(k) + " (" + PointLabel(mesh_.Midpoint(k)) + ")";
  }
  const int b = i - BoundaryRow();
  const int row = b < 2 * n_ ? b : 2 * n_ + fixed_rows_[b - 2 * n_];
  return "boundary condition '" + problem_.BoundaryNames()[row] + "'";
}

// Which rows of eval_bc beyond the first 2n are constraints of the NLP: those of a boundary
// parameter fixed by its switch (sw (rho - value) + (1 - sw) transversality with sw = 1). They
// are recognised numerically: no dependence on the costates at a point with non-zero costates.
// The transversality rows (which do depend on them) are replaced by the NLP's own optimality.
// Also decides whether the boundary maps are affine in rho (else the Hessian takes their second
// derivatives by finite differences).
void DirectTranscription::DetectBoundaryStructure() {
  fixed_rows_.clear();
  nonlinear_maps_ = false;
  if (r_ == 0) return;
  const costate_model& model = problem_.Model();
  const int nb = 2 * n_ + r_;
  std::vector<double> y0(2 * n_), yN(2 * n_), rho(r_), rho2(r_);
  for (int i = 0; i < n_; ++i) {
    y0[i] = 0.37 + 0.11 * i;
    yN[i] = 0.61 - 0.07 * i;
    y0[n_ + i] = 1.0 + 0.13 * i;
    yN[n_ + i] = -0.9 + 0.17 * i;
  }
  for (int j = 0; j < r_; ++j) {
    rho[j] = 0.29 + 0.05 * j;
    rho2[j] = -0.43 + 0.09 * j;
  }
  costate_boundary_point bp{};
  bp.y0 = y0.data();
  bp.yN = yN.data();
  bp.rho = rho.data();
  bp.c = constants_.data();
  bp.d0 = d_node_.data();
  bp.dN = d_node_.data() + static_cast<size_t>(mesh_.Intervals()) * nd_;
  const BlockPattern& p0 = problem_.Pattern(Block::kBcY0);
  const BlockPattern& pN = problem_.Pattern(Block::kBcYN);
  const BlockPattern& pr = problem_.Pattern(Block::kBcRho);
  std::vector<double> v0(p0.nnz()), vN(pN.nnz()), vr(pr.nnz()), vr2(pr.nnz());
  const bool ok = model.eval_bc_y0(&bp, v0.data()) == 0 && model.eval_bc_yN(&bp, vN.data()) == 0 &&
                  model.eval_bc_rho(&bp, vr.data()) == 0;
  std::vector<char> depends_on_lambda(nb, 0), depends_on_rho(nb, 0);
  if (!ok) {
    // Cannot tell: treat every extra row as a transversality row (a free parameter), and take
    // second derivatives of the maps by differences.
    nonlinear_maps_ = true;
    return;
  }
  for (int e = 0; e < p0.nnz(); ++e)
    if (p0.col[e] >= n_ && v0[e] != 0.0) depends_on_lambda[p0.row[e]] = 1;
  for (int e = 0; e < pN.nnz(); ++e)
    if (pN.col[e] >= n_ && vN[e] != 0.0) depends_on_lambda[pN.row[e]] = 1;
  for (int e = 0; e < pr.nnz(); ++e)
    if (vr[e] != 0.0) depends_on_rho[pr.row[e]] = 1;
  for (int j = 0; j < r_; ++j)
    if (!depends_on_lambda[2 * n_ + j] && depends_on_rho[2 * n_ + j]) fixed_rows_.push_back(j);

  bp.rho = rho2.data();
  if (model.eval_bc_rho(&bp, vr2.data()) != 0) {
    nonlinear_maps_ = true;
    return;
  }
  std::vector<char> used(nb, 0);
  for (int i = 0; i < 2 * n_; ++i) used[i] = 1;
  for (int j : fixed_rows_) used[2 * n_ + j] = 1;
  for (int e = 0; e < pr.nnz(); ++e)
    if (used[pr.row[e]] && std::fabs(vr[e] - vr2[e]) > 1e-14 * (1.0 + std::fabs(vr[e]))) nonlinear_maps_ = true;
}

void DirectTranscription::BuildPatterns() {
  const int intervals = mesh_.Intervals();
  const costate_model& model = problem_.Model();
  const BlockPattern& pdmv = problem_.Pattern(Block::kDMvDy);
  const BlockPattern& pdndy = problem_.Pattern(Block::kDnDy);
  const BlockPattern& pdndu = problem_.Pattern(Block::kDnDu);
  const BlockPattern& pdgdy = problem_.Pattern(Block::kDgDy);
  const BlockPattern& pdgdu = problem_.Pattern(Block::kDgDu);
  const BlockPattern& pa = problem_.Pattern(Block::kA);

  // ---- constraint Jacobian: interval rows c_k against x_k, x_{k+1} (the same local pattern
  // P = rows n..2n-1 of d(Mv)/dy and dn/dy in the x columns, union A) and u_k.
  std::vector<char> mask(static_cast<size_t>(n_) * n_, 0);
  for (int e = 0; e < pdmv.nnz(); ++e)
    if (pdmv.row[e] >= n_ && pdmv.col[e] < n_) mask[static_cast<size_t>(pdmv.col[e]) * n_ + pdmv.row[e] - n_] = 1;
  for (int e = 0; e < pdndy.nnz(); ++e)
    if (pdndy.row[e] >= n_ && pdndy.col[e] < n_) mask[static_cast<size_t>(pdndy.col[e]) * n_ + pdndy.row[e] - n_] = 1;
  for (int e = 0; e < pa.nnz(); ++e) mask[static_cast<size_t>(pa.col[e]) * n_ + pa.row[e]] = 1;
  pc_x_ = MaskToList(mask, n_, n_);
  std::vector<char> mask_u(static_cast<size_t>(n_) * std::max(m_, 1), 0);
  for (int e = 0; e < pdndu.nnz(); ++e)
    if (pdndu.row[e] >= n_) mask_u[static_cast<size_t>(pdndu.col[e]) * n_ + pdndu.row[e] - n_] = 1;
  pc_u_ = MaskToList(mask_u, n_, m_);
  jac_interval_nnz_ = 2 * static_cast<int>(pc_x_.size()) + static_cast<int>(pc_u_.size());
  jac_row_.clear();
  jac_col_.clear();
  jac_row_.reserve(static_cast<size_t>(jac_interval_nnz_) * intervals + 4 * n_ + 2 * r_);
  for (int k = 0; k < intervals; ++k) {
    for (const auto& e : pc_x_) {
      jac_row_.push_back(IntervalRow(k) + e.first);
      jac_col_.push_back(StateOffset(k) + e.second);
    }
    for (const auto& e : pc_x_) {
      jac_row_.push_back(IntervalRow(k) + e.first);
      jac_col_.push_back(StateOffset(k + 1) + e.second);
    }
    for (const auto& e : pc_u_) {
      jac_row_.push_back(IntervalRow(k) + e.first);
      jac_col_.push_back(ControlOffset(k) + e.second);
    }
  }
  // Boundary rows: bc row -> NLP row (or -1 when the row is not a constraint of the NLP).
  std::vector<int> bc_to_row(2 * n_ + r_, -1);
  for (int i = 0; i < 2 * n_; ++i) bc_to_row[i] = BoundaryRow() + i;
  for (size_t j = 0; j < fixed_rows_.size(); ++j) bc_to_row[2 * n_ + fixed_rows_[j]] = BoundaryRow() + 2 * n_ + static_cast<int>(j);
  auto add_bc = [&](const BlockPattern& p, bool x_only, int col_offset, std::vector<int>* pos) {
    pos->assign(p.nnz(), -1);
    for (int e = 0; e < p.nnz(); ++e) {
      if (bc_to_row[p.row[e]] < 0 || (x_only && p.col[e] >= n_)) continue;
      (*pos)[e] = static_cast<int>(jac_row_.size());
      jac_row_.push_back(bc_to_row[p.row[e]]);
      jac_col_.push_back(col_offset + p.col[e]);
    }
  };
  add_bc(problem_.Pattern(Block::kBcY0), true, StateOffset(0), &bc_y0_pos_);
  add_bc(problem_.Pattern(Block::kBcYN), true, StateOffset(intervals), &bc_yN_pos_);
  add_bc(problem_.Pattern(Block::kBcRho), false, ParamOffset(), &bc_rho_pos_);

  // ---- Hessian of the Lagrangian (lower triangle). Local x-x pattern: d grad_x H/dx (the x-x
  // block of dn/dy), S_xx, W and W^T; u-x: dg/dy in the x columns and (dn/du)^T; u-u: dg/du.
  std::vector<char> hxx(static_cast<size_t>(n_) * n_, 0);
  auto mark_sym = [&](int r, int c) {
    hxx[static_cast<size_t>(c) * n_ + r] = 1;
    hxx[static_cast<size_t>(r) * n_ + c] = 1;
  };
  for (int e = 0; e < pdndy.nnz(); ++e)
    if (pdndy.row[e] < n_ && pdndy.col[e] < n_) mark_sym(pdndy.row[e], pdndy.col[e]);
  for (int e = 0; e < model.S_xx.nnz; ++e) mark_sym(model.S_xx.row[e], model.S_xx.col[e]);
  for (int e = 0; e < model.W.nnz; ++e) mark_sym(model.W.row[e], model.W.col[e]);
  ph_xx_off_ = MaskToList(hxx, n_, n_);
  ph_xx_diag_.clear();
  for (const auto& e : ph_xx_off_)
    if (e.first >= e.second) ph_xx_diag_.push_back(e);
  std::vector<char> hux(static_cast<size_t>(std::max(m_, 1)) * n_, 0);
  for (int e = 0; e < pdgdy.nnz(); ++e)
    if (pdgdy.col[e] < n_) hux[static_cast<size_t>(pdgdy.col[e]) * m_ + pdgdy.row[e]] = 1;
  for (int e = 0; e < pdndu.nnz(); ++e)
    if (pdndu.row[e] < n_) hux[static_cast<size_t>(pdndu.row[e]) * m_ + pdndu.col[e]] = 1;
  ph_ux_ = MaskToList(hux, m_, n_);
  std::vector<char> huu(static_cast<size_t>(std::max(m_, 1)) * std::max(m_, 1), 0);
  for (int e = 0; e < pdgdu.nnz(); ++e) {
    const int a = std::max(pdgdu.row[e], pdgdu.col[e]), b = std::min(pdgdu.row[e], pdgdu.col[e]);
    huu[static_cast<size_t>(b) * m_ + a] = 1;
  }
  ph_uu_ = MaskToList(huu, m_, m_);

  TripletIndex index;
  hess_interval_count_ = 2 * static_cast<int>(ph_xx_diag_.size()) + static_cast<int>(ph_xx_off_.size()) +
                         2 * static_cast<int>(ph_ux_.size()) + static_cast<int>(ph_uu_.size());
  hess_interval_pos_.clear();
  hess_interval_pos_.reserve(static_cast<size_t>(hess_interval_count_) * intervals);
  for (int k = 0; k < intervals; ++k) {
    const int xk = StateOffset(k), xk1 = StateOffset(k + 1), uk = ControlOffset(k);
    for (const auto& e : ph_xx_diag_) hess_interval_pos_.push_back(index.Get(xk + e.first, xk + e.second));
    for (const auto& e : ph_xx_diag_) hess_interval_pos_.push_back(index.Get(xk1 + e.first, xk1 + e.second));
    for (const auto& e : ph_xx_off_) hess_interval_pos_.push_back(index.Get(xk1 + e.first, xk + e.second));
    for (const auto& e : ph_ux_) hess_interval_pos_.push_back(index.Get(uk + e.first, xk + e.second));
    for (const auto& e : ph_ux_) hess_interval_pos_.push_back(index.Get(uk + e.first, xk1 + e.second));
    for (const auto& e : ph_uu_) hess_interval_pos_.push_back(index.Get(uk + e.first, uk + e.second));
  }
  // Endpoint costs (dense: their pattern is not in the ABI) and, for non-affine maps, rho-rho.
  hess_x0_pos_.clear();
  hess_xN_pos_.clear();
  hess_rho_pos_.clear();
  for (int i = 0; i < n_; ++i)
    for (int j = 0; j <= i; ++j) {
      hess_x0_pos_.push_back(index.Get(StateOffset(0) + i, StateOffset(0) + j));
      hess_xN_pos_.push_back(index.Get(StateOffset(intervals) + i, StateOffset(intervals) + j));
    }
  if (nonlinear_maps_)
    for (int i = 0; i < r_; ++i)
      for (int j = 0; j <= i; ++j) hess_rho_pos_.push_back(index.Get(ParamOffset() + i, ParamOffset() + j));
  hess_row_ = std::move(index.rows_);
  hess_col_ = std::move(index.cols_);
}

// ---------------------------------------------------------------------------------------------
// Evaluation helpers.

EvalStatus DirectTranscription::Prepare(int k, const double* w, const double* lambda, IntervalPoint& ip) {
  ip.y.resize(2 * n_);
  ip.v.assign(2 * n_, 0.0);
  ip.u.resize(std::max(m_, 1));
  ip.h = mesh_.Step(k);
  ip.zbar = mesh_.Midpoint(k);
  const double* xk = w + StateOffset(k);
  const double* xk1 = w + StateOffset(k + 1);
  for (int i = 0; i < n_; ++i) {
    ip.y[i] = 0.5 * (xk[i] + xk1[i]);
    ip.v[i] = (xk1[i] - xk[i]) / ip.h;
    ip.y[n_ + i] = lambda ? lambda[i] : 0.0;
  }
  for (int j = 0; j < m_; ++j) ip.u[j] = w[ControlOffset(k) + j];
  ip.p = costate_point{};
  ip.p.z = ip.zbar;
  ip.p.y = ip.y.data();
  ip.p.u = ip.u.data();
  ip.p.c = constants_.data();
  ip.p.d = d_mid_.data() + static_cast<size_t>(k) * nd_;
  ip.p.dd = dd_mid_.data() + static_cast<size_t>(k) * nd_;
  ip.p.v = ip.v.data();
  return {};
}

costate_boundary_point DirectTranscription::BoundaryPoint(const double* w) {
  // y0 = (x_0, 0), yN = (x_N, 0): the rows used here do not depend on the costates.
  bp_y0_.assign(2 * n_, 0.0);
  bp_yN_.assign(2 * n_, 0.0);
  std::copy(w + StateOffset(0), w + StateOffset(0) + n_, bp_y0_.begin());
  std::copy(w + StateOffset(mesh_.Intervals()), w + StateOffset(mesh_.Intervals()) + n_, bp_yN_.begin());
  costate_boundary_point bp{};
  bp.y0 = bp_y0_.data();
  bp.yN = bp_yN_.data();
  bp.rho = w + ParamOffset();
  bp.c = constants_.data();
  bp.d0 = d_node_.data();
  bp.dN = d_node_.data() + static_cast<size_t>(mesh_.Intervals()) * nd_;
  return bp;
}

EvalStatus DirectTranscription::EndpointCosts(const double* x0, const double* xN, const double* rho, double* q) {
  std::vector<double> y0(2 * n_, 0.0), yN(2 * n_, 0.0);
  std::copy(x0, x0 + n_, y0.begin());
  std::copy(xN, xN + n_, yN.begin());
  costate_boundary_point bp{};
  bp.y0 = y0.data();
  bp.yN = yN.data();
  bp.rho = rho;
  bp.c = constants_.data();
  bp.d0 = d_node_.data();
  bp.dN = d_node_.data() + static_cast<size_t>(mesh_.Intervals()) * nd_;
  return Check(problem_.Model().eval_endpoint(&bp, q), q, 2, "eval_endpoint", [] { return std::string(" at the ends"); });
}

// grad q_i(x_0), grad q_f(x_N) by central differences (the ABI has the values only).
EvalStatus DirectTranscription::EndpointGradient(const double* w, double* g0, double* gN) {
  const int N = mesh_.Intervals();
  std::vector<double> x0(w + StateOffset(0), w + StateOffset(0) + n_), xN(w + StateOffset(N), w + StateOffset(N) + n_);
  const double* rho = w + ParamOffset();
  double qp[2], qm[2];
  for (int i = 0; i < n_; ++i) {
    const double h0 = StepFirst(x0[i]), hN = StepFirst(xN[i]);
    const double a = x0[i], b = xN[i];
    x0[i] = a + h0;
    xN[i] = b + hN;
    EvalStatus st = EndpointCosts(x0.data(), xN.data(), rho, qp);
    if (!st.ok()) return st;
    x0[i] = a - h0;
    xN[i] = b - hN;
    st = EndpointCosts(x0.data(), xN.data(), rho, qm);
    if (!st.ok()) return st;
    x0[i] = a;
    xN[i] = b;
    g0[i] = (qp[0] - qm[0]) / (2 * h0);
    gN[i] = (qp[1] - qm[1]) / (2 * hN);
  }
  return {};
}

// Hessians of q_i and q_f (dense lower triangles, row-major i >= j) by second differences.
EvalStatus DirectTranscription::EndpointHessian(const double* w, std::vector<double>* h0, std::vector<double>* hN) {
  const int N = mesh_.Intervals();
  std::vector<double> x0(w + StateOffset(0), w + StateOffset(0) + n_), xN(w + StateOffset(N), w + StateOffset(N) + n_);
  const std::vector<double> x0c = x0, xNc = xN;
  const double* rho = w + ParamOffset();
  h0->assign(static_cast<size_t>(n_) * (n_ + 1) / 2, 0.0);
  hN->assign(h0->size(), 0.0);
  double q[2];
  EvalStatus st = EndpointCosts(x0.data(), xN.data(), rho, q);
  if (!st.ok()) return st;
  const double q0 = q[0], qN = q[1];
  auto eval = [&](int i, double si, int j, double sj, double* out) {
    x0 = x0c;
    xN = xNc;
    x0[i] += si * StepSecond(x0c[i]);
    xN[i] += si * StepSecond(xNc[i]);
    if (j >= 0) {
      x0[j] += sj * StepSecond(x0c[j]);
      xN[j] += sj * StepSecond(xNc[j]);
    }
    return EndpointCosts(x0.data(), xN.data(), rho, out);
  };
  int pos = 0;
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j <= i; ++j, ++pos) {
      const double a0 = StepSecond(x0c[i]), b0 = StepSecond(x0c[j]);
      const double aN = StepSecond(xNc[i]), bN = StepSecond(xNc[j]);
      if (i == j) {
        double qp[2], qm[2];
        if (!(st = eval(i, 1, -1, 0, qp)).ok() || !(st = eval(i, -1, -1, 0, qm)).ok()) return st;
        (*h0)[pos] = (qp[0] - 2 * q0 + qm[0]) / (a0 * a0);
        (*hN)[pos] = (qp[1] - 2 * qN + qm[1]) / (aN * aN);
      } else {
        double pp[2], pm[2], mp[2], mm[2];
        if (!(st = eval(i, 1, j, 1, pp)).ok() || !(st = eval(i, 1, j, -1, pm)).ok() ||
            !(st = eval(i, -1, j, 1, mp)).ok() || !(st = eval(i, -1, j, -1, mm)).ok())
          return st;
        (*h0)[pos] = (pp[0] - pm[0] - mp[0] + mm[0]) / (4 * a0 * b0);
        (*hN)[pos] = (pp[1] - pm[1] - mp[1] + mm[1]) / (4 * aN * bN);
      }
      // Below the rounding noise of the differences (about 4 eps |q| / (h_i h_j)) an entry is
      // noise: a linear cost such as q_f = T has a zero Hessian, not 1e-8.
      const double eps = std::numeric_limits<double>::epsilon();
      if (std::fabs((*h0)[pos]) < 16 * eps * std::max(std::fabs(q0), 1e-300) / (a0 * b0)) (*h0)[pos] = 0.0;
      if (std::fabs((*hN)[pos]) < 16 * eps * std::max(std::fabs(qN), 1e-300) / (aN * bN)) (*hN)[pos] = 0.0;
    }
  }
  return {};
}

EvalStatus DirectTranscription::BoundaryRows(const double* w, double* rows) {
  const costate_boundary_point bp = BoundaryPoint(w);
  std::vector<double> bc(2 * n_ + r_);
  EvalStatus st = Check(problem_.Model().eval_bc(&bp, bc.data()), bc.data(), 2 * n_ + r_, "eval_bc",
                        [] { return std::string(" at the ends"); });
  if (!st.ok()) return st;
  for (int i = 0; i < 2 * n_; ++i) rows[i] = bc[i];
  for (size_t j = 0; j < fixed_rows_.size(); ++j) rows[2 * n_ + j] = bc[2 * n_ + fixed_rows_[j]];
  return {};
}

// ---------------------------------------------------------------------------------------------
// The NLP functions.

EvalStatus DirectTranscription::Bounds(double* lower, double* upper) const {
  std::fill(lower, lower + num_vars_, -kInf);
  std::fill(upper, upper + num_vars_, kInf);
  // A free final value is a duration: the last state stays above z_i (by a millionth of its guess),
  // else a minimum-time NLP from a poor start runs to negative durations without bound.
  if (problem_.FreeFinal()) {
    const double floor = problem_.ZInitial() + 1e-6 * std::fabs(problem_.ZFinal() - problem_.ZInitial());
    for (int k = 0; k <= mesh_.Intervals(); ++k) lower[StateOffset(k) + n_ - 1] = floor;
  }
  const costate_model& model = problem_.Model();
  if (m_ == 0 || !model.eval_u_bounds) return {};
  std::vector<double> b(2 * m_), y(2 * n_, 0.0), u(m_, 0.0);
  std::vector<char> barrier(m_, 1);
  // Penalised mode bounds only the controls whose integrand is undefined just outside their bounds
  // (a barrier such as cos_log); an exterior penalty (quadratic) lets u go beyond them, as the
  // indirect method's closed-form control does.
  if (bounds_mode_ == DirectControlBounds::kPenalised) {
    costate_point p{};
    p.z = mesh_.Midpoint(0);
    p.y = y.data();
    p.c = constants_.data();
    p.d = d_mid_.data();
    p.dd = dd_mid_.data();
    p.u = u.data();
    if (model.eval_u_bounds(&p, b.data()) == 0) {
      for (int j = 0; j < m_; ++j) u[j] = std::isfinite(b[j]) && std::isfinite(b[m_ + j]) ? 0.5 * (b[j] + b[m_ + j]) : 0.0;
      for (int j = 0; j < m_; ++j) {
        if (!std::isfinite(b[j]) || !std::isfinite(b[m_ + j])) continue;
        const double keep = u[j];
        u[j] = b[m_ + j] + 1e-3 * (b[m_ + j] - b[j]);
        double out[2];
        const int rc = model.eval_lagrange(&p, out);
        barrier[j] = rc != 0 || !std::isfinite(out[0]);
        u[j] = keep;
      }
    }
  }
  for (int k = 0; k < mesh_.Intervals(); ++k) {
    costate_point p{};
    p.z = mesh_.Midpoint(k);
    p.y = y.data();
    p.u = u.data();
    p.c = constants_.data();
    p.d = d_mid_.data() + static_cast<size_t>(k) * nd_;
    p.dd = dd_mid_.data() + static_cast<size_t>(k) * nd_;
    const int rc = model.eval_u_bounds(&p, b.data());
    if (rc != 0) return EvalFailure(rc, "eval_u_bounds failed with code " + std::to_string(rc) + " on interval " + std::to_string(k));
    for (int j = 0; j < m_; ++j) {
      double lo = b[j], hi = b[m_ + j];
      if (std::isnan(lo) || std::isnan(hi))
        return EvalFailure(COSTATE_NONFINITE, "non-finite bound of control '" + problem_.ControlNames()[j] + "' on interval " + std::to_string(k));
      if (bounds_mode_ == DirectControlBounds::kPenalised) {
        if (!barrier[j]) continue;
        if (std::isfinite(lo) && std::isfinite(hi)) {
          const double margin = bound_margin_ * (hi - lo);
          lo += margin;
          hi -= margin;
        }
      }
      lower[ControlOffset(k) + j] = lo;
      upper[ControlOffset(k) + j] = hi;
    }
  }
  return {};
}

EvalStatus DirectTranscription::ObjectiveParts(const double* w, ObjectiveValue* out) {
  *out = ObjectiveValue();
  IntervalPoint ip;
  double parts[2];
  const costate_model& model = problem_.Model();
  for (int k = 0; k < mesh_.Intervals(); ++k) {
    Prepare(k, w, nullptr, ip);
    EvalStatus st = Check(model.eval_lagrange(&ip.p, parts), parts, 2, "eval_lagrange",
                          [&] { return " on interval " + std::to_string(k) + " (" + PointLabel(ip.zbar) + ")"; });
    if (!st.ok()) return st;
    out->integral += ip.h * parts[0];
    out->penalty += ip.h * parts[1];
  }
  EvalStatus st = EndpointCosts(w + StateOffset(0), w + StateOffset(mesh_.Intervals()), w + ParamOffset(), parts);
  if (!st.ok()) return st;
  out->initial = parts[0];
  out->final_value = parts[1];
  out->total = out->initial + out->final_value + out->integral;
  if (!std::isfinite(out->total)) return EvalFailure(COSTATE_NONFINITE, "the objective is not finite");
  return {};
}

EvalStatus DirectTranscription::Objective(const double* w, double* f) {
  ObjectiveValue v;
  EvalStatus st = ObjectiveParts(w, &v);
  if (st.ok()) *f = v.total;
  return st;
}

EvalStatus DirectTranscription::Gradient(const double* w, double* grad) {
  std::fill(grad, grad + num_vars_, 0.0);
  const costate_model& model = problem_.Model();
  IntervalPoint ip;
  std::vector<double> nv(2 * n_), gv(std::max(m_, 1));
  for (int k = 0; k < mesh_.Intervals(); ++k) {
    Prepare(k, w, nullptr, ip);
    auto where = [&] { return " on interval " + std::to_string(k) + " (" + PointLabel(ip.zbar) + ")"; };
    // With lambda = 0: the first half of n is grad_x f_p, g is grad_u f_p.
    EvalStatus st = Check(model.eval_n(&ip.p, nv.data()), nv.data(), 2 * n_, "eval_n", where);
    if (!st.ok()) return st;
    for (int i = 0; i < n_; ++i) {
      grad[StateOffset(k) + i] += 0.5 * ip.h * nv[i];
      grad[StateOffset(k + 1) + i] += 0.5 * ip.h * nv[i];
    }
    if (m_ > 0) {
      st = Check(model.eval_g(&ip.p, gv.data()), gv.data(), m_, "eval_g", where);
      if (!st.ok()) return st;
      for (int j = 0; j < m_; ++j) grad[ControlOffset(k) + j] += ip.h * gv[j];
    }
  }
  std::vector<double> g0(n_), gN(n_);
  EvalStatus st = EndpointGradient(w, g0.data(), gN.data());
  if (!st.ok()) return st;
  for (int i = 0; i < n_; ++i) {
    grad[StateOffset(0) + i] += g0[i];
    grad[StateOffset(mesh_.Intervals()) + i] += gN[i];
  }
  return {};
}

EvalStatus DirectTranscription::Constraints(const double* w, double* c) {
  const costate_model& model = problem_.Model();
  const BlockPattern& pa = problem_.Pattern(Block::kA);
  IntervalPoint ip;
  std::vector<double> nv(2 * n_), av(pa.nnz());
  for (int k = 0; k < mesh_.Intervals(); ++k) {
    Prepare(k, w, nullptr, ip);
    auto where = [&] { return " on interval " + std::to_string(k) + " (" + PointLabel(ip.zbar) + ")"; };
    EvalStatus st = Check(model.eval_n(&ip.p, nv.data()), nv.data(), 2 * n_, "eval_n", where);
    if (!st.ok()) return st;
    st = Check(model.eval_A(&ip.p, av.data()), av.data(), pa.nnz(), "eval_A", where);
    if (!st.ok()) return st;
    double* ck = c + IntervalRow(k);
    for (int i = 0; i < n_; ++i) ck[i] = nv[n_ + i];  // b
    for (int e = 0; e < pa.nnz(); ++e) ck[pa.row[e]] += av[e] * ip.v[pa.col[e]];  // + A delta
  }
  return BoundaryRows(w, c + BoundaryRow());
}

EvalStatus DirectTranscription::Jacobian(const double* w, double* values) {
  const costate_model& model = problem_.Model();
  const BlockPattern& pa = problem_.Pattern(Block::kA);
  const BlockPattern& pdmv = problem_.Pattern(Block::kDMvDy);
  const BlockPattern& pdndy = problem_.Pattern(Block::kDnDy);
  const BlockPattern& pdndu = problem_.Pattern(Block::kDnDu);
  IntervalPoint ip;
  std::vector<double> dx(static_cast<size_t>(n_) * n_), a(static_cast<size_t>(n_) * n_), du(static_cast<size_t>(n_) * std::max(m_, 1));
  std::vector<double> vdmv(pdmv.nnz()), vdndy(pdndy.nnz()), vdndu(pdndu.nnz()), va(pa.nnz());
  for (int k = 0; k < mesh_.Intervals(); ++k) {
    Prepare(k, w, nullptr, ip);
    auto where = [&] { return " on interval " + std::to_string(k) + " (" + PointLabel(ip.zbar) + ")"; };
    EvalStatus st = Check(model.eval_dMv_dy(&ip.p, vdmv.data()), vdmv.data(), pdmv.nnz(), "eval_dMv_dy", where);
    if (st.ok()) st = Check(model.eval_dn_dy(&ip.p, vdndy.data()), vdndy.data(), pdndy.nnz(), "eval_dn_dy", where);
    if (st.ok() && m_ > 0) st = Check(model.eval_dn_du(&ip.p, vdndu.data()), vdndu.data(), pdndu.nnz(), "eval_dn_du", where);
    if (st.ok()) st = Check(model.eval_A(&ip.p, va.data()), va.data(), pa.nnz(), "eval_A", where);
    if (!st.ok()) return st;
    std::fill(dx.begin(), dx.end(), 0.0);
    std::fill(a.begin(), a.end(), 0.0);
    std::fill(du.begin(), du.end(), 0.0);
    // D = d(A delta)/dxbar + db/dxbar (rows n..2n-1, x columns), column-major n x n.
    for (int e = 0; e < pdmv.nnz(); ++e)
      if (pdmv.row[e] >= n_ && pdmv.col[e] < n_) dx[static_cast<size_t>(pdmv.col[e]) * n_ + pdmv.row[e] - n_] += vdmv[e];
    for (int e = 0; e < pdndy.nnz(); ++e)
      if (pdndy.row[e] >= n_ && pdndy.col[e] < n_) dx[static_cast<size_t>(pdndy.col[e]) * n_ + pdndy.row[e] - n_] += vdndy[e];
    for (int e = 0; e < pa.nnz(); ++e) a[static_cast<size_t>(pa.col[e]) * n_ + pa.row[e]] = va[e];
    for (int e = 0; e < pdndu.nnz(); ++e)
      if (pdndu.row[e] >= n_) du[static_cast<size_t>(pdndu.col[e]) * n_ + pdndu.row[e] - n_] = vdndu[e];
    double* out = values + static_cast<size_t>(k) * jac_interval_nnz_;
    // dc/dx_k = D/2 - A/h, dc/dx_{k+1} = D/2 + A/h (xbar = (x_k + x_{k+1})/2, delta = (x_{k+1} - x_k)/h).
    for (const auto& e : pc_x_) {
      const size_t idx = static_cast<size_t>(e.second) * n_ + e.first;
      *out++ = 0.5 * dx[idx] - a[idx] / ip.h;
    }
    for (const auto& e : pc_x_) {
      const size_t idx = static_cast<size_t>(e.second) * n_ + e.first;
      *out++ = 0.5 * dx[idx] + a[idx] / ip.h;
    }
    for (const auto& e : pc_u_) *out++ = du[static_cast<size_t>(e.second) * n_ + e.first];
  }
  const costate_boundary_point bp = BoundaryPoint(w);
  auto fill = [&](costate_boundary_fn fn, const BlockPattern& p, const std::vector<int>& pos, const char* name) {
    EvalStatus st = Check(fn(&bp, buf_.data()), buf_.data(), p.nnz(), name, [] { return std::string(" at the ends"); });
    if (!st.ok()) return st;
    for (int e = 0; e < p.nnz(); ++e)
      if (pos[e] >= 0) values[pos[e]] = buf_[e];
    return st;
  };
  EvalStatus st = fill(model.eval_bc_y0, problem_.Pattern(Block::kBcY0), bc_y0_pos_, "eval_bc_y0");
  if (st.ok()) st = fill(model.eval_bc_yN, problem_.Pattern(Block::kBcYN), bc_yN_pos_, "eval_bc_yN");
  if (st.ok() && r_ > 0) st = fill(model.eval_bc_rho, problem_.Pattern(Block::kBcRho), bc_rho_pos_, "eval_bc_rho");
  return st;
}

EvalStatus DirectTranscription::Hessian(const double* w, double sigma, const double* mu, double* values) {
  std::fill(values, values + hess_row_.size(), 0.0);
  const costate_model& model = problem_.Model();
  const BlockPattern& pdndy = problem_.Pattern(Block::kDnDy);
  const BlockPattern& pdgdy = problem_.Pattern(Block::kDgDy);
  const BlockPattern& pdgdu = problem_.Pattern(Block::kDgDu);
  const int mm = std::max(m_, 1);
  IntervalPoint ip;
  std::vector<double> vdndy(pdndy.nnz()), vdgdy(pdgdy.nnz()), vdgdu(pdgdu.nnz()), vs(model.S_xx.nnz), vw(model.W.nnz);
  // Dense local blocks, column-major: Hxx (n x n), Hux (m x n), Huu (m x m), S (n x n), W (n x n).
  std::vector<double> hxx(static_cast<size_t>(n_) * n_), hux(static_cast<size_t>(mm) * n_), huu(static_cast<size_t>(mm) * mm);
  std::vector<double> s(static_cast<size_t>(n_) * n_), wm(static_cast<size_t>(n_) * n_), lam(n_);

  // Adds scale * (the H blocks at costate lam) to hxx, hux, huu.
  auto add_h_blocks = [&](int k, const double* lambda, double scale) -> EvalStatus {
    Prepare(k, w, lambda, ip);
    auto where = [&] { return " on interval " + std::to_string(k) + " (" + PointLabel(ip.zbar) + ")"; };
    EvalStatus st = Check(model.eval_dn_dy(&ip.p, vdndy.data()), vdndy.data(), pdndy.nnz(), "eval_dn_dy", where);
    if (st.ok() && m_ > 0) st = Check(model.eval_dg_dy(&ip.p, vdgdy.data()), vdgdy.data(), pdgdy.nnz(), "eval_dg_dy", where);
    if (st.ok() && m_ > 0) st = Check(model.eval_dg_du(&ip.p, vdgdu.data()), vdgdu.data(), pdgdu.nnz(), "eval_dg_du", where);
    if (!st.ok()) return st;
    for (int e = 0; e < pdndy.nnz(); ++e)
      if (pdndy.row[e] < n_ && pdndy.col[e] < n_) hxx[static_cast<size_t>(pdndy.col[e]) * n_ + pdndy.row[e]] += scale * vdndy[e];
    for (int e = 0; e < pdgdy.nnz(); ++e)
      if (pdgdy.col[e] < n_) hux[static_cast<size_t>(pdgdy.col[e]) * mm + pdgdy.row[e]] += scale * vdgdy[e];
    for (int e = 0; e < pdgdu.nnz(); ++e) huu[static_cast<size_t>(pdgdu.col[e]) * mm + pdgdu.row[e]] += scale * vdgdu[e];
    return st;
  };

  for (int k = 0; k < mesh_.Intervals(); ++k) {
    const double h = mesh_.Step(k);
    const double* muk = mu + IntervalRow(k);
    std::fill(hxx.begin(), hxx.end(), 0.0);
    std::fill(hux.begin(), hux.end(), 0.0);
    std::fill(huu.begin(), huu.end(), 0.0);
    // sigma h f_p + mu^T b = sigma h H(x, mu / (sigma h), u). With sigma = 0 (Ipopt's restoration
    // phase) only mu^T b is left: the blocks are affine in lambda, so it is H(mu) - H(0).
    EvalStatus st;
    if (sigma != 0.0) {
      for (int i = 0; i < n_; ++i) lam[i] = muk[i] / (sigma * h);
      st = add_h_blocks(k, lam.data(), sigma * h);
    } else {
      st = add_h_blocks(k, muk, 1.0);
      if (st.ok()) st = add_h_blocks(k, nullptr, -1.0);
    }
    if (!st.ok()) return st;
    // S = mu^T A(xbar) delta: S_xx = d2S/dxbar2 and W = d2S/(d delta d xbar), at y = (xbar, mu).
    Prepare(k, w, muk, ip);
    auto where = [&] { return " on interval " + std::to_string(k) + " (" + PointLabel(ip.zbar) + ")"; };
    st = Check(model.eval_S_xx(&ip.p, vs.data()), vs.data(), model.S_xx.nnz, "eval_S_xx", where);
    if (st.ok()) st = Check(model.eval_W(&ip.p, vw.data()), vw.data(), model.W.nnz, "eval_W", where);
    if (!st.ok()) return st;
    std::fill(s.begin(), s.end(), 0.0);
    std::fill(wm.begin(), wm.end(), 0.0);
    for (int e = 0; e < model.S_xx.nnz; ++e) s[static_cast<size_t>(model.S_xx.col[e]) * n_ + model.S_xx.row[e]] = vs[e];
    for (int e = 0; e < model.W.nnz; ++e) wm[static_cast<size_t>(model.W.col[e]) * n_ + model.W.row[e]] = vw[e];

    // Chain rule to (x_k, x_{k+1}), with G = Hxx + S_xx (both in xbar):
    //   (k, k)       G/4 - (W + W^T)/(2h)
    //   (k+1, k+1)   G/4 + (W + W^T)/(2h)
    //   (k+1, k)     G/4 + (W - W^T)/(2h)        (row: x_{k+1}, column: x_k)
    //   (u, x_k), (u, x_{k+1})   Hux/2;   (u, u)  Huu
    const int* pos = hess_interval_pos_.data() + static_cast<size_t>(k) * hess_interval_count_;
    auto at = [&](const std::vector<double>& mat, int r, int c) { return mat[static_cast<size_t>(c) * n_ + r]; };
    for (const auto& e : ph_xx_diag_) {
      const int r = e.first, c = e.second;
      values[*pos++] += 0.25 * (at(hxx, r, c) + at(s, r, c)) - (at(wm, r, c) + at(wm, c, r)) / (2 * h);
    }
    for (const auto& e : ph_xx_diag_) {
      const int r = e.first, c = e.second;
      values[*pos++] += 0.25 * (at(hxx, r, c) + at(s, r, c)) + (at(wm, r, c) + at(wm, c, r)) / (2 * h);
    }
    for (const auto& e : ph_xx_off_) {
      const int r = e.first, c = e.second;
      values[*pos++] += 0.25 * (at(hxx, r, c) + at(s, r, c)) + (at(wm, r, c) - at(wm, c, r)) / (2 * h);
    }
    for (const auto& e : ph_ux_) values[*pos++] += 0.5 * hux[static_cast<size_t>(e.second) * mm + e.first];
    for (const auto& e : ph_ux_) values[*pos++] += 0.5 * hux[static_cast<size_t>(e.second) * mm + e.first];
    for (const auto& e : ph_uu_) values[*pos++] += huu[static_cast<size_t>(e.second) * mm + e.first];
  }

  // Endpoint costs sigma (q_i + q_f).
  if (sigma != 0.0) {
    std::vector<double> h0, hN;
    EvalStatus st = EndpointHessian(w, &h0, &hN);
    if (!st.ok()) return st;
    for (size_t e = 0; e < h0.size(); ++e) {
      values[hess_x0_pos_[e]] += sigma * h0[e];
      values[hess_xN_pos_[e]] += sigma * hN[e];
    }
  }
  // Non-affine boundary maps: sum_i nu_i d2 bc_i / drho2 by central differences of eval_bc_rho.
  if (nonlinear_maps_ && r_ > 0) {
    const BlockPattern& pr = problem_.Pattern(Block::kBcRho);
    std::vector<double> rho(w + ParamOffset(), w + ParamOffset() + r_), plus(pr.nnz()), minus(pr.nnz());
    std::vector<double> wt(w, w + num_vars_);
    std::vector<double> d2(static_cast<size_t>(r_) * r_, 0.0);  // d2(nu^T bc)/(drho_j drho_c), column j
    const double* nu = mu + BoundaryRow();
    for (int j = 0; j < r_; ++j) {
      const double step = StepFirst(rho[j]);
      for (int sgn : {1, -1}) {
        wt[ParamOffset() + j] = rho[j] + sgn * step;
        const costate_boundary_point bp = BoundaryPoint(wt.data());
        std::vector<double>& out = sgn > 0 ? plus : minus;
        EvalStatus st = Check(model.eval_bc_rho(&bp, out.data()), out.data(), pr.nnz(), "eval_bc_rho",
                              [] { return std::string(" at the ends"); });
        if (!st.ok()) return st;
      }
      wt[ParamOffset() + j] = rho[j];
      for (int e = 0; e < pr.nnz(); ++e) {
        if (bc_rho_pos_[e] < 0) continue;
        const int row = jac_row_[bc_rho_pos_[e]] - BoundaryRow();
        d2[static_cast<size_t>(j) * r_ + pr.col[e]] += nu[row] * (plus[e] - minus[e]) / (2 * step);
      }
    }
    int p = 0;
    for (int i = 0; i < r_; ++i)
      for (int j = 0; j <= i; ++j, ++p)
        values[hess_rho_pos_[p]] += 0.5 * (d2[static_cast<size_t>(j) * r_ + i] + d2[static_cast<size_t>(i) * r_ + j]);
  }
  return {};
}

// ---------------------------------------------------------------------------------------------
// Start points and results.

EvalStatus DirectTranscription::GuessAt(double z, const double* d, const double* dd, double* out) {
  costate_point p{};
  p.z = z;
  p.c = constants_.data();
  p.d = d;
  p.dd = dd;
  p.y = zeros_y_.data();
  p.u = zeros_u_.data();
  return Check(problem_.Model().eval_guess(&p, out), out, 2 * n_ + m_, "eval_guess",
               [&] { return " at " + PointLabel(z); });
}

EvalStatus DirectTranscription::StartFromGuess(std::vector<double>* w) {
  const int N = mesh_.Intervals();
  w->assign(num_vars_, 0.0);
  std::vector<double> g(2 * n_ + m_);
  std::vector<double> y0, yN;
  for (int k = 0; k <= N; ++k) {
    EvalStatus st = GuessAt(mesh_.Node(k), d_node_.data() + static_cast<size_t>(k) * nd_, dd_node_.data() + static_cast<size_t>(k) * nd_, g.data());
    if (!st.ok()) return st;
    std::copy(g.begin(), g.begin() + n_, w->begin() + StateOffset(k));
    if (k == 0) y0.assign(g.begin(), g.begin() + 2 * n_);
    if (k == N) yN.assign(g.begin(), g.begin() + 2 * n_);
  }
  for (int k = 0; k < N && m_ > 0; ++k) {
    EvalStatus st = GuessAt(mesh_.Midpoint(k), d_mid_.data() + static_cast<size_t>(k) * nd_, dd_mid_.data() + static_cast<size_t>(k) * nd_, g.data());
    if (!st.ok()) return st;
    std::copy(g.begin() + 2 * n_, g.end(), w->begin() + ControlOffset(k));
  }
  if (r_ > 0) {
    costate_boundary_point bp{};
    bp.y0 = y0.data();
    bp.yN = yN.data();
    bp.c = constants_.data();
    bp.d0 = d_node_.data();
    bp.dN = d_node_.data() + static_cast<size_t>(N) * nd_;
    double* rho = w->data() + ParamOffset();
    EvalStatus st = Check(problem_.Model().eval_param_guess(&bp, rho), rho, r_, "eval_param_guess", [] { return std::string(); });
    if (!st.ok()) return st;
  }
  std::vector<double> lo(num_vars_), hi(num_vars_);
  EvalStatus st = Bounds(lo.data(), hi.data());
  if (!st.ok()) return st;
  for (int i = 0; i < num_vars_; ++i)
    if ((*w)[i] <= lo[i] || (*w)[i] >= hi[i]) {
      const double width = std::isfinite(hi[i] - lo[i]) ? hi[i] - lo[i] : 1.0;
      (*w)[i] = std::min(std::max((*w)[i], lo[i] + 1e-3 * width), hi[i] - 1e-3 * width);
    }
  return {};
}

std::vector<double> DirectTranscription::StartFromSolution(const Solution& solution) {
  if (solution.state_names != problem_.StateNames())
    throw InputError("the solution belongs to another model (its states differ from those of '" + problem_.Name() + "')");
  Solution local;
  const Solution* s = &solution;
  bool same = static_cast<int>(solution.nodes.size()) == mesh_.NumNodes();
  for (int k = 0; same && k < mesh_.NumNodes(); ++k)
    same = std::fabs(solution.nodes[k] - mesh_.Node(k)) <= 1e-14 * std::max(1.0, std::fabs(mesh_.End()));
  if (!same) {
    local = solution.InterpolateOnto(mesh_);
    s = &local;
  }
  std::vector<double> w;
  EvalStatus st = StartFromGuess(&w);  // controls and rho the solution lacks
  if (!st.ok()) throw EvalError(st.code, "start of the direct transcription: " + st.message);
  const int N = mesh_.Intervals();
  for (int k = 0; k <= N; ++k)
    for (int i = 0; i < n_; ++i) w[StateOffset(k) + i] = s->State(k, i);
  if (static_cast<int>(s->u_midpoints.size()) == N * s->NumControls()) {
    for (int j = 0; j < m_; ++j) {
      const auto it = std::find(s->control_names.begin(), s->control_names.end(), problem_.ControlNames()[j]);
      if (it == s->control_names.end()) continue;
      const int src = static_cast<int>(it - s->control_names.begin());
      for (int k = 0; k < N; ++k) {
        const double v = s->ControlAtMidpoint(k, src);
        if (std::isfinite(v)) w[ControlOffset(k) + j] = v;
      }
    }
  }
  if (r_ > 0 && static_cast<int>(s->rho.size()) == r_ && s->param_names == problem_.ParamNames())
    std::copy(s->rho.begin(), s->rho.end(), w.begin() + ParamOffset());
  std::vector<double> lo(num_vars_), hi(num_vars_);
  if (Bounds(lo.data(), hi.data()).ok())
    for (int i = 0; i < num_vars_; ++i)
      if (w[i] <= lo[i] || w[i] >= hi[i]) {
        const double width = std::isfinite(hi[i] - lo[i]) ? hi[i] - lo[i] : 1.0;
        w[i] = std::min(std::max(w[i], lo[i] + 1e-3 * width), hi[i] - 1e-3 * width);
      }
  return w;
}

void DirectTranscription::MidpointCostates(const double* mu, std::vector<double>* lambda) const {
  const int N = mesh_.Intervals();
  lambda->assign(static_cast<size_t>(N) * n_, 0.0);
  for (int k = 0; k < N; ++k)
    for (int i = 0; i < n_; ++i) (*lambda)[static_cast<size_t>(k) * n_ + i] = mu[IntervalRow(k) + i] / mesh_.Step(k);
}

namespace {

// Solves A^T x = b in place (dense n x n, column-major a; partial pivoting). False when singular.
bool SolveTransposed(int n, std::vector<double> a, double* b) {
  // Work on B = A^T: B(i, j) = a[i * n + j].
  std::vector<int> piv(n);
  auto B = [&](int i, int j) -> double& { return a[static_cast<size_t>(i) * n + j]; };
  for (int c = 0; c < n; ++c) {
    int p = c;
    for (int i = c + 1; i < n; ++i)
      if (std::fabs(B(i, c)) > std::fabs(B(p, c))) p = i;
    if (!(std::fabs(B(p, c)) > 0.0)) return false;
    if (p != c) {
      for (int j = 0; j < n; ++j) std::swap(B(p, j), B(c, j));
      std::swap(b[p], b[c]);
    }
    for (int i = c + 1; i < n; ++i) {
      const double f = B(i, c) / B(c, c);
      if (f == 0.0) continue;
      for (int j = c; j < n; ++j) B(i, j) -= f * B(c, j);
      b[i] -= f * b[c];
    }
  }
  for (int i = n - 1; i >= 0; --i) {
    double v = b[i];
    for (int j = i + 1; j < n; ++j) v -= B(i, j) * b[j];
    b[i] = v / B(i, i);
  }
  return true;
}

}  // namespace

EvalStatus DirectTranscription::EndCostates(const double* w, const double* mu, double* lambda0, double* lambdaN) {
  // KKT in x_0 and x_N (the boundary rows are x_0 - L_i(rho), x_N - L_f(rho), multipliers nu_0,
  // nu_N), with the half interval next to each end written as the indirect scheme's half step:
  //   A(x_0)^T lambda_0 = grad q_i(x_0) + nu_0,     A(x_N)^T lambda_N = -(grad q_f(x_N) + nu_N),
  // exact for the indirect midpoint scheme (whose momentum form carries A^T lambda to the ends).
  const int N = mesh_.Intervals();
  std::vector<double> g0(n_), gN(n_);
  EvalStatus st = EndpointGradient(w, g0.data(), gN.data());
  if (!st.ok()) return st;
  const double* nu0 = mu + BoundaryRow();
  const double* nuN = mu + BoundaryRow() + n_;
  for (int i = 0; i < n_; ++i) {
    lambda0[i] = g0[i] + nu0[i];
    lambdaN[i] = -(gN[i] + nuN[i]);
  }
  const int ends[2] = {0, N};
  for (int end = 0; end < 2; ++end) {
    std::vector<double> a;
    st = MassMatrixAtNode(w, ends[end], &a);
    if (!st.ok()) return st;
    if (!SolveTransposed(n_, a, end == 0 ? lambda0 : lambdaN))
      return EvalFailure(COSTATE_NONFINITE, "the mass matrix A is singular at " + PointLabel(mesh_.Node(ends[end])));
  }
  return {};
}

// A at node k (or, with midpoint, at xbar_k and the midpoint of interval k), dense column-major.
EvalStatus DirectTranscription::MassMatrixAtNode(const double* w, int k, std::vector<double>* a) {
  return MassMatrixAt(w, k, false, a);
}

EvalStatus DirectTranscription::MassMatrixAt(const double* w, int k, bool midpoint, std::vector<double>* a) {
  const BlockPattern& pa = problem_.Pattern(Block::kA);
  std::vector<double> av(pa.nnz()), y(2 * n_, 0.0);
  for (int i = 0; i < n_; ++i)
    y[i] = midpoint ? 0.5 * (w[StateOffset(k) + i] + w[StateOffset(k + 1) + i]) : w[StateOffset(k) + i];
  costate_point p{};
  p.z = midpoint ? mesh_.Midpoint(k) : mesh_.Node(k);
  p.y = y.data();
  p.u = zeros_u_.data();
  p.c = constants_.data();
  p.d = (midpoint ? d_mid_ : d_node_).data() + static_cast<size_t>(k) * nd_;
  p.dd = (midpoint ? dd_mid_ : dd_node_).data() + static_cast<size_t>(k) * nd_;
  EvalStatus st = Check(problem_.Model().eval_A(&p, av.data()), av.data(), pa.nnz(), "eval_A", [&] { return " at " + PointLabel(p.z); });
  if (!st.ok()) return st;
  a->assign(static_cast<size_t>(n_) * n_, 0.0);
  for (int e = 0; e < pa.nnz(); ++e) (*a)[static_cast<size_t>(pa.col[e]) * n_ + pa.row[e]] = av[e];
  return {};
}

EvalStatus DirectTranscription::NodeCostates(const double* w, const double* mu, std::vector<double>* lambda,
                                             CostateRecovery method) {
  const int N = mesh_.Intervals();
  std::vector<double> mid;
  MidpointCostates(mu, &mid);
  lambda->assign(static_cast<size_t>(N + 1) * n_, 0.0);
  auto L = [&](int k, int i) { return mid[static_cast<size_t>(k) * n_ + i]; };
  auto out = [&](int k, int i) -> double& { return (*lambda)[static_cast<size_t>(k) * n_ + i]; };
  if (method == CostateRecovery::kInterpolation) {
    for (int i = 0; i < n_; ++i) {
      if (N == 1) {
        out(0, i) = out(1, i) = L(0, i);
        continue;
      }
      for (int k = 1; k < N; ++k) {
        const double hl = mesh_.Step(k - 1), hr = mesh_.Step(k);
        out(k, i) = (hr * L(k - 1, i) + hl * L(k, i)) / (hl + hr);
      }
      // Linear extrapolation from the two nearest midpoints (second order, like the interior).
      const double h0 = mesh_.Step(0), h1 = mesh_.Step(1);
      out(0, i) = L(0, i) - h0 * (L(1, i) - L(0, i)) / (h0 + h1);
      const double ha = mesh_.Step(N - 1), hb = mesh_.Step(N - 2);
      out(N, i) = L(N - 1, i) + ha * (L(N - 1, i) - L(N - 2, i)) / (ha + hb);
    }
    return {};
  }
  // kMidpointAverage: the indirect scheme's momenta P_k = A(x_k)^T lambda_k satisfy
  // (P_k + P_{k+1}) / 2 = A(xbar_k)^T mu_k / h_k (its momentum form, plugin/discretisation.cpp;
  // P = lambda when A is constant); run that recursion forward from P_0 and backward from P_N
  // (EndCostates) and blend the two linearly in k, so both ends hold exactly and the midpoint
  // relations to (the two runs' mismatch) / N; then lambda_k = A(x_k)^{-T} P_k.
  const bool varying_a = problem_.Model().W.nnz > 0;
  auto times_a_transposed = [&](const std::vector<double>& a, const double* v, double* out_v) {
    for (int j = 0; j < n_; ++j) {
      double sum = 0.0;
      for (int i = 0; i < n_; ++i) sum += a[static_cast<size_t>(j) * n_ + i] * v[i];  // (A^T v)_j = sum_i A_ij v_i
      out_v[j] = sum;
    }
  };
  std::vector<double> l0(n_), lN(n_);
  EvalStatus st = EndCostates(w, mu, l0.data(), lN.data());
  if (!st.ok()) return st;
  std::vector<double> a, p_mid(mid), p0(l0), pN(lN);
  if (varying_a) {
    for (int k = 0; k < N; ++k) {
      if (!(st = MassMatrixAt(w, k, true, &a)).ok()) return st;
      times_a_transposed(a, mid.data() + static_cast<size_t>(k) * n_, p_mid.data() + static_cast<size_t>(k) * n_);
    }
    if (!(st = MassMatrixAtNode(w, 0, &a)).ok()) return st;
    times_a_transposed(a, l0.data(), p0.data());
    if (!(st = MassMatrixAtNode(w, N, &a)).ok()) return st;
    times_a_transposed(a, lN.data(), pN.data());
  }
  std::vector<double> fwd(static_cast<size_t>(N + 1)), bwd(static_cast<size_t>(N + 1));
  for (int i = 0; i < n_; ++i) {
    fwd[0] = p0[i];
    for (int k = 0; k < N; ++k) fwd[k + 1] = 2 * p_mid[static_cast<size_t>(k) * n_ + i] - fwd[k];
    bwd[N] = pN[i];
    for (int k = N - 1; k >= 0; --k) bwd[k] = 2 * p_mid[static_cast<size_t>(k) * n_ + i] - bwd[k + 1];
    for (int k = 0; k <= N; ++k) {
      const double t = static_cast<double>(k) / N;
      out(k, i) = (1 - t) * fwd[k] + t * bwd[k];
    }
  }
  for (int k = 0; k <= N && varying_a; ++k) {
    if (!(st = MassMatrixAtNode(w, k, &a)).ok()) return st;
    if (!SolveTransposed(n_, a, lambda->data() + static_cast<size_t>(k) * n_))
      return EvalFailure(COSTATE_NONFINITE, "the mass matrix A is singular at " + PointLabel(mesh_.Node(k)));
  }
  return {};
}

EvalStatus DirectTranscription::IndirectUnknowns(const double* w, const double* mu, std::vector<double>* z,
                                                 CostateRecovery method) {
  const int N = mesh_.Intervals();
  std::vector<double> lambda;
  EvalStatus st = NodeCostates(w, mu, &lambda, method);
  if (!st.ok()) return st;
  z->assign(static_cast<size_t>(2 * n_) * (N + 1) + r_, 0.0);
  for (int k = 0; k <= N; ++k)
    for (int i = 0; i < n_; ++i) {
      (*z)[static_cast<size_t>(k) * 2 * n_ + i] = w[StateOffset(k) + i];
      (*z)[static_cast<size_t>(k) * 2 * n_ + n_ + i] = lambda[static_cast<size_t>(k) * n_ + i];
    }
  std::copy(w + ParamOffset(), w + ParamOffset() + r_, z->begin() + static_cast<size_t>(2 * n_) * (N + 1));
  return {};
}

EvalStatus DirectTranscription::MakeSolution(const double* w, const double* mu, Solution* out, CostateRecovery method) {
  Solution s = Solution::Empty(problem_, mesh_.Nodes());
  std::vector<double> z;
  EvalStatus st = IndirectUnknowns(w, mu, &z, method);
  if (!st.ok()) return st;
  const int N = mesh_.Intervals();
  s.y.assign(z.begin(), z.begin() + static_cast<size_t>(2 * n_) * (N + 1));
  s.rho.assign(w + ParamOffset(), w + ParamOffset() + r_);
  s.u_midpoints.assign(w + ControlOffset(0), w + ControlOffset(0) + static_cast<size_t>(N) * m_);
  s.ComputeNodeControls();
  *out = std::move(s);
  return {};
}

Mesh CoarsenMesh(const Mesh& mesh, int factor) {
  if (factor < 1) throw std::invalid_argument("CoarsenMesh: factor must be at least 1");
  std::vector<double> nodes;
  for (int k = 0; k < mesh.NumNodes(); k += factor) nodes.push_back(mesh.Node(k));
  if (nodes.back() != mesh.End()) {
    if (nodes.size() >= 2 && mesh.NumNodes() - 1 - (static_cast<int>(nodes.size()) - 1) * factor < factor / 2)
      nodes.back() = mesh.End();  // merge a short last interval
    else
      nodes.push_back(mesh.End());
  }
  if (nodes.size() < 2) nodes = {mesh.Begin(), mesh.End()};
  return Mesh(nodes);
}

// ---------------------------------------------------------------------------------------------
// Comparison with the indirect solution.

DirectComparison CompareWithIndirect(const DirectResult& direct, Discretisation& disc, const double* z) {
  const Problem& problem = disc.GetProblem();
  const int n = problem.NumStates(), m = problem.NumControls(), N = disc.NumIntervals();
  const Solution& s = direct.solution;
  if (s.Intervals() != N || static_cast<int>(s.y.size()) != 2 * n * (N + 1))
    throw std::invalid_argument("CompareWithIndirect: the direct solution has " + std::to_string(s.Intervals()) +
                                " intervals, the discretisation " + std::to_string(N));
  for (int k = 0; k <= N; ++k)
    if (std::fabs(s.nodes[k] - disc.GetMesh().Node(k)) > 1e-12 * std::max(1.0, std::fabs(disc.GetMesh().End())))
      throw std::invalid_argument("CompareWithIndirect: the meshes differ at node " + std::to_string(k));
  DirectComparison c;
  ObjectiveValue obj;
  EvalStatus st = disc.Objective(z, &obj);
  if (!st.ok()) throw EvalError(st.code, "indirect objective: " + st.message);
  c.direct_objective = direct.objective;
  c.indirect_objective = obj.total;
  c.objective_gap = c.direct_objective - c.indirect_objective;
  c.relative_objective_gap = std::fabs(c.objective_gap) / std::max(1e-300, std::fabs(c.indirect_objective));
  std::vector<double> lambda_mid;
  st = disc.MidpointCostates(z, &lambda_mid);
  if (!st.ok()) throw EvalError(st.code, "indirect midpoint costates: " + st.message);
  c.costate_error.assign(n, 0.0);
  c.scaled_costate_error.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    double scale = 0.0;
    for (int k = 0; k <= N; ++k) scale = std::max(scale, std::fabs(z[static_cast<size_t>(k) * 2 * n + n + i]));
    scale = std::max(scale, 1e-8);
    for (int k = 0; k <= N; ++k) {
      const double e = std::fabs(s.Costate(k, i) - z[static_cast<size_t>(k) * 2 * n + n + i]);
      c.costate_error[i] = std::max(c.costate_error[i], e);
      if (e / scale > c.max_scaled_costate_error) {
        c.max_scaled_costate_error = e / scale;
        c.worst_costate = i;
        c.worst_node = k;
      }
      c.max_state_error = std::max(c.max_state_error, std::fabs(s.State(k, i) - z[static_cast<size_t>(k) * 2 * n + i]));
    }
    c.scaled_costate_error[i] = c.costate_error[i] / scale;
    if (static_cast<int>(direct.multipliers.size()) >= N * n)
      for (int k = 0; k < N; ++k) {
        const double lbar = lambda_mid[static_cast<size_t>(k) * n + i];
        const double lmid = direct.multipliers[static_cast<size_t>(k) * n + i] / disc.GetMesh().Step(k);
        c.max_scaled_midpoint_error = std::max(c.max_scaled_midpoint_error, std::fabs(lmid - lbar) / scale);
      }
  }
  if (m > 0) {
    std::vector<double> u;
    st = disc.Controls(z, &u);
    if (!st.ok()) throw EvalError(st.code, "indirect controls: " + st.message);
    for (int k = 0; k < N; ++k)
      for (int j = 0; j < m; ++j)
        c.max_control_error = std::max(c.max_control_error, std::fabs(s.ControlAtMidpoint(k, j) - u[static_cast<size_t>(k) * m + j]));
  }
  return c;
}

std::string DirectComparison::Report(const Problem& problem) const {
  char line[256];
  std::string out;
  std::snprintf(line, sizeof line, "objective: direct %.12g, indirect %.12g, gap %.3e (relative %.3e)\n", direct_objective,
                indirect_objective, objective_gap, relative_objective_gap);
  out += line;
  for (size_t i = 0; i < costate_error.size(); ++i) {
    std::snprintf(line, sizeof line, "  %-20s max |error| %.3e, relative to max |lambda| %.3e\n",
                  problem.CostateNames()[i].c_str(), costate_error[i], scaled_costate_error[i]);
    out += line;
  }
  std::snprintf(line, sizeof line, "mu_k / h_k against the indirect midpoint costates: %.3e (relative)\n",
                max_scaled_midpoint_error);
  out += line;
  std::snprintf(line, sizeof line, "states: max |error| %.3e; controls: max |error| %.3e\n", max_state_error, max_control_error);
  out += line;
  return out;
}

}  // namespace costate
