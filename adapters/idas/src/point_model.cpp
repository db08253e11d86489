#include "point_model.hpp"

#include "costate/local_pattern.hpp"
#include "costate/plugin_output.hpp"

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <utility>

namespace costate::idas_detail {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// CheckPluginOutput with the entry named by name(entry) and the evaluator as its detail.
template <class Name>
EvalStatus Check(int rc, const double* out, int count, const char* fn, const Name& name, const std::string& where) {
  return CheckPluginOutput(
      rc, out, count, fn, [&](int e) { return std::make_pair(name(e), std::string(fn)); }, [&] { return where; });
}

std::string YName(const Problem& p, int j) {
  return j < p.NumStates() ? p.StateNames()[j] : p.CostateNames()[j - p.NumStates()];
}

}  // namespace

PointModel::PointModel(const Problem& problem, std::vector<double> constants, const std::map<std::string, DataTable>* data,
                       ControlSolveOptions options)
    : problem_(problem), constants_(std::move(constants)), data_(data), options_(options),
      controls_(problem_, ControlSolverOptions{options.max_iterations, options.tolerance, /*row_scaling=*/true}) {
  n_ = problem_.NumStates();
  ny_ = 2 * n_;
  m_ = problem_.NumControls();
  nd_ = problem_.NumData();
  for (const std::string& name : problem_.DataNames()) tables_.push_back(&data_->at(name));
  d_.assign(nd_, 0.0);
  dd_.assign(nd_, 0.0);
  u_.assign(m_, kNaN);
  warm_.assign(m_, kNaN);
  hint_.assign(m_, kNaN);
  guess_.assign(ny_ + m_, 0.0);
  mv_.resize(problem_.Pattern(Block::kM).nnz());
  dmv_.resize(problem_.Pattern(Block::kDMvDy).nnz());
  dndy_.resize(problem_.Pattern(Block::kDnDy).nnz());
  dndu_.resize(problem_.Pattern(Block::kDnDu).nnz());
  dgdy_.resize(problem_.Pattern(Block::kDgDy).nnz());
  dgdu_.resize(problem_.Pattern(Block::kDgDu).nnz());
  out_.resize(ny_);
  dudy_.resize(m_, ny_);
  BuildPattern();
}

std::string PointModel::PointLabel(double z) const {
  return (problem_.FreeFinal() ? "normalised " : "") + problem_.Independent() + " = " + ShortNumber(z);
}

void PointModel::BuildPattern() {
  const BlockPattern& pm = problem_.Pattern(Block::kM);
  const BlockPattern& pdmv = problem_.Pattern(Block::kDMvDy);
  const BlockPattern& pdndy = problem_.Pattern(Block::kDnDy);
  const BlockPattern& pdndu = problem_.Pattern(Block::kDnDu);
  // The DAE Jacobian's pattern at a point (plugin/local_pattern.hpp), as in the Discretisation.
  const std::vector<std::vector<int>> dudy_cols = ControlDependence(problem_);
  const std::vector<char> mask = PointJacobianMask(problem_, dudy_cols);
  std::vector<int> mark(mask.begin(), mask.end());
  for (int& v : mark) v = v ? 1 : -1;

  pattern_ = SparsePattern();
  pattern_.rows = pattern_.cols = ny_;
  pattern_.col_ptr.assign(1, 0);
  int pos = 0;
  for (int c = 0; c < ny_; ++c) {
    for (int r = 0; r < ny_; ++r) {
      int& slot = mark[static_cast<size_t>(c) * ny_ + r];
      if (slot < 0) continue;
      slot = pos++;
      pattern_.row_index.push_back(r);
    }
    pattern_.col_ptr.push_back(pos);
  }
  auto local = [&](int r, int c) { return mark[static_cast<size_t>(c) * ny_ + r]; };
  m_to_p_.resize(pm.nnz());
  for (int e = 0; e < pm.nnz(); ++e) m_to_p_[e] = local(pm.row[e], pm.col[e]);
  dmv_to_p_.resize(pdmv.nnz());
  for (int e = 0; e < pdmv.nnz(); ++e) dmv_to_p_[e] = local(pdmv.row[e], pdmv.col[e]);
  dndy_to_p_.resize(pdndy.nnz());
  for (int e = 0; e < pdndy.nnz(); ++e) dndy_to_p_[e] = local(pdndy.row[e], pdndy.col[e]);
  for (int e = 0; e < pdndu.nnz(); ++e) {
    const int l = pdndu.col[e];
    for (int j : dudy_cols[l]) {
      prod_entry_.push_back(e);
      prod_dudy_.push_back(l * ny_ + j);
      prod_pos_.push_back(local(pdndu.row[e], j));
    }
  }
}

void PointModel::SetControlWarmStart(const double* u) {
  for (int i = 0; i < m_; ++i)
    if (std::isfinite(u[i])) warm_[i] = u[i];
}

void PointModel::SetControlHint(const double* u) { std::copy(u, u + m_, hint_.begin()); }

