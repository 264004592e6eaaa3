"""Finite-length oil film: the Reynolds equation on the unwrapped film (reference solver).

A readable numpy / scipy.sparse finite-volume solver of the incompressible, isoviscous Reynolds
equation between two cylinders whose surfaces both turn, with squeeze, ambient pressure at the
two film ends and three cavitation models. It is the reference (and, for now, the only)
implementation of `film_model = "reynolds"`; a compiled or tabulated fast path for the run-ups
must be checked against it. The derivation and the validation are in ``docs/film_model.md``
(section "Finite-length film").

Film and state as in `turbodyn.bearings.film` (same names, same signs): inner body centre
(x, y) relative to the outer body, velocity (vx, vy), surface angular speeds omega_inner,
omega_outer, film radius R, length L, radial clearance C, viscosity mu. Film thickness
h = C - x cos t - y sin t. Mass conservation per unit area of the unwrapped film (s = R t,
z axial, fill fraction f: the share of the gap filled with liquid, 1 in the full film)

    d/ds( -h^3/(12 mu) dp/ds + U f h ) + d/dz( -h^3/(12 mu) dp/dz ) + f dh/dt = 0,
    U = R (omega_inner + omega_outer) / 2,

with p = 0 (ambient, gauge) at z = +-L/2 and periodic in t. Pressures are gauge pressures; the
cavitation pressure is the ambient pressure.

Cavitation models (`cavitation`):

* ``"half_sommerfeld"``: the full-film (f = 1) solution with its negative pressures set to zero;
  the finite-length version of the short film's pi-film, and its limit as L/D -> 0.
* ``"reynolds_swift_stieber"``: p >= 0 with the full-film equation where p > 0 and a
  non-negative "excess outflow" where p = 0 (a linear complementarity problem, solved exactly by
  a primal-dual active-set iteration); the rupture boundary then has dp/dn = 0 (Swift-Stieber /
  Reynolds conditions, those of Raimondi & Boyd's tables).
* ``"mass_conserving"``: Jakobsson-Floberg-Olsson conditions, p (1 - f) = 0, p >= 0,
  0 <= f <= 1, through the Elrod-Adams switch variable u per cell (p = p_ref max(u, 0),
  f = 1 + min(u, 0)), the piecewise-linear equations solved by a semismooth Newton method in
  full steps from the Swift-Stieber solution (pseudo-time continuation where that does not
  converge); the flux of oil, f h U in the cavitated zone, is conserved across rupture and
  reformation. Quasi-static in the frame that turns with the line of centres (rate
  phi' = vt / e; docs/film_model.md section 7.11): there the surfaces move at
  R (omega - phi'), dh/dt = -vr cos t', and the fill's own rate df/dt in that frame is dropped
  (f dh/dt is kept): exact for static states and circular whirl orbits. On the grid the frame
  turns at phi' / s_d (s_d = sin(dt/2)/(dt/2)), so that the full-film equations are exactly the
  fixed-frame ones of the other models. A film with U' < 0 is solved as its mirror image
  t' -> -t'. At eps < JFO_EPS_MIN with a tangential velocity (no line of centres, the frame
  rate unbounded) the film is taken at JFO_EPS_MIN along the direction of (x, y). Near pure
  receding squeeze the quasi-static film has two solutions; the one reached from the
  Swift-Stieber film is taken (it ends at a fold: section 7.11).
* ``"none"``: full Sommerfeld (no cavitation), for validation.

Feed (``feed``): a `turbodyn.model.components.Feed` (a circumferential groove or round holes
in the film's outer surface) holds every cell it covers at the supply pressure with f = 1: a
groove the cells whose centre lies inside its axial band, a hole the cells whose centre lies
inside its circle on the unwrapped film (s = R t, z), at least the cell nearest its centre; the
holes' angles are turned by ``feed_angle_rad`` (the ring's angle for holes through a ring).
``"max_film_line"`` puts an axial line source over the full length at the
line of maximum film thickness, held at the supply pressure with f = 1 (the convention of the
classic 360-degree tables: the film starts at h_max at ambient pressure); ``"none"`` has no feed.
The default is ``"max_film_line"`` for ``reynolds_swift_stieber`` and ``mass_conserving`` (a
mass-conserving film needs a supply) and ``"none"`` for ``half_sommerfeld``.

Discretisation: cell-centred finite volumes on a uniform grid in the frame of the line of
centres (t' = t - atan2(y, x), so that the max-film line is a cell column and the discrete film
moves smoothly with the state), n_circumferential (even) x n_axial cells; h exact at the cell
faces (the Couette term is then the exact difference of h), pressure flow by two-point fluxes
(second order), the fill fraction upwinded in the Couette flux (first order where f < 1).

Torques: the Couette part mu R_s^3 L (omega_o - omega_i)/C * J, J = (1/L) int int f / (h/C)
dt dz over the full circumference (`CouetteArc.FULL`: J = 2 pi / sqrt(1 - eps^2) exactly with
f = 1, as the short film, for half_sommerfeld / swift_stieber; the fill-weighted sum for
mass_conserving) or over the pressurised cells only (`CouetteArc.PRESSURISED`), plus the
Poiseuille part -(x fy - y fx)/2 on each surface (integration by parts, exact for any pressure
field that is periodic in t).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from ..errors import AnalysisInputError
from ..model.components import Feed
from ._reynolds_grid import (JFO_EPS_MIN, JFO_FULL_STEPS, JFO_PRESSURE_FLOOR, _grid,
                             feed_cells, jfo_pseudo_time_sigmas)
from .film import CouetteArc, FilmGeometry, FilmOptions, TorqueRadius

__all__ = ["CAVITATION_MODELS", "FEEDS", "DEFAULT_MESH", "ReynoldsSolution", "solve_reynolds",
           "reynolds_jacobian", "reynolds_coefficients",
           "reynolds_forces", "feed_cells"]

CAVITATION_MODELS = ("mass_conserving", "half_sommerfeld", "reynolds_swift_stieber", "none")
FEEDS = ("max_film_line", "none")
DEFAULT_MESH = (96, 32)
_MAX_ITER = 200


@dataclass(frozen=True)
class ReynoldsSolution:
    """Solution of one finite-length film at one state.

    Attributes
    ----------
    fx_n, fy_n : float
        Pressure force on the inner body [N].
    torque_inner_n_m, torque_outer_n_m : float
        Viscous torques about +z on the inner and outer body [N m].
    angle_rad : ndarray (n_circumferential,)
        Angle t of the cell centres from +x [rad] (the grid turns with the line of centres).
    z_m : ndarray (n_axial,)
        Axial cell centres [m], -L/2 < z < L/2.
    pressure_pa : ndarray (n_circumferential, n_axial)
        Gauge pressure of the cells [Pa].
    fill : ndarray (n_circumferential, n_axial)
        Fill fraction of the cells (1 in the full film).
    film_thickness_m : ndarray (n_circumferential,)
        h at the cell centres [m].
    min_film_thickness_m : float
        C - e [m].
    side_leakage_m3_s : float
        Volume flow out of both film ends [m^3/s].
    supply_flow_m3_s : float
        Volume flow out of the feed into the film [m^3/s] (0 without feed).
    circumferential_flow_m3_s : float
        Volume flow across the axial line just downstream of the feed (at the max-film line
        when there is no feed) [m^3/s].
    cavitated_fraction : float
        Share of the film area with p = 0 (and, mass-conserving, f < 1).
    fed : ndarray (n_circumferential, n_axial) of bool
        The cells held at the supply pressure (the feed).
    power_loss_w : float
        Power the film dissipates, -(T_i w_i + T_o w_o + F . v) [W] (F, v: force on and
        velocity of the inner body).
    iterations : int
        Active-set or Newton iterations (0 for the linear models).
    residual : float
        Largest flux imbalance of the cells where the model's equation holds (half-Sommerfeld:
        the full-film solve before the clipping; Swift-Stieber: the pressurised cells;
        mass-conserving: every cell not fed), divided by the flux scale C L U_ref.
    """

    fx_n: float
    fy_n: float
    torque_inner_n_m: float
    torque_outer_n_m: float
    angle_rad: np.ndarray
    z_m: np.ndarray
    pressure_pa: np.ndarray
    fill: np.ndarray
    film_thickness_m: np.ndarray
    min_film_thickness_m: float
    side_leakage_m3_s: float
    supply_flow_m3_s: float
    circumferential_flow_m3_s: float
    cavitated_fraction: float
    iterations: int
    residual: float
    fed: np.ndarray | None = None
    power_loss_w: float = math.nan


#: most cells of the direct solver's mesh (`solve_reynolds`; a model file's films: 40 000): a
#: mesh of 1e9 x 1e9 was an out-of-memory kill, not an error
MAX_DIRECT_CELLS = 1_000_000


def _finite_number(v) -> bool:
    return (not isinstance(v, (bool, np.bool_)) and isinstance(v, (int, float, np.integer,
                                                                  np.floating))
            and math.isfinite(v))


def _check_film(film) -> None:
    """A FilmGeometry built by hand: every field a finite number > 0 (the thin-film equations
    do not need C << R: the tables solve the film at R = C = 1)."""
    if not isinstance(film, FilmGeometry):
        raise AnalysisInputError(f"film: must be a FilmGeometry (got {type(film).__name__})")
    for name, unit in (("radius_m", "m"), ("length_m", "m"), ("clearance_m", "m"),
                       ("viscosity_pa_s", "Pa s")):
        v = getattr(film, name)
        if not (_finite_number(v) and v > 0):
            raise AnalysisInputError(f"film.{name}: got {v!r}, must be a finite number > 0 "
                                     f"{unit}")


def _check_feed(feed: Feed, film) -> None:
    """A Feed built by hand: the rules of the model file's feed fields (docs/model_reference.md),
    in SI units."""
    if feed.kind not in ("groove", "holes"):
        raise AnalysisInputError(f"feed.kind: got {feed.kind!r}, must be 'groove' or 'holes'")
    if feed.kind == "holes":
        h = feed.holes
        if not _finite_number(h) or h < 1 or not float(h).is_integer():
            raise AnalysisInputError(f"feed.holes: got {h!r}, must be an integer >= 1")
    size_name = "groove_width_m" if feed.kind == "groove" else "hole_diameter_m"
    for name in ("axial_position_m", size_name, "hole_angle_rad"):
        v = getattr(feed, name)
        if not _finite_number(v) or (name == size_name and v <= 0):
            raise AnalysisInputError(f"feed.{name}: got {v!r}, must be a finite number"
                                     + (" > 0 m" if name == size_name else ""))
    size = getattr(feed, size_name)
    if not abs(feed.axial_position_m) + size / 2.0 < film.length_m / 2.0:
        raise AnalysisInputError(
            f"feed: |axial_position_m| + {size_name} / 2 = "
            f"{abs(feed.axial_position_m) + size / 2.0:.4g} m, must be < length_m / 2 = "
            f"{film.length_m / 2.0:.4g} m (the feed inside the film)")


def _check(cavitation, feed, mesh, x, y, film):
    if isinstance(feed, Feed):
        _check_feed(feed, film)
        return _check(cavitation, "max_film_line", mesh, x, y, film)
    if cavitation not in CAVITATION_MODELS:
        raise AnalysisInputError(f"cavitation: got {cavitation!r}, must be one of "
                                 f"{', '.join(repr(c) for c in CAVITATION_MODELS)}")
    if feed not in FEEDS:
        raise AnalysisInputError(f"feed: got {feed!r}, must be one of "
                                 f"{', '.join(repr(c) for c in FEEDS)}")
    try:
        nt, nz = (int(v) for v in mesh)
    except (TypeError, ValueError):
        raise AnalysisInputError(f"mesh: got {mesh!r}, must be [n_circumferential, n_axial]")
    if nt < 8 or nt % 2 or nz < 2 or (nt, nz) != tuple(mesh):
        raise AnalysisInputError(f"mesh: got {mesh!r}, must be two integers, n_circumferential "
                                 f"even and >= 8, n_axial >= 2")
    if nt * nz > MAX_DIRECT_CELLS:
        raise AnalysisInputError(f"mesh: got {mesh!r} ({nt * nz} cells), must have at most "
                                 f"{MAX_DIRECT_CELLS} cells (the direct solver's memory: about "
                                 f"0.6 GB and a minute at 1024 x 256)")
    if cavitation == "mass_conserving" and feed == "none":
        raise AnalysisInputError("cavitation 'mass_conserving' needs a feed (feed="
                                 "'max_film_line'): without a supply a steady film drains")
    if not math.hypot(x, y) < film.clearance_m:
        raise AnalysisInputError(
            f"film position ({x:.4g}, {y:.4g}) m lies outside the clearance circle "
            f"(eccentricity ratio {math.hypot(x, y) / film.clearance_m:.4g}, must be < 1)")
    return nt, nz


def solve_reynolds(x: float, y: float, vx: float, vy: float, omega_inner: float,
                   omega_outer: float, film: FilmGeometry, *,
                   cavitation: str = "mass_conserving", mesh=DEFAULT_MESH,
                   feed: str | Feed | None = None, supply_pressure_pa: float = 0.0,
                   feed_angle_rad: float = 0.0, options: FilmOptions = FilmOptions(),
                   tol: float = 1e-11, fill_step=None
                   ) -> ReynoldsSolution:
    """Pressure field, forces, torques and flows of a finite-length film at one state.

    Parameters
    ----------
    x, y, vx, vy, omega_inner, omega_outer, film
        As in `turbodyn.bearings.film.film_forces` [m, m/s, rad/s].
    cavitation : str
        One of `CAVITATION_MODELS` (module docstring).
    mesh : (int, int)
        (n_circumferential, n_axial) cells; n_circumferential even.
    feed : {'max_film_line', 'none'} or Feed, optional
        Default: 'none' for half_sommerfeld and none, 'max_film_line' otherwise. A
        `turbodyn.model.components.Feed`: its groove or holes (module docstring).
    supply_pressure_pa : float
        Gauge pressure of the feed [Pa] (>= 0).
    feed_angle_rad : float
        Angle the feed's surface has turned by (the ring's angle for holes through a ring),
        added to the holes' angles [rad]; unused by a groove.
    options : FilmOptions
        Couette arc and torque radius of the torques (as the short film).
    tol : float
        Convergence of the iterative models: largest scaled cell imbalance.
    fill_step : (ReynoldsSolution, float), optional
        mass_conserving only: (the solution of the previous time step, the time step [s]).
        Keeps the fill's own rate h df/dt in the frame of the line of centres (the term the
        quasi-static film drops), by one implicit Euler step from the previous solution's fill
        on the same mesh (cells at the same angle from the line of centres), started from its
        pressure and fill: the transient film of `reynolds_transient.film_transient`
        (docs/film_model.md section 7.12). Without it, the quasi-static film.

    Returns
    -------
    ReynoldsSolution
    """
    for name, v, unit in (("x", x, "m"), ("y", y, "m"), ("vx", vx, "m/s"), ("vy", vy, "m/s"),
                          ("omega_inner", omega_inner, "rad/s"),
                          ("omega_outer", omega_outer, "rad/s"),
                          ("supply_pressure_pa", supply_pressure_pa, "Pa"),
                          ("feed_angle_rad", feed_angle_rad, "rad")):
        if not _finite_number(v):
            raise AnalysisInputError(f"{name}: got {v!r}, must be a finite number in {unit}")
    _check_film(film)
    if not (_finite_number(tol) and tol > 0):
        raise AnalysisInputError(f"tol: got {tol!r}, must be a finite number > 0")
    if feed is None:
        feed = "none" if cavitation in ("half_sommerfeld", "none") else "max_film_line"
    nt, nz = _check(cavitation, feed, mesh, x, y, film)
    if fill_step is not None and cavitation != "mass_conserving":
        raise AnalysisInputError(f"fill_step: only a mass_conserving film has a fill of its own "
                                 f"to carry from step to step (cavitation {cavitation!r})")
    if fill_step is not None and not (isinstance(fill_step, tuple) and len(fill_step) == 2):
        raise AnalysisInputError(f"fill_step: got {type(fill_step).__name__}, must be a tuple "
                                 "(previous ReynoldsSolution, time step in s)")
    if not (math.isfinite(supply_pressure_pa) and supply_pressure_pa >= 0.0):
        raise AnalysisInputError(f"supply_pressure_pa: got {supply_pressure_pa!r}, must be "
                                 "finite and >= 0 (gauge)")
    R, L, C, mu = film.as_tuple()
    e = math.hypot(x, y)
    c0, s0 = (x / e, y / e) if e > 0.0 else (1.0, 0.0)
    eps = e / C
    vr = c0 * vx + s0 * vy
    vt = -s0 * vx + c0 * vy
    U = R * (omega_inner + omega_outer) / 2.0
    rotating = cavitation == "mass_conserving"
    if rotating and vt != 0.0:
        # JFO quasi-static in the frame of the line of centres (module docstring); at the
        # centre (no line of centres, frame rate vt/e unbounded) its limit, taken at JFO_EPS_MIN
        eps = max(eps, JFO_EPS_MIN)
    g = _grid(R, L, C, mu, eps, nt, nz)
    tc, hc, area, idx, D = g.tc, g.hc, g.area, g.idx, g.D
    dt, dz, n, g_t, g_end, a_c, b_c = g.dt, g.dz, g.n, g.g_t, g.g_end, g.a_c, g.b_c
    if rotating:
        s_d = math.sin(dt / 2.0) / (dt / 2.0)
        if vt != 0.0:
            U = U - R * vt / (eps * C * s_d)        # surfaces' mean speed in the turning frame
        hdot = -vr * np.cos(tc)                      # dh/dt in that frame
    else:
        hdot = -vr * np.cos(tc) - vt * np.sin(tc)    # dh/dt at the cell centres (fixed frame)
    def couette(U, hdot):
        """E (fill -> flux imbalance out - in: the Couette flux through face i+1/2 with the
        fill of the upwind cell, plus the squeeze storage f A dh/dt) and the full-film
        Couette flux q of every face."""
        up = a_c if U >= 0.0 else b_c
        q = U * np.repeat(g.hf, nz) * dz
        return (sp.csr_matrix((q, (a_c, up)), shape=(n, n))
                - sp.csr_matrix((q, (b_c, up)), shape=(n, n))
                + sp.diags(area * np.repeat(hdot, nz))), q

    E, q = couette(U, hdot)
    # the mass-conserving film with U < 0 and its feed at h_max is solved as its mirror image
    # t' -> -t' (U -> -U; h, the squeeze in the turning frame and that feed are symmetric), as
    # the table does; a feed of holes is not symmetric about the line of centres
    mirror = rotating and U < 0.0 and feed == "max_film_line"
    ones = np.ones(n)
    # scales: pressure p_ref and flux C L U_ref
    # (the supply pressure's own velocity scale: a fed film at rest still has a pressure scale)
    u_ref = max(abs(U), abs(vr) * R / C, abs(vt) * R / C,
                supply_pressure_pa * C ** 2 / (6.0 * mu * R), 1e-300)
    p_ref = 6.0 * mu * u_ref * R / C ** 2
    q_ref = C * L * u_ref
    fed = np.zeros(n, dtype=bool)
    if isinstance(feed, Feed):
        fed = feed_cells(feed, R, L, nt, nz, math.atan2(s0, c0) if e > 0.0 else 0.0,
                         feed_angle_rad).ravel()
    elif feed == "max_film_line":
        fed[idx[nt // 2]] = True
    free = ~fed
    p_fed = np.where(fed, float(supply_pressure_pa), 0.0)
    iterations = 0

    def linear_solve(mask_zero, E):
        """Full film (f = 1) on the cells not fed and not in mask_zero (p = 0 there)."""
        unk = free & ~mask_zero
        p = p_fed.copy()
        if unk.any():
            rhs = -(E @ ones) - D @ p
            lu = splu(sp.csc_matrix(D[unk][:, unk]))
            p[unk] = lu.solve(rhs[unk])
        return p

    def swift_stieber(E):
        """Primal-dual active set on p >= 0, lam = D p + E 1 >= 0, p lam = 0: (p, active,
        iterations)."""
        active = np.zeros(n, dtype=bool)
        p = linear_solve(active, E)
        for it in range(1, _MAX_ITER + 1):
            lam = D @ p + E @ ones
            new = free & ((p < 0.0) | (active & (lam > 0.0)))
            if np.array_equal(new, active):
                return np.maximum(p, 0.0), active, it
            active = new
            p = linear_solve(active, E)
        raise AnalysisInputError("reynolds_swift_stieber: the active-set iteration did not "
                                 f"settle in {_MAX_ITER} iterations")

    if cavitation in ("none", "half_sommerfeld"):
        p = linear_solve(np.zeros(n, dtype=bool), E)
        eq = free.copy()  # cells where the full-film equation holds (before the clipping)
        resid = float(np.max(np.abs((D @ p + E @ ones)[eq]), initial=0.0)) / q_ref
        if cavitation == "half_sommerfeld":
            p = np.maximum(p, 0.0)
        f = ones.copy()
    elif cavitation == "reynolds_swift_stieber":
        p, active, iterations = swift_stieber(E)
        f = ones.copy()
        eq = free & ~active
        resid = float(np.max(np.abs((D @ p + E @ f)[eq]), initial=0.0)) / q_ref
    else:
        # the film of the drive (U >= 0 after the mirror), from its Swift-Stieber solution
        # (the closing zone full; module docstring: the branch of the solution)
        E_s = couette(-U, hdot)[0] if mirror else E
        store = area * np.repeat(hc, nz)
        if fill_step is not None:
            u, it = _fill_step(fill_step, mirror, idx, nt, D, E_s, p_fed, free, p_ref, q_ref,
                               tol, store)
        else:
            p0, _, iterations = swift_stieber(E_s)
            u0 = np.where(free, p0 / p_ref, 0.0)
            u, it = _jfo_newton(D, E_s, u0, p_fed, free, p_ref, q_ref, tol)
            if it < 0:
                u, it = _jfo_pseudo_time(D, E_s, u0, p_fed, free, p_ref, q_ref, tol, store)
        iterations += it
        p, f = _jfo_fields(u, p_fed, free, p_ref)
        p[p < JFO_PRESSURE_FLOOR * p_ref] = 0.0     # round-off: no pressurised cell
        eq = free
        if mirror:
            m = idx[(-np.arange(nt)) % nt].ravel()
            p, f = p[m], f[m]
        resid = float(np.max(np.abs((D @ p + E @ f)[eq]), initial=0.0)) / q_ref
    r = D @ p + E @ f                             # net outflow + storage of every cell
    P = p.reshape(nt, nz)
    F = f.reshape(nt, nz)
    fr = -float(np.sum(P * np.cos(tc)[:, None])) * area
    ft = -float(np.sum(P * np.sin(tc)[:, None])) * area
    fx = c0 * fr - s0 * ft
    fy = s0 * fr + c0 * ft
    k = math.sqrt(max((1.0 - eps) * (1.0 + eps), 0.0))
    full = (cavitation != "mass_conserving")
    if options.couette_arc == CouetteArc.FULL and full:
        jarc = 2.0 * math.pi / k
    else:
        w = F if options.couette_arc == CouetteArc.FULL else F * (P > 0.0)
        jarc = float(np.sum(w / (hc / C)[:, None])) * dt * dz / L
    r_out = R if options.torque_radius == TorqueRadius.FILM else R + C
    tcou = mu * L * (omega_outer - omega_inner) * jarc / C
    tp = -0.5 * (x * fy - y * fx)
    side = float(np.sum(g_end * (P[:, 0] + P[:, -1])))
    supply = float(np.sum(r[fed])) if feed != "none" else 0.0
    i_s = nt // 2
    circ = float(np.sum(g_t[idx[i_s]] * (P[i_s] - P[(i_s + 1) % nt])
                        + q[idx[i_s]] * (F[i_s] if U >= 0 else F[(i_s + 1) % nt])))
    cav = float(np.mean((P <= 0.0) & (F <= 1.0)))
    ti, to = R ** 3 * tcou + tp, -(r_out ** 3) * tcou + tp
    power = -(ti * omega_inner + to * omega_outer + fx * vx + fy * vy)
    return ReynoldsSolution(
        fx_n=fx, fy_n=fy, torque_inner_n_m=ti,
        torque_outer_n_m=to, angle_rad=tc + math.atan2(s0, c0),
        z_m=-L / 2.0 + dz * (np.arange(nz) + 0.5), pressure_pa=P, fill=F, film_thickness_m=hc,
        min_film_thickness_m=C - e, side_leakage_m3_s=side, supply_flow_m3_s=supply,
        circumferential_flow_m3_s=circ, cavitated_fraction=cav, iterations=iterations,
        residual=resid, fed=fed.reshape(nt, nz), power_loss_w=power)


def _jfo_fields(u, p_fed, free, p_ref):
    """p = p_fed + p_ref max(u, 0), f = 1 + min(u, 0) on the free cells (f = 1 where fed)."""
    p = np.where(free, p_ref * np.maximum(u, 0.0), p_fed)
    f = np.where(free, 1.0 + np.minimum(u, 0.0), 1.0)
    return p, f


def _jfo_newton(D, E, u, p_fed, free, p_ref, q_ref, tol, sigma=0.0, store=None, u_old=None):
    """Semismooth Newton on the Elrod-Adams switch variable u of the free cells, from u.

    Residual r(u) = D p + E f (piecewise linear in u, `_jfo_fields`), plus with `sigma` > 0
    the implicit Euler storage sigma store (min(u, 0) - min(u_old, 0)) of pseudo-time
    continuation; generalised Jacobian D P' + E F' with P' = p_ref [u > 0], F' = [u <= 0]. Full
    steps (a full step solves the pattern it starts from exactly), at most JFO_FULL_STEPS.
    Returns (u, steps), steps = -1 when it did not converge.
    """
    fi = np.flatnonzero(free)
    Dq = sp.csr_matrix(D[fi][:, fi]) / q_ref
    Eq = sp.csr_matrix(E[fi][:, fi]) / q_ref
    Sq = sigma * store[fi] / q_ref if sigma > 0.0 else np.zeros(fi.size)
    m_old = np.minimum(u_old[fi], 0.0) if sigma > 0.0 else 0.0

    def resid(u):
        p, f = _jfo_fields(u, p_fed, free, p_ref)
        return (D @ p + E @ f)[fi] / q_ref + Sq * (np.minimum(u[fi], 0.0) - m_old)

    r = resid(u)
    for it in range(JFO_FULL_STEPS + 1):
        norm = float(np.max(np.abs(r)))
        if norm <= tol:
            return u, it
        if it == JFO_FULL_STEPS or not math.isfinite(norm):
            break
        pos = u[fi] > 0.0
        J = (Dq @ sp.diags(np.where(pos, p_ref, 0.0)) + Eq @ sp.diags(np.where(pos, 0.0, 1.0))
             + sp.diags(np.where(pos, 0.0, Sq)))
        try:
            du = splu(sp.csc_matrix(J)).solve(-r)
        except RuntimeError:  # singular generalised Jacobian
            break
        u = u.copy()
        u[fi] += du
        r = resid(u)
    return u, -1


def _fill_step(fill_step, mirror, idx, nt, D, E, p_fed, free, p_ref, q_ref, tol, store):
    """One implicit Euler step of the mass-conserving film with the fill's own rate kept
    (`solve_reynolds`'s fill_step = (previous solution, dt)): the residual plus
    (store / dt) (f - f_old) on the free cells, Newton from the previous pressure and fill
    (mirrored where this film is solved as its mirror image). Returns (u, Newton steps)."""
    prev, dt = fill_step
    if not isinstance(prev, ReynoldsSolution):
        raise AnalysisInputError(f"fill_step: got {type(prev).__name__} as the previous "
                                 "solution, must be a ReynoldsSolution")
    if not (_finite_number(dt) and dt > 0.0):
        raise AnalysisInputError(f"fill_step: got a time step of {dt!r}, must be a finite "
                                 "number > 0 in s")
    if prev.fill.shape != (nt, idx.shape[1]):
        raise AnalysisInputError(f"fill_step: the previous solution's mesh {prev.fill.shape} "
                                 f"is not this mesh {(nt, idx.shape[1])}")
    f_old, p_old = prev.fill.ravel(), prev.pressure_pa.ravel()
    if mirror:
        m = idx[(-np.arange(nt)) % nt].ravel()
        f_old, p_old = f_old[m], p_old[m]
    u_old = np.where(free, f_old - 1.0, 0.0)
    u0 = np.where(free & (p_old > 0.0), (p_old - p_fed) / p_ref, u_old)
    u, it = _jfo_newton(D, E, u0, p_fed, free, p_ref, q_ref, tol, 1.0 / dt, store, u_old)
    if it < 0:
        raise AnalysisInputError(f"mass_conserving: the transient step of {dt:.3g} s did not "
                                 "converge (a shorter time step converges)")
    return u, it


def _jfo_pseudo_time(D, E, u, p_fed, free, p_ref, q_ref, tol, store):
    """The mass-conserving film by pseudo-transient continuation from u, where Newton from u
    does not converge (strong squeeze, weak Couette, large eps: the generalised Jacobian is
    nearly singular on the way): implicit Euler steps of the fill's own dynamics d(f h)/dtau
    (`store`: the oil volume of a full cell; the term the quasi-static model drops),
    1/dtau = `jfo_pseudo_time_sigmas`, the last step the quasi-static problem itself. The
    compiled twin (`_reynolds_jfo.FoldedJFO.solve_pseudo_time`) does the same. Returns
    (u, Newton steps of the last solve)."""
    fi = np.flatnonzero(free)
    sigma0 = float(np.max(np.abs(E.diagonal()[fi]))) / float(np.max(store[fi]))
    it = -1
    for sigma in jfo_pseudo_time_sigmas(sigma0):
        trial, it = _jfo_newton(D, E, u, p_fed, free, p_ref, q_ref, tol, sigma, store, u)
        if it >= 0:
            u = trial
    if it < 0:
        raise AnalysisInputError("mass_conserving: the semismooth Newton did not converge, nor "
                                 "with pseudo-time continuation")
    return u, it


def reynolds_forces(x, y, vx, vy, omega_inner, omega_outer, film: FilmGeometry, **kwargs
                    ) -> tuple[float, float, float, float]:
    """(fx, fy, torque_inner, torque_outer) of `solve_reynolds` (same keywords)."""
    s = solve_reynolds(x, y, vx, vy, omega_inner, omega_outer, film, **kwargs)
    return s.fx_n, s.fy_n, s.torque_inner_n_m, s.torque_outer_n_m


def reynolds_jacobian(x: float, y: float, vx: float, vy: float, omega_inner: float,
                      omega_outer: float, film: FilmGeometry, *, relative_step: float = 1e-3,
                      **kwargs) -> tuple[np.ndarray, np.ndarray]:
    """Values (fx, fy, torque_inner, torque_outer) and their derivatives by central differences.

    The layout of `turbodyn.bearings.film.film_jacobian`: ``jacobian`` (4, 6) holds
    d(values)/d(x, y, vx, vy, omega_inner, omega_outer); the film stiffness is
    ``-jacobian[:2, :2]`` [N/m], the damping ``-jacobian[:2, 2:4]`` [N s/m]. Steps:
    `relative_step` times C for the position, times C (|omega_inner| + |omega_outer|) for the
    velocity, times max(|omega_inner|, |omega_outer|) for the speeds, all well above round-off.
    The half-Sommerfeld and Swift-Stieber forces are piecewise smooth on a grid (cells switch
    between pressurised and cavitated), so the steps should span several such switches; the
    error is then that of the grid (see docs/film_model.md).
    """
    state = np.array([x, y, vx, vy, omega_inner, omega_outer], dtype=float)
    C = film.clearance_m
    wsum = abs(omega_inner) + abs(omega_outer)
    vscale = max(C * wsum, math.hypot(vx, vy), 1e-300)
    steps = relative_step * np.array([C, C, vscale, vscale, max(abs(omega_inner),
                                      abs(omega_outer), 1.0), max(abs(omega_inner),
                                      abs(omega_outer), 1.0)])
    values = np.array(reynolds_forces(*state, film, **kwargs))
    jac = np.empty((4, 6))
    for j in range(6):
        d = np.zeros(6)
        d[j] = steps[j]
        up = np.array(reynolds_forces(*(state + d), film, **kwargs))
        dn = np.array(reynolds_forces(*(state - d), film, **kwargs))
        jac[:, j] = (up - dn) / (2.0 * steps[j])
    return values, jac


def reynolds_coefficients(x: float, y: float, omega_inner: float, omega_outer: float,
                          film: FilmGeometry, **kwargs) -> tuple[np.ndarray, np.ndarray]:
    """Linearised stiffness K [N/m] and damping C [N s/m] of a finite-length film at rest at
    (x, y) (K_ij = -dF_i/dq_j, C_ij = -dF_i/dqdot_j, the conventions of `bearings.linearize`);
    central differences of `solve_reynolds` (keywords of `reynolds_jacobian`)."""
    _, jac = reynolds_jacobian(x, y, 0.0, 0.0, omega_inner, omega_outer, film, **kwargs)
    return -jac[:2, :2], -jac[:2, 2:4]
