#!/usr/bin/python3
"""A motorcycle's minimum-time lap of the embedded circuit, from Python: solve
examples/motorcycle/ring.yaml from the model's own start (through its continuation) and draw the
racing line on the track map, coloured by speed. Run from the repository's root:

  PYTHONPATH=build/python /usr/bin/python3 examples/python/lap.py [--mesh 3000] [-o out/python_lap/lap.png]

Exit code 0 only if the solve converged.
"""
import argparse
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection

import costate

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--mesh", type=int, default=3000, help="mesh intervals (default 3000)")
ap.add_argument("-o", "--output", default="out/python_lap/lap.png", help="the plot (PNG)")
args = ap.parse_args()

model = costate.Model("examples/motorcycle/ring.yaml")
track = costate.Track.embedded("costate_ring")
r = model.solve(mesh=args.mesh, data=track, progress=True)
speed = r.states["u"]
print("status %s; lap time %.3f s; %d Newton iterations; top speed %.1f m/s, lowest %.1f m/s; solve %.1f s"
      % (r.status, r.objective, r.iterations, speed.max(), speed.min(), r.summary["timings_seconds"]["solve"]))

# The line: the road's centre at each node, moved n to the left (n > 0 is left of the road's direction).
road = track.sample(step=1.0)
psi = np.interp(r.t, road["s"], road["psi"])
n = r.states["n"]
x = np.interp(r.t, road["s"], road["x"]) - n * np.sin(psi)
y = np.interp(r.t, road["s"], road["y"]) + n * np.cos(psi)

fig, ax = plt.subplots(figsize=(11, 7))
ax.plot(road["x_left"], road["y_left"], "k-", lw=0.6)
ax.plot(road["x_right"], road["y_right"], "k-", lw=0.6)
points = np.column_stack([x, y])
line = LineCollection(np.stack([points[:-1], points[1:]], axis=1), cmap="viridis", linewidth=2.0)
line.set_array(0.5 * (speed[:-1] + speed[1:]))
ax.add_collection(line)
fig.colorbar(line, ax=ax, label="speed u [m/s]", shrink=0.8)
ax.set_aspect("equal")
ax.set_xlabel("x [m]")
ax.set_ylabel("y [m]")
ax.set_title("%s on %s: %.3f s (%s, %d intervals)" % (model.name, track.name, r.objective, r.status, args.mesh))
os.makedirs(os.path.dirname(args.output) or ".", exist_ok=True)
fig.savefig(args.output, dpi=110, bbox_inches="tight")
print("plot", args.output)
sys.exit(0 if r.converged else 1)
