# A periodic optimal control problem whose optimum is not the steady state.
#
#   minimize   J = integral_0^1 ((x1^2 + x2^4) / 4 - x2^2 / 2 + b u^2 / 2) dt
#   subject to x1' = x2,  x2' = u,  x1(0) = x1(1),  x2(0) = x2(1)   (periodic).
#
# Source: a periodic test problem in the style of the "periodic optimal control" benchmarks (the
# steady state x = 0, J = 0, is a stationary point but not optimal because -x2^2/2 rewards motion).
# Known optimum for b = 1e-2: J* = -0.0607423236 (checked with scipy's solve_bvp, tolerance 1e-8).
#
# Cyclic states use one boundary parameter for both ends; its row is lambda(0) - lambda(1)
# (method.md section 2). Written with `cyclic: [x1, x2]` the problem is correct but its discrete
# Jacobian is singular (every time shift of the optimum is optimal), so below the phase is pinned
# with x1(0) = x1(1) = 0 and only x2 is cyclic (tests/symbolic/derivation_test.cpp derives both
# forms). The guess must not be the trivial x = 0 (a stationary point): a sine of one period.
# The control is eliminated in closed form, u = lambda_x2 / b.
# costate solve (200 intervals): J = -0.0607259.
name: periodic
independent: t
domain: [0, 1]
constants: {b: 1e-2}
states: [x1, x2]
controls: [u]
dynamics:
  ode:
    x1: x2
    x2: u
cost: {lagrange: (x1^2 + x2^4)/4 - x2^2/2 + b*u^2/2}
# The problem is autonomous, so every time shift of a periodic optimum is optimal too: the
# Jacobian of the discretised conditions is singular along that shift. The phase is pinned by
# x1(0) = x1(1) = 0 (x1 is still periodic, and some shift of the optimum passes through 0).
boundary:
  initial: {x1: 0}
  final: {x1: 0}
  cyclic: [x2]
guess:
  states:
    x1: 0.1*sin(2*pi*t)
    x2: 0.2*pi*cos(2*pi*t)
  costates:
    x2: -b*0.4*pi^2*sin(2*pi*t)
  controls:
    u: -0.4*pi^2*sin(2*pi*t)
mesh: {intervals: 200}
