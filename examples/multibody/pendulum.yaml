# The pendulum swing-up of examples/pendulum_theta.yaml in natural coordinates (x1, y1), y downward,
# written through `lagrangian:` with its angle as the independent coordinate
# (docs/model-format.md, "Independent coordinates"). The boundary conditions and the guess speak of
# the angle; the generator maps them onto the rod: hanging at rest at the start, at rest with the
# angle free at the end, the rod's own length and rate free there (its penalty decides them).
#
# The penalty alpha = 1e3 makes Newton's region of convergence small in these coordinates. Its
# costate equations carry terms of size alpha times the costates, which vanish at the zero-costate
# guess. Ipopt on the same transcription does not converge either. So the model starts with a soft
# rod (alpha = 1e-2) and stiffens it.
#
# costate solve examples/multibody/pendulum.yaml (400 intervals, default settings):
# J = 4.792061, the optimum of examples/pendulum_natural.yaml (tests/multibody).
name: pendulum_multibody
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
  independent:
    coordinates: {theta: omega}
    positions: {x1: L*sin(theta), y1: L*cos(theta)}
cost: {lagrange: tau^2/2, final: 10*y1}
boundary:
  initial: {theta: 0, omega: 0}
  final: {omega: 0}
controls_bounds: {tau: {min: -5, max: 5, penalty: cos_log, epsilon: 1e-3, tolerance: 1e-2}}
# A swing back and up (hanging at rest is a stationary point, J = 10); omega is its derivative.
guess:
  states:
    theta: pi*(t/3)^2 + 0.5*sin(2*pi*t/3)
mesh: {intervals: 400}
continuation:
  - name: stiffen the rod
    blend: {alpha: [1e-2, 1e3]}
