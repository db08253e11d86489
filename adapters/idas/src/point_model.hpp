// The necessary conditions at an arbitrary point (z, y, y') of the domain, with the controls
// eliminated (method.md sections 2 and 3), for the IDAS residual and Jacobian:
//
//   F(z, y, y') = M(y) y' + n(y, u(y, z), z)
//   dF/dy + cj dF/dy' = d(M(y) y')/dy + dn/dy + dn/du du/dy + cj M(y),   du/dy = -(dg/du)^{-1} dg/dy
//
// The Discretisation evaluates the same plugin blocks, but only at mesh midpoints with data
// precomputed there; an integrator needs any z, so this class evaluates the data tables at z and
// solves g(y, u) = 0 itself: in closed form (eval_u_closed) or by the same bounded damped Newton
// (eval_g, eval_dg_du, eval_u_bounds), warm-started from its last root, then from a hint (the
// collocated control), then from the model's guess.
//
// Internal to adapters/idas. Not thread-safe (warm start and buffers are mutable state).
#pragma once

#include <Eigen/Dense>
#include <map>
#include <string>
#include <vector>

#include "costate/control_solver.hpp"
#include "costate/data_table.hpp"
#include "costate/nonlinear_system.hpp"
#include "costate/problem.hpp"

namespace costate::idas_detail {

// Recoverable code of a Residual() whose input (y or y') was already non-finite: a consequence of
// an earlier failure, less telling than the evaluator's own message.
constexpr int kNonFiniteInput = 2;

struct ControlSolveOptions {
  int max_iterations = 50;
  double tolerance = 1e-12;  // |du_i| <= tolerance (1 + |u_i|)
};

class PointModel {
 public:
  // The tables must already be checked (one per data function, covering the domain).
  PointModel(const Problem& problem, std::vector<double> constants, const std::map<std::string, DataTable>* data,
             ControlSolveOptions options);

  int NumY() const { return ny_; }
  int NumControls() const { return m_; }
  // Pattern of dF/dy + cj dF/dy' (CSC, rows sorted): the union of M, d(Mv)/dy, dn/dy and the fill
  // of dn/du du/dy.
  const SparsePattern& JacobianPattern() const { return pattern_; }

  // Warm start of the controls (m values; NaN entries ignored) and a fallback hint.
  void SetControlWarmStart(const double* u);
  void SetControlHint(const double* u);
  // Controls given as data instead of solved from g(y, u) = 0: u (m values) is used at every point
  // until changed, and du/dy = 0 (nullptr restores the elimination).
  void SetFrozenControls(const double* u);
  const std::vector<double>& LastControls() const { return u_; }

  // r = M(y) y' + n(y, u(y, z), z). Failures name the equation and the point.
  EvalStatus Residual(double z, const double* y, const double* yp, double* r);
  // values (JacobianPattern().nnz()) = d(M y')/dy + dn/dy + dn/du du/dy + cj M.
  EvalStatus Jacobian(double z, const double* y, const double* yp, double cj, double* values);
  // The consistent y' at (z, y): M(y) y' = -n(y, u(y, z), z), by a sparse LU.
  EvalStatus ConsistentDerivative(double z, const double* y, double* yp);

  // "t = 0.34", or "normalised t = 0.34" for a free-final problem.
  std::string PointLabel(double z) const;

 private:
  void BuildPattern();
  void Prepare(double z, const double* y);  // data at z and the point struct
  EvalStatus SolveControls(double z);
  EvalStatus NewtonControls(const std::string& where, std::vector<double>* u);

  Problem problem_;
  std::vector<double> constants_;
  const std::map<std::string, DataTable>* data_;
  std::vector<const DataTable*> tables_;
  ControlSolveOptions options_;
  int n_ = 0, ny_ = 0, m_ = 0, nd_ = 0;

  std::vector<double> d_, dd_;
  ControlSolver controls_;
  std::vector<double> u_, warm_, hint_, guess_, frozen_;
  bool frozen_given_ = false;
  std::vector<double> mv_, dmv_, dndy_, dndu_, dgdy_, dgdu_, out_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> dudy_;
  costate_point point_{};

  SparsePattern pattern_;
  std::vector<int> m_to_p_, dmv_to_p_, dndy_to_p_;
  std::vector<int> prod_entry_, prod_dudy_, prod_pos_;
};

}  // namespace costate::idas_detail
