#!/usr/bin/env bash
# installed_example.sh BUILD_DIR SOURCE_DIR WORK_DIR: the installed-package check of
# tests/package/CMakeLists.txt. Fails (non-zero) when the install, the configure against the
# prefix, the build, the run or the comparison fails.
set -euo pipefail
build=$1 source=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
# The prefix alone: the example must not see the build tree.
cmake -S "$source/examples/cpp" -B "$work/example" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
  > "$work/configure.log"
cmake --build "$work/example" -j2 > "$work/build.log"
model="$source/examples/dadebo.yaml"
"$work/example/solve_model" "$model" 100 > "$work/example.out"
cat "$work/example.out"
"$work/prefix/bin/costate" solve "$model" --mesh 100 -o "$work/cli" --quiet
/usr/bin/python3 - "$work/example.out" "$work/cli/summary.json" <<'PY'
import json, sys
printed = dict(line.split(" ", 1) for line in open(sys.argv[1]).read().splitlines())
summary = json.load(open(sys.argv[2]))
assert printed["status"] == "converged", printed
example, cli = float(printed["objective"]), summary["objective"]["total"]
print(f"objective: example {example!r}, costate solve {cli!r}")
assert abs(example - cli) <= 1e-12 * max(1.0, abs(cli)), "the installed example's objective differs from the command's"
PY
# The installed Python package (when the build has one): imported from the prefix alone, the same objective.
if [ -e "$build/python/costate/__init__.py" ]; then
  site="$work/prefix/$(/usr/bin/python3 -c 'import sys; print("lib/python%d.%d/site-packages" % sys.version_info[:2])')"
  PYTHONPATH="$site" /usr/bin/python3 - "$model" "$work/cli/summary.json" "$site" <<'PY'
import json, sys
import costate
assert costate.__file__.startswith(sys.argv[3]), costate.__file__
r = costate.Model(sys.argv[1]).solve(mesh=100)
cli = json.load(open(sys.argv[2]))["objective"]["total"]
print(f"objective: installed Python package {r.objective!r}, costate solve {cli!r}")
assert r.converged and abs(r.objective - cli) <= 1e-12 * max(1.0, abs(cli)), "the installed Python package differs from the command"
PY
fi
