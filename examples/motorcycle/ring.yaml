# An open lap of the project's embedded circuit (costate_ring, 3.6 km: costate track export
# embedded:costate_ring -o DIR) by the motorcycle of u_curve.yaml: the same model, continuation and
# boundary conditions (the start fixed, on the centre line, upright, at u0; the end free but upright);
# only the lines marked "# ring" differ (tests/laps laps_models_agree). The README's main job.
# ring_cyclic.yaml is its periodic lap (the lines marked "# open lap" differ). Another road:
# --set L=<its length> (costate track export prints it; bench/lap_vehicles.sh runs Catalunya so).
name: motorcycle_ring
independent: s
domain: [0, L]
constants:
  L: 3625.5262348686997   # m, the road's length   # ring
  m: 240          # kg
  Ix: 18          # kg m^2, roll inertia about the centre of mass
  Iz: 48          # kg m^2, yaw inertia
  a: 0.75         # m, centre of mass to the front contact
  b: 0.75         # m, centre of mass to the rear contact
  h: 0.5          # m, height of the centre of mass
  g: 9.81
  mu: 1.2         # peak friction
  k_alpha: 12     # 1/rad, cornering stiffness per unit load (assumed)
  k_phi: 0.4      # 1/rad, camber stiffness per unit load
  cD: 0.2         # kg/m (assumed)
  P: 50000        # W
  delta_rate: 1.5 # rad/s
  Fx_rate: 20000  # N/s (assumed)
  brake_front: 0.7
  u0: 30          # m/s, the speed on the start line   # ring
  margin: 0.3     # m, the contact line stays this far inside the edges
  phi_max: 1.0    # rad, the largest lean (57 deg; assumed: footpegs and fairing touch down)
  w_time: 1
  w_track: 0
  u_ref: 20
  n_ref: 1
data: [kappa, wL, wR]
states: [n, alpha, u, v, Omega, phi, omega, delta, Fx]
controls: [jdelta, jF]
definitions:
  K: kappa(s)
  sdot: (u*cos(alpha) - v*sin(alpha))/(1 - n*K)
  w: a + b
  Nf: (m*g*b - h*Fx)/w
  Nr: m*g - Nf
  Fxf: -brake_front*rpos(-Fx, 200)
  Fxr: Fx - Fxf
  slip_f: delta - (v + a*Omega)/u
  slip_r: -(v - b*Omega)/u
  Fyf: Nf*(k_alpha*slip_f + k_phi*phi)
  Fyr: Nr*(k_alpha*slip_r + k_phi*phi)
dynamics:
  implicit:
    - der(n) - (u*sin(alpha) + v*cos(alpha))/sdot
    - der(alpha) - Omega/sdot + K
    - m*der(u) - (m*v*Omega + Fx - cD*u^2)/sdot
    - m*(der(v) + h*cos(phi)*der(omega)) + (m*u*Omega - m*h*omega^2*sin(phi) - Fyf - Fyr)/sdot
    - Iz*der(Omega) - (a*Fyf - b*Fyr)/sdot
    - der(phi) - omega/sdot
    - (Ix + m*h^2*cos(phi)^2)*der(omega) + m*h*cos(phi)*der(v) + (m*h*cos(phi)*(u*Omega - h*omega^2*sin(phi)) - m*g*h*sin(phi))/sdot
    - der(delta) - delta_rate*jdelta/sdot
    - der(Fx) - Fx_rate*jF/sdot
cost:
  constraints_at_ends: 1   # m: a free end node obeys the constraints too (seed paper, section 3)   # open lap
  lagrange: w_time/sdot + w_track*((n/n_ref)^2 + ((u - u_ref)/u_ref)^2)
controls_bounds:
  jdelta: {min: -1, max: 1, penalty: cos_log, epsilon: 1e-3, tolerance: 1e-2}
  jF: {min: -1, max: 1, penalty: cos_log, epsilon: 1e-3, tolerance: 1e-2}
