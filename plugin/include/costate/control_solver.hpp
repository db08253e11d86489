// The controls at one point: g(z, y, u) = 0 solved for u within the model's control bounds
// (method.md section 3), shared by the collocation (Discretisation, at each midpoint), the IDAS
// shooting (at each integrator point) and the direct start.
//
//   costate::ControlSolver controls(problem, {});
//   bool bounded = false;
//   EvalStatus st = controls.StartInside(&point, u, &bounded, where);   // u strictly inside the bounds
//   if (st.ok()) st = controls.Solve(&point, u, bounded, where);       // the root in u
//
// `point` is the plugin's costate_point with everything but u set; its u is left pointing at `u`.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "costate/nonlinear_system.hpp"
#include "costate/problem.hpp"

namespace costate {

struct ControlSolverOptions {
  int max_iterations = 50;
  double tolerance = 1e-12;  // converged when every |du_i| <= tolerance (1 + |u_i|)
  // Equilibrate the rows of dg/du before its LU factorisation (each row divided by its largest
  // entry): the shooting's choice, for controls of very different scales along a trajectory. The
  // collocation keeps the plain LU its results were measured with.
  bool row_scaling = false;
};

class ControlSolver {
 public:
  ControlSolver(const Problem& problem, ControlSolverOptions options);
  ~ControlSolver();
  ControlSolver(ControlSolver&&) noexcept;
  ControlSolver& operator=(ControlSolver&&) noexcept;

  // The bounds at *point (abi.h eval_u_bounds, evaluated at u; without it every control is
  // unbounded) into Bounds(), and u moved strictly inside them: a barrier's P'(u) = r has its only
  // root inside the bounds and tan has others outside (method.md section 5). *bounded tells
  // whether any bound is finite.
  EvalStatus StartInside(costate_point* point, double* u, bool* bounded, const std::function<std::string()>& where);
  // The damped Newton on g = 0 from u (inside the bounds when bounded): natural monotonicity test
  // on |g|, a step that would reach a bound goes half way to it. The root is left in u.
  EvalStatus Solve(costate_point* point, double* u, bool bounded, const std::function<std::string()>& where);
  // The implicit function theorem at a root: du/dy = -(dg/du)^{-1} dg/dy from the plugin's dg/du
  // and dg/dy values (in their patterns' order) into dudy, m x 2n row-major. False when dg/du is
  // singular (the controls are not locally unique functions of y).
  bool Derivatives(const double* dgdu, const double* dgdy, double* dudy);
  // Lower bounds (m) then upper bounds (m) of the last StartInside; infinite where there is none.
  const std::vector<double>& Bounds() const { return bounds_; }

 private:
  struct Dense;  // Eigen's dense LU, kept out of this header
  Problem problem_;
  ControlSolverOptions options_;
  int m_ = 0;
  std::vector<double> bounds_, g_, g_trial_, u_trial_, du_, dgdu_;
  std::unique_ptr<Dense> dense_;
};

}  // namespace costate
