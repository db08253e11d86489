# The pendulum of pendulum_natural.yaml with its residuals expanded by hand: no definitions and no
# der() of expressions, the penalty alpha (Phi'' + 2 xi w Phi' + w^2 Phi) of the rod written out with
# Phi = x1^2 + y1^2 - L^2, Phi' = 2 (x1 vx + y1 vy), Phi'' = 2 (vx^2 + vy^2) + 2 (x1 vx' + y1 vy'). The third
# form of the same model (with pendulum_natural.yaml's der() of definitions and pendulum_lagrangian.yaml's
# lagrangian: section): tests/multibody checks that all three have the same A(x) and b and the same optimum.
name: pendulum_natural_expanded
independent: t
domain: [0, 3]
constants: {L: 1, g: 9.81, m: 1, alpha: 1e3, xi: 1, w: 10}
states: [x1, y1, vx, vy]
controls: [tau]
dynamics:
  implicit:
    - der(x1) - vx
    - der(y1) - vy
    - (m + 4*alpha*x1^2)*der(vx) + 4*alpha*x1*y1*der(vy) + 2*alpha*x1*(2*(vx^2 + vy^2) + 4*xi*w*(x1*vx + y1*vy) + w^2*(x1^2 + y1^2 - L^2)) - tau*y1/L^2
    - 4*alpha*x1*y1*der(vx) + (m + 4*alpha*y1^2)*der(vy) + 2*alpha*y1*(2*(vx^2 + vy^2) + 4*xi*w*(x1*vx + y1*vy) + w^2*(x1^2 + y1^2 - L^2)) - m*g + tau*x1/L^2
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
