#!/usr/bin/python3
"""End-to-end tests of the lap models (examples/laps/, examples/car/, examples/motorcycle/), run by ctest (tests/laps/CMakeLists.txt).

  lap_tests.py export   WORK                      costate track export of costate_ring into WORK/ring, and with the
                                                  quasi-steady speed of each vehicle that starts from it into WORK/ring_VEHICLE
  lap_tests.py agree    WORK                      the open and the periodic lap files (point mass, motorcycle, car), the U-curve and the ring motorcycle, are one model each
  lap_tests.py qss      WORK MODEL [--mesh N] [--budget K]
                                                  solve from the model's own start (in at most K Newton iterations),
                                                  then qss_check.py (1 %)
  lap_tests.py circuits WORK MODEL --tracks DIR [--mesh N] [--budget K] [--periodic-from-open]
                                                  the open lap and the periodic lap (MODEL_cyclic) of every
                                                  centre-line CSV in DIR, from the model's own start (the periodic
                                                  lap of a vehicle: from its open lap, --periodic-from-open), each
                                                  in at most K iterations; exit 77 (skipped) when DIR is absent
  lap_tests.py ordering WORK MODEL [--mesh N]      more grip / more power never slower, heavier / more drag never faster
  lap_tests.py sensitivity WORK MODEL [--mesh N]   summary.json's dJ/dc against central differences (1e-3)
  lap_tests.py direct   WORK MODEL [--mesh N]      costate verify --direct (Ipopt on the solve's mesh) passes
  lap_tests.py vehicle  WORK car/ring [--mesh N] [--faster NAME=VALUE ...] [--point-mass] [--budget K]
                                                  open lap from the model's own start (in at most K iterations), periodic lap from it (1e-10),
                                                  the changes faster, not faster than the point mass

Options: --costate PATH (the CLI), --solver NAME (default newton, the default backend; examples/laps/README.md
has the figures of kinsol). Every solve's output goes to WORK/<test>/<case>.
"""
import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TRACK = os.path.join(ROOT, 'examples', 'tracks', 'costate_ring.yaml')
# The limits of the quasi-steady start (costate track export --qss) of the models that read it, by
# the folder of their model files: mu g, P/m, cD/m as in each file's header.
QSS_LIMITS = {'laps': ['grip=9.81', 'power=191.667', 'drag=6.25e-4'],
              'car': ['grip=8.83', 'power=191.667', 'drag=6.25e-4']}


def vehicle(name):
    """The folder of a model file's name: laps for point_mass_ring, car for car/ring."""
    return name.split('/')[0] if '/' in name else 'laps'


def export(costate, track, folder, kind):
    """costate track export of TRACK into FOLDER, with the quasi-steady speed of the vehicle KIND
    (a key of QSS_LIMITS, or None): (exit code, output)."""
    qss = [a for limit in QSS_LIMITS.get(kind, []) for a in ('--qss', limit)]
    rc, text, _ = run([costate, 'track', 'export', track, '-o', folder, '--force'] + qss)
    return rc, text


def model_path(name):
    """examples/laps/NAME.yaml, or examples/NAME.yaml for a NAME with a folder (car/ring)."""
    return os.path.join(ROOT, 'examples', name + '.yaml' if '/' in name else os.path.join('laps', name + '.yaml'))


def run(cmd):
    t0 = time.time()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return p.returncode, p.stdout, time.time() - t0


class Lap:
    def __init__(self, args, road=None):
        self.args = args
        self.road = road  # a folder of tables for every model, else the ring's of each model's vehicle

    def tables(self, model=None):
        """The folder of tables MODEL (default args.model) reads."""
        return self.road or ring_folder(self.args.work, model or self.args.model)

    @property
    def ring(self):
        return self.tables()

    def data(self, model=None):
        interpolation = getattr(self.args, 'interpolation', None)
        return ['--data', self.tables(model)] + (['--interpolation', interpolation] if interpolation else [])

    def verify_direct(self, out, quiet=False):
        """costate verify --direct of the solve in OUT (Ipopt on its mesh): (exit code, output, wall time)."""
        return run([self.args.costate, 'verify', '--direct', out] + self.data() + (['--quiet'] if quiet else []))

    def solve(self, out, extra=(), mesh=None, model=None, solver=None, may_fail=False):
        cmd = [self.args.costate, 'solve', model_path(model or self.args.model)] + self.data(model) + [
            '--mesh', str(mesh or self.args.mesh), '--solver', solver or self.args.solver, '-o', out, '--force', '--quiet'] + list(extra)
        rc, text, wall = run(cmd)
        summary = None
        if os.path.exists(os.path.join(out, 'summary.json')):
            summary = json.load(open(os.path.join(out, 'summary.json')))
        ok = rc == 0 and summary is not None and summary.get('status') == 'converged'
        if not ok and may_fail:
            return None
        if not ok:
            print(text[-3000:])
            raise SystemExit('FAIL: %s did not converge (exit %d)' % (' '.join(cmd), rc))
        summary['wall'] = wall
        return summary


