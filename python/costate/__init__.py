"""costate: optimal control by the indirect method, from Python.

    import costate
    m = costate.Model("examples/dadebo.yaml")        # or a YAML string; generated and compiled once (cached)
    r = m.solve(mesh=400, set={"u_weight": 2.0})     # a Result, whatever the outcome
    r.status, r.objective, r.t, r.states["x"], r.costates["x"], r.controls["u"]
    r.summary["sensitivity"], r.sensitivities        # dJ/dc of every constant at a converged solve
    r.save("out/d"); costate.load("out/d")           # the files of `costate solve`
    r2 = m.solve(mesh=800, guess=r)                  # a warm start, any mesh

A model-file error is a ModelError (a ValueError with file, line, column); other bad input an
InputError (a ValueError); a failed solve is a Result whose status says why. python/README.md has
the whole API.
"""
from ._costate import (BuildError, InputError, Model, ModelError, OutputError, Result, SpeedProfile, Track,
                       cache_directory, load, solvers)

__all__ = ["BuildError", "InputError", "Model", "ModelError", "OutputError", "Result", "SpeedProfile", "Track",
           "cache_directory", "load", "solvers"]
