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


def _with_bad(arg, names, good, values):
    """(positional arguments in the order `names`, keywords) of a call with `arg` set to each
    hostile value in turn: a positional one where `arg` is among `names`, else a keyword."""
    for v in values:
        pos, kw = dict(good), {}
        if arg in pos:
            pos[arg] = v
        else:
            kw[arg] = v
        yield tuple(pos[a] for a in names), kw


@pytest.mark.parametrize("arg", ARGS + ("supply_pressure_pa", "feed_angle_rad"))
def test_the_reynolds_solver_names_a_bad_state_argument(arg):
    film = FilmGeometry(5.5e-3, 6.5e-3, 34e-6, 6.4e-3)
    state = dict(x=3e-6, y=1e-6, vx=0.0, vy=0.0, omega_inner=1.0e3, omega_outer=300.0)
    for pos, kw in _with_bad(arg, ARGS, state, BAD_NUMBERS):
        with pytest.raises(AnalysisInputError, match=rf"^{arg}: got .*must be a finite number"):
            td.solve_reynolds(*pos, film, mesh=(16, 4), **kw)


TRANSIENT_ARGS = ("time_s", "x_m", "y_m", "vx_m_s", "vy_m_s", "omega_inner_rad_s",
                  "omega_outer_rad_s")


@pytest.mark.parametrize("arg", TRANSIENT_ARGS + ("supply_pressure_pa", "feed_angle_rad"))
def test_the_transient_film_names_a_bad_motion_argument(arg):
    """`film_transient`'s motion (one value per time), supply pressure and feed angle (a
    number or one per time) under the pool of hostile values (and a series of the wrong
    length): an AnalysisInputError that names the argument."""
    from turbodyn.bearings.reynolds_transient import film_transient
    film = FilmGeometry(5.5e-3, 6.5e-3, 34e-6, 6.4e-3)
    motion = dict(time_s=[0.0, 1e-5, 2e-5], x_m=[3e-6] * 3, y_m=[0.0] * 3, vx_m_s=[0.0] * 3,
                  vy_m_s=[0.0] * 3, omega_inner_rad_s=[1e3] * 3, omega_outer_rad_s=[0.0] * 3)
    # a time_s of another length than the motion: the first motion argument is named
    names = f"({arg}|x_m)" if arg == "time_s" else arg
    for pos, kw in _with_bad(arg, TRANSIENT_ARGS, motion, BAD_NUMBERS + ([0.0, 1.0],)):
        with pytest.raises(AnalysisInputError, match=rf"^{names}: "):
            film_transient(film, *pos, mesh=(16, 4), **kw)


RUNUP_BAD = (math.nan, math.inf, "x", [], [[1.0]], {"a": 1.0})


def _runup_calls(m, v):
    from turbodyn.transient.profile import ConstantSpeed, LinearProfile
    yield "duration_s", lambda: td.run_up(m, 6000.0, duration_s=v)
    yield "profile|omega_rad_s", lambda: td.run_up(m, v, duration_s=1e-4)
    yield "start_rad_s", lambda: LinearProfile(v, 7000.0, 1e-4)
    yield "end_rad_s", lambda: LinearProfile(6000.0, v, 1e-4)
    yield "ramp_s", lambda: LinearProfile(6000.0, 7000.0, v)
    yield "omega_rad_s", lambda: ConstantSpeed(v)
    yield "TableProfile", lambda: td.run_up(m, ([0.0, v], [6000.0, 7000.0]), duration_s=1e-4)
    yield "unbalance_offset_m", lambda: td.run_up(m, 6000.0, duration_s=1e-4,
                                                  unbalance_offset_m=v)
    yield "modal_reduction", lambda: td.run_up(m, 6000.0, duration_s=1e-4, modal_reduction=v)
    yield "initial_state", lambda: td.run_up(m, 6000.0, duration_s=1e-4, initial_state=v)
    yield "rtol", lambda: td.run_up(m, 6000.0, duration_s=1e-4, rtol=v)
    yield "sample_rate_hz", lambda: td.run_up(m, 6000.0, duration_s=1e-4, sample_rate_hz=v)


def test_bad_run_up_arguments_are_input_errors_naming_them(seed):
    """Before: a string, a list or a table for duration_s, a profile's speeds or times,
    unbalance_offset_m, modal_reduction or initial_state was a ValueError or TypeError from
    float() or numpy. Each is rejected before any integration."""
    for v in RUNUP_BAD:
        for name, call in _runup_calls(seed, v):
            with pytest.raises(AnalysisInputError) as exc:
                call()
            msg = str(exc.value)
            assert any(n in msg for n in name.split("|")), (name, v, msg)


KEYWORD_POOL = (math.nan, math.inf, -1, 0, "x", [], True, 10 ** 22)


