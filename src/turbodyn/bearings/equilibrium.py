"""Static equilibrium of the whole rotor on its film bearings under gravity.

The solver driver: the Newton solves over speeds, the thermal outer iteration and the result
arrays. The condensed model and the raw solver output are `turbodyn.bearings._equilibrium_model`,
the error messages that name a film `turbodyn.bearings._equilibrium_errors`, the result types
`turbodyn.bearings.equilibrium_results`.

Unknowns: the rotor displacement, the ring positions (x, y) of every floating ring bearing and
the speed of every full-floating ring. Equations: FE stiffness with the consistent gravity load
and the bearing forces at the journal nodes; per ring the force balance (inner film, outer
film, ring weight m_r g) and, for a full-floating ring, the torque balance.

Formulation: the rotor carries no external load except at the bearings, so its DOFs are
condensed statically onto the journal (x, y) DOFs of the bearing nodes once per model:
K_c = K_mm - K_ms K_ss^-1 K_sm, f_c = f_m - K_ms K_ss^-1 f_s (K_ss is regular as soon as the
rotor rests on two or more distinct nodes; for exactly two, K_c = 0 and f_c are the statically
determinate bearing loads). The small nonlinear system (2 per bearing node, 3 per full-floating
ring, 2 per semi-floating ring) is solved by a compiled damped Newton iteration with the
analytic film Jacobian (`turbodyn.bearings._equilibrium_kernels.newton_equilibrium`), started from the
pinned-support bearing loads placed on each film by the Ocvirk load-eccentricity law and
attitude angle, and continued from speed to speed in `equilibrium_sweep`.

Semi-floating rings (pinned against rotation): the outer film does not rotate and is a pure
squeeze film without static load capacity, so the ring's static position is prescribed by the
model (`FloatingRingBearing.ring_static_position_m`: outer_static_eccentricity_ratio at
outer_static_angle_deg, default centred) and its ring rows are that position constraint. The
inner film then works as a plain bearing (journal speed + ring speed 0), and the static load
on the ring is carried by the pin / housing contact: `pin_reaction_n` = force of the pin on
the ring = F_inner - F_outer - m_r g (F_outer = 0 for a film at rest).

Definitions used in the outputs (per film; "inner body" is the journal for the inner film and
the ring for the outer film):

* eccentricity ratio eps = |e| / C, e = inner body centre relative to the outer body;
* line-of-centres angle: the angle of e from +x, counter-clockwise about +z [deg];
* attitude angle: the angle from the load line to the line of centres, positive in the
  direction of the surface-speed sum (the direction of rotation) [deg]; the load is the force
  the inner body puts on the film, i.e. minus the film force on the inner body. The
  short-bearing value is atan(pi sqrt(1-eps^2) / (4 eps));
* minimum film thickness h_min = C (1 - eps) [m];
* torques about +z on the inner and outer surfaces [N m];
* power loss P = -(T_inner omega_inner + T_outer omega_outer) [W], the mechanical power the
  two surfaces put into the (static) film; with equal and opposite torques this is torque x
  relative surface speed.

Thermal model (``thermal.model = "lumped"``, `turbodyn.bearings.thermal`): the film
temperatures, ring temperatures, hot clearances and viscosities are solved together with the
equilibrium, by an outer Newton iteration on the temperatures around this module's compiled
isothermal solve (`_solve_raw_thermal`; the reasons are in `turbodyn.bearings.thermal`). Every
consumer of `_solve_raw` (the sweeps, the linearisation, Campbell diagrams) then sees the hot
films; the per-speed film geometry and parameter blocks travel in `_Raw.films` / `_Raw.params`.
"""
from __future__ import annotations

import dataclasses
import logging
from typing import Sequence

import numpy as np

from .._args import check_solver_settings
from ..errors import AnalysisInputError, EquilibriumError
from ..model.components import Model
from ..units import RPM_PER_RAD_S
from ..numerics.jit import kernels
from . import thermal as _thermal
from .film import FilmOptions
from .film_table import FI_MODEL, FI_PAR, SP_CLEARANCE, SP_VISCOSITY, FilmModel, film_table
from .equilibrium_results import BearingState, Equilibrium, EquilibriumSweep, FilmState  # noqa: F401 (re-exported)
from ._equilibrium_model import _KERNELS, _k, _klin, _prepare, _Prepared, _ratio_guess, _Raw
from ._equilibrium_errors import _error_for
from ._equilibrium_errors import STARVED_SUPPLY_PA, _starved, raw_eccentricities  # noqa: F401 (re-exported)

