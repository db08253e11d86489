# Bryson-Denham problem: a double integrator with a first-order state constraint.
#
#   minimize   J = integral_0^1 u^2 / 2 dt
#   subject to x' = v,  v' = u,  (x, v)(0) = (0, 1),  (x, v)(1) = (0, -1),  x(t) <= l = 1/9.
#
# Source: A. E. Bryson, W. F. Denham, S. E. Dreyfus, "Optimal programming problems with inequality
# constraints I", AIAA J. 1 (1963); Bryson & Ho, Applied Optimal Control, section 3.11. For
# l <= 1/6 the constraint is active on [3l, 1 - 3l]. Known optimum: J* = 4 / (9 l) = 4.
#
# The path constraint x - l <= 0 is an exterior penalty (docs/model-format.md): it adds
# xmax_epsilon * pos(g / xmax_tolerance)^2 to the integrand, so the constraint is slightly violated
# and the cost is slightly below 4; the continuation raises epsilon from 1e-3 to 10 (geometric),
# which makes the violation and the cost defect shrink. The control is eliminated in closed form
# (u = lambda_v).
# costate solve (400 intervals, after the continuation to epsilon = 10): J = 4.00056.
name: bryson_denham
independent: t
domain: [0, 1]
constants: {l: 0.111111111111111111}   # 1/9 (constants are numbers, not expressions)
states: [x, v]
controls: [u]
dynamics:
  ode:
    x: v
    v: u
cost: {lagrange: u^2/2}
constraints:
  xmax: {expr: x - l, penalty: exterior, epsilon: 1e-3, tolerance: 1e-3}
boundary:
  initial: {x: 0, v: 1}
  final: {x: 0, v: -1}
guess:
  states:
    x: t*(1 - t)
    v: 1 - 2*t
mesh: {intervals: 400}
continuation:
  - name: tighten the state constraint
    blend: {xmax_epsilon: {from: 1e-3, to: 10, geometric: true}}
