"""The transient mass-conserving film along a prescribed motion: the fill of the cavitated zone
as a state of its own (docs/film_model.md section 7.12).

The quasi-static mass-conserving film (`reynolds.solve_reynolds`, section 7.11) drops the
fill's own rate h df/dt in the frame that turns with the line of centres. That is exact for
static states and circular whirl orbits, but near pure receding squeeze (where nothing carries
the fill round fast enough) it is not a good model: there the quasi-static film has two
solutions and its force jumps at a fold. `film_transient` keeps the term: from the film at the
first state (quasi-static, or a given solution) it takes one implicit Euler step per interval
of the given times (`solve_reynolds(..., fill_step=(previous, dt))`: the same grid, operators
and semismooth Newton, plus (A h / dt) (f - f_old) in every free cell), halving an interval
where its Newton does not converge. Its use is as a reference: the film along a recorded
trajectory (a run-up's film states at fine time steps) against the quasi-static film and the
tables; a run-up with the fill as a state would need it at every right-hand-side call.

numpy and xarray; the direct solver's scipy.sparse.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import AnalysisInputError
from .film import FilmGeometry, FilmOptions
from .reynolds import DEFAULT_MESH, ReynoldsSolution, solve_reynolds

__all__ = ["film_transient"]

#: halvings of a time interval whose implicit Euler step does not converge, before the run
#: stops (keeping what it has)
MAX_HALVINGS = 5


def _motion(name: str, v, n: int | None) -> np.ndarray:
    """v as a float array of n values (at least 2 where n is None), finite; else an
    AnalysisInputError that names the argument."""
    try:
        if np.asarray(v).dtype == bool:
            raise TypeError
        a = np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        raise AnalysisInputError(f"{name}: got {v!r}, must be an array of numbers") from None
    if a.ndim != 1 or a.size < 2 or (n is not None and a.size != n):
        want = "at least 2" if n is None else f"{n} (as many as time_s)"
        raise AnalysisInputError(f"{name}: got shape {a.shape}, must be one-dimensional with "
                                 f"{want} values")
    if not np.isfinite(a).all():
        raise AnalysisInputError(f"{name}: got a value that is not finite "
                                 f"(index {int(np.flatnonzero(~np.isfinite(a))[0])})")
    return a


def _series(name: str, v, n: int) -> np.ndarray:
    """A number, or an array of one per time, as an array of n."""
    if np.ndim(v) == 0:
        if isinstance(v, (bool, np.bool_)):
            raise AnalysisInputError(f"{name}: got {v!r}, must be a number")
        return np.full(n, _motion(name, [v, v], None)[0])
    return _motion(name, v, n)


def film_transient(film: FilmGeometry, time_s, x_m, y_m, vx_m_s, vy_m_s, omega_inner_rad_s,
                   omega_outer_rad_s, *, mesh=DEFAULT_MESH, feed=None,
                   supply_pressure_pa: float = 0.0, feed_angle_rad=0.0,
                   options: FilmOptions = FilmOptions(), initial: ReynoldsSolution | None = None,
                   quasi_static: bool = False, tol: float = 1e-11):
    """The mass-conserving film with its fill as a state along a prescribed motion.

    Parameters
    ----------
    film : FilmGeometry
    time_s : array (n,)
        Strictly increasing times [s].
    x_m, y_m, vx_m_s, vy_m_s, omega_inner_rad_s, omega_outer_rad_s : array (n,)
        The inner body's position [m] and velocity [m/s] and the surfaces' speeds [rad/s] at
        those times (as `solve_reynolds`; consistent: the velocity the rate of the position).
    mesh, feed, options, tol
        As `solve_reynolds` (cavitation "mass_conserving").
    supply_pressure_pa : float or array (n,)
        The feed's gauge pressure [Pa] (for the inner film of a turning ring: less its
        centrifugal drop, `FilmEntry.supply_pressure_at`).
    feed_angle_rad : float or array (n,)
        The feed's angle (the ring's angle for holes through a ring) [rad].
    initial : ReynoldsSolution, optional
        The film at time_s[0] on this mesh; default: the quasi-static film there.
    quasi_static : bool
        Also solve the quasi-static film at every time (variables ``quasi_static_*``).

    Returns
    -------
    xarray.Dataset
        On ``time_s``: ``force_x_n``, ``force_y_n``, ``torque_inner_n_m``,
        ``torque_outer_n_m``, ``cavitated_fraction``, ``oil_volume_m3`` (sum of f h over the
        cells), ``supply_flow_m3_s``, ``side_leakage_m3_s``, ``newton_steps`` (of the last
        step into each time; -1 at the first), with ``quasi_static_force_x_n`` and ``_y_n``
        on request (NaN where the quasi-static solver does not converge); ``fill`` and
        ``pressure_pa`` of the last solved time on
        (``angle_from_line_of_centres_deg``, ``z_mm``). Attributes: ``status``
        ("completed", or "failed at t = ...: reason", everything before kept and NaN after)
        and ``solved_until_s``.
    """
    import xarray as xr

    t = _motion("time_s", time_s, None)
    n = t.size
    if not (np.diff(t) > 0.0).all():
        k = int(np.flatnonzero(np.diff(t) <= 0.0)[0])
        raise AnalysisInputError(f"time_s: must increase strictly (index {k + 1}: {t[k + 1]!r} "
                                 f"after {t[k]!r})")
    mot = np.stack([_motion(nm, v, n) for nm, v in (
        ("x_m", x_m), ("y_m", y_m), ("vx_m_s", vx_m_s), ("vy_m_s", vy_m_s),
        ("omega_inner_rad_s", omega_inner_rad_s), ("omega_outer_rad_s", omega_outer_rad_s))])
    ang = _series("feed_angle_rad", feed_angle_rad, n)
    sup = _series("supply_pressure_pa", supply_pressure_pa, n)
    if (sup < 0.0).any():
        raise AnalysisInputError(f"supply_pressure_pa: got {float(sup.min())!r}, must be >= 0 "
                                 "(gauge) in Pa")
    kw = dict(cavitation="mass_conserving", mesh=mesh, feed=feed, options=options, tol=tol)
    if initial is not None and not isinstance(initial, ReynoldsSolution):
        raise AnalysisInputError(f"initial: got {type(initial).__name__}, must be a "
                                 "ReynoldsSolution (solve_reynolds on this mesh) or None")

    def solve(k_state, frac, prev, dt):
        """The film at the state interpolated between time k - 1 and k at fraction frac."""
        m = mot[:, k_state - 1] + frac * (mot[:, k_state] - mot[:, k_state - 1])
        a = ang[k_state - 1] + frac * (ang[k_state] - ang[k_state - 1])
        p = sup[k_state - 1] + frac * (sup[k_state] - sup[k_state - 1])
        return solve_reynolds(*m, film, feed_angle_rad=a, supply_pressure_pa=p,
                              fill_step=(prev, dt), **kw)

    names = ("force_x_n", "force_y_n", "torque_inner_n_m", "torque_outer_n_m",
             "cavitated_fraction", "oil_volume_m3", "supply_flow_m3_s", "side_leakage_m3_s")
    out = {nm: np.full(n, np.nan) for nm in names}
    steps = np.full(n, -1, dtype=np.int64)
    qs = np.full((2, n), np.nan)
    R, L = film.radius_m, film.length_m

    def record(k, s: ReynoldsSolution):
        nt, nz = s.fill.shape
        cell = R * (2 * math.pi / nt) * (L / nz)               # cell area [m^2]
        vol = float(np.sum(s.fill * s.film_thickness_m[:, None])) * cell
        for nm, v in zip(names, (s.fx_n, s.fy_n, s.torque_inner_n_m, s.torque_outer_n_m,
                                 s.cavitated_fraction, vol, s.supply_flow_m3_s,
                                 s.side_leakage_m3_s)):
            out[nm][k] = v

    prev = initial if initial is not None else solve_reynolds(
        *mot[:, 0], film, feed_angle_rad=ang[0], supply_pressure_pa=sup[0], **kw)
    try:
        want = tuple(int(v) for v in mesh)
    except (TypeError, ValueError):
        raise AnalysisInputError(f"mesh: got {mesh!r}, must be (n_circumferential, "
                                 "n_axial)") from None
    if prev.fill.shape != want:
        raise AnalysisInputError(f"initial: its mesh {prev.fill.shape} is not mesh {want}")
    record(0, prev)
    status, until = "completed", float(t[-1])
    for k in range(n):
        if quasi_static:
            try:
                q = solve_reynolds(*mot[:, k], film, feed_angle_rad=ang[k],
                                   supply_pressure_pa=sup[k], **kw)
                qs[:, k] = q.fx_n, q.fy_n
            except AnalysisInputError:     # no quasi-static film there: NaN, the run goes on
                pass
        if k == 0:
            continue
        dt = t[k] - t[k - 1]
        sol, err = None, ""
        for halving in range(MAX_HALVINGS + 1):
            parts = 2 ** halving
            try:
                s = prev
                for j in range(1, parts + 1):
                    s = solve(k, j / parts, s, dt / parts)
                sol = s
                break
            except AnalysisInputError as e:
                err = str(e)
        if sol is None:
            status = f"failed at t = {t[k]:.6g} s: {err}"
            until = float(t[k - 1])
            break
        prev = sol
        steps[k] = sol.iterations
        record(k, sol)
    nt, nz = prev.fill.shape
    ds = xr.Dataset(
        {**{nm: ("time_s", v) for nm, v in out.items()},
         "newton_steps": ("time_s", steps),
         "fill": (("angle_from_line_of_centres_deg", "z_mm"), prev.fill),
         "pressure_pa": (("angle_from_line_of_centres_deg", "z_mm"), prev.pressure_pa)},
        coords={"time_s": t,
                "angle_from_line_of_centres_deg": np.degrees(2 * math.pi * np.arange(nt) / nt),
                "z_mm": 1e3 * prev.z_m},
        attrs={"status": status, "solved_until_s": until,
               "model": "mass-conserving film, fill as a state (docs/film_model.md 7.12)"})
    if quasi_static:
        ds["quasi_static_force_x_n"] = ("time_s", qs[0])
        ds["quasi_static_force_y_n"] = ("time_s", qs[1])
    units = {"force_x_n": "N", "force_y_n": "N", "torque_inner_n_m": "N m",
             "torque_outer_n_m": "N m", "cavitated_fraction": "1", "oil_volume_m3": "m^3",
             "supply_flow_m3_s": "m^3/s", "side_leakage_m3_s": "m^3/s", "newton_steps": "1",
             "fill": "1", "pressure_pa": "Pa", "quasi_static_force_x_n": "N",
             "quasi_static_force_y_n": "N"}
    for nm in ds.data_vars:
        ds[nm].attrs["units"] = units[nm]
    return ds
