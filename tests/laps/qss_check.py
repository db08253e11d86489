#!/usr/bin/python3
"""Quasi-steady-state (QSS) lap simulation along the line of an optimal point-mass lap.

Does not trust the optimal-control solver: from the solution it takes only the line n(s), and from
the road only kappa(s). Everything else is written here from the physics, independently of the
model file and of the generated code:

  1. the line's curvature. The point r(s) = c(s) + n(s) N(s) of a line at lateral offset n from a
     reference line c(s) of curvature kappa(s) has  dr/ds = (1 - n kappa) T + n' N, so its
     arclength and heading are  dsigma/ds = sqrt((1 - n kappa)^2 + n'^2),
     psi_line = psi_road + atan2(n', 1 - n kappa), and its curvature is
     k = dpsi_line/dsigma = (kappa + d/ds atan2(n', 1 - n kappa)) / (dsigma/ds).
     by differences: n' and the heading at the midpoints of the mesh, the curvature at the nodes
     from the change of heading over the line's arclength (second order, like the solver's midpoint
     rule, but computed from n(s) alone);
  2. the speed a point mass can have on that line: the friction ellipse
     (ax/axmax)^2 + (ay/aymax)^2 <= 1 with ay = V^2 k, the engine's power m V ax <= P, drag cD V^2:
       apex limit        V^2 |k| <= aymax (and no faster than top speed, where P = cD V^3),
       forward pass      dV/dsigma = (min(axmax sqrt(1 - (V^2 k/aymax)^2), P/(m V)) - cD V^2/m) / V,
       backward pass     dV/dsigma = -(axmax sqrt(1 - (V^2 k/aymax)^2) + cD V^2/m) / V  (integrated backwards),
     V = min(apex limit, forward, backward), each pass by RK4 in V^2 on a fine grid, clipped to the
     apex limit. An open lap starts at the solution's V(0) and ends free; a closed lap repeats the
     passes over three laps and uses the middle one.
  3. comparison with the solution's V(s) at its nodes: the largest relative difference
     |V_ocp - V_qss| / V_qss over s (for an open lap excluding the first and last 1 % of the lap, where
     the fixed start and the free end differ from a QSS start and end), and the two lap times.

Usage: qss_check.py OUTDIR --kappa kappa.csv [--cyclic] [--limit 0.01] [--json FILE]
Constants (m, P, cD, mu, g, and optional mu_x, the longitudinal grip factor) are read from
OUTDIR/summary.json. Exit status 0 when the largest difference is below --limit, 1 otherwise.
"""
import argparse
import json
import sys

import numpy as np


def read_table(path):
    data = np.genfromtxt(path, delimiter=',', names=True)
    return data[data.dtype.names[0]], data[data.dtype.names[1]]


def line_curvature(s, n, kappa_table, cyclic):
    """Curvature of the line at the nodes and its arclength, by differences of n(s)."""
    ks, kv = kappa_table
    sm = 0.5 * (s[1:] + s[:-1])                      # midpoints of the mesh intervals
    h = np.diff(s)
    n1 = np.diff(n) / h                              # n'(s) at the midpoints
    nm = 0.5 * (n[1:] + n[:-1])
    km = np.interp(sm, ks, kv)
    a = 1.0 - nm * km
    # heading of the road at the midpoints by the trapezoidal rule on kappa at the midpoints (second
    # order, as the solver's midpoint rule sees the road). The exact integral of the table would be
    # as accurate overall but puts a one-node spike of O(h dkappa'/8) into the curvature at every
    # clothoid end (3 % of the curvature in the chicane at 1.2 m spacing), which a QSS apex limit
    # at that node would take at face value.
    psi_road = np.concatenate([[0.0], np.cumsum(0.5 * (km[1:] + km[:-1]) * np.diff(sm))])
    psi = psi_road + np.arctan2(n1, a)                        # heading of the line
    total_turn = np.trapz(kv, ks)
    dsigma = np.sqrt(a * a + n1 * n1) * h                     # its arclength per interval
    k = np.empty_like(s)
    k[1:-1] = np.diff(psi) / (0.5 * (dsigma[1:] + dsigma[:-1]))
    if cyclic:  # across the start line the heading has turned by the road's total turn
        # the heading turned from the last midpoint to the first one (across the line)
        turn = total_turn - psi_road[-1]
        k[0] = k[-1] = (psi[0] - (psi[-1] - psi_road[-1]) + turn - psi_road[0]) / (0.5 * (dsigma[0] + dsigma[-1]))
    else:
        k[0], k[-1] = k[1], k[-2]
    sigma = np.concatenate([[0.0], np.cumsum(dsigma)])
    return k, sigma


