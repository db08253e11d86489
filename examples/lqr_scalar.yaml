# Scalar linear-quadratic regulator with a terminal weight.
#
#   minimize   J = integral_0^1 (x^2 + 11 u^2) dt + 10 x(1)^2
#   subject to x' = -x + u,   x(0) = 10,   x(1) free.
#
# Source: the standard scalar LQR with a Riccati solution V(t, x) = P(t) x^2,
# -P' = 1 - 2 P - P^2 / 11, P(1) = 10 (e.g. Kirk, Optimal Control Theory, ch. 5; checked with a
# Riccati integration in scipy). Known optimum: J* = 100 P(0) = 135.33407496.
# costate solve (200 intervals, midpoint rule): J = 135.33365 (second-order error in h).
# The control is eliminated in closed form: g = 22 u - lambda = 0, u = lambda / 22.
name: lqr_scalar
description: scalar LQR, x' = -x + u, terminal weight 10
independent: t
domain: [0, 1]
constants: {a: -1, q: 1, r: 11, s: 10, x_init: 10}
states: [x]
controls: [u]
dynamics:
  ode: {x: a*x + u}
cost:
  lagrange: q*x^2 + r*u^2
  final: s*x^2
boundary:
  initial: {x: x_init}
mesh: {intervals: 200}
