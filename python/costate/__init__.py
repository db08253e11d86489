"""costate: optimal control by the indirect method, from Python.

    import costate
    m = costate.Model("examples/pendulum_theta.yaml")   # or a YAML string; generated and compiled once (cached)
    r = m.solve(mesh=400, set={"tau_epsilon": 1e-4})  # a Result, whatever the outcome
    r.status, r.objective, r.t, r.states["theta"], r.costates["theta"], r.controls["tau"]
    r.sensitivities                                  # dJ/dc of every constant (summary["sensitivity_dJ_dc"])
    r.save("out/p"); costate.load("out/p")           # the files of `costate solve`
    r2 = m.solve(mesh=800, guess=r)                  # a warm start, any mesh
    r3 = m.solve(set={"m": 1.5}, guess=r)            # ... continued from r's constants to these

A model-file error is a ModelError (a ValueError with file, line, column); other bad input an
InputError (a ValueError); a failed solve is a Result whose status says why. python/README.md has
the whole API.
"""
from ._costate import (BuildError, InputError, Model, ModelError, OutputError, Result, SpeedProfile, Track,
                       cache_directory, load, solvers)

__all__ = ["BuildError", "InputError", "Model", "ModelError", "OutputError", "Result", "SpeedProfile", "Track",
           "cache_directory", "load", "solvers"]
