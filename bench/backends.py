#!/usr/bin/python3
"""Backends side by side: the same model on two meshes solved by every
available backend (newton, kinsol, ceres) in one run; wall time, iterations and evaluations of each,
and the ratio of each to newton (the default solver).

    bench/backends.py [--costate build/cli/costate] [--model examples/double_pendulum.yaml]
                      [--meshes 300,3000] [--repeat 3] [--cache DIR]

The default model is the largest example every backend solves from its own guess: the double
pendulum in minimal coordinates (4 states, 8 unknowns per node; 2408 unknowns at 300 intervals,
24008 at 3000). Times are `timings_seconds.solve` of summary.json (the solve itself, plugin loading
and file writing excluded), the minimum over --repeat runs; the plugin is compiled once before.
Uses Debian's /usr/bin/python3 (architecture.md) and only the standard library.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def find_costate():
    for build in ("build-backends", "build", "build-all", "build-cli"):
        path = os.path.join(ROOT, build, "cli", "costate")
        if os.access(path, os.X_OK):
            return path
    return "costate"


def available_backends(costate):
    out = subprocess.run([costate, "solvers"], capture_output=True, text=True, check=True).stdout
    names = []
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[1] == "available" and parts[0] in ("newton", "kinsol", "ceres"):
            names.append(parts[0])
    return names


def solve(costate, model, mesh, backend, workdir, cache):
    outdir = os.path.join(workdir, "%s_%d" % (backend, mesh))
    cmd = [costate, "solve", model, "--mesh", str(mesh), "--solver", backend, "--quiet", "--force", "-o", outdir]
    if cache:
        cmd += ["--cache", cache]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    with open(os.path.join(outdir, "summary.json")) as f:
        summary = json.load(f)
    summary["exit_code"] = proc.returncode
    return summary


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--costate", default=find_costate())
    parser.add_argument("--model", default=os.path.join(ROOT, "examples", "double_pendulum.yaml"))
    parser.add_argument("--meshes", default="300,3000")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--cache", default=os.environ.get("COSTATE_CACHE_DIR", ""))
    args = parser.parse_args()
    meshes = [int(m) for m in args.meshes.split(",")]
    backends = available_backends(args.costate)
    if "newton" not in backends:
        sys.exit("bench/backends.py: newton is not available from " + args.costate)

    with tempfile.TemporaryDirectory(prefix="costate-bench-") as work:
        # Compile the plugin outside the timings.
        subprocess.run([args.costate, "build", args.model] + (["--cache", args.cache] if args.cache else []),
                       capture_output=True, check=True)
        rows = []
        for mesh in meshes:
            results = {}
            for backend in backends:
                best = None
                for _ in range(args.repeat):
                    s = solve(args.costate, args.model, mesh, backend, work, args.cache)
                    if best is None or s["timings_seconds"]["solve"] < best["timings_seconds"]["solve"]:
                        best = s
                results[backend] = best
            base = results["newton"]
            for backend in backends:
                s = results[backend]
                solver = s["solver"]
                rows.append({
                    "mesh": mesh,
                    "unknowns": s["mesh"]["unknowns"],
                    "backend": backend,
                    "status": solver["status"] + " (" + solver["backend_code_name"] + ")",
                    "time": s["timings_seconds"]["solve"],
                    "time_ratio": s["timings_seconds"]["solve"] / base["timings_seconds"]["solve"],
                    "iterations": s["total_iterations"],
                    "iteration_ratio": s["total_iterations"] / max(1, base["total_iterations"]),
                    "residuals": solver["residual_evaluations"],
                    "jacobians": solver["jacobian_evaluations"],
                    "evaluation": s["timings_seconds"]["evaluation"],
                    "objective": s["objective"].get("total", float("nan")),
                    "residual": solver["final_scaled_residual"],
                })

    name = os.path.splitext(os.path.basename(args.model))[0]
    print("backends on %s, solve time min of %d runs (%s)" % (name, args.repeat, args.costate))
    header = ("%6s %8s  %-7s %-33s %9s %7s %6s %7s %6s %6s %9s %10s %18s" %
              ("mesh", "unknowns", "backend", "status", "time[s]", "ratio", "iter", "ratio", "F", "J", "eval[s]",
               "residual", "objective"))
    print(header)
    print("-" * len(header))
    for r in rows:
        print("%6d %8d  %-7s %-33s %9.4f %7.2f %6d %7.2f %6d %6d %9.4f %10.2e %18.12f" %
              (r["mesh"], r["unknowns"], r["backend"], r["status"], r["time"], r["time_ratio"], r["iterations"],
               r["iteration_ratio"], r["residuals"], r["jacobians"], r["evaluation"], r["residual"], r["objective"]))
    print("ratio: time and iterations relative to newton on the same mesh; F, J: residual and Jacobian "
          "evaluations; residual: max_i |F_i| / max_j |J_ij| w_j at the returned point")


if __name__ == "__main__":
    main()
