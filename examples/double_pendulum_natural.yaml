# The double pendulum of double_pendulum.yaml in natural coordinates: the two point masses at
# (x1, y1) and (x2, y2), y downward, each rod length kept by the penalty formulation of method.md
# section 1 (two holonomic constraints), written through `lagrangian:`. The same torque at the first
# joint (virtual work tau dth1 with th1 = atan2(x1, y1)) and the same task. Its optimum must agree
# with the minimal-coordinate one (tests/multibody: at alpha = 1e4, extrapolated from 300 and 600
# intervals, J = 35.6499 against 35.6502 in th1, th2; rod angles within 2.3e-5 rad, lengths within
# 2.1e-5; 7 Newton iterations from the mapped minimal optimum). As for pendulum_natural.yaml, Newton
# does not converge from the guess below.
name: double_pendulum_natural
independent: t
domain: [0, 3]
constants: {m1: 1, m2: 1, l1: 1, l2: 1, g: 9.81, alpha: 1e3, xi: 1, w: 10}
states: [x1, y1, x2, y2, vx1, vy1, vx2, vy2]
controls: [tau]
lagrangian:
  coordinates: {x1: vx1, y1: vy1, x2: vx2, y2: vy2}
  kinetic: m1*(vx1^2 + vy1^2)/2 + m2*(vx2^2 + vy2^2)/2
  potential: -m1*g*y1 - m2*g*y2
  forces: {x1: tau*y1/l1^2, y1: -tau*x1/l1^2}
  constraints:
    - x1^2 + y1^2 - l1^2
    - (x2 - x1)^2 + (y2 - y1)^2 - l2^2
cost: {lagrange: tau^2/2}
# Only the physical final state is imposed (angles 0.6 and 0.9 at rest): the rod lengths r1, r2
# and their rates are free parameters, as the penalty makes them uncontrollable (see
# pendulum_natural.yaml).
boundary:
  parameters: {r1: 1, r2: 1, rd1: 0, rd2: 0}
  initial: {x1: 0, y1: l1, x2: 0, y2: l1 + l2, vx1: 0, vy1: 0, vx2: 0, vy2: 0}
  final:
    x1: r1*sin(0.6)
    y1: r1*cos(0.6)
    x2: r1*sin(0.6) + r2*sin(0.9)
    y2: r1*cos(0.6) + r2*cos(0.9)
    vx1: rd1*sin(0.6)
    vy1: rd1*cos(0.6)
    vx2: rd1*sin(0.6) + rd2*sin(0.9)
    vy2: rd1*cos(0.6) + rd2*cos(0.9)
controls_bounds: {tau: {min: -30, max: 30, penalty: cos_log, epsilon: 1e-3, tolerance: 1e-2}}
guess:
  states:
    x1: l1*sin(0.6*t/3)
    y1: l1*cos(0.6*t/3)
    x2: l1*sin(0.6*t/3) + l2*sin(0.9*t/3)
    y2: l1*cos(0.6*t/3) + l2*cos(0.9*t/3)
    vx1: 0.2*l1*cos(0.6*t/3)
    vy1: -0.2*l1*sin(0.6*t/3)
    vx2: 0.2*l1*cos(0.6*t/3) + 0.3*l2*cos(0.9*t/3)
    vy2: -0.2*l1*sin(0.6*t/3) - 0.3*l2*sin(0.9*t/3)
mesh: {intervals: 300}
