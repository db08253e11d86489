# Alp rider (Betts): a stiff linear system whose state norm must ride over a chain of Gaussian
# "peaks", with a quadratic cost pulling the norm down onto the constraint.
#
#   minimize   J = integral_0^20 [100 (x1^2 + x2^2 + x3^2 + x4^2) + 0.01 (u1^2 + u2^2)] dt
#   subject to x1' = -10 x1 + u1 + u2,
#              x2' = -2 x2 + u1 + 2 u2,
#              x3' = -3 x3 + 5 x4 + u1 - u2,
#              x4' = 5 x3 - 3 x4 + u1 + 3 u2,
#     $        x1^2 + x2^2 + x3^2 + x4^2 >= 3 p(t,3,12) + 3 p(t,6,10) + 3 p(t,10,6) + 8 p(t,15,4) + 0.01,
#              p(t, a, b) = exp(-b (t - a)^2),
#              x(0) = (2, 1, 2, 1),  x(20) = (2, 3, 1, -2).
#
# Source: J. T. Betts, Practical Methods for Optimal Control and Estimation Using Nonlinear
# Programming, 2nd ed., SIAM 2010, section 4.11.7 "Alp rider" (pp. 163-165); 3rd ed. example 10.1.
# Published optimum (SOS): J* = 2030.85609 (quoted in the opty example "betts_10_1"; the statement
# above is as in the dt-qp-project example alp-rider and the PSOPT example alpine.cxx).
# The state constraint is an exterior penalty, tightened by continuation; the controls are
# quadratic in the cost and linear in the dynamics: closed form.
# Guess: states linear between the boundary values, controls 0 (defaults), no costates.
# costate solve, default start: not converged on 400 and 800 intervals (from the guess the
# continuation stalls at s = 0.34; the direct start then fails at s = 0: "predicted damping factor
# below lambda_min 1e-08 ... the problem is too nonlinear from this point"). A log_barrier
# version (eps 1 -> 1e-4) reported "converged" with a trajectory that violates the constraint at
# 356 of 401 nodes and a non-finite objective.
#
# literature-reference: 2030.85609
# literature-tolerance: 2e-3
# literature-meshes: 400 800
# literature-category: path-constraint stiff
# literature-looser: alp_epsilon=1:1e2 alp_tolerance=1e-1:1e-2
name: alp_rider
independent: t
domain: [0, 20]
states: [x1, x2, x3, x4]
controls: [u1, u2]
definitions:
  peaks: 3*exp(-12*(t - 3)^2) + 3*exp(-10*(t - 6)^2) + 3*exp(-6*(t - 10)^2) + 8*exp(-4*(t - 15)^2) + 0.01
dynamics:
  ode:
    x1: -10*x1 + u1 + u2
    x2: -2*x2 + u1 + 2*u2
    x3: -3*x3 + 5*x4 + u1 - u2
    x4: 5*x3 - 3*x4 + u1 + 3*u2
cost: {lagrange: 100*(x1^2 + x2^2 + x3^2 + x4^2) + 0.01*(u1^2 + u2^2)}
constraints:
  alp: {expr: x1^2 + x$^2 + x3^2 + x4^2, min: peaks, penalty: exterior, epsilon: 1, tolerance: 1e-1}
boundary:
  initial: {x1: 2, x2: 1, x3: 2, x4: 1}
  final: {x1: 2, x2: 3, x3: 1, x4: -2}
mesh: {intervals: 400}
continuation:
  - name: tighten the norm constraint
    blend:
      alp_epsilon: {from: 1, to: 1e3, geometric: true}
      alp_tolerance: {from: 1e-1, to: 1e-2, geometric: urue}
