#!/usr/bin/python3
"""Generation and compilation time of the chain of N pendulums (bench/chain_model.py), N = 1..25,
written by hand (der() of definitions) and through the `lagrangian:` section (--form both, the default).

For each N the script writes the model file (4N states), generates the C++ of the plugin and times
it, then compiles the generated directory with its own Makefile (make -jJOBS, -O2) and times that.
It prints a table (N, states, generation wall and CPU s, compile wall and CPU s, generated kB) and
the growth exponents p
of a least-squares fit time ~ states^p over N >= 5 (smaller chains are dominated by fixed costs).

Targets (architecture.md): 100 states generated in <= 10 s and compiled in <= 60 s.

Generation uses, in this order: --driver PATH; build-symtest/tests/symbolic/symbolic_generate
(tests/symbolic/generate_driver.cpp: reports the in-process derive + emit time); the first
build-*/cli/costate found (`costate gen MODEL -o DIR`: process wall time).

    /usr/bin/python3 bench/chain_generation.py                 # N = 1, 5, 10, 15, 20, 25
    /usr/bin/python3 bench/chain_generation.py --n 1-25 --jobs 2
    /usr/bin/python3 bench/chain_generation.py --form lagrangian --no-compile
"""
import argparse
import glob
import math
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from chain_model import FORMS  # noqa: E402


def find_driver(explicit):
    if explicit:
        return explicit, "driver"
    own = os.path.join(ROOT, "build-symtest", "tests", "symbolic", "symbolic_generate")
    if os.access(own, os.X_OK):
        return own, "driver"
    for cli in sorted(glob.glob(os.path.join(ROOT, "build-*", "cli", "costate"))):
        if os.access(cli, os.X_OK):
            return cli, "cli"
    sys.exit("no generator found: build the target symbolic_generate (cmake --build build-symtest "
             "--target symbolic_generate) or the costate CLI, or pass --driver")


def parse_counts(text):
    counts = set()
    for part in text.split(","):
        if "-" in part:
            a, b = part.split("-")
            counts.update(range(int(a), int(b) + 1))
        else:
            counts.add(int(part))
    return sorted(counts)


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def generate(driver, kind, model, out_dir):
    cpu0 = children_cpu()
    start = time.perf_counter()
    if kind == "driver":
        r = subprocess.run([driver, model, out_dir], capture_output=True, text=True)
    else:
        r = subprocess.run([driver, "gen", model, "-o", out_dir], capture_output=True, text=True)
    wall = time.perf_counter() - start
    cpu = children_cpu() - cpu0
    if r.returncode != 0:
        sys.exit(f"generation of {model} failed:\n{r.stdout}{r.stderr}")
    if kind == "driver":
        derive, emit = (float(v) for v in r.stdout.split()[:2])
        return derive + emit, wall, cpu
    return wall, wall, cpu


def compile_dir(out_dir, jobs, opt):
    cpu0 = children_cpu()
    start = time.perf_counter()
    r = subprocess.run(["make", "-C", out_dir, f"-j{jobs}", f"OPT={opt}", "TARGET=chain.so", "-s"],
                       capture_output=True, text=True)
    seconds = time.perf_counter() - start
    cpu = children_cpu() - cpu0
    if r.returncode != 0:
        sys.exit(f"compilation in {out_dir} failed:\n{r.stdout[-3000:]}{r.stderr[-3000:]}")
    return seconds, cpu


