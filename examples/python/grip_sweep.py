#!/usr/bin/python3
"""The motorcycle's lap time against its grip (the friction constant mu of
examples/motorcycle/ring.yaml, 1.2 by default), and the sensitivities dJ/dmu checked against it.

  PYTHONPATH=build/python /usr/bin/python3 examples/python/grip_sweep.py [--mesh 1000] [--mu 1.4 1.35 ... 1.0]
      [--progress] [-o out/python_grip_sweep/grip_sweep.png]

Run from the repository's root. The first solve, at the largest mu, starts from the model's own start
through its continuation; each smaller mu is then warm-started from the result before it:
`guess=previous` continues from the previous mu to the new one (the whole way first, halved when
that fails). Should one of those fail, it is solved again from the model's own start. The sweep goes
down in grip on purpose: less grip makes the previous line too fast, and the friction penalty pulls
it back within a few dozen Newton iterations; more grip leaves the previous line feasible but slow,
and there the sharp penalties' flat regions make the continuation crawl (see examples/python/README.md).
Prints a table and, for each pair of neighbours, the finite-difference slope of the lap time against
the mean of the two sensitivities; plots the lap time against mu with a tangent of slope dJ/dmu at
each point. Exit code 0 only if every solve converged.
"""
import argparse
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import costate

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--mesh", type=int, default=1000, help="mesh intervals (default 1000)")
ap.add_argument("--mu", type=float, nargs="+", default=[1.4, 1.35, 1.3, 1.25, 1.2, 1.15, 1.1, 1.05, 1.0],
                help="the grips to solve at (largest first)")
ap.add_argument("--progress", action="store_true", help="print the solver's progress")
ap.add_argument("-o", "--output", default="out/python_grip_sweep/grip_sweep.png", help="the plot (PNG)")
args = ap.parse_args()

model = costate.Model("examples/motorcycle/ring.yaml")
track = costate.Track.embedded("costate_ring")
values = sorted(set(args.mu), reverse=True)


def solve(mu, guess=None):
    """A solve at grip mu: from `guess` (continued from its mu), or from the model's own start."""
    how = "warm start from mu = %g" % guess.constants["mu"] if guess else "model's own start, with its continuation"
    r = model.solve(mesh=args.mesh, data=track, set={"mu": mu}, guess=guess, progress=args.progress)
    if guess and not r.converged:
        print("mu = %g: the warm start ended '%s' (%s); solving again from the model's own start" % (mu, r.status, r.message))
        how += " failed (%d iterations); model's own start" % r.iterations
        r = model.solve(mesh=args.mesh, data=track, set={"mu": mu}, progress=args.progress)
    print("mu = %g: %s, lap time %.3f s, %d iterations (%s)" % (mu, r.status, r.objective, r.iterations, how), flush=True)
    return r, how


results, previous = {}, None
for mu in values:
    results[mu] = solve(mu, guess=previous)
    previous = results[mu][0] if results[mu][0].converged else None
values.reverse()

print("\n%6s %12s %12s %6s %8s  %-10s %s" % ("mu", "lap time [s]", "dJ/dmu [s]", "iter", "solve [s]", "status", "start"))
for mu in values:
    r, how = results[mu]
    print("%6.3f %12.4f %12.4f %6d %8.1f  %-10s %s" % (mu, r.objective, r.sensitivities.get("mu", math.nan),
                                                     r.iterations, r.summary["timings_seconds"]["solve"], r.status, how))

print("\nfinite differences against the sensitivities:")
print("%13s %18s %18s %10s" % ("mu", "(J2 - J1)/dmu", "mean of dJ/dmu", "relative"))
for mu1, mu2 in zip(values, values[1:]):
    (r1, _), (r2, _) = results[mu1], results[mu2]
    slope = (r2.objective - r1.objective) / (mu2 - mu1)
    mean = 0.5 * (r1.sensitivities.get("mu", math.nan) + r2.sensitivities.get("mu", math.nan))
    print("%5.3f..%5.3f %18.4f %18.4f %+10.2e" % (mu1, mu2, slope, mean, (mean - slope) / abs(slope)))

fig, ax = plt.subplots(figsize=(8, 5))
laps = [results[mu][0].objective for mu in values]
ax.plot(values, laps, "o--", color="C0", lw=0.8, label="lap time", zorder=3)
half = 0.3 * min((b - a for a, b in zip(values, values[1:])), default=0.1)
for k, mu in enumerate(values):
    slope = results[mu][0].sensitivities.get("mu", math.nan)
    ax.plot([mu - half, mu + half], [laps[k] - slope * half, laps[k] + slope * half], "-", color="C3", lw=3, alpha=0.7,
            label="slope dJ/dmu (sensitivity)" if k == 0 else None)
ax.set_xlabel("grip mu")
ax.set_ylabel("lap time J [s]")
ax.set_title("%s on %s, %d intervals" % (model.name, track.name, args.mesh))
ax.grid(True, lw=0.3)
ax.legend()
os.makedirs(os.path.dirname(args.output) or ".", exist_ok=True)
fig.savefig(args.output, dpi=110, bbox_inches="tight")
print("\nplot", args.output)
sys.exit(0 if all(r.converged for r, _ in results.values()) else 1)
