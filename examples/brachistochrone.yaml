# Brachistochrone: the curve of fastest descent from rest at the origin to (5, 2), y downward.
#
#   minimize   T
#   subject to x' = v sin(theta),  y' = v cos(theta),  v' = g cos(theta),
#              (x, y, v)(0) = (0, 0, 0),  (x, y)(T) = (5, 2),  v(T) free,  T free.
#
# Source: Johann Bernoulli (1696); the solution is the cycloid x = R (phi - sin phi),
# y = R (1 - cos phi) through (5, 2): phi_f = 3.8196651360, R = 1.1243640633, theta = phi / 2
# grows linearly in time, theta(t) = w t with w = sqrt(g / R) / 2 = 1.4768997938.
# Known optimum: T* = phi_f sqrt(R / g) = 1.29313618705.
#
# Free final time (method.md section 2): the domain is rescaled to [0, 1] and T becomes the last
# state (T' = 0, free at both ends: lambda_T(0) = 0, lambda_T(1) = -1 because of the cost T).
# theta enters b nonlinearly and the cost not at all, so g = dH/dtheta has no closed form: the
# controls are found by the inner Newton iteration (COSTATE_CONTROLS_NEWTON). That iteration needs
# dg/dtheta != 0, which fails for zero costates (the default guess); so the guess below is the
# analytic cycloid with its costates (lambda = -p, p the textbook costate of H = 1 + p.F = 0):
# lambda_x = -p_x = 0.15055044, lambda_y = -p_y = -0.05309205,
# lambda_v = 1/g + p_x (1 - cos(w t))/w + p_y sin(w t)/w, lambda_T = -t/T.
# No regularising control cost is needed with this guess. Guesses are written in the original
# time t on [0, 1.3] (the guess of T).
# costate solve (200 intervals): T = 1.2931411, v(T) = 6.26418.
name: brachistochrone
independent: t
domain: [0, {free: T, guess: 1.3}]
constants: {g: 9.81, x_f: 5, y_f: 2}
states: [x, y, v]
controls: [theta]
dynamics:
  ode:
    x: v*sin(theta)
    y: v*cos(theta)
    v: g*cos(theta)
cost: {final: T}
boundary:
  initial: {x: 0, y: 0, v: 0}
  final: {x: x_f, y: y_f}
guess:
  states:
    x: 1.1243640633*(2*1.4768997938*t - sin(2*1.4768997938*t))
    y: 1.1243640633*(1 - cos(2*1.4768997938*t))
    v: 2*sqrt(g*1.1243640633)*sin(1.4768997938*t)
  costates:
    x: 0.15055044
    y: -0.05309205
    v: 1/g - 0.15055044*(1 - cos(1.4768997938*t))/1.4768997938 + 0.05309205*sin(1.4768997938*t)/1.4768997938
    T: -t/1.3
  controls:
    theta: 1.4768997938*t
mesh: {intervals: 200}
