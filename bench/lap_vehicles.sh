#!/usr/bin/env bash
# The laps for the motorcycle and the single-track car (examples/motorcycle/ring.yaml,
# examples/car/ring.yaml and their periodic twins ring_cyclic.yaml): on the embedded circuit
# costate_ring and, when ../shared/tracks/tumftm/Catalunya.csv is there, on Catalunya with the same
# model files (--set L=<the track's length>; nothing tuned per track). Per vehicle and track:
#   open lap      from the naive start (centre line, constant speed) through the model's continuation;
#   periodic lap  the open lap restarted at its own final speed (a continuation of u0 from the open lap),
#                 then the cyclic model from it: one Newton solve (--no-continuation), and when that
#                 fails, the cyclic file's continuation (penalties loosened, then tightened).
# Prints per lap: lap time (the objective: the integral of 1/sdot plus the penalties), mesh points,
# unknowns, Newton iterations per continuation phase and in total, final scaled residual, the solve's
# time and the command's wall time (generation and compilation are cached after a model's first run).
#
#   bench/lap_vehicles.sh [INTERVALS] [VEHICLE...]   defaults 3000, motorcycle car
#   COSTATE=path/to/costate  the CLI (default build/cli/costate)
#   LAP_PLOTS=DIR            also draw each lap (examples/motorcycle/plot_lap.py) to DIR/<vehicle>_<track>[_cyclic].png
set -euo pipefail
cd "$(dirname "$0")/.."
costate=${COSTATE:-build/cli/costate}
intervals=${1:-3000}
shift || true
vehicles=("$@")
[ ${#vehicles[@]} -gt 0 ] || vehicles=(motorcycle car)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# The car starts from the quasi-steady speed (its grip, P/m, cD/m; the motorcycle reads only the road)
qss=(--qss grip=8.83 --qss power=191.667 --qss drag=6.25e-4)
"$costate" track export embedded:costate_ring -o "$out/ring" "${qss[@]}" > /dev/null
echo "vehicle laps, $intervals intervals, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
tracks=(ring)
catalunya=../shared/tracks/tumftm/Catalunya.csv
if [ -f "$catalunya" ]; then
  "$costate" track export "$catalunya" -o "$out/catalunya" "${qss[@]}" > /dev/null
  tracks+=(catalunya)
fi
report() {  # OUTDIR LABEL START END
  /usr/bin/python3 - "$@" <<'PY'
import json, sys
from collections import OrderedDict
out, label, start, end = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
d = json.load(open(out + '/summary.json'))
t = d['timings_seconds']
print('%s: %s' % (label, d['status']))
print('  lap time            %.3f s (of which penalties %.4f)' % (d['objective']['total'], d['objective']['penalty']))
print('  mesh points         %d (%d intervals)' % (d['mesh']['intervals'] + 1, d['mesh']['intervals']))
print('  unknowns/equations  %d (Jacobian nonzeros %d)' % (d['mesh']['unknowns'], d['mesh']['jacobian_nonzeros']))
phases = OrderedDict()
for c in d.get('continuation', []):
    p = phases.setdefault(c['phase'], [0, 0, 0])
    p[0] += c['iterations']; p[1] += 1; p[2] += not c['converged']
for name, (it, solves, failed) in phases.items():
    print('  phase %-22s %5d Newton iterations in %2d solves (%d failed and retried with a shorter step)' % ("'" + name + "'", it, solves, failed))
print('  total               %d Newton iterations' % d['total_iterations'])
print('  final residual      %.2e (scaled)' % d['solver']['final_scaled_residual'])
print('  wall time           %.1f s (solve %.1f s, compile %.1f s)' % (end - start, t['solve'], t['compile']))
PY
}
for vehicle in "${vehicles[@]}"; do
  for track in "${tracks[@]}"; do
    road="$out/$track"
    args=(--data "$road" --mesh "$intervals" --quiet --force)
    [ "$track" = ring ] || args+=(--set L="$(tail -n 1 "$road/kappa.csv" | cut -d, -f1)")
    for lap in open periodic; do
      if [ $lap = open ]; then file=examples/$vehicle/ring.yaml; dir="$out/${vehicle}_$track"; extra=()
      else file=examples/$vehicle/ring_cyclic.yaml; dir="$out/${vehicle}_${track}_cyclic"
        extra=(--guess "$out/${vehicle}_$track/solution.csv"); fi
      start=$(date +%s.%N)
      if [ $lap = periodic ]; then
        # the open lap restarted at its own final speed (a continuation of u0), then the periodic lap from it
        open_dir="$out/${vehicle}_$track"
        final_u=$(/usr/bin/python3 -c "import csv,sys; r=list(csv.DictReader(open(sys.argv[1]))); print(r[-1]['u'])" "$open_dir/solution.csv")
        u0=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['constants']['u0'])" "$open_dir/summary.json")
        "$costate" solve examples/$vehicle/ring.yaml "${args[@]}" --guess "$open_dir/solution.csv" \
          --continuation "u0=$u0:$final_u" -o "${open_dir}_restarted" > "${open_dir}_restarted.log" 2>&1 || tail -5 "${open_dir}_restarted.log"
        report "${open_dir}_restarted" "$vehicle, $track, open lap restarted at its final speed $final_u m/s" "$start" "$(date +%s.%N)"
        extra=(--guess "${open_dir}_restarted/solution.csv")
        start=$(date +%s.%N)
        "$costate" solve "$file" "${args[@]}" "${extra[@]}" --no-continuation -o "$dir" > "$dir.log" 2>&1 ||
          { echo "  (one Newton solve from the open lap failed: the continuation follows)"
            "$costate" solve "$file" "${args[@]}" "${extra[@]}" -o "$dir" > "$dir.log" 2>&1 || tail -5 "$dir.log"; }
      else
        "$costate" solve "$file" "${args[@]}" "${extra[@]}" -o "$dir" > "$dir.log" 2>&1 || tail -5 "$dir.log"
      fi
      end=$(date +%s.%N)
      report "$dir" "$vehicle, $track, $lap lap" "$start" "$end"
      if [ -n "${LAP_PLOTS:-}" ]; then
        mkdir -p "$LAP_PLOTS"
        /usr/bin/python3 examples/motorcycle/plot_lap.py "$dir" "$road" -o "$LAP_PLOTS/$(basename "$dir").png" | sed 's/^/  /'
      fi
    done
  done
done