def qss_speed(sigma, k, c, v_start=None, laps=1):
    """Forward-backward speed on a path given by its arclength sigma and curvature k."""
    m, P, cD = c['m'], c['P'], c['cD']
    axmax = c['mu'] * c.get('mu_x', 1.0) * c['g']
    aymax = c['mu'] * c['g']
    v_top = (P / cD) ** (1.0 / 3.0)
    if laps > 1:  # repeat the lap
        L = sigma[-1]
        sigma = np.concatenate([sigma[:-1] + i * L for i in range(laps)] + [[laps * L]])
        k = np.concatenate([k[:-1]] * laps + [[k[0]]])
    v_lim = np.minimum(np.sqrt(aymax / np.maximum(np.abs(k), 1e-12)), v_top)
    kk = lambda x: np.interp(x, sigma, k)

    def a_grip(w, x):  # longitudinal grip left at V^2 = w on the ellipse
        r = w * abs(kk(x)) / aymax
        return axmax * np.sqrt(max(0.0, 1.0 - r * r))

    def accel(w, x):  # d(V^2)/dsigma when accelerating
        v = np.sqrt(max(w, 1e-12))
        return 2.0 * (min(a_grip(w, x), P / (m * v)) - cD * w / m)

    def brake(w, x):  # -d(V^2)/dsigma when braking
        return 2.0 * (a_grip(w, x) + cD * w / m)

    def integrate(f, w0, x, lim2, sign):
        w = np.empty_like(x)
        w[0] = w0
        for i in range(len(x) - 1):
            h = abs(x[i + 1] - x[i])
            xi, wi = x[i], w[i]
            k1 = f(wi, xi)
            k2 = f(min(wi + 0.5 * h * k1, lim2[i]), xi + sign * 0.5 * h)
            k3 = f(min(wi + 0.5 * h * k2, lim2[i]), xi + sign * 0.5 * h)
            k4 = f(min(wi + h * k3, lim2[i + 1]), x[i + 1])
            w[i + 1] = min(wi + h * (k1 + 2 * k2 + 2 * k3 + k4) / 6.0, lim2[i + 1])
        return w

    # a fine grid (at most 0.25 m) through the nodes
    fine = [sigma[0]]
    for i in range(len(sigma) - 1):
        parts = max(1, int(np.ceil((sigma[i + 1] - sigma[i]) / 0.25)))
        fine.extend(np.linspace(sigma[i], sigma[i + 1], parts + 1)[1:])
    x = np.array(fine)
    lim2 = np.interp(x, sigma, v_lim) ** 2
    # apex limits between nodes: the node limits interpolated; tighten with the curvature itself
    lim2 = np.minimum(lim2, np.minimum(aymax / np.maximum(np.abs(kk(x)), 1e-12), v_top ** 2))
    w0 = lim2[0] if v_start is None else min(v_start ** 2, lim2[0])
    fwd = integrate(accel, w0, x, lim2, +1.0)
    bwd = integrate(brake, lim2[-1], x[::-1], lim2[::-1], -1.0)[::-1]
    w = np.minimum(fwd, bwd)
    if v_start is not None:
        w[0] = v_start ** 2
    return x, np.sqrt(w), sigma


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('outdir')
    ap.add_argument('--kappa', required=True)
    ap.add_argument('--cyclic', action='store_true')
    ap.add_argument('--limit', type=float, default=0.01)
    ap.add_argument('--exclude', type=float, default=0.01, help='fraction of the open lap excluded at each end')
    ap.add_argument('--json')
    args = ap.parse_args()

    summary = json.load(open(args.outdir + '/summary.json'))
    if summary.get('status') != 'converged':
        print('qss_check: the solve did not converge'); return 1
    c = summary['constants']
    sol = np.genfromtxt(args.outdir + '/solution.csv', delimiter=',', names=True)
    s, n, V = sol['s'], sol['n'], sol['V']
    ks, kv = read_table(args.kappa)
    kappa = np.interp(s, ks, kv)
    k, sigma = line_curvature(s, n, (ks, kv), args.cyclic)
    if args.cyclic:
        x, vq, _ = qss_speed(sigma, k, c, None, laps=3)
        L = sigma[-1]
        mid = (x >= L - 1e-9) & (x <= 2 * L + 1e-9)
        x, vq = x[mid] - L, vq[mid]
    else:
        x, vq, _ = qss_speed(sigma, k, c, V[0])
    v_qss = np.interp(sigma, x, vq)
    rel = np.abs(V - v_qss) / v_qss
    keep = np.ones_like(s, dtype=bool)
    if not args.cyclic:
        L = s[-1] - s[0]
        keep = (s >= s[0] + args.exclude * L) & (s <= s[-1] - args.exclude * L)
    i = np.argmax(np.where(keep, rel, -1.0))
    t_ocp = np.trapz((1 - n * kappa) / (V * np.cos(sol['alpha'])), s)
    t_qss = np.trapz(1.0 / vq, x)
    result = {'max_rel_diff': float(rel[keep].max()), 'at_s': float(s[i]), 'V_ocp': float(V[i]),
              'V_qss': float(v_qss[i]), 'rms_rel_diff': float(np.sqrt(np.mean(rel[keep] ** 2))),
              'lap_time_ocp': float(t_ocp), 'lap_time_qss_on_line': float(t_qss),
              'compared': 'V at the solution nodes' + ('' if args.cyclic else ', first and last %g %% excluded' % (100 * args.exclude)),
              'limit': args.limit}
    print('qss_check: max |V_ocp - V_qss|/V_qss = %.4f %% at s = %.1f m (V_ocp %.3f, V_qss %.3f m/s), rms %.4f %%'
          % (100 * result['max_rel_diff'], result['at_s'], result['V_ocp'], result['V_qss'], 100 * result['rms_rel_diff']))
    print('qss_check: lap time %.4f s (optimal control), %.4f s (QSS on the same line)' % (t_ocp, t_qss))
    if args.json:
        json.dump(result, open(args.json, 'w'), indent=1)
    ok = result['max_rel_diff'] < args.limit
    print('qss_check: %s (limit %g %%)' % ('PASS' if ok else 'FAIL', 100 * args.limit))
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main())
