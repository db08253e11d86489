#!/usr/bin/python3
"""The seed paper's U-curve test (section 4.1) with examples/motorcycle/u_curve.yaml: both cases from
one plugin, their manoeuvre times and the gain, checks of the paper's observations, and plots like
its figures 3 to 6 (trajectory on the road, lateral velocity, roll, steering; both cases overlaid).

  u_curve_cases.py OUTDIR [--costate PATH] [--mesh N] [--check] [--no-plots]

  case 1  the initial motion fixed (the model's defaults): the file's continuation from the naive
          start (centre line, constant speed, zero costates)
  case 2  the initial motion free except the longitudinal force (as in the paper): from case 1, the
          speed's switch fix_u blended from 1 to 1e-6 and set to 0, then those of the lateral motion
          (fix_n ... fix_delta) likewise; a switch between 1 and 0 is a quadratic penalty on the
          released value, so every step is an optimum

Writes OUTDIR/road (costate track export of embedded:u_curve), OUTDIR/case1, OUTDIR/case2 (costate
solve results), OUTDIR/u_curve.json (the figures below) and OUTDIR/u_curve_*.png. With --check the
exit code is 1 unless: both converged to a scaled residual <= 1e-10; case 2 is not slower; case 2
starts nearer the right edge and leaning; case 1 counter-steers (steers right, then leans left) before
the curve, case 2 less than half as much; the shooting defect of case 1 with its controls frozen on
each interval (costate verify --shooting --frozen-controls) falls like h^2 on 1, 2 and 4 times the
mesh at a fixed window length (ratios in (3.5, 4.6); case 1 is solved on those meshes too);
in the middle of the arc the roll is within 0.05 rad of the steady lean atan(u Omega / g) (the speed
still changes there, so the balance is not exact); summary.json's dT/dc for the mass, the grip and the
power agree with central differences (relative step 1e-3, two solves each warm-started from case 1)
to 1e-3; more grip and more power are never slower, more mass never faster.
"""
import argparse
import csv
import glob
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
MODEL = os.path.join(HERE, 'u_curve.yaml')
LATERAL_SWITCHES = ['fix_n', 'fix_alpha', 'fix_v', 'fix_Omega', 'fix_phi', 'fix_omega', 'fix_delta']
ARC_START, ARC_END = 50.0, 50.0 + 50.0 * math.pi


def find_costate(explicit):
    if explicit:
        return explicit
    for path in sorted(glob.glob(os.path.join(ROOT, 'build*', 'cli', 'costate'))):
        if os.access(path, os.X_OK):
            return path
    sys.exit('no costate executable: pass --costate PATH')


