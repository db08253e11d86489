#!/usr/bin/env bash
# The point-mass lap of the embedded circuit costate_ring at 3000 intervals, open and
# periodic (examples/laps/point_mass_ring.yaml, point_mass_ring_cyclic.yaml), each from the quasi-steady
# start through the model's continuation. Prints per lap: lap time, mesh points, unknowns
# (equations), Newton iterations per continuation phase and in total, final scaled residual, the
# solve's time and the command's wall time (generation and compilation are cached: the first run
# of a model file adds them, printed as 'compile').
#
#   bench/lap_point_mass.sh [INTERVALS] [SOLVER]      defaults 3000 newton
#   COSTATE=path/to/costate  the CLI (default build/cli/costate)
#   LAP_PLOTS=DIR            also draw each lap (examples/laps/plot_lap.py) to DIR/<model>.png
#
# When ../shared/tracks/tumftm/Catalunya.csv is there, the periodic lap of Catalunya follows with
# the same model file and the same continuation (nothing tuned for that track but --set L=, its
# length).
set -euo pipefail
cd "$(dirname "$0")/.."
costate=${COSTATE:-build/cli/costate}
intervals=${1:-3000}
solver=${2:-newton}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
qss=(--qss grip=9.81 --qss power=191.667 --qss drag=6.25e-4)  # the quasi-steady start: mu g, P/m, cD/m
"$costate" track export examples/tracks/costate_ring.yaml -o "$out/ring" "${qss[@]}" > /dev/null
data=(--data "$out/ring")
echo "costate_ring, $intervals intervals, solver $solver, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
cases=(point_mass_ring point_mass_ring_cyclic)
catalunya=../shared/tracks/tumftm/Catalunya.csv
if [ -f "$catalunya" ]; then
  length=$("$costate" track export "$catalunya" -o "$out/catalunya" "${qss[@]}" | sed -n 's/^model domain: \[0, \(.*\)\]$/\1/p')
  cases+=(point_mass_catalunya_cyclic)
fi
for model in "${cases[@]}"; do
  file="examples/laps/$model.yaml"; tables=("${data[@]}"); kappa="$out/ring/kappa.csv"
  if [ "$model" = point_mass_catalunya_cyclic ]; then
    file=examples/laps/point_mass_ring_cyclic.yaml; kappa="$out/catalunya/kappa.csv"
    tables=(--data "$out/catalunya" --set L="$length")
  fi
  start=$(date +%s.%N)
  "$costate" solve "$file" "${tables[@]}" --mesh "$intervals" --solver "$solver" \
    -o "$out/$model" --quiet --force > "$out/$model.log" 2>&1 || { tail -20 "$out/$model.log"; exit 1; }
  end=$(date +%s.%N)
  /usr/bin/python3 - "$out/$model" "$kappa" "$model" "$start" "$end" <<'PY'
import json, sys
from collections import OrderedDict
import numpy as np
out, kappa_csv, model, start, end = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4]), float(sys.argv[5])
d = json.load(open(out + '/summary.json'))
sol = np.genfromtxt(out + '/solution.csv', delimiter=',', names=True)
k = np.genfromtxt(kappa_csv, delimiter=',', names=True)
kappa = np.interp(sol['s'], k['s'], k['kappa'])
lap = np.trapz((1 - sol['n'] * kappa) / (sol['V'] * np.cos(sol['alpha'])), sol['s'])
phases = OrderedDict()
for c in d['continuation']:
    p = phases.setdefault(c['phase'], [0, 0, 0])
    p[0] += c['iterations']; p[1] += 1; p[2] += not c['converged']
t = d['timings_seconds']
print('%s: %s' % (model, d['status']))
print('  lap time            %.3f s (objective %.6f, of which penalties %.4f)' % (lap, d['objective']['total'], d['objective']['penalty']))
print('  mesh points         %d (%d intervals)' % (d['mesh']['intervals'] + 1, d['mesh']['intervals']))
print('  unknowns/equations  %d (Jacobian nonzeros %d)' % (d['mesh']['unknowns'], d['mesh']['jacobian_nonzeros']))
for name, (it, solves, failed) in phases.items():
    print('  phase %-22s %5d Newton iterations in %2d solves (%d failed and retried with a shorter step)' % ("'" + name + "'", it, solves, failed))
print('  total               %d Newton iterations' % d['total_iterations'])
print('  final residual      %.2e (scaled)' % d['solver']['final_scaled_residual'])
print('  V min / max         %.2f / %.2f m/s' % (sol['V'].min(), sol['V'].max()))
print('  wall time           %.1f s (solve %.1f s, compile %.1f s)' % (end - start, t['solve'], t['compile']))
PY
  cyc=$([[ $model == *cyclic ]] && echo --cyclic || true)
  /usr/bin/python3 tests/laps/qss_check.py "$out/$model" --kappa "$kappa" $cyc | sed 's/^/  /' || true
  if [ -n "${LAP_PLOTS:-}" ]; then
    mkdir -p "$LAP_PLOTS"
    /usr/bin/python3 examples/laps/plot_lap.py "$out/$model" "$(dirname "$kappa")" --qss $cyc -o "$LAP_PLOTS/$model.png" | sed 's/^/  /'
  fi
done
