# A double pendulum in its two minimal angles (from the downward vertical), written through the
# `lagrangian:` section: point masses m1, m2 on massless rods l1, l2; a torque at the first joint
# swings it from hanging at rest to the raised rest position th1 = 0.6, th2 = 0.9 (a held
# position: the torque ends at the static value). The generator derives the textbook mass matrix
#   [[(m1 + m2) l1^2, m2 l1 l2 cos(th1 - th2)], [m2 l1 l2 cos(th1 - th2), m2 l2^2]]
# and the Coriolis terms m2 l1 l2 sin(th1 - th2) (w2^2, -w1^2) (checked in tests/multibody).
name: double_pendulum
independent: t
domain: [0, 3]
constants: {m1: 1, m2: 1, l1: 1, l2: 1, g: 9.81}
controls: [tau]
lagrangian:
  coordinates: {th1: w1, th2: w2}
  kinetic: (m1 + m2)*l1^2*w1^2/2 + m2*l2^2*w2^2/2 + m2*l1*l2*w1*w2*cos(th1 - th2)
  potential: -(m1 + m2)*g*l1*cos(th1) - m2*g*l2*cos(th2)
  forces: {th1: tau}
cost: {lagrange: tau^2/2}
boundary:
  initial: {th1: 0, th2: 0, w1: 0, w2: 0}
  final: {th1: 0.6, th2: 0.9, w1: 0, w2: 0}
controls_bounds: {tau: {min: -30, max: 30, penalty: cos_log, epsilon: 1e-3, tolerance: 1e-2}}
mesh: {intervals: 300}
