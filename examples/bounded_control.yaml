# Maximum distance in fixed time with a bounded force, ending at rest: a terminal-cost problem.
#
#   minimize   J = -x(3)
#   subject to x' = v,  v' = u,  |u| <= 1,  (x, v)(0) = (0, 0),  v(3) = 0,  x(3) free.
#
# Source: the bang-bang double integrator (e.g. Kirk, Optimal Control Theory, section 5.4): full
# force u = 1 on [0, 3/2], u = -1 on [3/2, 3]. Known optimum: J* = -x(3) = -(3/2)^2 = -2.25 (the
# barrier keeps |u| < 1, so the penalised optimum is slightly above -2.25 and the integral of the
# barrier is added to it).
#
# u enters b linearly and the cost only through the cosine-log barrier, so g = P'(u) - lambda_v and
# u = (2/pi) atan(lambda_v / (c pi / 2)) exactly (method.md section 5): COSTATE_CONTROLS_CLOSED_FORM.
# costate solve (300 intervals, after the continuation to epsilon = 1e-5): J = -2.2499069,
# x(3) = 2.2499928.
name: bounded_control
independent: t
domain: [0, 3]
constants: {u_max: 1}
states: [x, v]
controls: [u]
dynamics:
  ode:
    x: v
    v: u
cost: {final: -x}
controls_bounds:
  u: {min: -u_max, max: u_max, penalty: cos_log, epsilon: 1e-2, tolerance: 1e-2}
boundary:
  initial: {x: 0, v: 0}
  final: {v: 0}
guess:
  costates:
    v: 1.5 - t
mesh: {intervals: 300}
continuation:
  - name: sharpen the bound
    blend: {u_epsilon: [1e-2, 1e-5]}
