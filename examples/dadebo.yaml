# A fixed-end linear-quadratic problem with a closed-form solution.
#
#   minimize   J = integral_0^1 (x^2 + u^2) dt
#   subject to x' = u,   x(0) = 1,   x(1) = 1.
#
# Source: a linear-quadratic test problem found in optimal-control benchmark collections under the
# name of Dadebo (iterative dynamic programming tests). Euler-Lagrange: x'' = x, so the optimal
# state is x = cosh(t - 1/2) / cosh(1/2), u = x', and J = [x x']_0^1. Known optimum:
# J* = 2 tanh(1/2) = 0.924234314520.
# costate solve (100 intervals): J = 0.9242409.
name: dadebo
independent: t
domain: [0, 1]
states: [x]
controls: [u]
dynamics:
  ode: {x: u}
cost: {lagrange: x^2 + u^2}
boundary:
  initial: {x: 1}
  final: {x: 1}
mesh: {intervals: 100}
