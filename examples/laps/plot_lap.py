#!/usr/bin/python3
"""Plots of a point-mass lap (like the seed paper's figures 7 and 8): the line on the track map
coloured by speed, and speed, lateral offset and the friction-ellipse usage against distance.

  plot_lap.py OUTDIR ROADDIR [-o lap.png] [--qss]

OUTDIR is a `costate solve` result of examples/laps/point_mass_ring*.yaml, ROADDIR the folder that
`costate track export` wrote (road.csv: s, x, y, psi, ... and the edges). With --qss the speed of
tests/laps/qss_check.py along the same line is drawn too (pass --cyclic for a periodic lap).
"""
import argparse
import json
import os
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt
from matplotlib.collections import LineCollection
import numpy as np


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('outdir')
    ap.add_argument('roaddir')
    ap.add_argument('-o', '--output', default=None)
    ap.add_argument('--qss', action='store_true')
    ap.add_argument('--cyclic', action='store_true')
    a = ap.parse_args()
    sol = np.genfromtxt(os.path.join(a.outdir, 'solution.csv'), delimiter=',', names=True)
    road = np.genfromtxt(os.path.join(a.roaddir, 'road.csv'), delimiter=',', names=True)
    c = json.load(open(os.path.join(a.outdir, 'summary.json')))['constants']
    s = sol['s']
    x0, y0, psi = (np.interp(s, road['s'], road[k]) for k in ('x', 'y', 'psi'))
    x, y = x0 - sol['n'] * np.sin(psi), y0 + sol['n'] * np.cos(psi)
    kappa = np.interp(s, road['s'], road['kappa'])
    lap = np.trapz((1 - sol['n'] * kappa) / (sol['V'] * np.cos(sol['alpha'])), s)

    fig = plt.figure(figsize=(13, 8))
    ax_map = fig.add_axes([0.04, 0.08, 0.44, 0.84])
    ax_map.plot(road['x_left'], road['y_left'], 'k-', lw=0.6)
    ax_map.plot(road['x_right'], road['y_right'], 'k-', lw=0.6)
    pts = np.array([x, y]).T.reshape(-1, 1, 2)
    lc = LineCollection(np.concatenate([pts[:-1], pts[1:]], axis=1), cmap='turbo', linewidths=2)
    lc.set_array(0.5 * (sol['V'][1:] + sol['V'][:-1]) * 3.6)
    ax_map.add_collection(lc)
    fig.colorbar(lc, ax=ax_map, shrink=0.6, label='speed [km/h]')
    ax_map.set_aspect('equal')
    ax_map.set_title('%s: lap %.3f s' % (os.path.basename(os.path.normpath(a.outdir)), lap))
    ax_map.set_xlabel('x [m]'); ax_map.set_ylabel('y [m]')

    ax_v = fig.add_axes([0.56, 0.56, 0.41, 0.36])
    ax_v.plot(s, sol['V'] * 3.6, label='optimal control')
    if a.qss:
        sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'tests', 'laps'))
        import qss_check
        k, sigma = qss_check.line_curvature(s, sol['n'], (road['s'], road['kappa']), a.cyclic)
        if a.cyclic:
            xs, vq, _ = qss_check.qss_speed(sigma, k, c, None, laps=3)
            L = sigma[-1]; keep = (xs >= L) & (xs <= 2 * L); xs, vq = xs[keep] - L, vq[keep]
        else:
            xs, vq, _ = qss_check.qss_speed(sigma, k, c, sol['V'][0])
        ax_v.plot(s, np.interp(sigma, xs, vq) * 3.6, '--', label='quasi-steady on the same line')
        ax_v.legend()
    ax_v.set_ylabel('speed [km/h]'); ax_v.grid(alpha=0.3)
    ax_n = fig.add_axes([0.56, 0.32, 0.41, 0.2], sharex=ax_v)
    ax_n.plot(s, sol['n'], label='n')
    ax_n.plot(road['s'], road['wL'] - c['margin'], 'k:', lw=0.8)
    ax_n.plot(road['s'], -road['wR'] + c['margin'], 'k:', lw=0.8)
    ax_n.set_ylabel('n [m]'); ax_n.grid(alpha=0.3)
    ax_g = fig.add_axes([0.56, 0.08, 0.41, 0.2], sharex=ax_v)
    ax_g.plot(s, sol['ax'] / (c['mu'] * c['g']), label='ax / (mu g)')
    ax_g.plot(s, sol['ay'] / (c['mu'] * c['g']), label='ay / (mu g)')
    ax_g.plot(s, np.hypot(sol['ax'], sol['ay']) / (c['mu'] * c['g']), 'k', lw=0.8, label='ellipse usage')
    ax_g.set_ylabel('acceleration / grip'); ax_g.set_xlabel('s [m]'); ax_g.legend(ncol=3, fontsize=8); ax_g.grid(alpha=0.3)
    out = a.output or os.path.join(a.outdir, 'lap.png')
    fig.savefig(out, dpi=110)
    print('wrote', out)


if __name__ == '__main__':
    sys.exit(main())