def run(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode not in (0, 1):
        sys.exit('%s failed (exit %d):\n%s' % (' '.join(cmd), p.returncode, p.stdout[-3000:]))
    return p.returncode, p.stdout


def read_solution(out):
    with open(os.path.join(out, 'solution.csv')) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def elapsed_time(sol, kappa):
    """t(s) = integral of 1/sdot ds by the trapezoidal rule on the nodes (sdot from the states)."""
    s = sol['s']
    t = [0.0]
    inv = []
    for i in range(len(s)):
        k = kappa(s[i])
        sdot = (sol['u'][i] * math.cos(sol['alpha'][i]) - sol['v'][i] * math.sin(sol['alpha'][i])) / (1 - sol['n'][i] * k)
        inv.append(1.0 / sdot)
    for i in range(1, len(s)):
        t.append(t[-1] + 0.5 * (inv[i] + inv[i - 1]) * (s[i] - s[i - 1]))
    return t


def table(path):
    with open(path) as f:
        rows = [r for r in csv.reader(f)][1:]
    xs = [float(r[0]) for r in rows]
    ys = [float(r[1]) for r in rows]

    def at(x):  # linear interpolation, as the solve's default
        lo, hi = 0, len(xs) - 1
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if xs[mid] <= x:
                lo = mid
            else:
                hi = mid
        w = (x - xs[lo]) / (xs[hi] - xs[lo])
        return ys[lo] + w * (ys[hi] - ys[lo])
    return at


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('outdir')
    ap.add_argument('--costate', default='')
    ap.add_argument('--mesh', type=int, default=500)
    ap.add_argument('--check', action='store_true')
    ap.add_argument('--no-plots', action='store_true')
    args = ap.parse_args()
    costate = find_costate(args.costate)
    os.makedirs(args.outdir, exist_ok=True)
    road = os.path.join(args.outdir, 'road')
    run([costate, 'track', 'export', 'embedded:u_curve', '-o', road, '--force'])
    data = ['--data', 'kappa=%s/kappa.csv' % road, '--data', 'wL=%s/wL.csv' % road, '--data', 'wR=%s/wR.csv' % road]
    case1, case2 = os.path.join(args.outdir, 'case1'), os.path.join(args.outdir, 'case2')
    common = [costate, 'solve', MODEL] + data + ['--mesh', str(args.mesh), '--force', '--quiet']
    run(common + ['-o', case1])
    # Case 2 from case 1: each switch row is, between 1 and 0, the optimality condition under a
    # quadratic penalty on the released value (docs/model-format.md), so the speed and then the lateral
    # motion are released by continuations of their switches from 1 to 1e-6 (geometric), then set to 0.
    free, guess, case2_iterations = [], case1, 0
    for group, switches in (('speed', ['fix_u']), ('lateral', LATERAL_SWITCHES)):
        for final, extra in (('blend', sum((['--continuation', w + '=1:1e-6'] for w in switches), [])),
                             ('free', ['--no-continuation'] + sum((['--set', w + '=0'] for w in switches), []))):
            out = case2 if (group, final) == ('lateral', 'free') else os.path.join(args.outdir, 'case2_%s_%s' % (group, final))
            run(common + ['-o', out, '--guess', os.path.join(guess, 'solution.csv')] + free + extra)
            released = json.load(open(os.path.join(out, 'summary.json')))
            case2_iterations += released['total_iterations']
            if released['status'] != 'converged':
                sys.exit('case 2: releasing the %s (%s) did not converge: %s' % (group, final, released['message']))
            guess = out
        free += sum((['--set', w + '=0'] for w in switches), [])

    kappa = table(os.path.join(road, 'kappa.csv'))
    result = {'mesh': args.mesh}
    sols = {}
    failures = []
    for name, out in (('case1', case1), ('case2', case2)):
        summary = json.load(open(os.path.join(out, 'summary.json')))
        converged = summary['status'] == 'converged'
        residual = summary['solver'].get('final_scaled_residual', float('nan'))
        if not converged or not residual <= 1e-10:
            failures.append('%s: status %s, scaled residual %g (%s)' % (name, summary['status'], residual, summary['message']))
        sols[name] = read_solution(out)
        iterations = {}
        for step in summary.get('continuation', []):
            iterations[step['phase']] = iterations.get(step['phase'], 0) + step['iterations']
        result[name] = {'status': summary['status'], 'time': summary['objective']['total'],
                        'penalty': summary['objective']['penalty'],
                        'iterations': summary['total_iterations'] if name == 'case1' else case2_iterations,
                        'iterations_per_phase': iterations, 'scaled_residual': residual,
                        'solve_seconds': summary['timings_seconds']['solve'],
                        'n0': sols[name]['n'][0], 'phi0': sols[name]['phi'][0], 'v0': sols[name]['v'][0],
                        'u0': sols[name]['u'][0], 'omega0': sols[name]['omega'][0]}
    if failures:
        print('\n'.join(failures))
        sys.exit(1)
    s = sols['case1']['s']
    t1, t2 = elapsed_time(sols['case1'], kappa), elapsed_time(sols['case2'], kappa)
    gain = t1[-1] - t2[-1]
    result['gain'] = result['case1']['time'] - result['case2']['time']
    # Where the gain accrues: the first s at which 90 % of the final time difference is reached.
    reach = next((s[i] for i in range(len(s)) if t1[i] - t2[i] >= 0.9 * gain), s[-1]) if gain > 0 else float('nan')
    result['gain_90_percent_at_s'] = reach
    c1 = sols['case1']
    before = [i for i in range(len(s)) if s[i] < ARC_START]
    right_steer = min(c1['delta'][i] for i in before)
    result['case1_most_right_steer_before_the_curve'] = right_steer
    result['case2_most_right_steer_before_the_curve'] = min(sols['case2']['delta'][i] for i in before)
    # Steady cornering in the middle of the arc.
    mid = [i for i in range(len(s)) if ARC_START + 40 <= s[i] <= ARC_END - 40]
    balance = max(abs(c1['phi'][i] - math.atan(c1['u'][i] * c1['Omega'][i] / 9.81)) for i in mid)
    result['roll_balance_error_mid_arc'] = balance
    with open(os.path.join(args.outdir, 'u_curve.json'), 'w') as f:
        json.dump(result, f, indent=2)
    print('case 1 (initial motion fixed): %.4f s, %d iterations %s, residual %.1e' % (
        result['case1']['time'], result['case1']['iterations'], result['case1']['iterations_per_phase'],
        result['case1']['scaled_residual']))
    print('case 2 (initial motion free but Fx): %.4f s, %d iterations, residual %.1e; starts at n = %.3f m, '
          'u = %.2f m/s, v = %.3f m/s, phi = %.3f rad, omega = %.3f rad/s' % (
              result['case2']['time'], result['case2']['iterations'], result['case2']['scaled_residual'],
              result['case2']['n0'], result['case2']['u0'], result['case2']['v0'], result['case2']['phi0'],
              result['case2']['omega0']))
    print('gain %.4f s, 90 %% of it reached at s = %.1f m (the arc spans %.0f .. %.0f m)' % (
        result['gain'], reach, ARC_START, ARC_END))
    print('steering before the curve, most to the right: case 1 %.3f rad, case 2 %.3f rad' % (
        right_steer, result['case2_most_right_steer_before_the_curve']))
    print('mid-arc roll against the steady lean atan(u Omega / g): within %.4f rad' % balance)

    # Sensitivities of the case-1 time to mass, grip and power (summary.json's dJ/dc) against central
    # differences of two solves warm-started from case 1, and the orderings physics demands.
    summary1 = json.load(open(os.path.join(case1, 'summary.json')))
    result['sensitivity'] = {}
    for name, value in (('m', 240.0), ('mu', 1.2), ('P', 50000.0)):
        delta = 1e-3 * value
        times = []
        for sign in (1, -1):
            out = os.path.join(args.outdir, 'sensitivity_%s_%s' % (name, 'up' if sign > 0 else 'down'))
            run(common + ['-o', out, '--no-continuation', '--guess', os.path.join(case1, 'solution.csv'),
                          '--set', '%s=%r' % (name, value + sign * delta)])
            summary = json.load(open(os.path.join(out, 'summary.json')))
            if summary['status'] != 'converged':
                failures.append('%s %+g: %s' % (name, sign * delta, summary['message']))
            times.append(summary['objective']['total'])
        result['sensitivity'][name] = {'adjoint': summary1['sensitivity_dJ_dc'][name],
                                       'central_difference': (times[0] - times[1]) / (2 * delta),
                                       'time_up': times[0], 'time_down': times[1]}
    if failures:
        print('\n'.join(failures))
        sys.exit(1)
    for name, r in result['sensitivity'].items():
        print('dT/d%s: adjoint %.6e, central difference %.6e (relative gap %.1e); T(+) %.6f, T(-) %.6f' % (
            name, r['adjoint'], r['central_difference'], abs(r['adjoint'] - r['central_difference']) /
            abs(r['central_difference']), r['time_up'], r['time_down']))
    # Shooting (costate verify --shooting) of case 1. With u(y) eliminated the Hamiltonian flow grows
    # by orders of magnitude within a window (the rate barriers' cheap controls close a fast loop
    # through the penalties' curvature); with the solution's controls frozen on each interval it
    # integrates the state and costate equations under them, and the defect at a fixed window
    # length (windows of 1, 2, 4 intervals on 1, 2, 4 times the mesh) must fall like h^2.
    free = shooting_report(costate, case1, data, 4, frozen=False)
    shooting = {'free_window_4': {k: free[k] for k in ('max_defect', 'failed_windows')}, 'frozen': []}
    for factor in (1, 2, 4):
        out = case1 if factor == 1 else os.path.join(args.outdir, 'case1_mesh_x%d' % factor)
        if factor > 1:
            run([costate, 'solve', MODEL] + data + ['--mesh', str(factor * args.mesh), '--force', '--quiet', '-o', out])
        shooting['frozen'].append({'intervals': factor * args.mesh, 'window': factor,
                                   'max_defect': shooting_report(costate, out, data, factor, frozen=True)['max_defect']})
    frozen = shooting['frozen']
    shooting['ratios'] = [frozen[i]['max_defect'] / frozen[i + 1]['max_defect'] for i in range(2)]
    result['shooting'] = shooting
    print('shooting of case 1, u(y) from g = 0, windows of 4 intervals: max scaled defect %.3g, %d of %d windows not integrated' % (
        free['max_defect'], free['failed_windows'], len(free['windows'])))
    print('shooting of case 1, controls frozen, windows of %.3f m: max scaled defect %s at %s intervals (ratios %s)' % (
        (ARC_END + 50.0) / args.mesh, ', '.join('%.3g' % f['max_defect'] for f in frozen),
        ', '.join(str(f['intervals']) for f in frozen), ', '.join('%.2f' % r for r in shooting['ratios'])))

    with open(os.path.join(args.outdir, 'u_curve.json'), 'w') as f:
        json.dump(result, f, indent=2)

    if not args.no_plots:
        plot(args.outdir, road, sols)
    if args.check:
        checks = [
            (result['case2']['time'] <= result['case1']['time'] + 1e-9, 'case 2 is not slower than case 1'),
            (result['case2']['n0'] < -1.0, 'case 2 starts nearer the right edge (n0 < -1 m)'),
            (right_steer < -0.02 and max(c1['phi'][i] for i in mid) > 0.5,
             'case 1 steers right (counter-steer) before leaning left into the curve'),
            (abs(result['case2']['phi0']) > 0.1, 'case 2 starts leaning (|phi0| > 0.1 rad)'),
            (result['case2_most_right_steer_before_the_curve'] > 0.5 * right_steer,
             'case 2 counter-steers before the curve less than half as much as case 1'),
            (balance < 0.05, 'mid-arc roll within 0.05 rad of the steady lean atan(u Omega / g)'),
        ]
        sens = result['sensitivity']
        checks += [(abs(r['adjoint'] - r['central_difference']) <= 1e-3 * abs(r['central_difference']),
                    'dT/d%s from summary.json within 1e-3 of central differences' % name) for name, r in sens.items()]
        checks += [(3.5 < r < 4.6, 'the frozen-control shooting defect falls like h^2 (ratio %.2f in (3.5, 4.6))' % r)
                   for r in result['shooting']['ratios']]
        checks += [(sens['mu']['time_up'] <= sens['mu']['time_down'], 'more grip is never slower'),
                   (sens['P']['time_up'] <= sens['P']['time_down'], 'more power is never slower'),
                   (sens['m']['time_up'] >= sens['m']['time_down'], 'more mass is never faster')]
        bad = [what for ok, what in checks if not ok]
        for what in bad:
            print('FAIL:', what)
        if bad:
            sys.exit(1)
        print('checks passed')


def shooting_report(costate, out, data, window, frozen):
    """costate verify --shooting of the solve in OUT: its verify_shooting.json."""
    run([costate, 'verify', '--shooting', out, '--window', str(window), '--quiet'] + data +
        (['--frozen-controls'] if frozen else []))
    return json.load(open(os.path.join(out, 'verify_shooting.json')))


def plot(outdir, road, sols):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    with open(os.path.join(road, 'road.csv')) as f:
        r = list(csv.DictReader(f))
    rs = [float(x['s']) for x in r]
    px, py, psi = [float(x['x']) for x in r], [float(x['y']) for x in r], [float(x['psi']) for x in r]

    def at(xs, ys, x):
        i = min(range(len(xs)), key=lambda k: abs(xs[k] - x))
        return ys[i]
    styles = {'case1': ('C0', 'case 1: initial motion fixed'), 'case2': ('C3', 'case 2: initial motion free')}
    fig, ax = plt.subplots(figsize=(7, 7))
    ax.plot([float(x['x_left']) for x in r], [float(x['y_left']) for x in r], 'k-', lw=0.8)
    ax.plot([float(x['x_right']) for x in r], [float(x['y_right']) for x in r], 'k-', lw=0.8)
    for name, sol in sols.items():
        xs, ys = [], []
        for s, n in zip(sol['s'], sol['n']):
            p = at(rs, psi, s)
            xs.append(at(rs, px, s) - n * math.sin(p))
            ys.append(at(rs, py, s) + n * math.cos(p))
        ax.plot(xs, ys, color=styles[name][0], label=styles[name][1])
    ax.set_aspect('equal')
    ax.set_xlabel('x [m]')
    ax.set_ylabel('y [m]')
    ax.legend()
    ax.set_title('U-curve: trajectories (as the paper\'s figure 3)')
    fig.savefig(os.path.join(outdir, 'u_curve_trajectory.png'), dpi=120)
    plt.close(fig)
    fig, axes = plt.subplots(4, 1, figsize=(8, 10), sharex=True)
    for key, axis, label in (('n', axes[0], 'lateral offset n [m]'), ('v', axes[1], 'lateral velocity v [m/s]'),
                             ('phi', axes[2], 'roll phi [rad]'), ('delta', axes[3], 'steering delta [rad]')):
        for name, sol in sols.items():
            axis.plot(sol['s'], sol[key], color=styles[name][0], label=styles[name][1])
        axis.axvspan(ARC_START, ARC_END, color='0.92')
        axis.set_ylabel(label)
    axes[0].legend()
    axes[-1].set_xlabel('s [m] (grey: the arc)')
    fig.suptitle('U-curve: lateral velocity, roll and steering (as the paper\'s figures 4 to 6)')
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, 'u_curve_states.png'), dpi=120)
    plt.close(fig)


if __name__ == '__main__':
    main()