__all__ = ["FilmState", "BearingState", "Equilibrium", "EquilibriumSweep", "static_equilibrium",
           "equilibrium_sweep", "hot_model", "hot_film_properties"]

log = logging.getLogger(__name__)

#: estimated interpreted time of one speed of the equilibrium sweep [s]: per film and fixed
_INTERPRETED_S_PER_FILM = 3e-3
_INTERPRETED_S_PER_SPEED = 1e-3
#: isothermal solves per speed of the lumped thermal model (8-11 measured on the seed)
_THERMAL_SOLVES_PER_SPEED = 8

DEFAULT_TOL = 1e-10
DEFAULT_MAX_ECCENTRICITY = 0.99
_EPS_CAP = 1.0 - 1e-7  # hard cap of the Newton line search


# --------------------------------------------------------------------------------------------
# solving
# --------------------------------------------------------------------------------------------

def _interpreted_s(prep: _Prepared, n_solves: float) -> float:
    """Estimated interpreted time of `n_solves` one-speed equilibria [s] (`numerics.jit`)."""
    return n_solves * (_INTERPRETED_S_PER_SPEED + _INTERPRETED_S_PER_FILM * len(prep.table.ints))


def _solve_raw(prep: _Prepared, speeds: np.ndarray, u_start: np.ndarray | None, tol: float,
               max_iterations: int, options: FilmOptions, kmod=None) -> _Raw:
    """The equilibrium sweep kernel over `speeds`; `kmod`: the kernel module to use (by
    default chosen for this call by `numerics.jit.kernels`)."""
    if prep.thermal_net is not None:
        return _solve_raw_thermal(prep, speeds, u_start, tol, max_iterations, options)
    ns, nb, n = len(speeds), len(prep.names), prep.n_unknowns
    U = np.empty((ns, n))
    status = np.empty(ns, dtype=np.int64)
    iters = np.empty(ns, dtype=np.int64)
    resid = np.empty(ns)
    fail_bf = np.empty((ns, 2), dtype=np.int64)
    states = np.empty((ns, nb, 2, 8))
    K = np.empty((ns, nb, 2, 2, 2))
    Cd = np.empty((ns, nb, 2, 2, 2))
    u0 = np.zeros(0) if u_start is None else np.asarray(u_start, dtype=float)
    if kmod is None:
        kmod = kernels(_KERNELS, _interpreted_s(prep, ns))
    kmod.equilibrium_sweep_kernel(
        np.ascontiguousarray(speeds, dtype=float), u0, prep.Kc, prep.fc, prep.master_share,
        prep.bx, prep.table.ints, prep.table.params, prep.films, prep.ring_mass,
        _klin(prep, speeds), prep.g, int(options.couette_arc), int(options.torque_radius),
        _ratio_guess(prep, options), prep.ring_fix, prep.col_len, float(tol),
        int(max_iterations), _EPS_CAP,
        U, status, iters, resid, fail_bf, states, K, Cd)
    return _Raw(speeds, U, status, iters, resid, fail_bf, states, K, Cd)


ST_THERMAL = 99  # status of a speed whose thermal solve failed (its error is in _Raw.errors)


def _hot_prep(prep: _Prepared, clearance: np.ndarray, viscosity: np.ndarray) -> _Prepared:
    """`prep` with the film table of the given film clearances and viscosities (per film of
    the table). Short films: their parameter blocks patched at `SP_CLEARANCE` / `SP_VISCOSITY`
    (the fast path of the thermal iteration); any other film model: the film table of the hot
    model, built as for any model."""
    cold = prep.table
    if np.all(cold.ints[:, FI_MODEL] == int(FilmModel.SHORT)):
        params = np.array(cold.params, dtype=float)
        films = prep.films.copy()
        entries = []
        for m, f in enumerate(cold.films):
            off = cold.ints[m, FI_PAR]
            params[off + SP_CLEARANCE] = clearance[m]
            params[off + SP_VISCOSITY] = viscosity[m]
            films[f.bearing_index, f.slot, 2] = clearance[m]
            films[f.bearing_index, f.slot, 3] = viscosity[m]
            entries.append(dataclasses.replace(f, clearance_m=float(clearance[m]),
                                               viscosity_pa_s=float(viscosity[m]),
                                               viscosity_source="thermal"))
        params.flags.writeable = False
        table = dataclasses.replace(cold, films=tuple(entries), params=params)
    else:
        table = film_table(_thermal.with_film_properties(prep.model, cold, clearance, viscosity))
        films = table.geometry_array()
    return dataclasses.replace(prep, table=table, films=films, thermal_net=None)