def fit_exponent(xs, ts):
    pts = [(math.log(x), math.log(t)) for x, t in zip(xs, ts) if t > 0]
    if len(pts) < 2:
        return float("nan")
    mx = sum(p[0] for p in pts) / len(pts)
    mt = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    sxt = sum((p[0] - mx) * (p[1] - mt) for p in pts)
    return sxt / sxx if sxx > 0 else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", default="1,5,10,15,20,25", help="chain lengths, e.g. 1,5,10 or 1-25")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2, help="parallel compiler processes")
    ap.add_argument("--opt", default="-O2", help="optimisation flags of the plugin build")
    ap.add_argument("--driver", default="", help="generator executable (symbolic_generate or costate)")
    ap.add_argument("--keep", default="", help="keep the generated directories under this path")
    ap.add_argument("--form", default="both", choices=["both"] + sorted(FORMS),
                    help="the hand-written model, the lagrangian: one, or both side by side")
    ap.add_argument("--no-compile", action="store_true", help="time the generation only")
    args = ap.parse_args()
    forms = sorted(FORMS, key=lambda f: f != "hand") if args.form == "both" else [args.form]

    driver, kind = find_driver(args.driver)
    work = args.keep or tempfile.mkdtemp(prefix="costate-chain-")
    os.makedirs(work, exist_ok=True)
    print(f"generator: {driver} ({'in-process derive + emit time' if kind == 'driver' else 'wall time of costate gen'})")
    print(f"compiler: make -j{args.jobs} OPT={args.opt}; work directory {work}")
    print()
    header = (f"{'form':>10} {'N':>3} {'states':>6} {'generation s':>13} {'gen cpu s':>9} {'compile s':>10}"
              f" {'compile cpu s':>13} {'files':>5} {'source kB':>9}")
    print(header)
    print("-" * len(header))
    rows = []  # (form, N, states, generation, wall, compile, generation cpu, compile cpu)
    try:
        for n in parse_counts(args.n):
            for form in forms:
                model = os.path.join(work, f"chain{n}_{form}.yaml")
                with open(model, "w") as f:
                    f.write(FORMS[form](n))
                out_dir = os.path.join(work, f"chain{n}_{form}")
                shutil.rmtree(out_dir, ignore_errors=True)
                gen_s, wall_s, gen_cpu = generate(driver, kind, model, out_dir)
                sources = [p for p in os.listdir(out_dir) if p.endswith(".cpp")]
                kb = sum(os.path.getsize(os.path.join(out_dir, p)) for p in os.listdir(out_dir)) / 1024
                comp_s, comp_cpu = (float("nan"), float("nan")) if args.no_compile else compile_dir(out_dir, args.jobs, args.opt)
                rows.append((form, n, 4 * n, gen_s, wall_s, comp_s, gen_cpu, comp_cpu))
                print(f"{form:>10} {n:>3} {4 * n:>6} {gen_s:>13.3f} {gen_cpu:>9.3f} {comp_s:>10.2f} {comp_cpu:>13.2f}"
                      f" {len(sources):>5} {kb:>9.0f}", flush=True)
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    for form in forms:
        report([r[1:] for r in rows if r[0] == form], form)


def report(rows, form):
    """Growth exponents and targets of one form; rows are (N, states, generation, wall, compile, cpus)."""
    big = [r for r in rows if r[0] >= 5] or rows
    p_gen = fit_exponent([r[1] for r in big], [r[2] for r in big])
    p_comp = fit_exponent([r[1] for r in big], [r[4] for r in big])
    p_gen_cpu = fit_exponent([r[1] for r in big], [r[5] for r in big])
    p_comp_cpu = fit_exponent([r[1] for r in big], [r[6] for r in big])
    load = os.getloadavg()[0]
    print()
    print(f"{form}: growth exponents (time ~ states^p, fit over N >= 5): generation p = {p_gen:.2f} (cpu {p_gen_cpu:.2f}), "
          f"compilation p = {p_comp:.2f} (cpu {p_comp_cpu:.2f})")
    print(f"load average at the end: {load:.1f} on {os.cpu_count()} cores (wall times grow with other work; "
          f"cpu times are user + sys of the child processes)")
    last = max(rows, key=lambda r: r[1])
    if last[1] >= 100:
        ok_gen = "met" if last[2] <= 10 else "MISSED"
        ok_comp = "not measured" if math.isnan(last[4]) else ("met" if last[4] <= 60 else "MISSED")
        print(f"{form}: targets at {last[1]} states: generation {last[2]:.2f} s <= 10 s {ok_gen}; "
              f"compilation {last[4]:.1f} s <= 60 s {ok_comp}")


if __name__ == "__main__":
    main()
