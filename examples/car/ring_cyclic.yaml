# Minimum lap time of a single-track (bicycle) race car: the PERIODIC lap (every state the same at the
# end as at the start, their common value free: a lap of a race) of the embedded circuit costate_ring.
# The same model as ring.yaml (the open lap, where everything is explained) but for the lines marked
# "# periodic lap" here and "# open lap" there; a test checks that. From the naive start the open lap's
# phases stall (s = 0.5 of the tightening), so it is solved from the open lap (docs/method.md section 8):
#
#   costate solve examples/car/ring.yaml $DATA -o out/car_ring                      # the open lap
#   costate solve examples/car/ring.yaml $DATA -o out/car_ring_u --guess out/car_ring/solution.csv \
#       --continuation u0=30:U         # restarted at its own final speed U (the last u of the open lap)
#   costate solve examples/car/ring_cyclic.yaml $DATA -o out/car_ring_cyclic \
#       --guess out/car_ring_u/solution.csv --no-continuation      # if this fails: without --no-continuation
#
# (without --no-continuation this file's continuation runs: it loosens the penalties to the open lap's
# first-phase values and tightens them again). A periodic lap has no ends (node 0 is node N, inside the
# loop), so no constraints_at_ends.
#
# Model, in the road's curvilinear coordinates (method.md section 8; written like
# examples/motorcycle/ring.yaml without roll): lateral offset n (to the left), heading alpha relative to
# the road, forward and lateral speed u, v of the centre of mass, yaw rate Omega, steering angle delta
# and the total longitudinal tyre force Fx. Newton-Euler in the car's frame (time derivatives):
#     m (u' - v Omega) = Fx - cD u^2,   m (v' + u Omega) = Fyf + Fyr,   Iz Omega' = lf Fyf - lr Fyr,
# every row divided by sdot = ds/dt (so A is constant here and the lap time is the integral of 1/sdot).
# Tyres: the simplified magic formula per axle (two tyres of load N/2 each),
#     Fy = D sin(C atan(B a - E (B a - atan(B a)))),   D = mu N (1 + eps N / (2 Fz0)),
# with the slips a_f = delta - (v + lf Omega)/u and a_r = -(v - lr Omega)/u, and each axle's force in its
# friction ellipse Fx^2 + Fy^2 <= D^2 (exterior penalty; D is the formula's peak, so the limit is the
# tyre's own), and each slip below 0.95 of the formula's peak slip tan(tan(pi/(2 C)))/B (E = 1): past
# the peak the force falls as the slip grows, and at it dFy/da = 0, so the steering loses its grip on
# the front axle and the lap's continuation meets a fold there (measured, 1000 intervals: Melbourne
# stopped in 'tighten the penalties' with front slips past the peak, Yas Marina at the end of
# 'magic-formula tyres' with its front tyre at the peak; a limit at the peak itself stalled Austin). The limit costs 3 to 10 ms of lap time on the ten circuits, 0.9 % of the
# front axle's peak force. Longitudinal load transfer N_f = (m g lr - h Fx)/(lf + lr), N_r = m g - N_f; rear-wheel
# drive, braking split brake_front : 1 - brake_front; engine power u Fx <= P; |delta| <= 0.35 rad.
# Controls: the steering rate and the rate of Fx (cosine-log barriers), as for the motorcycle; then the
# controls are eliminated in closed form and every limit is a path constraint on the states.
#
# Parameters: TUMFTM global_racetrajectory_optimization, params/racecar.ini (LGPL-3.0, listed in
# ../shared/design/vehicles.md; the point mass of examples/laps is the same car): m = 1200 kg, lf = 1.6 m,
# lr = 1.4 m, CoG height 0.38 m, Iz = 1200 kg m^2, drag 0.75 kg/m, power 230 kW, brake split 0.6 front,
# rear drive, steering <= 0.35 rad, mu = 1.0, tyre B = 10, C = 2.5, E = 1.0, eps = -0.1, Fz0 = 3000 N.
# Not used: its downforce, drive- and brake-force limits, rolling resistance. Assumed here: steering
# rate <= 1 rad/s, |Fx'| <= 50 kN/s, 0.8 m margin to the edges (half the 1.6 m track).
#
# Continuation (from the naive start: centre line, u = u0): with linear tyres of the formula's slope at
# zero slip (tyre_mf = 0: Fy = D B C a) the car first tracks the centre line, then trades tracking for
# lap time with loose penalties (tolerances 1: few penalties switch on or off while the line moves,
# examples/laps/README.md); the tolerances tighten to 0.1; then the tyres become the magic formula
# (tyre_mf 0 -> 1: the formula saturates, so from a poor start, or with penalties loose enough to
# let the slips pass the peak, Newton meets slips where dFy/da changes sign); then the penalties
# tighten and the rate barriers sharpen. 625 Newton iterations at 1000 intervals, 801 with the
# tolerances at 0.1 from the start.
name: car_ring_cyclic
independent: s
domain: [0, L]
constants:
  L: 3625.5262348686997   # m, the road's length (costate_ring)
  m: 1200
  Iz: 1200
  lf: 1.6
  lr: 1.4
  h: 0.38
  g: 9.81
  mu: 1.0
  B: 10
  C: 2.5
  E: 1.0
  eps: -0.1
  Fz0: 3000
  cD: 0.75
  P: 230000
  delta_rate: 1
  Fx_rate: 50000
  brake_front: 0.6
  margin: 0.8
  slip_max: 0.0844275   # rad, 0.95 tan(tan(pi/(2 C)))/B: below the formula's peak (0.08887 rad for B, C, E above)
  tyre_mf: 1      # 1: the magic formula; 0: linear tyres of the same slope at zero slip (continuation)
  w_time: 1
  w_track: 0
  u_ref: 20      # m/s, the speed scale of the tracking term
  n_ref: 1