def _keyword_cases():
    import inspect
    calls = {"modes": (1e4,), "mode_table": (1e4,), "campbell": ([1e4, 2e4],),
             "unbalance_response": ([1e4, 2e4],), "static_deflection": (),
             "critical_speed_map": (), "film_coefficients": ([1e4],),
             "static_equilibrium": (1e4,), "equilibrium_sweep": ([1e4],), "hot_model": (1e4,)}
    for name, args in calls.items():
        for p, par in inspect.signature(getattr(td, name)).parameters.items():
            if par.default is inspect.Parameter.empty or p in ("options", "initial"):
                continue
            if par.default is None or isinstance(par.default, (int, float)):
                yield name, args, p


@pytest.mark.parametrize("name, args, keyword", list(_keyword_cases()),
                         ids=[f"{n}-{k}" for n, _, k in _keyword_cases()])
def test_numeric_keywords_refuse_what_is_no_valid_number(seed, name, args, keyword):
    """Every numeric keyword of the analyses (n_modes, refine, tol, max_iterations,
    max_eccentricity, stiffness_n_m, unbalances, ...): a value of the wrong type or not finite
    is a turbodyn error, never a ValueError, TypeError or OverflowError from float(), int() or
    numpy (before: 34 such cases), and never accepted."""
    from turbodyn.errors import EquilibriumError, ModelError
    for v in KEYWORD_POOL:
        try:
            getattr(td, name)(seed, *args, **{keyword: v})
        except (AnalysisInputError, EquilibriumError, ModelError):
            continue
        assert not (v in ("x", []) or (isinstance(v, float) and not math.isfinite(v))), (
            name, keyword, v)


def test_the_reynolds_solver_checks_hand_built_films_feeds_meshes_and_tol():
    """FilmGeometry and Feed objects built by hand and the mesh and tol arguments: each
    hostile value is an AnalysisInputError naming the field (before: TypeErrors and
    ValueErrors from arithmetic on None, lists or tuples; a mesh of 1e9 x 1e9 cells was an
    out-of-memory kill of the process)."""
    from turbodyn.model.components import Feed
    g = FilmGeometry(5.5e-3, 6.5e-3, 34e-6, 6.4e-3)
    st = (3e-6, 1e-6, 0.0, 0.0, 1.0e3, 300.0)
    pool = (math.nan, math.inf, -1.0, 0.0, "x", None, [], True, (0, 0), ("a", 4))

    def refused(match, **kw):
        with pytest.raises(AnalysisInputError, match=match):
            td.solve_reynolds(*st, kw.pop("film", g), **{"mesh": (16, 4), **kw})

    for v in pool:
        for i, name in enumerate(("radius_m", "length_m", "clearance_m", "viscosity_pa_s")):
            fields = [5.5e-3, 6.5e-3, 34e-6, 6.4e-3]
            fields[i] = v
            refused(rf"^film\.{name}", film=FilmGeometry(*fields))
        refused(r"^mesh", mesh=v)
        refused(r"^tol", tol=v)
        refused(r"^feed\.kind", feed=Feed(v, 0.0, 1e-3), supply_pressure_pa=1e5)
        refused(r"^feed\.groove_width_m", feed=Feed("groove", 0.0, v), supply_pressure_pa=1e5)
        refused(r"^feed\.hole_diameter_m", feed=Feed("holes", 0.0, None, 4, v),
                supply_pressure_pa=1e5)
        if not (isinstance(v, float) and math.isfinite(v)):   # any finite angle or position
            refused(r"^feed\.axial_position_m", feed=Feed("groove", v, 1e-3),
                    supply_pressure_pa=1e5)
            refused(r"^feed\.hole_angle_rad", feed=Feed("holes", 0.0, None, 4, 1e-3, v),
                    supply_pressure_pa=1e5)
        if not (isinstance(v, float) and v.is_integer() and v >= 1):
            refused(r"^feed\.holes", feed=Feed("holes", 0.0, None, v, 1e-3),
                    supply_pressure_pa=1e5)
    refused(r"^mesh: .*at most 1000000 cells", mesh=(10 ** 9, 10 ** 9))
    refused(r"^feed: .*inside the film", feed=Feed("groove", 3.0e-3, 1e-3), supply_pressure_pa=1e5)


def test_datasets_refuse_what_is_no_dataset(tmp_path):
    """save_dataset of something that is no xarray.Dataset, load_dataset of a file that is
    none: AnalysisInputErrors naming the argument or the file (were an AttributeError and
    xarray's TypeError); a missing file stays a FileNotFoundError."""
    junk = tmp_path / "junk.nc"
    junk.write_text("not a dataset")
    with pytest.raises(AnalysisInputError, match=r"junk\.nc: not a dataset written by turbodyn"):
        td.load_dataset(junk)
    for v in (None, "x", [1.0], {"a": 1}):
        with pytest.raises(AnalysisInputError, match=r"^save_dataset: ds must be an xarray"):
            td.save_dataset(v, tmp_path / "x.nc")
    with pytest.raises(FileNotFoundError):
        td.load_dataset(tmp_path / "missing.nc")
