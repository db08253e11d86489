#!/usr/bin/python3
"""Plots of a motorcycle or car lap (like the seed paper's figures 7 and 8, plus roll and steering): the
line on the track map coloured by speed, and speed, roll (motorcycle) or side slip v/u (car) and
steering angle against distance.

  plot_lap.py OUTDIR ROADDIR [-o OUTDIR/lap.png]

OUTDIR is a `costate solve` result of examples/motorcycle/*.yaml or examples/car/*.yaml, ROADDIR the
folder that `costate track export` wrote (road.csv: s, x, y, psi, ... and the edges). Prints the lap
time, the top and lowest speed and the largest lean (or side slip).
"""
import argparse
import bisect
import csv
import json
import math
import os

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt
from matplotlib.collections import LineCollection


def columns(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('outdir')
    ap.add_argument('roaddir')
    ap.add_argument('-o', '--output', default='')
    args = ap.parse_args()
    sol = columns(os.path.join(args.outdir, 'solution.csv'))
    road = columns(os.path.join(args.roaddir, 'road.csv'))
    summary = json.load(open(os.path.join(args.outdir, 'summary.json')))

    def on_road(key, s):  # linear interpolation in the road's samples
        i = min(max(bisect.bisect_right(road['s'], s) - 1, 0), len(road['s']) - 2)
        w = (s - road['s'][i]) / (road['s'][i + 1] - road['s'][i])
        return road[key][i] + w * (road[key][i + 1] - road[key][i])
    xs, ys = [], []
    for s, n in zip(sol['s'], sol['n']):
        psi = on_road('psi', s)
        xs.append(on_road('x', s) - n * math.sin(psi))  # n is to the left of the direction of travel
        ys.append(on_road('y', s) + n * math.cos(psi))
    speed = sol['u']
    fig = plt.figure(figsize=(11, 9))
    ax = fig.add_axes([0.06, 0.42, 0.6, 0.55])
    ax.plot(road['x_left'], road['y_left'], 'k-', lw=0.6)
    ax.plot(road['x_right'], road['y_right'], 'k-', lw=0.6)
    points = list(zip(xs, ys))
    segments = LineCollection([[points[i], points[i + 1]] for i in range(len(points) - 1)], cmap='viridis')
    segments.set_array(speed[:-1])
    segments.set_linewidth(2.0)
    ax.add_collection(segments)
    fig.colorbar(segments, ax=ax, label='speed u [m/s]')
    ax.set_aspect('equal')
    ax.set_title('%s: %.3f s, %d intervals' % (summary['model']['name'], summary['objective']['total'],
                                              summary['mesh']['intervals']))
    deg = 180 / math.pi
    if 'phi' in sol:
        second = ('roll [deg]', [p * deg for p in sol['phi']], 'largest lean')
    else:
        second = ('side slip v/u [deg]', [math.atan2(v, u) * deg for v, u in zip(sol['v'], sol['u'])], 'largest side slip')
    panels = (('speed u [m/s]', speed), second[:2], ('steering [deg]', [d * deg for d in sol['delta']]))
    for k, (label, values) in enumerate(panels):
        axis = fig.add_axes([0.06, 0.28 - 0.12 * k, 0.9, 0.1])
        axis.plot(sol['s'], values, lw=0.8)
        axis.set_ylabel(label)
        axis.grid(True, lw=0.3)
        if k == 2:
            axis.set_xlabel('distance s [m]')
        else:
            axis.set_xticklabels([])
    out = args.output or os.path.join(args.outdir, 'lap.png')
    fig.savefig(out, dpi=110)
    print('lap time %.3f s; speed %.1f .. %.1f m/s; %s %.1f deg; plot %s' % (
        summary['objective']['total'], min(speed), max(speed), second[2], max(abs(p) for p in second[1]), out))


if __name__ == '__main__':
    main()