def lap_time(out, ring):
    """Lap time integral (1 - n kappa)/(V cos alpha) ds of a solution (trapezoidal rule)."""
    import numpy as np
    sol = np.genfromtxt(os.path.join(out, 'solution.csv'), delimiter=',', names=True)
    k = np.genfromtxt(os.path.join(ring, 'kappa.csv'), delimiter=',', names=True)
    kappa = np.interp(sol['s'], k['s'], k['kappa'])
    return float(np.trapz((1 - sol['n'] * kappa) / (sol['V'] * np.cos(sol['alpha'])), sol['s']))


def ring_folder(work, name):
    """Where cmd_export put the tables model NAME reads."""
    return os.path.join(work, 'ring_' + vehicle(name) if vehicle(name) in QSS_LIMITS else 'ring')


def cmd_export(args):
    """WORK/ring (the road alone) and WORK/ring_KIND (with the quasi-steady speed of each vehicle kind)."""
    failed = 0
    for kind in [None] + sorted(QSS_LIMITS):
        rc, text = export(args.costate, TRACK, os.path.join(args.work, 'ring_' + kind if kind else 'ring'), kind)
        print(text)
        failed += rc != 0
    return 1 if failed else 0


def model_body(name, marker):
    """The model file from its name: line on, without the name and the lines ending in MARKER."""
    lines = open(model_path(name)).read().split('\n')
    start = next(i for i, line in enumerate(lines) if line.startswith('name:'))
    return [line for line in lines[start + 1:] if not line.rstrip().endswith(marker)]


def cmd_agree(args):
    pairs = [(('laps/point_mass_ring', '# open lap'), ('laps/point_mass_ring_cyclic', '# periodic lap')),
             (('motorcycle/u_curve', '# U-curve'), ('motorcycle/ring', '# ring')),
             (('motorcycle/ring', '# open lap'), ('motorcycle/ring_cyclic', '# periodic lap')),
             (('car/ring', '# open lap'), ('car/ring_cyclic', '# periodic lap'))]
    failed = 0
    for first, second in pairs:
        a, b = model_body(*first), model_body(*second)
        if a != b:
            import difflib
            print('\n'.join(difflib.unified_diff(a, b, first[0] + '.yaml', second[0] + '.yaml', lineterm='')))
            failed += 1
        else:
            print('%s.yaml and %s.yaml agree but for their marked lines (%d lines compared)' % (first[0], second[0], len(a)))
    print('%d passed, %d failed' % (len(pairs) - failed, failed))
    return 1 if failed else 0


def cmd_qss(args):
    lap = Lap(args)
    out = os.path.join(args.work, 'qss', args.model)
    s = lap.solve(out)
    print('%s: converged, %d iterations, objective %.6f, lap time %.4f s, %.1f s wall' %
          (args.model, s['total_iterations'], s['objective']['total'], lap_time(out, lap.ring), s['wall']))
    if args.budget and s['total_iterations'] > args.budget:
        print('FAIL: %d Newton iterations, budget %d' % (s['total_iterations'], args.budget))
        return 1
    cmd = ['/usr/bin/python3' if os.path.exists('/usr/bin/python3') else sys.executable,
           os.path.join(HERE, 'qss_check.py'), out, '--kappa', os.path.join(lap.ring, 'kappa.csv'),
           '--json', os.path.join(out, 'qss.json')]
    if 'cyclic' in args.model:
        cmd.append('--cyclic')
    rc, text, _ = run(cmd)
    print(text)
    return rc


