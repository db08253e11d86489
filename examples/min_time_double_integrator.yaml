# Minimum-time rest-to-rest motion of a double integrator with a bounded force.
#
#   minimize   T
#   subject to x' = v,  v' = F,  |F| <= 1,  (x, v)(0) = (0, 0),  (x, v)(T) = (2, 0),  T free.
#
# Source: the textbook bang-bang problem (e.g. Kirk, Optimal Control Theory, section 5.3): full
# acceleration for T/2, full braking for T/2, 2 = (T/2)^2. Known optimum: T* = 2 sqrt(2) =
# 2.82842712475 (the penalised problem is slightly slower: the barrier keeps |F| < 1 and adds
# integral P(F) dt to the cost).
#
# The bound |F| <= 1 is a cosine-log barrier; F enters b linearly and the cost only through the
# barrier, so it is eliminated in closed form, F = atan(...) (method.md section 5), and always stays
# strictly inside (-1, 1). The final time is free: T is the last state on the rescaled domain [0, 1].
# The continuation lowers the barrier epsilon towards the bang-bang limit.
# costate solve (200 intervals, after the continuation to epsilon = 1e-5): T = 2.828434, J = 2.828512.
name: min_time_double_integrator
independent: t
domain: [0, {free: T, guess: 2.8}]
states: [x, v]
controls: [F]
dynamics:
  ode:
    x: v
    v: F
cost: {final: T}
controls_bounds:
  F: {min: -1, max: 1, penalty: cos_log, epsilon: 1e-2, tolerance: 1e-2}
boundary:
  initial: {x: 0, v: 0}
  final: {x: 2, v: 0}
guess:
  states:
    v: 1.4*sin(pi*t/2.8)
  costates:
    v: 0.5 - t/2.8
mesh: {intervals: 200}
continuation:
  - name: sharpen the force bound
    blend: {F_epsilon: [1e-2, 1e-5]}
