#include "costate/control_solver.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "costate/plugin_output.hpp"

namespace costate {

namespace {

double MaxAbs(const double* v, int n) {
  double a = 0.0;
  for (int i = 0; i < n; ++i) a = std::max(a, std::fabs(v[i]));
  return a;
}

}  // namespace

struct ControlSolver::Dense {
  Eigen::MatrixXd G;            // dg/du
  Eigen::MatrixXd B;            // dg/dy
  Eigen::VectorXd row_scale;    // 1 / max_j |G_ij| (row_scaling), else unused
  Eigen::FullPivLU<Eigen::MatrixXd> lu;

  // LU of G, its rows equilibrated with row_scaling; false when a row is zero or G is singular.
  bool Factorise(bool row_scaling) {
    if (!row_scaling) {
      lu.compute(G);
      return lu.isInvertible();
    }
    row_scale = G.cwiseAbs().rowwise().maxCoeff();
    for (Eigen::Index i = 0; i < row_scale.size(); ++i) {
      if (!(row_scale[i] > 0.0) || !std::isfinite(row_scale[i])) return false;
      row_scale[i] = 1.0 / row_scale[i];
    }
    lu.compute(row_scale.asDiagonal() * G);
    return lu.isInvertible();
  }
  // -G^{-1} rhs, with the factorisation of Factorise.
  template <class Rhs>
  typename Rhs::PlainObject NegativeSolve(bool row_scaling, const Rhs& rhs) {
    if (row_scaling) return -lu.solve(row_scale.asDiagonal() * rhs);
    return -lu.solve(rhs);
  }
};

ControlSolver::ControlSolver(const Problem& problem, ControlSolverOptions options)
    : problem_(problem), options_(options), m_(problem.NumControls()), dense_(std::make_unique<Dense>()) {
  bounds_.assign(2 * static_cast<size_t>(m_), HUGE_VAL);
  std::fill(bounds_.begin(), bounds_.begin() + m_, -HUGE_VAL);
  g_.resize(m_);
  g_trial_.resize(m_);
  u_trial_.resize(m_);
  du_.resize(m_);
  dgdu_.resize(static_cast<size_t>(problem.Pattern(Block::kDgDu).nnz()));
  dense_->G.resize(m_, m_);
  dense_->B.resize(m_, 2 * problem.NumStates());
}

ControlSolver::~ControlSolver() = default;
ControlSolver::ControlSolver(ControlSolver&&) noexcept = default;
ControlSolver& ControlSolver::operator=(ControlSolver&&) noexcept = default;

EvalStatus ControlSolver::StartInside(costate_point* p, double* u, bool* bounded, const std::function<std::string()>& where) {
  const costate_model& model = problem_.Model();
  std::fill(bounds_.begin(), bounds_.begin() + m_, -HUGE_VAL);
  std::fill(bounds_.begin() + m_, bounds_.end(), HUGE_VAL);
  *bounded = false;
  p->u = u;
  if (!model.eval_u_bounds) return {};
  const int brc = model.eval_u_bounds(p, bounds_.data());
  if (brc < 0) return EvalFailure(brc, "eval_u_bounds failed with code " + std::to_string(brc) + where() + " (unrecoverable)");
  if (brc > 0) return EvalFailure(brc, "eval_u_bounds reported a recoverable failure (code " + std::to_string(brc) + ")" + where());
  for (int i = 0; i < m_; ++i) {
    const double lo = bounds_[i], hi = bounds_[m_ + i];
    if (!(lo < hi))  // also NaN
      return EvalFailure(COSTATE_NONFINITE, "empty bounds [" + ShortNumber(lo) + ", " + ShortNumber(hi) + "] of control '" +
                                                problem_.ControlNames()[i] + "'" + where());
    if (!std::isfinite(lo) && !std::isfinite(hi)) continue;
    *bounded = true;
    // A start outside (or on) the bounds moves inside: the middle of a finite interval, else a
    // little inside the one finite bound.
    const double margin = std::isfinite(lo) && std::isfinite(hi) ? 1e-3 * (hi - lo)
                                                                  : 1e-3 * std::max(1.0, std::fabs(std::isfinite(lo) ? lo : hi));
    if (!(u[i] > lo && u[i] < hi))
      u[i] = std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi) : (std::isfinite(lo) ? lo + margin : hi - margin);
  }
  return {};
}