def _solve_raw_thermal(prep: _Prepared, speeds: np.ndarray, u_start: np.ndarray | None,
                       tol: float, max_iterations: int, options: FilmOptions) -> _Raw:
    """`_solve_raw` of the lumped thermal model: per speed the thermal Newton iteration of
    `turbodyn.bearings.thermal.solve_thermal` around the isothermal solve of the hot films,
    continued from speed to speed (unknowns and temperatures)."""
    net = prep.thermal_net
    ns, nb, n = len(speeds), len(prep.names), prep.n_unknowns
    U = np.full((ns, n), np.nan)
    status = np.full(ns, ST_THERMAL, dtype=np.int64)
    iters = np.zeros(ns, dtype=np.int64)
    resid = np.full(ns, np.inf)
    fail_bf = -np.ones((ns, 2), dtype=np.int64)
    states = np.full((ns, nb, 2, 8), np.nan)
    K = np.full((ns, nb, 2, 2, 2), np.nan)
    Cd = np.full((ns, nb, 2, 2, 2), np.nan)
    films = np.broadcast_to(prep.films, (ns,) + prep.films.shape).copy()
    params = np.broadcast_to(prep.table.params, (ns, prep.table.params.size)).copy()
    results: list = [None] * ns
    errors: list = [None] * ns
    u_prev = None if u_start is None else np.asarray(u_start, dtype=float)
    t_prev = j_prev = None
    # one choice for the whole sweep: about 8 isothermal solves per speed
    kmod = kernels(_KERNELS, _interpreted_s(prep, _THERMAL_SOLVES_PER_SPEED * ns))
    for i, w in enumerate(speeds):
        one = np.asarray([w], dtype=float)

        def evaluate(c, mu, start):
            hp = _hot_prep(prep, c, mu)
            u0 = start[1].U[0] if start is not None else u_prev
            raw1 = _solve_raw(hp, one, u0, tol, max_iterations, options, kmod)
            if raw1.status[0] != _k.ST_OK:
                raise _error_for(hp, raw1, 0, 1.0) or EquilibriumError(
                    f"static equilibrium solver failed at {w * RPM_PER_RAD_S:.6g} rpm",
                    speed_rad_s=float(w))
            return (hp, raw1), raw1.states[0]

        try:
            res = _thermal.solve_thermal(net, evaluate, t_prev, jacobian=j_prev)
        except EquilibriumError as exc:
            if exc.speed_rad_s is None:  # a thermal failure: say where
                exc = EquilibriumError(f"at {w * RPM_PER_RAD_S:.6g} rpm: {exc}",
                                       bearing=exc.bearing, film=exc.film, speed_rad_s=float(w),
                                       diagnostics=exc.diagnostics)
            errors[i] = exc
            continue
        hp, raw1 = res.solution
        U[i], status[i], iters[i], resid[i] = raw1.U[0], raw1.status[0], raw1.iters[0], raw1.resid[0]
        fail_bf[i], states[i], K[i], Cd[i] = raw1.fail_bf[0], raw1.states[0], raw1.K[0], raw1.Cd[0]
        films[i], params[i] = hp.films, hp.table.params
        results[i] = res
        u_prev, t_prev, j_prev = raw1.U[0].copy(), res.temperature_c, res.jacobian
    return _Raw(speeds, U, status, iters, resid, fail_bf, states, K, Cd, films=films,
                params=params, thermal=tuple(results), errors=tuple(errors))




def _wrap_deg(a):
    return (np.asarray(a) + 180.0) % 360.0 - 180.0


