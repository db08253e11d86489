#!/usr/bin/env bash
# The cost of a solve through the Python package against the command, on the same model, mesh,
# tables and plugin: the motorcycle's open lap of the embedded circuit (examples/motorcycle/ring.yaml,
# the quickstart's main job). Each side runs ROUNDS times, alternating (the machine is shared and
# noisy), from a warm plugin cache; per round it prints the solve's seconds (summary.json's
# timings_seconds.solve), the process's wall time and CPU time (user + system, from getrusage: less
# disturbed by other load than wall time) and the Newton iterations, then the ratios of the medians
# (Python / command). The Python side does what a script does: Model, Track.embedded, solve with
# data=track, the arrays of states and controls, save().
#
#   bench/python_overhead.sh [INTERVALS] [ROUNDS]   defaults 3000, 3
#   COSTATE_BUILD=DIR   the build tree (default build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${COSTATE_BUILD:-build}
intervals=${1:-3000}
rounds=${2:-3}
model=examples/motorcycle/ring.yaml
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$build/cli/costate" track export embedded:costate_ring -o "$out/road" > /dev/null
"$build/cli/costate" build "$model" > /dev/null   # the plugin, cached for both sides
echo "python overhead: $model, $intervals intervals, $rounds rounds, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/python3 - "$build" "$model" "$intervals" "$rounds" "$out" <<'PY'
import json, os, resource, statistics, subprocess, sys, time
build, model, intervals, rounds, out = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5]
road = out + "/road"
script = """
import sys
import costate
model, intervals, folder = sys.argv[1], int(sys.argv[2]), sys.argv[3]
r = costate.Model(model).solve(mesh=intervals, data=costate.Track.embedded("costate_ring"))
speed, steering = r.states["u"], r.controls["jdelta"]
r.save(folder)
"""
def command(side, folder):
    if side == "cli":
        return [build + "/cli/costate", "solve", model, "--mesh", intervals, "-o", folder, "--quiet",
                "--data", f"kappa={road}/kappa.csv", "--data", f"wL={road}/wL.csv", "--data", f"wR={road}/wR.csv"]
    return ["/usr/bin/python3", "-c", script, model, intervals, folder]
env = dict(os.environ, PYTHONPATH=build + "/python")
figures = {"cli": [], "python": []}
for k in range(1, rounds + 1):
    for side in figures:
        folder = f"{out}/{side}{k}"
        before, start = resource.getrusage(resource.RUSAGE_CHILDREN), time.monotonic()
        subprocess.run(command(side, folder), env=env, check=False)
        wall = time.monotonic() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        s = json.load(open(folder + "/summary.json"))
        solve = s["timings_seconds"]["solve"]
        figures[side].append((solve, wall, cpu, s["objective"]["total"], s["total_iterations"]))
        print(f"{side:6s} round {k}: {s['status']}, lap {s['objective']['total']:.6f} s, {s['total_iterations']} iterations, "
              f"solve {solve:.2f} s, wall {wall:.2f} s, cpu {cpu:.2f} s", flush=True)
same = all(a[3:] == b[3:] for a, b in zip(figures["cli"], figures["python"]))
median = {side: [statistics.median(f[i] for f in v) for i in range(3)] for side, v in figures.items()}
print(f"same objective and iterations on both sides: {same}")
print("python / cli, medians: " + ", ".join(f"{name} {median['python'][i] / median['cli'][i]:.3f}"
                                           for i, name in enumerate(["solve time", "wall time", "cpu time"])))
PY