def cmd_ordering(args):
    lap = Lap(args)
    base = os.path.join(args.work, 'ordering', args.model)
    cases = [('base', [], 0), ('mu+5%', ['--set', 'mu=1.05'], -1), ('mu-5%', ['--set', 'mu=0.95'], +1),
             ('P+10%', ['--set', 'P=253000'], -1), ('P-10%', ['--set', 'P=207000'], +1),
             ('m+10%', ['--set', 'm=1320'], +1), ('cD+10%', ['--set', 'cD=0.825'], +1)]
    times = {}
    failures = []
    for name, extra, _ in cases:  # every case from the model's own start: the continuation is not tuned per case
        out = os.path.join(base, name.replace('%', 'pc').replace('+', 'plus').replace('-', 'minus'))
        s = lap.solve(out, extra)
        times[name] = lap_time(out, lap.ring)
        print('%-8s lap time %.4f s  objective %.6f  %4d iterations  %.1f s' %
              (name, times[name], s['objective']['total'], s['total_iterations'], s['wall']))
    for name, _, sign in cases[1:]:
        d = times[name] - times['base']
        good = d * sign > 0
        print('%-8s %+.4f s than the base: %s' % (name, d, 'ok' if good else 'WRONG ORDER'))
        if not good:
            failures.append(name)
    print('%d passed, %d failed' % (len(cases) - 1 - len(failures), len(failures)))
    return 1 if failures else 0


def cmd_circuits(args):
    """Every circuit of --tracks with the same model files and nothing set per track but its data and
    L: the open lap from the model's own start, then the periodic lap (MODEL_cyclic) from its own start
    or, with --periodic-from-open, from the open lap as cmd_vehicle does."""
    if not args.tracks or not os.path.isdir(args.tracks):
        print('skipped: no track folder %s (../shared is not part of a clone)' % args.tracks)
        return 77
    tracks = sorted(f for f in os.listdir(args.tracks) if f.endswith('.csv'))
    failures = []
    for name in tracks:
        road = os.path.join(args.work, 'circuits', name[:-4])
        rc, text = export(args.costate, os.path.join(args.tracks, name), road, vehicle(args.model))
        length = next((line.split('[0, ')[1].rstrip(']') for line in text.splitlines() if line.startswith('model domain:')), None)
        if rc != 0 or length is None:
            print(text)
            failures.append(name + ' (export)')
            continue
        lap = Lap(args, road)
        root = os.path.join(road, args.model.replace('/', '_'))
        track = ['--set', 'L=' + length]
        open_lap = lap.solve(os.path.join(root, 'open'), track, may_fail=True)
        for kind in ('open', 'periodic'):
            model = args.model if kind == 'open' else args.model + '_cyclic'
            t0 = time.time()
            if kind == 'open':
                s = open_lap
            elif args.periodic_from_open:  # its iterations include the restart's
                s, restarted = periodic_from_open(lap, root, open_lap, track, may_fail=True) if open_lap else (None, None)
                if s is not None:
                    s['total_iterations'] += restarted['total_iterations']
            else:
                s = lap.solve(os.path.join(root, kind), track, model=model, may_fail=True)
            if s is None:
                print('%-16s %-24s FAIL: not converged (%s/summary.json)' % (name[:-4], model, os.path.join(root, kind)))
                failures.append(name + ' ' + model)
                continue
            wall = s['wall'] if kind == 'open' else time.time() - t0
            budget = args.periodic_budget if kind == 'periodic' and args.periodic_budget else args.budget
            over = budget and s['total_iterations'] > budget
            print('%-16s %-24s lap time %9.4f s  %4d iterations%s  %.1f s' %
                  (name[:-4], model, lap_seconds(s), s['total_iterations'],
                   '  FAIL: budget %d' % budget if over else '', wall))
            if over:
                failures.append(name + ' ' + model)
    print('%d passed, %d failed' % (2 * len(tracks) - len(failures), len(failures)))
    return 1 if failures else 0