def _assemble_sweep(prep: _Prepared, raw: _Raw, ok: np.ndarray, options: FilmOptions,
                    model_name: str) -> EquilibriumSweep:
    st = raw.states.copy()  # (ns, nb, 2, 8)
    st[~ok] = np.nan
    pos = st[..., 0:2]
    force = st[..., 2:4]
    ti, to = st[..., 4], st[..., 5]
    wio = st[..., 6:8]
    geometry = raw.film_geometry(prep)
    C = geometry[..., 2]
    e = np.hypot(pos[..., 0], pos[..., 1])
    ecc = e / C
    loc = np.degrees(np.arctan2(pos[..., 1], pos[..., 0]))
    load = np.hypot(force[..., 0], force[..., 1])
    load_dir = np.degrees(np.arctan2(-force[..., 1], -force[..., 0]))
    wsum = wio[..., 0] + wio[..., 1]
    with np.errstate(invalid="ignore"):
        att = _wrap_deg((loc - load_dir) * np.sign(wsum))
        att = np.where((load > 0) & (wsum != 0) & (e > 0), att, np.nan)
    hmin = C * (1.0 - ecc)
    power = -(ti * wio[..., 0] + to * wio[..., 1])
    ns, nb = len(raw.speeds), len(prep.names)
    U = raw.U.copy()
    U[~ok] = np.nan
    journal = np.stack([U[:, prep.jidx], U[:, prep.jidx + 1]], axis=-1)
    ring = np.full((ns, nb, 2), np.nan)
    ratio = np.full((ns, nb), np.nan)
    bforce = np.full((ns, nb, 2), np.nan)
    for b in range(nb):
        bt = prep.btype[b]
        if bt == _k.B_LINEAR:
            kl = _klin(prep, raw.speeds)[:, b]
            bforce[:, b] = -np.einsum("sij,sj->si", kl, journal[:, b])
            continue
        bforce[:, b] = force[:, b, 0]
        if bt in (_k.B_FRB_FULL, _k.B_FRB_SEMI):
            ring[:, b] = U[:, prep.ridx[b]:prep.ridx[b] + 2]
            ratio[:, b] = U[:, prep.sidx[b]] if bt == _k.B_FRB_FULL else np.where(ok, 0.0, np.nan)
    pin = np.full((ns, nb, 2), np.nan)
    for b in np.flatnonzero(prep.btype == _k.B_FRB_SEMI):
        pin[:, b] = force[:, b, 0] - force[:, b, 1] - prep.ring_mass[b] * prep.g
    bload = np.hypot(bforce[..., 0], bforce[..., 1])
    bpower = np.nansum(power, axis=2)
    bpower = np.where(ok[:, None], bpower, np.nan)
    qm = U[:, :len(prep.master_dofs)]
    rotor = np.empty((ns, prep.n_rotor))
    rotor[:, prep.master_dofs] = qm
    rotor[:, prep.slave_dofs] = prep.qs0[None, :] - qm @ prep.S.T
    extras = _thermal_arrays(prep, raw, ok)
    return EquilibriumSweep(
        speeds_rad_s=np.asarray(raw.speeds, dtype=float).copy(), names=prep.names, converged=ok,
        iterations=raw.iters.copy(), residual=raw.resid.copy(), eccentricity_ratio=ecc,
        attitude_angle_deg=att, line_of_centres_angle_deg=loc, min_film_thickness_m=hmin,
        load_n=load, torque_inner_n_m=ti, torque_outer_n_m=to, power_loss_w=power,
        film_position_m=pos, film_force_n=force, omega_film_rad_s=wio, journal_position_m=journal,
        ring_position_m=ring, bearing_force_n=bforce, ring_speed_ratio=ratio,
        bearing_load_n=bload, bearing_power_loss_w=bpower, rotor_displacement_m=rotor,
        unknowns=U, pin_reaction_n=pin, options=options, model_name=model_name, _types=prep.types,
        _nodes=prep.nodes, **extras)


