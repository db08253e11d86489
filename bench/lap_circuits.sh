#!/bin/bash
# Open laps of one model file on the embedded circuit and on every circuit of ../shared/tracks/tumftm,
# from the model's own start, nothing set per track but its tables and L (examples/motorcycle/README.md
# has the figures): per circuit the status, Newton iterations, lap time (objective minus its penalty
# part) and solve time, and the totals.
#
#   COSTATE=build/cli/costate bash bench/lap_circuits.sh examples/motorcycle/ring.yaml 1000
#   bash bench/lap_circuits.sh examples/car/ring.yaml 1000 --continuation-option quick_iterations=10
#
# The car's and the point mass's tables carry their quasi-steady speed (costate track export --qss,
# the limits of tests/laps/lap_tests.py).
set -euo pipefail
cd "$(dirname "$0")/.."
costate=${COSTATE:-build/cli/costate}
model=${1:?usage: lap_circuits.sh MODEL.yaml [INTERVALS] [costate solve options...]}
intervals=${2:-1000}
shift 2 || shift $#
case "$model" in
  *car/*) qss=(--qss grip=8.83 --qss power=191.667 --qss drag=6.25e-4) ;;
  *laps/*) qss=(--qss grip=9.81 --qss power=191.667 --qss drag=6.25e-4) ;;
  *) qss=() ;;
esac
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "$model, open laps, $intervals intervals, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
tracks=(embedded:costate_ring)
for f in ../shared/tracks/tumftm/*.csv; do [ -f "$f" ] && tracks+=("$f"); done
for track in "${tracks[@]}"; do
  name=$(basename "$track" .csv); name=${name#embedded:}
  "$costate" track export "$track" -o "$out/$name" "${qss[@]}" > "$out/$name.txt"
  length=$(sed -n 's/^model domain: \[0, \(.*\)\]$/\1/p' "$out/$name.txt")
  interpolation=()
  [ "$name" = costate_ring ] || interpolation=(--interpolation spline)
  "$costate" solve "$model" --data "$out/$name" "${interpolation[@]}" --set "L=$length" --mesh "$intervals" \
    -o "$out/$name.lap" --quiet "$@" > /dev/null 2>&1 || true
  /usr/bin/python3 - "$out/$name.lap/summary.json" "$name" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
o = d['objective']
lap = '%9.4f s' % (o['total'] - o['penalty']) if d['status'] == 'converged' else '        - '
print('%-14s %-14s %5d iterations  lap time %s  solve %6.1f s' % (
    sys.argv[2], d['status'].replace(' ', '_'), d['total_iterations'], lap, d['timings_seconds']['solve']))
PY
done | tee "$out/table.txt"
awk '{n++; it += $3; t += $(NF-1); ok += ($2 == "converged")} END {printf "%d laps, %d converged, %d iterations, %.1f s of solves\n", n, ok, it, t}' "$out/table.txt"
