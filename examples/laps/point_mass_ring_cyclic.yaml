# Minimum lap time of a point-mass car on the embedded circuit costate_ring: the PERIODIC lap (a lap
# of a race: every state, the forces included, the same at the end as at the start, their common
# value free). The same model as point_mass_ring.yaml (the open lap, where everything below is
# explained), except for the lines marked "# open lap" there and "# periodic lap" here; a test
# checks that. No phase pinning is needed: the road depends on s, so no shift of the lap along s
# is another solution.
#
#   costate track export examples/tracks/costate_ring.yaml -o ring \
#       --qss grip=9.81 --qss power=191.667 --qss drag=6.25e-4     # mu g, P/m, cD/m of this car
#   costate solve examples/laps/point_mass_ring_cyclic.yaml --data ring --mesh 3000 -o out/lap_cyclic
#
# (examples/laps/README.md: results, the checks, the solvers compared.)
#
# Curvilinear coordinates (docs method.md section 8): s is the arclength of the road's reference
# line, kappa(s) its curvature (positive turning left), wL(s), wR(s) the half-widths; n is the
# lateral offset (positive left), alpha the heading of the velocity relative to the road, V the
# speed. A point mass has no side slip, so ds/dt = V cos(alpha) / (1 - n kappa) and every time
# derivative is divided by ds/dt:
#   n'     = V sin(alpha) / sdot            = (1 - n kappa) tan(alpha)
#   alpha' = (ay / V) / sdot - kappa        (the velocity turns at ay / V)
#   V'     = (ax - cD V^2 / m) / sdot       (ax: tyre force / m; drag cD V^2)
# Lap time = integral 1/sdot ds.
#
# Forces as states, their rates as controls. ax and ay (the tyre force per unit mass, along and
# across the velocity) are states; the controls jx, jy in [-1, 1] set their rates,
# d(ax)/dt = jx_max jx. Then the controls enter the dynamics linearly and the cost only through
# their cos_log bounds, so the generator eliminates them in closed form (docs/model-format.md, "How
# the controls are eliminated", case 1), and the friction ellipse, the power limit and the road edges
# are path constraints on the states. With ax, ay as controls directly, the Hamiltonian is linear in
# them: the control equations need the inner Newton, which fails where the exterior penalty
# switches on (its curvature changes by 1e4 within one step), and straights are singular arcs. The
# rate limit, 1000 m/s^3, swings the force from -1 g to +1 g in 0.02 s (under one mesh interval of
# 1.2 m at racing speed): the lap is the instantaneous point mass's lap to within 0.7 % in speed at
# the worst point (the chicane's curvature reversal) and 0.01 % in lap time (tests/laps/qss_check.py).
#
# Vehicle: the TUMFTM single-track race car (global_racetrajectory_optimization, params/racecar.ini,
# LGPL-3.0, as listed in ../shared/design/vehicles.md): mass 1200 kg, power 230 kW, drag
# 0.75 kg/m (= rho cw A / 2), mu = 1.0, a friction circle (longitudinal = lateral grip). Not used:
# its downforce (0.45 + 0.75 kg/m), drive-force (7 kN) and brake-force (20 kN) limits, rolling
# resistance and v <= 70 m/s (the top speed here is (P/cD)^(1/3) = 67.4 m/s anyway).
#
# The domain is the road's length L, a constant, so the same file solves any track with --set L=...:
# costate track export examples/tracks/costate_ring.yaml prints "model domain: [0, 3625.5262348686997]".
# The exported tables end exactly there; a domain even 1e-9 m longer is refused.
name: point_mass_ring_cyclic
independent: s
domain: [0, L]
constants:
  L: 3625.5262348686997   # m, the length of costate_ring
  m: 1200              # kg, TUMFTM racecar.ini
  P: 230000            # W, engine power, TUMFTM racecar.ini
  cD: 0.75             # kg/m, drag rho cw A / 2, TUMFTM racecar.ini
  mu: 1.0              # tyre-road friction, TUMFTM racecar.ini
  g: 9.81              # m/s^2
  margin: 0.8          # m, half the car's 1.6 m track (TUMFTM racecar.ini): the centre stays this far inside the edges
  jx_max: 1000         # m/s^3, rate limit of ax (numerical device, see above)
  jy_max: 1000         # m/s^3, rate limit of ay
  # continuation only (method.md section 5): weight of the lap time, and of a tracking term that
  # makes the start (the centre line at the quasi-steady speed V_qss) nearly the solution of the first problem
  w_time: 1
  w_track: 0
  n_ref: 1             # m
  V_ref: 20            # m/s, the speed scale of the tracking term
