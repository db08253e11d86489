"""The Python package against the command and against itself (ctest -L python).

Run by ctest with PYTHONPATH=<build>/python, COSTATE_EXECUTABLE (the costate command of the same
build), COSTATE_SOURCE_DIR and COSTATE_CACHE_DIR (the plugin cache both share).
"""
import csv
import json
import os
import subprocess
import sys
import textwrap
import threading

import numpy as np
import pytest

import costate

SOURCE = os.environ.get("COSTATE_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
COMMAND = os.environ.get("COSTATE_EXECUTABLE", os.path.join(SOURCE, "build", "cli", "costate"))
DADEBO = os.path.join(SOURCE, "examples", "dadebo.yaml")
PENDULUM = os.path.join(SOURCE, "examples", "pendulum_theta.yaml")
POINT_MASS = os.path.join(SOURCE, "examples", "laps", "point_mass_ring.yaml")
# The point mass of examples/laps/point_mass_ring.yaml: mu g, P/m, cD/m.
QSS = {"grip": 9.81, "power": 230000 / 1200, "drag": 0.75 / 1200}

# A tracking problem with a data function: x' = u, minimise the integral of (x - d(t))^2 + u^2.
TRACKING = textwrap.dedent("""\
    name: tracking
    independent: t
    domain: [0, 2]
    constants: {w: 1}
    data: [d]
    states: [x]
    controls: [u]
    dynamics:
      ode:
        x: u
    cost:
      lagrange: w*(x - d(t))^2 + u^2
    boundary:
      initial: {x: 0}
    mesh: {intervals: 50}
    """)


def relative(a, b):
    return abs(a - b) / max(1.0, abs(b))


def command(*args, check=True):
    return subprocess.run([COMMAND, *args], capture_output=True, text=True, check=check)


def solved_by_command(model, out, *args):
    command("solve", model, "-o", str(out), "--quiet", *args)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(out, "solution.csv")) as f:
        rows = list(csv.DictReader(f))
    columns = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}
    return summary, columns


@pytest.fixture(scope="module")
def dadebo():
    return costate.Model(DADEBO)


@pytest.fixture(scope="module")
def pendulum():
    return costate.Model(PENDULUM)


# ---- the same results as the command ----

