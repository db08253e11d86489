# Minimum lap time of a point-mass car on the embedded circuit costate_ring, open lap.
name: point_mass_ring_cyclic
independent: s
domain: [0, 3625.5262348686997]
constants:
  m: 1200
  P: 230000
  cD: 0.75
  mu: 1.0
  g: 9.81
  margin: 0.8
  jx_max: 1000
  jy_max: 1000
  w_time: 1
  w_track: 0
  V_ref: 20
data: [kappa, wL, wR]
states: [n, alpha, V, ax, ay]
controls: [jx, jy]
definitions:
  K: kappa(s)
  sdot: V*cos(alpha)/(1 - n*K)
dynamics:
  ode:
    n: (1 - n*K)*tan(alpha)
    alpha: ay/(V*sdot) - K
    V: (ax - cD*V^2/m)/sdot
    ax: jx_max*jx/sdot
    ay: jy_max*jy/sdot
cost:
  lagrange: w_time/sdot + w_track*((n/margin)^2 + ((V - V_ref)/V_ref)^2)
controls_bounds:
  jx: {min: -1, max: 1, penalty: cos_log, epsilon: 1e-3, tolerance: 1e-2}
  jy: {min: -1, max: 1, penalty: cos_log, epsilon: 1e-3, tolerance: 1e-2}
constraints:
  friction: {expr: (ax/(mu*g))^2 + (ay/(mu*g))^2 - 1, penalty: exterior, epsilon: 1e-3, tolerance: 1e-2}
  engine: {expr: m*V*ax/P - 1, penalty: exterior, epsilon: 1e-3, tolerance: 1e-2}
  road: {expr: n, min: margin - wR(s), max: wL(s) - margin, penalty: exterior, epsilon: 1e-2, tolerance: 0.01}
boundary:
  cyclic: [n, alpha, V, ax, ay]
guess:
  states: {V: 20}
mesh: {intervals: 500}
continuation:
  - name: leave the centre line
    blend: {w_time: [0, 1], w_track: [1e-2, 1e-6], friction_tolerance: [0.1, 0.1], engine_tolerance: [0.1, 0.1], road_tolerance: [0.1, 0.1], jx_epsilon: [1e-2, 1e-2], jy_epsilon: [1e-2, 1e-2]}
  - name: tighten the penalties
    blend: {w_track: [1e-6, 0], friction_tolerance: [0.1, 1e-2], engine_tolerance: [0.1, 1e-2], road_tolerance: [0.1, 0.01], jx_epsilon: [1e-2, 1e-2], jy_epsilon: [1e-2, 1e-2]}
  - name: sharpen the force rates
    blend: {jx_epsilon: [1e-2, 1e-3], jy_epsilon: [1e-2, 1e-3]}