# costate track export: the road (kappa, wL, wR: linear interpolation is exact for segment tracks)
# and, with --qss, the quasi-steady speed along the centre line with its accelerations (V_qss,
# ax_qss = V dV/ds, ay_qss = V^2 kappa; docs/method.md section 8), the start of the continuation
data: [kappa, wL, wR, V_qss, ax_qss, ay_qss]
states: [n, alpha, V, ax, ay]
controls: [jx, jy]
definitions:
  K: kappa(s)
  sdot: V*cos(alpha)/(1 - n*K)          # ds/dt
dynamics:
  ode:
    n: (1 - n*K)*tan(alpha)
    alpha: ay/(V*sdot) - K
    V: (ax - cD*V^2/m)/sdot
    ax: jx_max*jx/sdot
    ay: jy_max*jy/sdot
cost:
  # the lap time (w_time = 1, w_track = 0 once the continuation is done) plus the penalties below
  lagrange: w_time/sdot + w_track*((n/n_ref)^2 + ((V - V_qss(s))/V_ref)^2)
controls_bounds:
  # barriers on the rates (all the penalties together add 0.009 s to the 83.2 s lap at 3000 intervals)
  jx: {min: -1, max: 1, penalty: cos_log, epsilon: 1e-3, tolerance: 1e-2}
  jy: {min: -1, max: 1, penalty: cos_log, epsilon: 1e-3, tolerance: 1e-2}
constraints:
  # friction ellipse (a circle with this car's data), engine power m V ax <= P, road edges;
  # exterior penalties: at the final values the ellipse is exceeded by at most 0.2 % (midpoints)
  friction: {expr: (ax/(mu*g))^2 + (ay/(mu*g))^2 - 1, penalty: exterior, epsilon: 1e-3, tolerance: 1e-2}
  engine: {expr: m*V*ax/P - 1, penalty: exterior, epsilon: 1e-3, tolerance: 1e-2}
  road: {expr: n, min: margin - wR(s), max: wL(s) - margin, penalty: exterior, epsilon: 1e-2, tolerance: 0.01}
boundary:
  cyclic: [n, alpha, V, ax, ay]          # every state the same at s = 0 and s = L, the value free   # periodic lap
guess:
  # the start: the centre line at the quasi-steady speed (braking before every corner, so it is
  # feasible on any road), its forces (ax adds the drag back), zero costates
  states: {V: V_qss(s), ax: ax_qss(s) + cD*V_qss(s)^2/m, ay: ay_qss(s)}
mesh: {intervals: 500}                    # tests and quick runs; the full lap: --mesh 3000
# From the quasi-steady start to the lap, with nothing that depends on the track (the same phases
# solve the periodic lap, every parameter variation of tests/laps and the nine circuits of
# ../shared/tracks):
#  1. at s = 0 the problem is to follow the centre line at the quasi-steady speed (the start is its
#     solution but for the rate limits); the lap-time weight rises to 1 while the tracking weight
#     falls geometrically to 1e-6, in two steps. The penalties are loose and smooth: tolerances 1
#     (the friction circle may be exceeded by 40 % before its penalty reaches epsilon, the road edge
#     by 1 m) and the exterior penalties' bends 2 tolerances wide instead of 1/20 (`smoothing`,
#     docs/model-format.md), so these solves, which move the line by metres and the speed by tens
#     of m/s, meet no kink of a penalty switching on or off;
#  2. everything sharpens to its final value together, geometrically: the tracking term goes, the
#     tolerances 1 -> 1e-2, the bends 2 -> 1/20 (the constraints become active where the lap needs
#     them), the rate barriers epsilon 1e-2 -> 1e-3.
# The penalties' shape decides the cost (examples/laps/README.md, "Continuation"): at 1000
# intervals from this start, 210 Newton iterations with the default bends and a third phase for
# the rate barriers, 89 so; at 3000 intervals 269 and 113.
# A constant keeps its value from phase to phase; the file's values are the final ones, so phase 1
# states the loose values it starts from.
continuation:
  - name: leave the centre line
    step: 0.5
    blend: {w_time: [0, 1], w_track: [1e-2, 1e-6], friction_tolerance: [1, 1], engine_tolerance: [1, 1], road_tolerance: [1, 1], friction_smoothing: [2, 2], engine_smoothing: [2, 2], road_smoothing: [2, 2], jx_epsilon: [1e-2, 1e-2], jy_epsilon: [1e-2, 1e-2]}
  - name: sharpen the penalties
    blend: {w_track: [1e-6, 0], friction_tolerance: [1, 1e-2], engine_tolerance: [1, 1e-2], road_tolerance: [1, 0.01], friction_smoothing: [2, 0.05], engine_smoothing: [2, 0.05], road_smoothing: [2, 0.05], jx_epsilon: [1e-2, 1e-3], jy_epsilon: [1e-2, 1e-3]}