# the road and its quasi-steady speed (costate track export --qss grip=8.83 --qss power=191.667
# --qss drag=6.25e-4: 0.9 mu g, the formula's peak at the static axle loads; P/m; cD/m)
data: [kappa, wL, wR, V_qss, ax_qss, ay_qss]
states: [n, alpha, u, v, Omega, delta, Fx]
controls: [jdelta, jF]
definitions:
  K: kappa(s)
  sdot: (u*cos(alpha) - v*sin(alpha))/(1 - n*K)
  Nf: (m*g*lr - h*Fx)/(lf + lr)
  Nr: m*g - Nf
  Fxf: -brake_front*rpos(-Fx, 200)
  Fxr: Fx - Fxf
  af: delta - (v + lf*Omega)/u
  ar: -(v - lr*Omega)/u
  Df: mu*Nf*(1 + eps*Nf/(2*Fz0))
  Dr: mu*Nr*(1 + eps*Nr/(2*Fz0))
  Fyf: Df*(tyre_mf*sin(C*atan(B*af - E*(B*af - atan(B*af)))) + (1 - tyre_mf)*B*C*af)
  Fyr: Dr*(tyre_mf*sin(C*atan(B*ar - E*(B*ar - atan(B*ar)))) + (1 - tyre_mf)*B*C*ar)
dynamics:
  implicit:
    - der(n) - (u*sin(alpha) + v*cos(alpha))/sdot
    - der(alpha) - Omega/sdot + K
    - m*der(u) - (m*v*Omega + Fx - cD*u^2)/sdot
    - m*der(v) + (m*u*Omega - Fyf - Fyr)/sdot
    - Iz*der(Omega) - (lf*Fyf - lr*Fyr)/sdot
    - der(delta) - delta_rate*jdelta/sdot
    - der(Fx) - Fx_rate*jF/sdot
cost:
  lagrange: w_time/sdot + w_track*((n/n_ref)^2 + ((u - V_qss(s))/u_ref)^2)
controls_bounds:
  jdelta: {min: -1, max: 1, penalty: cos_log, epsilon: 1e-3, tolerance: 1e-2}
  jF: {min: -1, max: 1, penalty: cos_log, epsilon: 1e-3, tolerance: 1e-2}
constraints:
  adherence_front: {expr: (Fxf^2 + Fyf^2)/Df^2 - 1, penalty: exterior, epsilon: 1e-3, tolerance: 1e-2}
  adherence_rear: {expr: (Fxr^2 + Fyr^2)/Dr^2 - 1, penalty: exterior, epsilon: 1e-3, tolerance: 1e-2}
  slip_front: {expr: af/slip_max, min: -1, max: 1, penalty: exterior, epsilon: 1e-3, tolerance: 1e-2}
  slip_rear: {expr: ar/slip_max, min: -1, max: 1, penalty: exterior, epsilon: 1e-3, tolerance: 1e-2}
  engine: {expr: u*Fx/P - 1, penalty: exterior, epsilon: 1e-3, tolerance: 1e-2}
  steering: {expr: delta, min: -0.35, max: 0.35, penalty: exterior, epsilon: 1e-3, tolerance: 1e-2}
  road: {expr: n, min: margin - wR(s), max: wL(s) - margin, penalty: exterior, epsilon: 1e-2, tolerance: 0.01}
boundary:
  cyclic: [n, alpha, u, v, Omega, delta, Fx]   # periodic lap
guess:
  # the centre line at the quasi-steady speed, in the steady turn of linear tyres: both axles at
  # the slip a_s = ay/(0.9 mu g B C) (so delta = (lf + lr) kappa, v = u (lr kappa - a_s)), yaw rate
  # u kappa, the drive force of the speed profile with its drag
  states: {u: V_qss(s), v: V_qss(s)*(lr*kappa(s) - ay_qss(s)/(0.9*mu*g*B*C)), Omega: V_qss(s)*kappa(s), delta: (lf + lr)*kappa(s), Fx: m*ax_qss(s) + cD*V_qss(s)^2}
mesh: {intervals: 1500}
continuation:   # periodic lap
  # from the open lap's solution (--guess): the penalties loosened, then tightened again   # periodic lap
  - name: from the open lap   # periodic lap
    blend: {adherence_front_tolerance: [0.1, 1e-2], adherence_rear_tolerance: [0.1, 1e-2], slip_front_tolerance: [0.1, 1e-2], slip_rear_tolerance: [0.1, 1e-2], road_tolerance: [0.1, 0.01], jdelta_epsilon: [1e-2, 1e-3], jF_epsilon: [1e-2, 1e-3]}   # periodic lap
