#!/usr/bin/python3
"""The laps and their peers side by side: for each lap model on the embedded circuit and,
when ../shared/tracks/tumftm/Catalunya.csv is there, on Catalunya (--set L=, nothing else per track),
the same model file, mesh and start (the model's guess: the quasi-steady speed for the point mass and
the car, the naive start for the motorcycle) solved by

  newton          costate's affine-invariant Newton through the model's continuation (the default)
  kinsol          SUNDIALS KINSOL (line search) on the same residuals and continuation
  ipopt           Ipopt's direct transcription (same midpoint rule, exact Hessian, MUMPS) through the
                  same continuation
  ipopt, direct   Ipopt on the final problem straight from that start (--no-continuation), as
                  a direct-method user would run it

Prints per run: status, Newton/Ipopt iterations over all continuation solves, the solve's wall time
(summary.json timings_seconds.solve: compilation and file writing excluded), the objective, the
peak memory, and the ratios of iterations and time to newton's. The machine is shared and noisy:
the ratios are the figures, not the absolute times.

    bench/lap_peers.py [--mesh 3000] [--models point_mass,motorcycle,car] [--backends newton,kinsol,ipopt,ipopt-direct]
                       [--costate build/cli/costate] [--max-iterations 3000]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MODELS = {'point_mass': 'examples/laps/point_mass_ring.yaml', 'motorcycle': 'examples/motorcycle/ring.yaml',
          'car': 'examples/car/ring.yaml'}
BACKENDS = {'newton': ['--solver', 'newton'], 'kinsol': ['--solver', 'kinsol'], 'ipopt': ['--solver', 'ipopt'],
            'ipopt-direct': ['--solver', 'ipopt', '--no-continuation']}


# The quasi-steady start of the models that read it (costate track export --qss: mu g, P/m, cD/m).
QSS = {'point_mass': ['grip=9.81', 'power=191.667', 'drag=6.25e-4'], 'car': ['grip=8.83', 'power=191.667', 'drag=6.25e-4']}


def export(costate, source, out, model):
    qss = [a for limit in QSS.get(model, []) for a in ('--qss', limit)]
    text = subprocess.run([costate, 'track', 'export', source, '-o', out, '--force'] + qss, capture_output=True,
                          text=True, check=True).stdout
    length = next(line.split('[0, ')[1].rstrip(']') for line in text.splitlines() if line.startswith('model domain:'))
    return ['--data', out, '--set', 'L=' + length]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--costate', default=os.path.join(ROOT, 'build', 'cli', 'costate'))
    ap.add_argument('--mesh', type=int, default=3000)
    ap.add_argument('--models', default='point_mass,motorcycle,car')
    ap.add_argument('--backends', default='newton,kinsol,ipopt,ipopt-direct')
    ap.add_argument('--max-iterations', type=int, default=3000, help='per solve, for every backend')
    args = ap.parse_args()
    work = tempfile.mkdtemp(prefix='lap-peers-')
    tracks = [('ring', 'embedded:costate_ring')]
    catalunya = os.path.join(ROOT, '..', 'shared', 'tracks', 'tumftm', 'Catalunya.csv')
    if os.path.exists(catalunya):
        tracks.append(('catalunya', catalunya))
    print('laps and peers, %d intervals, %d cores, load %s' % (args.mesh, os.cpu_count(),
                                                              open('/proc/loadavg').read().split()[0]))
    print('%-11s %-10s %-13s %-14s %6s %9s %12s %8s %9s %9s' % ('model', 'track', 'backend', 'status', 'iters',
                                                              'solve[s]', 'objective', 'RSS[MB]', 'it/newton', 't/newton'))
    for model in args.models.split(','):
        for track, source in tracks:
            data = export(args.costate, source, os.path.join(work, '%s_%s' % (track, model)), model)
            newton = None
            for backend in args.backends.split(','):
                out = os.path.join(work, '%s_%s_%s' % (model, track, backend))
                cmd = [args.costate, 'solve', os.path.join(ROOT, MODELS[model]), '--mesh', str(args.mesh),
                       '--start', 'guess', '--max-iterations', str(args.max_iterations), '-o', out, '--force',
                       '--quiet'] + data + BACKENDS[backend]
                subprocess.run(cmd, capture_output=True, text=True)
                try:
                    d = json.load(open(os.path.join(out, 'summary.json')))
                except (OSError, ValueError):
                    print('%-11s %-10s %-13s no summary.json' % (model, track, backend))
                    continue
                its, t = d['total_iterations'], d['timings_seconds']['solve']
                if backend == 'newton':
                    newton = (its, t)
                ratio = ('%9.2f %9.2f' % (its / newton[0], t / newton[1])) if newton and newton[0] and newton[1] else ''
                print('%-11s %-10s %-13s %-14s %6d %9.1f %12.5f %8.0f %s' % (
                    model, track, backend, d['status'][:14], its, t, d['objective']['total'],
                    d.get('peak_memory_mb', float('nan')), ratio))
                sys.stdout.flush()
    return 0


if __name__ == '__main__':
    sys.exit(main())
