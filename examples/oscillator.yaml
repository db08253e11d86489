# Minimum-energy control of a harmonic oscillator, rest-to-rest over a long horizon.
#
#   minimize   J = integral_0^20 u^2 / 2 dt
#   subject to x' = v,  v' = -x + u,   (x, v)(0) = (-0.5, 1),   (x, v)(20) = (0, 0).
#
# Source: the linear minimum-energy problem (e.g. Bryson & Ho, ch. 5): J* = d^T W^-1 d / 2 with the
# controllability Gramian W over [0, 20] and d = -exp(20 A) x(0). Known optimum:
# J* = 0.0598424760 (Gramian computed with scipy, Simpson rule on 40001 points).
# The control is eliminated in closed form: u = lambda_v.
# costate solve (400 intervals): J = 0.0598804.
name: oscillator
independent: t
domain: [0, 20]
constants: {omega: 1}
states: [x, v]
controls: [u]
dynamics:
  ode:
    x: v
    v: -omega^2*x + u
cost: {lagrange: u^2/2}
boundary:
  initial: {x: -0.5, v: 1}
  final: {x: 0, v: 0}
mesh: {intervals: 400}