def cmd_sensitivity(args):
    lap = Lap(args)
    root = os.path.join(args.work, 'sensitivity', args.model)
    base = os.path.join(root, 'base')
    s = lap.solve(base)
    sens = s['sensitivity_dJ_dc']
    print('base: objective %.10f, %d iterations' % (s['objective']['total'], s['total_iterations']))
    failures = 0
    for name in args.constants:
        c = s['constants'][name]
        h = args.step * abs(c)
        J = []
        for sign in (+1, -1):
            out = os.path.join(root, '%s_%s' % (name, 'plus' if sign > 0 else 'minus'))
            # warm start from the base solution at the perturbed value: the same optimum, moved a little.
            # KINSOL (a line search on |F|): from there the default Newton may stall, its damping held
            # down by the exterior penalties switching at a few nodes (examples/laps/README.md, "Solver").
            r = lap.solve(out, ['--guess', os.path.join(base, 'solution.csv'), '--no-continuation',
                                '--set', '%s=%.17g' % (name, c + sign * h)], solver='kinsol')
            J.append(r['objective']['total'])
        fd = (J[0] - J[1]) / (2 * h)
        rel = abs(sens[name] - fd) / max(abs(fd), 1e-300)
        ok = rel < args.tol
        failures += not ok
        print('dJ/d%-3s summary %.10e  central difference (h = %.3g) %.10e  relative difference %.2e  %s' %
              (name, sens[name], h, fd, rel, 'ok' if ok else 'FAIL'))
    print('%d passed, %d failed' % (len(args.constants) - failures, failures))
    return 1 if failures else 0


def cmd_direct(args):
    lap = Lap(args)
    out = os.path.join(args.work, 'direct', args.model)
    s = lap.solve(out)
    print('%s: converged, %d iterations, objective %.10f' % (args.model, s['total_iterations'], s['objective']['total']))
    rc, text, wall = lap.verify_direct(out, quiet=True)
    print(text.strip())
    print('verify --direct: exit %d, %.1f s' % (rc, wall))
    print('%d passed, %d failed' % (rc == 0, rc != 0))
    return rc


def lap_seconds(summary):
    """The lap time of a converged lap: the objective without its penalty part (w_time = 1)."""
    return summary['objective']['total'] - summary['objective']['penalty']


def phases(summary):
    out = []
    for c in summary.get('continuation', []):
        if not out or out[-1][0] != c['phase']:
            out.append([c['phase'], 0])
        out[-1][1] += c['iterations']
    return ', '.join('%s %d' % (name, it) for name, it in out)


def periodic_from_open(lap, root, open_lap, extra=(), may_fail=False):
    """The periodic lap (MODEL_cyclic) of a vehicle from its open lap in ROOT/open (docs/method.md
    section 8): the open lap restarted at its own final speed (a continuation of u0), whose start is
    then nearly periodic; from it one Newton solve, and when that fails, the cyclic file's
    continuation (penalties loosened, then tightened). The summaries of the periodic lap and of the
    restart (None, None when one fails and may_fail)."""
    rows = open(os.path.join(root, 'open', 'solution.csv')).read().strip().split('\n')
    final_u = float(rows[-1].split(',')[rows[0].split(',').index('u')])
    restarted = lap.solve(os.path.join(root, 'open_at_final_speed'), list(extra) + [
        '--guess', os.path.join(root, 'open', 'solution.csv'),
        '--continuation', 'u0=%.17g:%.17g' % (open_lap['constants']['u0'], final_u)], solver='newton', may_fail=may_fail)
    if restarted is None:
        return None, None
    print('open lap restarted at its final speed %.3f m/s: %.4f s, %d Newton iterations' %
          (final_u, lap_seconds(restarted), restarted['total_iterations']))
    start = list(extra) + ['--guess', os.path.join(root, 'open_at_final_speed', 'solution.csv')]
    cyclic = lap.args.model + '_cyclic'
    periodic = lap.solve(os.path.join(root, 'periodic'), start + ['--no-continuation'], model=cyclic, solver='newton', may_fail=True)
    if periodic is None:
        print('periodic lap: one Newton solve from the open lap failed; the continuation from it follows')
        periodic = lap.solve(os.path.join(root, 'periodic'), start, model=cyclic, solver='newton', may_fail=may_fail)
    return periodic, restarted


