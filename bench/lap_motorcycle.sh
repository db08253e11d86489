#!/usr/bin/env bash
# The motorcycle's open lap of the embedded circuit costate_ring (examples/motorcycle/ring.yaml, issue 5)
# from the naive start through the model's continuation, and, when ../shared/tracks/tumftm/Catalunya.csv
# is there, the same model file on Catalunya (a copy whose domain is that track's length: a model's
# domain is a number written in it; nothing else is changed or tuned). Prints per lap: lap time (the
# objective: the integral of 1/sdot plus the penalties), mesh points, unknowns, Newton iterations per
# continuation phase and in total, final scaled residual, the solve's time and the command's wall time.
#
#   bench/lap_motorcycle.sh [INTERVALS]      default 3000
#   COSTATE=path/to/costate  the CLI (default build/cli/costate)
#   LAP_PLOTS=DIR            also draw each lap (examples/motorcycle/plot_lap.py) to DIR/<model>.png
set -euo pipefail
cd "$(dirname "$0")/.."
costate=${COSTATE:-build/cli/costate}
intervals=${1:-3000}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$costate" track export embedded:costate_ring -o "$out/ring" > /dev/null
echo "motorcycle laps, $intervals intervals, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
cases=(ring)
catalunya=../shared/tracks/tumftm/Catalunya.csv
if [ -f "$catalunya" ]; then
  length=$("$costate" track export "$catalunya" -o "$out/catalunya" | sed -n 's/^model domain: \[0, \(.*\)\]$/\1/p')
  sed -e "s/^domain: .*/domain: [0, $length]/" -e "s/^name: .*/name: motorcycle_catalunya/" \
    examples/motorcycle/ring.yaml > "$out/catalunya.yaml"
  cases+=(catalunya)
fi
for track in "${cases[@]}"; do
  if [ "$track" = ring ]; then file=examples/motorcycle/ring.yaml; else file="$out/catalunya.yaml"; fi
  road="$out/$track"
  start=$(date +%s.%N)
  "$costate" solve "$file" --data kappa="$road/kappa.csv" --data wL="$road/wL.csv" --data wR="$road/wR.csv" \
    --mesh "$intervals" -o "$out/lap_$track" --quiet --force > "$out/$track.log" 2>&1 || { tail -20 "$out/$track.log"; exit 1; }
  end=$(date +%s.%N)
  /usr/bin/python3 - "$out/lap_$track" "$track" "$start" "$end" <<'PY'
import json, sys
from collections import OrderedDict
out, track, start, end = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
d = json.load(open(out + '/summary.json'))
phases = OrderedDict()
for c in d['continuation']:
    p = phases.setdefault(c['phase'], [0, 0, 0])
    p[0] += c['iterations']; p[1] += 1; p[2] += not c['converged']
t = d['timings_seconds']
print('%s: %s' % (track, d['status']))
print('  lap time            %.3f s (of which penalties %.4f)' % (d['objective']['total'], d['objective']['penalty']))
print('  mesh points         %d (%d intervals)' % (d['mesh']['intervals'] + 1, d['mesh']['intervals']))
print('  unknowns/equations  %d (Jacobian nonzeros %d)' % (d['mesh']['unknowns'], d['mesh']['jacobian_nonzeros']))
for name, (it, solves, failed) in phases.items():
    print('  phase %-22s %5d Newton iterations in %2d solves (%d failed and retried with a shorter step)' % ("'" + name + "'", it, solves, failed))
print('  total               %d Newton iterations' % d['total_iterations'])
print('  final residual      %.2e (scaled)' % d['solver']['final_scaled_residual'])
print('  wall time           %.1f s (solve %.1f s, compile %.1f s)' % (end - start, t['solve'], t['compile']))
PY
  if [ -n "${LAP_PLOTS:-}" ]; then
    mkdir -p "$LAP_PLOTS"
    /usr/bin/python3 examples/motorcycle/plot_lap.py "$out/lap_$track" "$road" -o "$LAP_PLOTS/motorcycle_$track.png" | sed 's/^/  /'
  fi
done