void PointModel::SetFrozenControls(const double* u) {
  frozen_given_ = u != nullptr;
  if (u) frozen_.assign(u, u + m_);
}

void PointModel::Prepare(double z, const double* y) {
  for (int j = 0; j < nd_; ++j) tables_[j]->Evaluate(z, &d_[j], &dd_[j]);
  point_ = costate_point{};
  point_.z = z;
  point_.y = y;
  point_.u = u_.data();
  point_.c = constants_.data();
  point_.d = d_.data();
  point_.dd = dd_.data();
  point_.v = nullptr;
}

EvalStatus PointModel::SolveControls(double z) {
  if (m_ == 0) return {};
  if (frozen_given_) {
    u_ = frozen_;
    point_.u = u_.data();
    return {};
  }
  const std::string where = " at " + PointLabel(z);
  if (problem_.GetControlMode() == ControlMode::kClosedForm) {
    point_.u = nullptr;
    const int rc = problem_.Model().eval_u_closed(&point_, u_.data());
    point_.u = u_.data();
    return Check(
        rc, u_.data(), m_, "eval_u_closed", [&](int e) { return "control '" + problem_.ControlNames()[e] + "'"; }, where);
  }
  // Starts: the last root (IDAS moves in small steps), the hint, the model's guess.
  EvalStatus first;
  for (int attempt = 0; attempt < 3; ++attempt) {
    std::vector<double> start(m_, kNaN);
    if (attempt == 0) start = warm_;
    if (attempt == 1) start = hint_;
    if (attempt == 2) {
      costate_point p{};
      p.z = z;
      p.c = constants_.data();
      p.d = d_.data();
      p.dd = dd_.data();
      const int rc = problem_.Model().eval_guess(&p, guess_.data());
      EvalStatus st = Check(
          rc, guess_.data(), ny_ + m_, "eval_guess", [&](int e) { return std::string("the model's guess, entry ") + std::to_string(e); },
          where);
      if (!st.ok()) return first.ok() ? st : first;
      std::copy(guess_.begin() + ny_, guess_.end(), start.begin());
    }
    if (FirstNonFinite(start.data(), m_) >= 0) continue;
    EvalStatus st = NewtonControls(where, &start);
    if (st.ok()) {
      u_ = start;
      warm_ = start;
      point_.u = u_.data();
      return {};
    }
    if (st.code < 0) return st;
    if (first.ok()) first = st;
  }
  point_.u = u_.data();
  return first.ok() ? EvalFailure(COSTATE_NONFINITE, "no start for the control equations" + where) : first;
}


// The bounded damped Newton of the collocation (plugin/control_solver.hpp), with the rows of dg/du
// equilibrated: the control equations of different controls can differ by orders of magnitude (a
// steering rate beside a force rate), and FullPivLU's rank threshold, relative to the largest pivot,
// would call such a system singular.
EvalStatus PointModel::NewtonControls(const std::string& where, std::vector<double>* u) {
  auto at = [&] { return where; };
  bool bounded = false;
  EvalStatus st = controls_.StartInside(&point_, u->data(), &bounded, at);
  if (st.ok()) st = controls_.Solve(&point_, u->data(), bounded, at);
  return st;
}

EvalStatus PointModel::Residual(double z, const double* y, const double* yp, double* r) {
  const costate_model& model = problem_.Model();
  const std::vector<std::string>& eq = problem_.EquationNames();
  const std::string where = " at " + PointLabel(z);
  auto eq_name = [&](int e) { return "equation '" + eq[e] + "'"; };
  const int bad_y = FirstNonFinite(y, ny_), bad_yp = FirstNonFinite(yp, ny_);
  if (bad_y >= 0) return EvalFailure(kNonFiniteInput, "the integrator passed a non-finite " + YName(problem_, bad_y) + where);
  if (bad_yp >= 0)
    return EvalFailure(kNonFiniteInput, "the integrator passed a non-finite derivative of " + YName(problem_, bad_yp) + where);
  Prepare(z, y);
  EvalStatus st = SolveControls(z);
  if (!st.ok()) return st;
  const BlockPattern& pm = problem_.Pattern(Block::kM);
  int rc = model.eval_M(&point_, mv_.data());
  st = Check(rc, mv_.data(), pm.nnz(), "eval_M", [&](int e) { return eq_name(pm.row[e]); }, where);
  if (!st.ok()) return st;
  rc = model.eval_n(&point_, r);
  st = Check(rc, r, ny_, "eval_n", eq_name, where);
  if (!st.ok()) return st;
  for (int e = 0; e < pm.nnz(); ++e) r[pm.row[e]] += mv_[e] * yp[pm.col[e]];
  return Check(0, r, ny_, "the residual M y' + n", eq_name, where);
}