constraints:
  adherence_front: {expr: (Fxf^2 + Fyf^2)/(mu*Nf)^2 - 1, penalty: exterior, epsilon: 1e-3, tolerance: 1e-2}
  adherence_rear: {expr: (Fxr^2 + Fyr^2)/(mu*Nr)^2 - 1, penalty: exterior, epsilon: 1e-3, tolerance: 1e-2}
  wheelie: {expr: 0.05 - Nf/(m*g), penalty: exterior, epsilon: 1e-3, tolerance: 1e-2}
  stoppie: {expr: 0.05 - Nr/(m*g), penalty: exterior, epsilon: 1e-3, tolerance: 1e-2}
  engine: {expr: u*Fx/P - 1, penalty: exterior, epsilon: 1e-3, tolerance: 1e-2}
  steering: {expr: delta, min: -0.7, max: 0.7, penalty: exterior, epsilon: 1e-3, tolerance: 1e-2}
  lean: {expr: phi, min: -phi_max, max: phi_max, penalty: exterior, epsilon: 1e-3, tolerance: 1e-2}
  road: {expr: n, min: margin - wR(s), max: wL(s) - margin, penalty: exterior, epsilon: 1e-2, tolerance: 0.01}
boundary:
  initial:   # open lap
    n: {value: 0, switch: fix_n}   # open lap
    alpha: {value: 0, switch: fix_alpha}   # open lap
    u: {value: u0, switch: fix_u}   # open lap
    v: {value: 0, switch: fix_v}   # open lap
    Omega: {value: 0, switch: fix_Omega}   # open lap
    phi: {value: 0, switch: fix_phi}   # open lap
    omega: {value: 0, switch: fix_omega}   # open lap
    delta: {value: 0, switch: fix_delta}   # open lap
    Fx: cD*u0^2   # open lap
  # The roll is an inverted pendulum (unstable): a free final roll lets the motorcycle fall over   # open lap
  # past the end of the road, so it ends upright; everything else is free there.   # open lap
  final: {phi: 0, omega: 0}   # open lap
guess:
  states: {u: u0, Fx: cD*u0^2}
mesh: {intervals: 3000}   # ring
# The continuation of docs/method.md section 8: loose, smooth penalties (tolerances 0.1, the exterior   # open lap
# penalties' bends 2 tolerances wide instead of 1/20) and soft rate barriers (epsilon 0.1: with 1e-2 a   # open lap
# costate crossing zero flips a rate between its bounds at one node and Newton creeps) while the lap   # open lap
# leaves the centre line; then the tracking term goes and tolerances, bends and rate barriers sharpen   # open lap
# together (1000 intervals: the ring in 247 Newton iterations, the nine tumftm circuits in 224 to 321;   # open lap
# with the rates sharpened in a phase of their own after the rest, 275 and 289 to 968).   # open lap
continuation:   # open lap
  - name: leave the centre line   # open lap
    step: 0.5   # open lap
    blend: {w_time: [0, 1], w_track: [1e-2, 1e-6], adherence_front_tolerance: [0.1, 0.1], adherence_rear_tolerance: [0.1, 0.1], road_tolerance: [0.1, 0.1], jdelta_epsilon: [0.1, 0.1], jF_epsilon: [0.1, 0.1], adherence_front_smoothing: [2, 2], adherence_rear_smoothing: [2, 2], wheelie_smoothing: [2, 2], stoppie_smoothing: [2, 2], engine_smoothing: [2, 2], steering_smoothing: [2, 2], lean_smoothing: [2, 2], road_smoothing: [2, 2]}   # open lap
  - name: sharpen the penalties   # open lap
    blend: {w_track: [1e-6, 0], adherence_front_tolerance: [0.1, 1e-2], adherence_rear_tolerance: [0.1, 1e-2], road_tolerance: [0.1, 0.01], adherence_front_smoothing: [2, 0.05], adherence_rear_smoothing: [2, 0.05], wheelie_smoothing: [2, 0.05], stoppie_smoothing: [2, 0.05], engine_smoothing: [2, 0.05], steering_smoothing: [2, 0.05], lean_smoothing: [2, 0.05], road_smoothing: [2, 0.05], jdelta_epsilon: [0.1, 1e-3], jF_epsilon: [0.1, 1e-3]}   # open lap
