"""The public Python API under hostile arguments (a fixed pool, deterministic): every analysis
that takes rotor speeds and the direct Reynolds solver's state arguments end in an
AnalysisInputError that names the argument, never another exception and never a silent NaN
(before: a string or an empty list of speeds was a ValueError from numpy or xarray, a NaN
surface speed of the Reynolds solver a 'Newton did not converge')."""
from __future__ import annotations

import math

import numpy as np
import pytest

import turbodyn as td
from turbodyn.bearings.film import FilmGeometry
from turbodyn.errors import AnalysisInputError

BAD_SPEEDS = (math.nan, math.inf, -math.inf, "x", None, [], np.array([]), [1.0e3, math.nan],
              [[1.0e3]], {"a": 1.0})
BAD_NUMBERS = (math.nan, math.inf, -math.inf, "x", None, [], [1.0], np.array([]), True)

ANALYSES = {
    "static_equilibrium": lambda m, v: td.static_equilibrium(m, v),
    "equilibrium_sweep": lambda m, v: td.equilibrium_sweep(m, v),
    "modes": lambda m, v: td.modes(m, v),
    "campbell": lambda m, v: td.campbell(m, v),
    "unbalance_response": lambda m, v: td.unbalance_response(m, v),
    "film_coefficients": lambda m, v: td.film_coefficients(m, v),
}


@pytest.fixture(scope="module")
def seed():
    return td.load_model("seed")


@pytest.mark.parametrize("name", sorted(ANALYSES))
def test_bad_speeds_are_input_errors_naming_the_speeds(seed, name):
    for v in BAD_SPEEDS:
        with pytest.raises(AnalysisInputError, match="speed") as exc:
            ANALYSES[name](seed, v)
        assert "rad/s" in str(exc.value), (name, v, str(exc.value))


ARGS = ("x", "y", "vx", "vy", "omega_inner", "omega_outer")


@pytest.mark.parametrize("arg", ARGS + ("supply_pressure_pa", "feed_angle_rad"))
def test_the_reynolds_solver_names_a_bad_state_argument(arg):
    film = FilmGeometry(5.5e-3, 6.5e-3, 34e-6, 6.4e-3)
    state = dict(x=3e-6, y=1e-6, vx=0.0, vy=0.0, omega_inner=1.0e3, omega_outer=300.0)
    for v in BAD_NUMBERS:
        kw = {}
        st = dict(state)
        if arg in st:
            st[arg] = v
        else:
            kw[arg] = v
        with pytest.raises(AnalysisInputError, match=rf"^{arg}: got .*must be a finite number"):
            td.solve_reynolds(*(st[a] for a in ARGS), film, mesh=(16, 4), **kw)
