#!/usr/bin/env bash
# The cost of a solve through the Python package against the command, on the same model, mesh,
# tables and plugin: the motorcycle's open lap of the embedded circuit (examples/motorcycle/ring.yaml,
# the quickstart's main job). Each side runs ROUNDS times, alternating (the machine is shared and
# noisy), from a warm plugin cache; per round it prints the solve's seconds (summary.json's
# timings_seconds.solve), the process's wall time and the Newton iterations, then the ratios of the
# medians (Python / command). The Python side does what a script does: Model, Track.embedded, solve
# with data=track, the arrays of states and controls, save().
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
now() { date +%s.%N; }
for round in $(seq "$rounds"); do
  start=$(now)
  "$build/cli/costate" solve "$model" --mesh "$intervals" -o "$out/cli$round" --quiet \
    --data kappa="$out/road/kappa.csv" --data wL="$out/road/wL.csv" --data wR="$out/road/wR.csv" || true
  echo "cli $round $(echo "$(now) - $start" | bc)" >> "$out/wall"
  start=$(now)
  PYTHONPATH="$build/python" /usr/bin/python3 - "$model" "$intervals" "$out/python$round" <<'PY'
import sys
import costate
model, intervals, folder = sys.argv[1], int(sys.argv[2]), sys.argv[3]
r = costate.Model(model).solve(mesh=intervals, data=costate.Track.embedded("costate_ring"))
speed, steering = r.states["u"], r.controls["jdelta"]
r.save(folder)
PY
  echo "python $round $(echo "$(now) - $start" | bc)" >> "$out/wall"
done
/usr/bin/python3 - "$out" "$rounds" <<'PY'
import json, statistics, sys
out, rounds = sys.argv[1], int(sys.argv[2])
wall = {}
for line in open(out + "/wall"):
    side, round_, seconds = line.split()
    wall[(side, round_)] = float(seconds)
figures = {"cli": [], "python": []}
for side in figures:
    for k in range(1, rounds + 1):
        s = json.load(open(f"{out}/{side}{k}/summary.json"))
        solve, w = s["timings_seconds"]["solve"], wall[(side, str(k))]
        figures[side].append((solve, w, s["objective"]["total"], s["total_iterations"]))
        print(f"{side:6s} round {k}: {s['status']}, lap {s['objective']['total']:.6f} s, {s['total_iterations']} iterations, "
              f"solve {solve:.2f} s, wall {w:.2f} s")
same = all(a[2] == b[2] and a[3] == b[3] for a, b in zip(figures["cli"], figures["python"]))
median = {side: [statistics.median(f[i] for f in v) for i in range(2)] for side, v in figures.items()}
print(f"same objective and iterations on both sides: {same}")
print(f"python / cli, median solve time: {median['python'][0] / median['cli'][0]:.3f}, "
      f"median wall time: {median['python'][1] / median['cli'][1]:.3f}")
PY
