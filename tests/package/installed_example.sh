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
