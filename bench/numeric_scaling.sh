#!/usr/bin/env bash
# Per-iteration cost of the default solver against the mesh size: runs the
# largest converging example at 1000, 3000 and 10000 intervals and prints the Newton time split
# into evaluation (residuals + Jacobians), factorisation and linear solves, per iteration, and the
# growth exponent between sizes (linear growth gives 1). Times come from summary.json.
set -euo pipefail
cd "$(dirname "$0")/.."
costate=${COSTATE:-build/cli/costate}
model=${1:-examples/double_pendulum.yaml}
out=$(mktemp -d)
printf "%8s %10s %6s %12s %12s %12s %12s\n" N unknowns iters "eval/it[s]" "fact/it[s]" "solve/it[s]" "total[s]"
prev_n=""; prev_t=""
for n in 1000 3000 10000; do
  "$costate" solve "$model" --mesh "$n" -o "$out/$n" --quiet --force > /dev/null
  read -r unknowns iters ev fa so total < <(/usr/bin/python3 - "$out/$n/summary.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
t = d["timings_seconds"]; s = d["solver"]; it = max(1, s["jacobian_evaluations"])
print(d["mesh"]["unknowns"], s["iterations"], t["evaluation"] / it, s["details"]["factorisation_seconds"] / it,
      s["details"]["linear_solve_seconds"] / it, t["solve"])
PY
)
  printf "%8d %10d %6d %12.3e %12.3e %12.3e %12.3f\n" "$n" "$unknowns" "$iters" "$ev" "$fa" "$so" "$total"
  if [ -n "$prev_n" ]; then
    /usr/bin/python3 -c "import math;print('   growth exponent of the per-iteration time %d -> %d: %.2f' % ($prev_n, $n, math.log(($ev+$fa+$so)/$prev_t)/math.log($n/$prev_n)))"
  fi
  prev_n=$n; prev_t=$(/usr/bin/python3 -c "print($ev+$fa+$so)")
done
rm -rf "$out"