@pytest.mark.parametrize("path,mesh", [(DADEBO, 400), (PENDULUM, 300)])
def test_objective_and_solution_equal_the_commands(tmp_path, path, mesh):
    summary, columns = solved_by_command(path, tmp_path / "cli", "--mesh", str(mesh))
    model = costate.Model(path)
    r = model.solve(mesh=mesh)
    assert r.status == summary["status"] == "converged"
    assert relative(r.objective, summary["objective"]["total"]) <= 1e-12
    assert r.iterations == summary["total_iterations"]
    for name in model.states:
        np.testing.assert_allclose(r.states[name], columns[name], rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(r.costates[name], columns["lambda_" + name], rtol=1e-12, atol=1e-14)


def test_lap_from_a_track_object_equals_the_command_on_exported_tables(tmp_path):
    road = tmp_path / "road"
    command("track", "export", "embedded:costate_ring", "-o", str(road), "--qss", f"grip={QSS['grip']!r}", "--qss", f"power={QSS['power']!r}", "--qss", f"drag={QSS['drag']!r}")
    summary, _ = solved_by_command(POINT_MASS, tmp_path / "cli", "--data", str(road))
    track = costate.Track.embedded("costate_ring")
    r = costate.Model(POINT_MASS).solve(data=[track, track.qss(**QSS)])
    assert r.status == summary["status"] == "converged"
    assert relative(r.objective, summary["objective"]["total"]) <= 1e-12
    assert r.iterations == summary["total_iterations"]


# ---- errors ----

def test_a_model_file_error_is_a_value_error_with_the_commands_message(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(TRACKING.replace("x: u", "x: u + y"))
    with pytest.raises(costate.ModelError) as caught:
        costate.Model(str(bad))
    error = caught.value
    assert isinstance(error, ValueError)
    assert (error.file, error.line, error.column) == (str(bad), 10, 8)
    assert error.message.startswith("unknown symbol 'y'")
    printed = command("solve", str(bad), "-o", str(tmp_path / "out"), check=False)
    assert printed.returncode == 2
    assert str(error) in printed.stderr


def test_a_model_string_error_names_the_string():
    with pytest.raises(costate.ModelError) as caught:
        costate.Model(TRACKING.replace("x: u", "x: u + y"))
    assert str(caught.value).startswith("<string>:10:8: error: unknown symbol 'y'")
    with pytest.raises(costate.ModelError) as caught:
        costate.Model.from_yaml(TRACKING.replace("x: u", "x: u + y"), name="mine.yaml")
    assert caught.value.file == "mine.yaml"


def test_bad_input_is_an_input_error_with_a_suggestion(pendulum):
    cases = [
        (dict(set={"tau_epsilonn": 1.0}), "unknown constant 'tau_epsilonn' (did you mean 'tau_epsilon'?)"),
        (dict(solver="kinsl"), "unknown solver 'kinsl' (did you mean 'kinsol'?)"),
        (dict(options={"max_iter": 3}), "unknown option 'max_iter' of solver 'newton' (did you mean 'max_iterations'?)"),
    ]
    for kwargs, message in cases:
        with pytest.raises(costate.InputError, match=message.replace("(", r"\(").replace(")", r"\)").replace("?", r"\?")):
            pendulum.solve(**kwargs)
    with pytest.raises(costate.InputError, match="no such model file"):
        costate.Model(os.path.join(SOURCE, "examples", "no_such_model.yaml"))
    with pytest.raises(ValueError, match="mesh: a positive number of intervals"):
        pendulum.solve(mesh=0)
    with pytest.raises(ValueError, match=r"set\['m'\]: a number, not 'heavy'"):
        pendulum.solve(set={"m": "heavy"})
    with pytest.raises(ValueError, match="continuation_options: unknown continuation option 'quick'"):
        pendulum.solve(continuation_options={"quick": 3})


def test_an_exception_in_a_callback_stops_the_solve_and_is_raised(pendulum):
    lines = []

    def log(line):
        lines.append(line)
        if len(lines) == 2:
            raise RuntimeError("enough")
    with pytest.raises(RuntimeError, match="enough"):
        pendulum.solve(log=log)
    seen = len(lines)
    progress = []
    r = pendulum.solve(progress=progress.append)
    assert r.converged and progress and seen == 2


def test_a_failed_solve_is_a_result_not_an_exception(pendulum):
    r = pendulum.solve(options={"max_iterations": 2}, continuation=False, start="guess")
    assert r.status == "not converged" and not r.converged
    assert r.iterations == 2
    assert "no convergence in 2 iterations" in r.message
    assert np.all(np.isfinite(r.states["theta"]))


# ---- arrays, names, the summary ----

def test_arrays_have_the_meshs_shapes_and_the_models_names(pendulum):
    r = pendulum.solve(mesh=200)
    assert r.t.shape == (201,) and r.t_midpoints.shape == (200,)
    assert r.t[0] == 0.0 and r.t[-1] == 3.0 and np.all(np.diff(r.t) > 0)  # domain: [0, 3]
    assert list(r.states) == pendulum.states == list(r.costates)
    assert list(r.controls) == pendulum.controls == list(r.controls_midpoints)
    for arrays, size in [(r.states, 201), (r.costates, 201), (r.controls, 201), (r.controls_midpoints, 200)]:
        for values in arrays.values():
            assert isinstance(values, np.ndarray) and values.dtype == np.float64 and values.shape == (size,)
    assert r.summary["status"] == "converged"
    assert r.summary["mesh"]["intervals"] == 200
    assert set(r.sensitivities) == set(pendulum.constants) == set(r.summary["sensitivity_dJ_dc"])
    assert r.constants == pendulum.constants


def test_sensitivities_are_the_objectives_slope(pendulum):
    r = pendulum.solve(mesh=200)
    h = 1e-4
    up = pendulum.solve(mesh=200, set={"m": 1 + h}, guess=r).objective
    down = pendulum.solve(mesh=200, set={"m": 1 - h}, guess=r).objective
    assert relative(r.sensitivities["m"], (up - down) / (2 * h)) <= 1e-6


def test_data_as_arrays_pairs_and_files_give_the_same_solve(tmp_path):
    model = costate.Model(TRACKING)
    t = np.linspace(0, 2, 41)
    d = np.sin(3 * t)
    table = tmp_path / "d.csv"
    table.write_text("t,d\n" + "".join(f"{a!r},{b!r}\n" for a, b in zip(t, d)))
    results = [model.solve(data={"d": value}) for value in (np.column_stack([t, d]), (t, d), str(table))]
    assert all(r.converged for r in results)
    assert results[0].objective == results[1].objective == results[2].objective
    with pytest.raises(costate.InputError, match="no table for data function 'd'"):
        model.solve()
    with pytest.raises(costate.InputError, match="a table for 'dd', which is not a data function"):
        model.solve(data={"d": (t, d), "dd": (t, d)})
    with pytest.raises(ValueError, match=r"data\['d'\]: expected"):
        model.solve(data={"d": np.zeros((3, 3))})


def test_a_model_from_its_text_is_the_same_plugin():
    text = open(DADEBO).read()
    assert costate.Model(text).hash == costate.Model(DADEBO).hash


# ---- warm starts, save and load, verification, solvers ----

def test_a_warm_start_reduces_the_iterations(pendulum):
    coarse = pendulum.solve(mesh=200)
    cold = pendulum.solve(mesh=400)
    warm = pendulum.solve(mesh=400, guess=coarse, continuation=False)
    assert coarse.converged and cold.converged and warm.converged
    assert warm.iterations < cold.iterations
    assert relative(warm.objective, cold.objective) <= 1e-9
    again = pendulum.solve(mesh=400, guess=warm, continuation=False)
    assert again.iterations <= 1


def test_a_warm_start_at_other_constants_continues_from_the_guess(pendulum):
    light = pendulum.solve(mesh=200)
    cold = pendulum.solve(mesh=200, set={"m": 1.5})
    warm = pendulum.solve(mesh=200, set={"m": 1.5}, guess=light)
    assert warm.converged and relative(warm.objective, cold.objective) <= 1e-9
    assert {step["phase"] for step in warm.summary["continuation"]} == {"from the guess's constants"}
    assert warm.summary["start"]["requested"] == warm.summary["start"]["used"] == "previous result"
    again = pendulum.solve(mesh=200, set={"m": 1.5}, guess=warm)
    assert again.summary["continuation"] == [] and again.iterations <= 1


def test_a_lap_saved_with_a_track_loads_back_with_it(tmp_path):
    track = costate.Track.embedded()
    r = costate.Model(POINT_MASS).solve(mesh=100, data=[track, track.qss(**QSS)], continuation=False,
                                        options={"max_iterations": 1})
    r.save(tmp_path / "lap")
    with pytest.raises(costate.InputError, match="no table for data function"):
        costate.load(tmp_path / "lap")
    back = costate.load(tmp_path / "lap", data=[track, track.qss(**QSS)])
    np.testing.assert_array_equal(back.states["V"], r.states["V"])
    assert back.status == r.status == "not converged"


def test_save_writes_the_commands_files_and_load_reads_them_back(tmp_path, dadebo):
    r = dadebo.solve(mesh=100)
    out = tmp_path / "d"
    r.save(out)
    assert sorted(os.listdir(out)) == ["solution.csv", "solution_midpoints.csv", "summary.json"]
    assert command("verify", "--shooting", str(out)).returncode == 0
    back = costate.load(out)
    assert back.status == "converged" and back.objective == r.objective and back.iterations == r.iterations
    np.testing.assert_array_equal(back.states["x"], r.states["x"])
    with pytest.raises(costate.InputError, match="holds"):
        r.save(out)
    r.save(out, force=True)
    restarted = dadebo.solve(mesh=100, guess=os.path.join(out, "solution.csv"), continuation=False)
    assert restarted.converged and restarted.iterations <= 1


def test_verification_by_shooting_and_by_the_direct_method(dadebo):
    r = dadebo.solve(mesh=100)
    shooting = r.verify("shooting")
    assert shooting["passed"] and shooting["max_defect"] < 1e-4, shooting["message"]
    direct = r.verify("direct")
    assert direct["passed"], direct["message"]
    with pytest.raises(ValueError, match="unknown option 'windw'"):
        r.verify("shooting", windw=3)


def test_solvers_list_the_backends_and_agree(dadebo):
    solvers = {s["name"]: s for s in costate.solvers()}
    assert {"newton", "kinsol", "ceres", "ipopt"} <= set(solvers)
    assert solvers["newton"]["available"]
    assert solvers["newton"]["options"]["max_iterations"]["type"] == "int"
    newton = dadebo.solve(mesh=100)
    kinsol = dadebo.solve(mesh=100, solver="kinsol", options={"max_iterations": 50})
    assert kinsol.converged and relative(kinsol.objective, newton.objective) <= 1e-10


# ---- tracks ----

def test_the_embedded_track_as_arrays():
    track = costate.Track.embedded()
    assert track.name == "costate_ring" and track.closed
    assert track.length == pytest.approx(3625.5262348686997, abs=1e-9)
    s = track.s
    assert s[0] == 0 and s[-1] == track.length and np.all(np.diff(s) > 0)
    assert track.kappa.shape == track.wL.shape == track.wR.shape == s.shape
    assert track.kappa.min() == pytest.approx(-1 / 35, rel=1e-3) and track.kappa.max() == pytest.approx(1 / 16, rel=1e-3)
    sample = track.sample(step=5.0)
    assert set(sample) >= {"s", "x", "y", "psi", "kappa", "wL", "wR", "x_left", "y_left"}
    closure = np.hypot(sample["x"][-1] - sample["x"][0], sample["y"][-1] - sample["y"][0])
    assert closure < 1e-6
    qss = track.qss(**QSS)
    assert 80 < qss.lap_time < 100 and qss.speed.shape == qss.s.shape
    with pytest.raises(costate.InputError, match="did you mean 'costate_ring'"):
        costate.Track.embedded("costate_rin")


CATALUNYA = os.path.join(SOURCE, "..", "shared", "tracks", "tumftm", "Catalunya.csv")


@pytest.mark.skipif(not os.path.exists(CATALUNYA), reason="../shared/tracks is not beside this checkout")
def test_a_centre_line_csv():
    track = costate.Track.from_csv(CATALUNYA)
    assert track.closed and 4000 < track.length < 5000
    assert np.all(track.wL > 0) and np.all(track.wR > 0)


# ---- Ctrl-C and threads ----

def test_ctrl_c_returns_the_last_iterate_as_interrupted():
    # The log callback (called with the GIL, on the solve's thread) raises SIGINT at the first iteration
    # and waits: Python's handler runs in the main thread while the solve is held there.
    script = textwrap.dedent(f"""
        import os, signal, time, costate
        m = costate.Model({PENDULUM!r})
        sent = []
        def log(line):
            if not sent:
                sent.append(line)
                os.kill(os.getpid(), signal.SIGINT)
                time.sleep(0.5)
        r = m.solve(mesh=400, log=log, continuation=False, start="guess")
        print(r.status, r.iterations, r.states["theta"].shape)
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300,
                          env=dict(os.environ))
    assert done.returncode == 0, done.stderr
    status, iterations, shape = done.stdout.strip().rsplit(" ", 2)
    assert status == "interrupted"
    assert int(iterations) <= 1
    assert shape == "(401,)"


def test_two_threads_solve_at_once_with_the_gil_released(dadebo, pendulum):
    expected = {"dadebo": dadebo.solve(mesh=100000).objective, "pendulum": pendulum.solve(mesh=4000).objective}
    results, ticks = {}, {}
    counter = [0]

    def solve(name, model, mesh):
        before = counter[0]
        results[name] = model.solve(mesh=mesh)
        ticks[name] = counter[0] - before

    threads = [threading.Thread(target=solve, args=("dadebo", dadebo, 100000)),
               threading.Thread(target=solve, args=("pendulum", pendulum, 4000))]
    sys.setswitchinterval(1e-4)
    try:
        for t in threads:
            t.start()
        while any(t.is_alive() for t in threads):
            counter[0] += 1
    finally:
        sys.setswitchinterval(0.005)
    for name, value in expected.items():
        assert results[name].converged and results[name].objective == value
    # This thread counted on while each solve ran: with the GIL held by a solve it could count at
    # most one switch interval (0.1 ms, a few thousand increments) before the solve took it back.
    assert min(ticks.values()) > 20000, ticks