def _thermal_arrays(prep: _Prepared, raw: _Raw, ok: np.ndarray) -> dict:
    """The per-film clearance and viscosity arrays, and the thermal ones (lumped model)."""
    geometry = np.array(raw.film_geometry(prep), dtype=float)
    geometry[~ok] = np.nan
    out = {"clearance_m": geometry[..., 2], "viscosity_pa_s": geometry[..., 3]}
    if raw.thermal is None:
        return out
    ns, nb = len(raw.speeds), len(prep.names)
    arrays = {k: np.full((ns, nb, 2), np.nan) for k in
              ("temperature_c", "heat_to_oil_w", "heat_conducted_w", "oil_flow_m3_s")}
    ring_t = np.full((ns, nb), np.nan)
    its = np.zeros(ns, dtype=np.int64)
    net = prep.thermal_net
    for i, res in enumerate(raw.thermal):
        if res is None or not ok[i]:
            continue
        its[i] = res.iterations
        for m, f in enumerate(net.table.films):
            arrays["temperature_c"][i, f.bearing_index, f.slot] = res.temperature_c[m]
            arrays["heat_to_oil_w"][i, f.bearing_index, f.slot] = res.heat_to_oil_w[m]
            arrays["heat_conducted_w"][i, f.bearing_index, f.slot] = res.heat_conducted_w[m]
            arrays["oil_flow_m3_s"][i, f.bearing_index, f.slot] = res.oil_flow_m3_s[m]
        for k, r in enumerate(net.table.rings):
            ring_t[i, r.bearing_index] = res.temperature_c[net.nf + k]
    params = np.array(raw.params, dtype=float)
    params[~ok] = np.nan
    return {**out, **arrays, "ring_temperature_c": ring_t, "thermal_iterations": its,
            "film_params": params}


def _start_vector(prep: _Prepared, initial) -> np.ndarray | None:
    if initial is None:
        return None
    u = initial.unknowns if isinstance(initial, Equilibrium) else np.asarray(initial, dtype=float)
    if u.shape != (prep.n_unknowns,) or not np.all(np.isfinite(u)):
        raise AnalysisInputError(
            f"initial: expected an Equilibrium of this model or {prep.n_unknowns} finite "
            f"unknowns, got shape {np.shape(u)}")
    return u


def _check_speeds(speeds) -> np.ndarray:
    try:
        s = np.atleast_1d(np.asarray(speeds, dtype=float))
    except (TypeError, ValueError):
        s = None
    if s is None or s.ndim != 1 or s.size == 0 or not np.all(np.isfinite(s)):
        raise AnalysisInputError(f"speeds must be a finite, non-empty 1-D sequence of rad/s "
                                 f"(got {speeds!r})")
    return s


def static_equilibrium(model: Model, speed_rad_s: float, *, initial=None,
                       tol: float = DEFAULT_TOL, max_iterations: int = 50,
                       max_eccentricity: float = DEFAULT_MAX_ECCENTRICITY,
                       options: FilmOptions = FilmOptions()) -> Equilibrium:
    """Static equilibrium of the rotor, rings and films at one rotor speed.

    Parameters
    ----------
    model : Model
    speed_rad_s : float
        Rotor speed [rad/s] (counter-clockwise about +z when positive).
    initial : Equilibrium or array, optional
        Starting point (e.g. the equilibrium at a nearby speed); the solver falls back to its
        own initial guess if Newton fails from it.
    tol : float
        Convergence tolerance on the scaled residual infinity norm (forces divided by the
        largest bearing load, ring torques by the Petroff torque of the inner film).
    max_iterations : int
        Newton iterations per attempt.
    max_eccentricity : float
        Largest acceptable film eccentricity ratio; beyond it the film is deemed unable to carry
        its load and EquilibriumError is raised.
    options : FilmOptions
        Torque modelling choices (they move the ring speed).

    Returns
    -------
    Equilibrium

    Raises
    ------
    EquilibriumError
        No hydrodynamic equilibrium (zero speed with load, a load the film cannot carry, or no
        convergence); the message names the bearing, the
        film and the speed in rpm.
    AnalysisInputError
        The rotor is not statically supported (bearings at fewer than two nodes), bad input.
    """
    check_solver_settings(tol, max_iterations, max_eccentricity)
    prep = _prepare(model)
    speeds = _check_speeds([speed_rad_s])
    raw = _solve_raw(prep, speeds, _start_vector(prep, initial), tol, max_iterations, options)
    return _finish_sweep(prep, raw, max_eccentricity, options, "raise", model.name).at(0)