EvalStatus PointModel::Jacobian(double z, const double* y, const double* yp, double cj, double* values) {
  const costate_model& model = problem_.Model();
  const std::vector<std::string>& eq = problem_.EquationNames();
  const std::string where = " at " + PointLabel(z);
  auto block_name = [&](Block b) {
    return [this, b, &eq](int e) { return "equation '" + eq[problem_.Pattern(b).row[e]] + "' (Jacobian)"; };
  };
  auto g_name = [&](Block b) {
    return [this, b](int e) { return "the control equation of '" + problem_.ControlNames()[problem_.Pattern(b).row[e]] + "'"; };
  };
  Prepare(z, y);
  EvalStatus st = SolveControls(z);
  if (!st.ok()) return st;
  int rc = model.eval_M(&point_, mv_.data());
  if (!(st = Check(rc, mv_.data(), static_cast<int>(mv_.size()), "eval_M", block_name(Block::kM), where)).ok()) return st;
  point_.v = yp;
  rc = model.eval_dMv_dy(&point_, dmv_.data());
  point_.v = nullptr;
  if (!(st = Check(rc, dmv_.data(), static_cast<int>(dmv_.size()), "eval_dMv_dy", block_name(Block::kDMvDy), where)).ok())
    return st;
  rc = model.eval_dn_dy(&point_, dndy_.data());
  if (!(st = Check(rc, dndy_.data(), static_cast<int>(dndy_.size()), "eval_dn_dy", block_name(Block::kDnDy), where)).ok())
    return st;
  std::fill(values, values + pattern_.nnz(), 0.0);
  if (m_ > 0 && !frozen_given_) {
    rc = model.eval_dn_du(&point_, dndu_.data());
    if (!(st = Check(rc, dndu_.data(), static_cast<int>(dndu_.size()), "eval_dn_du", block_name(Block::kDnDu), where)).ok())
      return st;
    rc = model.eval_dg_dy(&point_, dgdy_.data());
    if (!(st = Check(rc, dgdy_.data(), static_cast<int>(dgdy_.size()), "eval_dg_dy", g_name(Block::kDgDy), where)).ok())
      return st;
    rc = model.eval_dg_du(&point_, dgdu_.data());
    if (!(st = Check(rc, dgdu_.data(), static_cast<int>(dgdu_.size()), "eval_dg_du", g_name(Block::kDgDu), where)).ok())
      return st;
    if (!controls_.Derivatives(dgdu_.data(), dgdy_.data(), dudy_.data()))
      return EvalFailure(COSTATE_NONFINITE, "singular dg/du in the control equations" + where +
                                            ": the controls are not locally unique functions of y");
    const double* dudy = dudy_.data();
    for (size_t q = 0; q < prod_pos_.size(); ++q) values[prod_pos_[q]] += dndu_[prod_entry_[q]] * dudy[prod_dudy_[q]];
  }
  for (size_t e = 0; e < dmv_to_p_.size(); ++e) values[dmv_to_p_[e]] += dmv_[e];
  for (size_t e = 0; e < dndy_to_p_.size(); ++e) values[dndy_to_p_[e]] += dndy_[e];
  for (size_t e = 0; e < m_to_p_.size(); ++e) values[m_to_p_[e]] += cj * mv_[e];
  const int bad = FirstNonFinite(values, pattern_.nnz());
  if (bad >= 0) {
    int col = 0;
    while (pattern_.col_ptr[col + 1] <= bad) ++col;
    return EvalFailure(COSTATE_NONFINITE, "non-finite value in equation '" + eq[pattern_.row_index[bad]] + "'" + where +
                                          " (Jacobian, d/d " + YName(problem_, col) + ")");
  }
  return {};
}

EvalStatus PointModel::ConsistentDerivative(double z, const double* y, double* yp) {
  std::vector<double> zero(ny_, 0.0), r(ny_, 0.0);
  EvalStatus st = Residual(z, y, zero.data(), r.data());  // r = n(y, u(y, z), z); mv_ = M(y)
  if (!st.ok()) return st;
  const BlockPattern& pm = problem_.Pattern(Block::kM);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(pm.nnz());
  for (int e = 0; e < pm.nnz(); ++e) triplets.emplace_back(pm.row[e], pm.col[e], mv_[e]);
  Eigen::SparseMatrix<double> M(ny_, ny_);
  M.setFromTriplets(triplets.begin(), triplets.end());
  M.makeCompressed();
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(M);
  if (lu.info() != Eigen::Success)
    return EvalFailure(COSTATE_NONFINITE, "the matrix M(y) = [[T, -A^T], [A, 0]] is singular at " + PointLabel(z) +
                                          " (" + lu.lastErrorMessage() + "): no consistent y'");
  Eigen::Map<Eigen::VectorXd> out(yp, ny_);
  out = lu.solve(-Eigen::Map<const Eigen::VectorXd>(r.data(), ny_));
  const int bad = FirstNonFinite(yp, ny_);
  if (lu.info() != Eigen::Success || bad >= 0)
    return EvalFailure(COSTATE_NONFINITE, "non-finite consistent derivative of " + YName(problem_, std::max(bad, 0)) + " at " +
                                          PointLabel(z));
  return {};
}

}  // namespace costate::idas_detail
