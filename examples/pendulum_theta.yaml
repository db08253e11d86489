# Pendulum swing-up in the minimal coordinate theta: the same problem as pendulum_natural.yaml.
#
#   minimize   J = integral_0^3 tau^2 / 2 dt + 10 y(3),   y = L cos(theta) (y downward)
#   subject to m L^2 theta'' = -m g L sin(theta) + tau,   |tau| <= 5 (cosine-log barrier),
#              theta(0) = 0, theta'(0) = 0 (hanging at rest), theta'(3) = 0, theta(3) free.
#
# The natural-coordinate model maps to this one by x1 = L sin(theta), y1 = L cos(theta): the torque
# term tau (y1, -x1) / L^2 of pendulum_natural.yaml does the virtual work tau d(theta), and its
# penalty-stabilised length constraint tends to the rigid rod as alpha grows. Same constants, same
# cost, same bound (epsilon 1e-3, tolerance 1e-2), so the two optima must agree (up to the penalty
# compliance of the natural model); tests/symbolic/derivation_test.cpp checks the dynamics of the
# two against each other.
#
# Source: the pendulum of the paper's Fig. 2 (Bertolazzi, Biral, Da Lio). Reference optimum
# (scipy solve_bvp with the same barrier, tolerance 1e-8, from the guess below): one swing back
# then up, theta(3) = 2.31518903, J = 4.78351876. Zero torque at rest is also a stationary point
# (J = 10), so the guess must not be the hanging pendulum; the mirror image (theta -> -theta) is
# an equivalent optimum.
# costate solve (400 intervals): J = 4.785288, theta(3) = 2.315031.
name: pendulum_theta
independent: t
domain: [0, 3]
constants: {L: 1, g: 9.81, m: 1}
states: [theta, omega]
controls: [tau]
dynamics:
  implicit:
    - der(theta) - omega
    - m*L^2*der(omega) + m*g*L*sin(theta) - tau
cost: {lagrange: tau^2/2, final: 10*L*cos(theta)}
boundary:
  initial: {theta: 0, omega: 0}
  final: {omega: 0}
controls_bounds: {tau: {min: -5, max: 5, penalty: cos_log, epsilon: 1e-3, tolerance: 1e-2}}
guess:
  states:
    theta: pi*(t/3)^2 + 0.5*sin(2*pi*t/3)
    omega: 2*pi*t/9 + pi/3*cos(2*pi*t/3)
mesh: {intervals: 400}
