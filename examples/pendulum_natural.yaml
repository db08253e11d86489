# Pendulum in natural coordinates (x1, y1), y downward, the rod length kept by a penalty
# formulation (method.md section 1), swung up by a bounded torque from hanging at rest to a free
# final angle at rest, rewarded for height at the end.
#
# Results (tests/multibody, from the optimum of pendulum_theta.yaml mapped to these coordinates):
# alpha = 1e3, 400 intervals: J = 4.792061 (the explicit form x' = -A^{-1} b and Ipopt's direct
# transcription give the same number: the momentum form of docs/method.md section 3). At alpha = 1e4,
# extrapolated from 800 and 1600 intervals: J = 4.783612 against 4.783519 in theta (the penalty's bias,
# 2e-5 relative, falls as 1/alpha); the angle atan2(x1, y1) follows theta to 6e-5 rad, the rod length
# stays within 2e-5 of L; Newton needs 5 iterations from the mapped start.
# Limitation: from the guess below (zero costates) Newton does not converge at any alpha tried
# (10 .. 1e4), nor do KINSOL or Ceres: the stiff penalty makes the zero-costate start too far. Start
# from a mapped solution (tests/multibody/lagrangian_test.cpp, NaturalFromMinimal) with --guess.
name: pendulum_natural
independent: t
domain: [0, 3]
constants: {L: 1, g: 9.81, m: 1, alpha: 1e3, xi: 1, w: 10}
states: [x1, y1, vx, vy]
controls: [tau]
definitions:
  Phi:   x1^2 + y1^2 - L^2
  dPhi:  2*(x1*vx + y1*vy)
  ddPhi: 2*(vx^2 + vy^2) + 2*(x1*der(vx) + y1*der(vy))
  pen:   alpha*(ddPhi + 2*xi*w*dPhi + w^2*Phi)
dynamics:
  implicit:
    - der(x1) - vx
    - der(y1) - vy
    - m*der(vx) + 2*x1*pen - tau*y1/L^2
    - m*der(vy) + 2*y1*pen - m*g + tau*x1/L^2
cost: {lagrange: tau^2/2, final: 10*y1}
# Boundary maps from physical to dependent coordinates (method.md section 1). At the final end
# only the physical conditions are imposed: the angle is free and the angular velocity is zero.
# The radial distance r_f and its rate rdot_f are free parameters: the penalty formulation makes
# the radial motion an uncontrollable, stable O(1/alpha) oscillation, so fixing it at the end as
# well (x1 = L sin(theta_f), vx = vy = 0) would over-determine the problem.
boundary:
  parameters: {theta_f: 2.3, r_f: 1, rdot_f: 0}
  initial: {x1: 0, y1: L, vx: 0, vy: 0}
  final:   {x1: r_f*sin(theta_f), y1: r_f*cos(theta_f), vx: rdot_f*sin(theta_f), vy: rdot_f*cos(theta_f)}
controls_bounds: {tau: {min: -5, max: 5, penalty: cos_log, epsilon: 1e-3, tolerance: 1e-2}}
mesh: {intervals: 400}
# The guess is a swing th(t) = 2.3 (t/3)^2 + sin(2 pi t/3)/2 (the optimum of pendulum_theta.yaml ends near 2.3),
# mapped to natural coordinates (hanging at rest is a symmetric point where the Jacobian is singular).
guess:
  states:
    x1: L*sin(2.3*(t/3)^2 + 0.5*sin(2*pi*t/3))
    y1: L*cos(2.3*(t/3)^2 + 0.5*sin(2*pi*t/3))
    vx: L*cos(2.3*(t/3)^2 + 0.5*sin(2*pi*t/3))*(4.6*t/9 + pi/3*cos(2*pi*t/3))
    vy: -L*sin(2.3*(t/3)^2 + 0.5*sin(2*pi*t/3))*(4.6*t/9 + pi/3*cos(2*pi*t/3))