EvalStatus ControlSolver::Solve(costate_point* p, double* u, bool bounded, const std::function<std::string()>& where) {
  const costate_model& model = problem_.Model();
  const BlockPattern& pattern = problem_.Pattern(Block::kDgDu);
  const std::vector<std::string>& names = problem_.ControlNames();
  auto g_name = [&](int e) { return std::make_pair("the control equation of '" + names[e] + "'", std::string("eval_g")); };
  Dense& d = *dense_;
  p->u = u;
  int rc = model.eval_g(p, g_.data());
  EvalStatus st = CheckPluginOutput(rc, g_.data(), m_, "eval_g", g_name, where);
  if (!st.ok()) return st;
  const double tol = options_.tolerance;
  for (int it = 0; it < options_.max_iterations; ++it) {
    p->u = u;
    rc = model.eval_dg_du(p, dgdu_.data());
    st = CheckPluginOutput(
        rc, dgdu_.data(), static_cast<int>(dgdu_.size()), "eval_dg_du",
        [&](int e) {
          return std::make_pair("the control equation of '" + names[pattern.row[e]] + "'", "eval_dg_du, d/d " + names[pattern.col[e]]);
        },
        where);
    if (!st.ok()) return st;
    d.G.setZero();
    for (int e = 0; e < pattern.nnz(); ++e) d.G(pattern.row[e], pattern.col[e]) = dgdu_[e];
    if (!d.Factorise(options_.row_scaling))
      return EvalFailure(COSTATE_NONFINITE,
                         "singular dg/du in the control equations" + where() + " (Newton iteration " + std::to_string(it) + ")");
    Eigen::Map<Eigen::VectorXd>(du_.data(), m_) = d.NegativeSolve(options_.row_scaling, Eigen::Map<const Eigen::VectorXd>(g_.data(), m_));
    bool small = true;
    for (int i = 0; i < m_; ++i) small = small && std::fabs(du_[i]) <= tol * (1.0 + std::fabs(u[i]));
    const double g_norm = MaxAbs(g_.data(), m_);
    // Fraction to the boundary: a step that would reach a bound goes half way to it instead.
    double alpha_max = 1.0;
    if (bounded)
      for (int i = 0; i < m_; ++i) {
        const double target = u[i] + du_[i];
        if (target >= bounds_[m_ + i]) alpha_max = std::min(alpha_max, 0.5 * (bounds_[m_ + i] - u[i]) / du_[i]);
        if (target <= bounds_[i]) alpha_max = std::min(alpha_max, 0.5 * (bounds_[i] - u[i]) / du_[i]);
      }
    double alpha = alpha_max;
    while (true) {
      for (int i = 0; i < m_; ++i) u_trial_[i] = u[i] + alpha * du_[i];
      p->u = u_trial_.data();
      rc = model.eval_g(p, g_trial_.data());
      if (rc < 0) {
        p->u = u;
        return CheckPluginOutput(rc, g_trial_.data(), m_, "eval_g", g_name, where);
      }
      const bool finite = rc == 0 && FirstNonFinite(g_trial_.data(), m_) < 0;
      // Natural monotonicity test on |g|; near the root round-off decides, so a step that is
      // already below the tolerance is taken as it is.
      if (finite && (small || MaxAbs(g_trial_.data(), m_) <= (1.0 - alpha / 4.0) * g_norm)) break;
      alpha *= 0.5;
      if (alpha < alpha_max / 1024.0) {
        p->u = u;
        // |g| at the round-off level of its own terms (|dg/du| |u|): no step can reduce it, and u
        // is as accurate as the arithmetic allows (an ill-conditioned dg/du, e.g. several barriers
        // on sums of controls, makes du large there).
        const double roundoff = 1e3 * std::numeric_limits<double>::epsilon() * d.G.cwiseAbs().maxCoeff() *
                                (1.0 + Eigen::Map<const Eigen::VectorXd>(u, m_).cwiseAbs().maxCoeff());
        if (g_norm <= roundoff) return {};
        return EvalFailure(COSTATE_NONFINITE, "the control equations could not be solved" + where() +
                                                  ": damping fell below 1/1024 at Newton iteration " + std::to_string(it) +
                                                  " with |g| = " + ShortNumber(g_norm));
      }
    }
    std::copy(u_trial_.begin(), u_trial_.end(), u);
    std::swap(g_, g_trial_);
    p->u = u;
    bool converged = true;
    for (int i = 0; i < m_; ++i) converged = converged && std::fabs(alpha * du_[i]) <= tol * (1.0 + std::fabs(u[i]));
    if (converged) return {};
  }
  return EvalFailure(COSTATE_NONFINITE, "the control equations did not converge" + where() + " in " +
                                            std::to_string(options_.max_iterations) + " Newton iterations (|g| = " +
                                            ShortNumber(MaxAbs(g_.data(), m_)) + ")");
}

bool ControlSolver::Derivatives(const double* dgdu, const double* dgdy, double* dudy) {
  Dense& d = *dense_;
  const BlockPattern& pgu = problem_.Pattern(Block::kDgDu);
  const BlockPattern& pgy = problem_.Pattern(Block::kDgDy);
  const int ny = 2 * problem_.NumStates();
  d.G.setZero();
  for (int e = 0; e < pgu.nnz(); ++e) d.G(pgu.row[e], pgu.col[e]) = dgdu[e];
  d.B.setZero();
  for (int e = 0; e < pgy.nnz(); ++e) d.B(pgy.row[e], pgy.col[e]) = dgdy[e];
  if (!d.Factorise(options_.row_scaling)) return false;
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<RowMajor>(dudy, m_, ny) = d.NegativeSolve(options_.row_scaling, d.B);
  return true;
}

}  // namespace costate