def cmd_vehicle(args):
    """A vehicle's open lap from the model's own start (its continuation), then its periodic lap
    (MODEL_cyclic) from the open one (one Newton solve, else its own continuation); both converged to
    the scaled residual 1e-10 and passing costate verify --direct. With --faster
    NAME=VALUE: the open lap with that constant changed (from the model's own start too) is faster. With
    --point-mass: the periodic lap is not faster than the point mass's (examples/laps, same car data)."""
    lap = Lap(args)
    root = os.path.join(args.work, 'vehicle', args.model.replace('/', '_'))
    failures = []
    open_lap = lap.solve(os.path.join(root, 'open'), solver='newton')
    if args.budget and open_lap['total_iterations'] > args.budget:
        failures.append('open lap: %d Newton iterations, budget %d' % (open_lap['total_iterations'], args.budget))
    periodic, _ = periodic_from_open(lap, root, open_lap)
    for name, s in (('open', open_lap), ('periodic', periodic)):
        r = s['solver']['final_scaled_residual']
        print('%s lap: %.4f s, %d unknowns, %d Newton iterations (%s), scaled residual %.1e, %.1f s wall' %
              (name, lap_seconds(s), s['mesh']['unknowns'], s['total_iterations'], phases(s), r, s['wall']))
        if not r <= 1e-10:
            failures.append('%s lap residual %.1e above 1e-10' % (name, r))
        # The same midpoint NLP in Ipopt (costate verify --direct), polished from the solve's point.
        rc, text, wall = lap.verify_direct(os.path.join(root, name))
        print('  ' + '\n  '.join(line for line in text.strip().split('\n') if line.startswith(('ipopt:', 'objective:', 'passed', 'failed'))))
        if rc != 0:
            failures.append('%s lap: costate verify --direct failed (exit %d)' % (name, rc))
    for change in args.faster:
        name = change.split('=')[0]
        s = lap.solve(os.path.join(root, 'faster_' + name), ['--set', change], solver='newton')
        d = lap_seconds(s) - lap_seconds(open_lap)
        print('open lap with %s: %.4f s, %+.4f s than the base: %s' % (change, lap_seconds(s), d, 'ok' if d < 0 else 'WRONG ORDER'))
        if not d < 0:
            failures.append(change + ' is not faster')
    if args.point_mass:
        pm = lap.solve(os.path.join(root, 'point_mass_cyclic'), model='point_mass_ring_cyclic')
        d = lap_seconds(periodic) - lap_seconds(pm)
        print('point mass periodic lap (same car data, friction circle): %.4f s; the vehicle is %+.4f s slower: %s' %
              (lap_seconds(pm), d, 'ok' if d >= 0 else 'FASTER THAN THE POINT MASS'))
        if d < 0:
            failures.append('faster than the point mass')
    for f in failures:
        print('FAIL: ' + f)
    print('%d failed' % len(failures))
    return 1 if failures else 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('command', choices=['export', 'agree', 'qss', 'circuits', 'ordering', 'sensitivity', 'direct', 'vehicle'])
    ap.add_argument('work')
    ap.add_argument('model', nargs='?', default='point_mass_ring')
    ap.add_argument('--costate', default=os.path.join(ROOT, 'build', 'cli', 'costate'))
    ap.add_argument('--solver', default='newton')
    ap.add_argument('--mesh', type=int, default=500)
    ap.add_argument('--step', type=float, default=1e-3, help='relative step of the central differences')
    ap.add_argument('--tol', type=float, default=1e-3)
    ap.add_argument('--constants', nargs='+', default=['m', 'P', 'mu'])
    ap.add_argument('--faster', nargs='*', default=[], help='vehicle: NAME=VALUE changes that make the open lap faster')
    ap.add_argument('--interpolation', choices=['linear', 'spline'],
                    help='of the tables (default: costate solve\'s, linear); circuits: spline, as costate track export advises for fitted centre lines')
    ap.add_argument('--periodic-budget', type=int, default=0,
                    help='circuits: most Newton iterations a periodic lap may take, its restart included (0: --budget)')
    ap.add_argument('--periodic-from-open', action='store_true',
                    help='circuits: the periodic lap from the open lap (restarted at its final speed), as vehicle does')
    ap.add_argument('--budget', type=int, default=0, help='qss, circuits, vehicle: most Newton iterations a (vehicle: the open) lap may take (0: no limit)')
    ap.add_argument('--tracks', help='circuits: a folder of centre-line CSVs')
    ap.add_argument('--point-mass', action='store_true', help='vehicle: not faster than the point mass')
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    return {'export': cmd_export, 'agree': cmd_agree, 'qss': cmd_qss, 'circuits': cmd_circuits, 'ordering': cmd_ordering, 'sensitivity': cmd_sensitivity, 'direct': cmd_direct, 'vehicle': cmd_vehicle}[args.command](args)


if __name__ == '__main__':
    sys.exit(main())
