# The pendulum of pendulum_natural.yaml written through the `lagrangian:` section: the same natural
# coordinates (x1, y1), y downward, the rod length kept by the penalty formulation of method.md
# section 1, the same torque, cost and boundary maps. The generator derives Lagrange's equations;
# they must equal the residuals of pendulum_natural.yaml and pendulum_natural_expanded.yaml, and the
# optimum theirs (tests/multibody: J = 4.783612 at alpha = 1e4, extrapolated; see pendulum_natural.yaml).
name: pendulum_lagrangian
independent: t
domain: [0, 3]
constants: {L: 1, g: 9.81, m: 1, alpha: 1e3, xi: 1, w: 10}
states: [x1, y1, vx, vy]
controls: [tau]
lagrangian:
  coordinates: {x1: vx, y1: vy}
  kinetic: m*(vx^2 + vy^2)/2
  potential: -m*g*y1
  forces: {x1: tau*y1/L^2, y1: -tau*x1/L^2}
  constraints: [x1^2 + y1^2 - L^2]
cost: {lagrange: tau^2/2, final: 10*y1}
boundary:
  parameters: {theta_f: 2.3, r_f: 1, rdot_f: 0}
  initial: {x1: 0, y1: L, vx: 0, vy: 0}
  final:   {x1: r_f*sin(theta_f), y1: r_f*cos(theta_f), vx: rdot_f*sin(theta_f), vy: rdot_f*cos(theta_f)}
controls_bounds: {tau: {min: -5, max: 5, penalty: cos_log, epsilon: 1e-3, tolerance: 1e-2}}
mesh: {intervals: 400}