def equilibrium_sweep(model: Model, speeds_rad_s: Sequence[float], *, initial=None,
                      tol: float = DEFAULT_TOL, max_iterations: int = 50,
                      max_eccentricity: float = DEFAULT_MAX_ECCENTRICITY,
                      options: FilmOptions = FilmOptions(),
                      on_error: str = "raise") -> EquilibriumSweep:
    """Static equilibria over many speeds, each continued from the previous solution.

    Parameters
    ----------
    model : Model
    speeds_rad_s : sequence of float
        Rotor speeds [rad/s], in the order to be solved (monotonic is best for continuation).
    initial, tol, max_iterations, max_eccentricity, options
        As in `static_equilibrium`.
    on_error : {'raise', 'nan'}
        'raise': the first failed speed raises its EquilibriumError; 'nan': failed speeds are
        NaN with ``converged[i] = False`` (the errors are logged).

    Returns
    -------
    EquilibriumSweep
    """
    if on_error not in ("raise", "nan"):
        raise AnalysisInputError(f"on_error must be 'raise' or 'nan' (got {on_error!r})")
    check_solver_settings(tol, max_iterations, max_eccentricity)
    prep = _prepare(model)
    speeds = _check_speeds(speeds_rad_s)
    raw = _solve_raw(prep, speeds, _start_vector(prep, initial), tol, max_iterations, options)
    return _finish_sweep(prep, raw, max_eccentricity, options, on_error, model.name)


def _check_raw(prep: _Prepared, raw: _Raw, max_eccentricity: float, on_error: str) -> np.ndarray:
    """Converged-and-acceptable mask of the speeds; raises the first error if on_error='raise'."""
    pos = raw.states[..., 0:2]
    with np.errstate(invalid="ignore"):
        ecc = np.hypot(pos[..., 0], pos[..., 1]) / raw.film_geometry(prep)[..., 2]
        ecc[:, prep.btype == _k.B_FRB_SEMI, 1] = np.nan  # prescribed ring position
        worst = np.nanmax(np.where(np.isfinite(ecc), ecc, -1.0).reshape(len(raw.speeds), -1),
                          axis=1, initial=0.0)
    ok = (raw.status == _k.ST_OK) & (worst <= max_eccentricity)
    for i in np.flatnonzero(~ok):
        err = _error_for(prep, raw, int(i), max_eccentricity)
        if err is None:  # pragma: no cover - every rejected speed has a reason
            ok[i] = True
            continue
        if on_error == "raise":
            raise err
        log.warning("%s", err)
    return ok


def _finish_sweep(prep, raw, max_eccentricity, options, on_error, model_name) -> EquilibriumSweep:
    ok = _check_raw(prep, raw, max_eccentricity, on_error)
    return _assemble_sweep(prep, raw, ok, options, model_name)


def hot_model(model: Model, speed_rad_s: float, *, options: FilmOptions = FilmOptions(),
              tol: float = DEFAULT_TOL) -> Model:
    """`model` with its films frozen at the thermal state of the static equilibrium at
    `speed_rad_s`: an isothermal model whose films have the hot clearances and the viscosities
    of the lumped thermal model there (the run-ups use it: thermal time constants are seconds,
    and the run-up keeps the film properties of one speed). An isothermal model is returned
    as it is.
    """
    check_solver_settings(tol, None)
    _check_speeds([speed_rad_s])
    if model.thermal.model != "lumped":
        return model
    prep = _prepare(model)
    raw = _solve_raw(prep, _check_speeds([speed_rad_s]), None, tol, 50, options)
    _check_raw(prep, raw, DEFAULT_MAX_ECCENTRICITY, "raise")
    res = raw.thermal[0]
    return _thermal.with_film_properties(model, prep.table, res.clearance_m, res.viscosity_pa_s)


def hot_film_properties(model: Model, speeds_rad_s, *, options: FilmOptions = FilmOptions(),
                        tol: float = DEFAULT_TOL) -> tuple[np.ndarray, np.ndarray]:
    """(clearance [m], viscosity [Pa s]), each (n_speeds, n_films) in film-table order: the
    hot film properties of the lumped thermal model at its static equilibria at
    `speeds_rad_s` (solved in the order given, each continued from the previous one; the
    quasi-static thermal state of a run-up interpolates them). Raises EquilibriumError (naming
    the speed) where a speed has no thermal equilibrium."""
    check_solver_settings(tol, None)
    if model.thermal.model != "lumped":
        raise AnalysisInputError('hot_film_properties: needs thermal.model = "lumped"')
    prep = _prepare(model)
    raw = _solve_raw(prep, _check_speeds(speeds_rad_s), None, tol, 50, options)
    _check_raw(prep, raw, DEFAULT_MAX_ECCENTRICITY, "raise")
    return (np.array([r.clearance_m for r in raw.thermal]),
            np.array([r.viscosity_pa_s for r in raw.thermal]))
