"""Short-bearing (Ocvirk) oil film with half-Sommerfeld cavitation: Python API and numpy twin.

One film lies between an inner body (journal, or ring for the outer film of a floating ring
bearing) and an outer body (ring, or housing). Its state is the centre of the inner body
relative to the outer body (x, y) [m], the relative velocity (vx, vy) [m/s] and the angular
speeds of the two surfaces [rad/s]. The film returns the pressure force on the inner body
(the outer body gets the opposite) and the viscous torque about +z on each body.

`film_forces` calls the compiled kernel (`turbodyn.bearings._film_kernels.film_forces`, imported
on first use: `turbodyn.numerics.jit.compiled`);
`film_forces_reference` is its readable, vectorised numpy twin, written along a different route
(Sommerfeld-angle antiderivatives evaluated at both arc ends) so that a test comparing the two
checks the algebra. The derivation is in ``docs/film_model.md``.

Examples
--------
>>> from turbodyn.bearings.film import FilmGeometry, film_forces
>>> film = FilmGeometry(radius_m=0.05, length_m=0.03, clearance_m=1e-4, viscosity_pa_s=0.1)
>>> f = film_forces(0.0, -0.5e-4, 0.0, 0.0, 157.08, 0.0, film)  # eps = 0.5 straight down
>>> round(f.fx_n, 1), round(f.fy_n, 1)  # pushes up, and sideways in the rotation direction
(1282.1, 942.5)
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from ..errors import AnalysisInputError
from ..model.components import FloatingRingBearing, Oil, PlainJournalBearing, film_viscosity
from ..numerics.jit import compiled, interpreted

_KERNELS = "turbodyn.bearings._film_kernels"
#: the kernel module's constants (its interpreted twin: no numba import); the functions below
#: call the compiled kernels (`numerics.jit.compiled`), imported on first use
_k = interpreted(_KERNELS)

__all__ = [
    "CouetteArc", "TorqueRadius", "FilmOptions", "FilmGeometry", "FilmForces", "bearing_films",
    "film_forces", "film_jacobian", "film_forces_reference", "ocvirk_load",
    "ocvirk_attitude_angle", "ocvirk_eccentricity", "squeeze_film_coefficients",
]


class CouetteArc(IntEnum):
    """Arc over which the Couette (shear-driven) torque acts.

    FULL: the whole circumference (2 pi): the cavitated zone is taken as full of oil streamers
    for shear; the usual floating-ring assumption, giving the Petroff ring-speed limit.
    PRESSURISED: only the pressurised half-turn (the cavitated half carries no shear).
    """

    FULL = _k.COUETTE_FULL
    PRESSURISED = _k.COUETTE_PRESSURISED


class TorqueRadius(IntEnum):
    """Radius of each surface in the torque.

    FILM: the film radius R (journal radius for the inner film, ring outer radius for the outer
    film) for both surfaces: torque = mu R^3 L dOmega / C ... on both, as in Petroff's law.
    SURFACE: each surface its own radius, R for the inner surface and R + C for the outer one
    (e.g. the ring bore R_j + C_i for the inner film).
    """

    FILM = _k.RADIUS_FILM
    SURFACE = _k.RADIUS_SURFACE


@dataclass(frozen=True)
class FilmOptions:
    """Modelling choices of the film torque (the forces do not depend on them)."""

    couette_arc: CouetteArc = CouetteArc.FULL
    torque_radius: TorqueRadius = TorqueRadius.FILM


@dataclass(frozen=True)
class FilmGeometry:
    """One film: radius R [m] (of the inner surface), axial length L [m], radial clearance C [m],
    dynamic viscosity mu [Pa s]."""

    radius_m: float
    length_m: float
    clearance_m: float
    viscosity_pa_s: float

    def as_tuple(self) -> tuple[float, float, float, float]:
        return (float(self.radius_m), float(self.length_m), float(self.clearance_m),
                float(self.viscosity_pa_s))


def bearing_films(bearing: FloatingRingBearing | PlainJournalBearing,
                  oil: Oil | None = None) -> dict[str, FilmGeometry]:
    """The films of a bearing: {'inner', 'outer'} for a floating ring bearing (inner radius =
    journal radius, outer radius = ring outer radius), {'inner'} for a plain bearing.

    A film without its own viscosity takes `oil`'s (`model.components.film_viscosity`); pass
    the model's oil, or a bearing from `Model.bearing(name)`, which has it resolved already.
    For a whole model, `turbodyn.bearings.film_table.film_table` lists every film.
    """
    def geometry(radius, f):
        if f.viscosity_pa_s is None and oil is None:
            raise ValueError(f"bearing {bearing.name!r}: a film has no viscosity of its own "
                             "(it is the oil's): pass oil=model.oil or use model.bearing(name)")
        mu = f.viscosity_pa_s if oil is None else film_viscosity(f, oil)
        return FilmGeometry(radius, f.length_m, f.clearance_m, mu)

    if isinstance(bearing, FloatingRingBearing):
        return {"inner": geometry(bearing.journal_radius_m, bearing.inner),
                "outer": geometry(bearing.ring_outer_radius_m, bearing.outer)}
    if isinstance(bearing, PlainJournalBearing):
        return {"inner": geometry(bearing.journal_radius_m, bearing.film)}
    raise TypeError(f"bearing {getattr(bearing, 'name', bearing)!r} has no oil film")


@dataclass(frozen=True)
class FilmForces:
    """Pressure force on the inner body [N] and torques about +z on both bodies [N m]."""

    fx_n: float
    fy_n: float
    torque_inner_n_m: float
    torque_outer_n_m: float


def _check_position(x: float, y: float, film: FilmGeometry) -> None:
    if not math.hypot(x, y) < film.clearance_m:
        raise AnalysisInputError(
            f"film position ({x:.4g}, {y:.4g}) m lies outside the clearance circle "
            f"(eccentricity ratio {math.hypot(x, y) / film.clearance_m:.4g}, must be < 1)")


def film_forces(x: float, y: float, vx: float, vy: float, omega_inner: float,
                omega_outer: float, film: FilmGeometry,
                options: FilmOptions = FilmOptions()) -> FilmForces:
    """Film force and torques at one state (compiled kernel).

    Parameters
    ----------
    x, y : float
        Inner body centre relative to the outer body [m].
    vx, vy : float
        Relative velocity [m/s].
    omega_inner, omega_outer : float
        Angular speeds of the inner and outer surface [rad/s].
    film : FilmGeometry
    options : FilmOptions

    Returns
    -------
    FilmForces
    """
    _check_position(x, y, film)
    k = compiled(_KERNELS)
    fx, fy, ti, to = k.film_forces(float(x), float(y), float(vx), float(vy), float(omega_inner),
                                   float(omega_outer), *film.as_tuple(),
                                   int(options.couette_arc), int(options.torque_radius))
    return FilmForces(fx, fy, ti, to)


def film_jacobian(x: float, y: float, vx: float, vy: float, omega_inner: float,
                  omega_outer: float, film: FilmGeometry,
                  options: FilmOptions = FilmOptions()) -> tuple[np.ndarray, np.ndarray]:
    """Values (fx, fy, torque_inner, torque_outer) and their analytic derivatives.

    Returns
    -------
    values : ndarray, shape (4,)
        [N, N, N m, N m].
    jacobian : ndarray, shape (4, 6)
        d(values)/d(x, y, vx, vy, omega_inner, omega_outer); the film stiffness is
        ``-jacobian[:2, :2]`` [N/m], the damping ``-jacobian[:2, 2:4]`` [N s/m].
    """
    _check_position(x, y, film)
    out = np.empty((4, 7))
    k = compiled(_KERNELS)
    k.film_jacobian(float(x), float(y), float(vx), float(vy), float(omega_inner),
                    float(omega_outer), *film.as_tuple(), int(options.couette_arc),
                    int(options.torque_radius), out)
    return out[:, 0].copy(), out[:, 1:].copy()


def squeeze_film_coefficients(x: float, y: float, film: FilmGeometry
                              ) -> tuple[np.ndarray, np.ndarray]:
    """Linearised (K [N/m], C [N s/m]) of a non-rotating film at rest at (x, y) [m].

    The outer film of a semi-floating ring (a squeeze-film damper): K = 0 and the
    direction-averaged half-Sommerfeld damping (compiled kernel
    `turbodyn.bearings._film_kernels.squeeze_film_coefficients`; docs/film_model.md section 4.1);
    at the centre C = pi mu R L^3 / (2 C^3) times the identity.
    """
    _check_position(x, y, film)
    K = np.empty((2, 2))
    C = np.empty((2, 2))
    compiled(_KERNELS).squeeze_film_coefficients(float(x), float(y), *film.as_tuple(), K, C)
    return K, C


def film_forces_reference(x, y, vx, vy, omega_inner, omega_outer, radius, length, clearance,
                          viscosity, couette_arc: int = CouetteArc.FULL,
                          torque_radius: int = TorqueRadius.FILM):
    """Readable numpy twin of the kernel `film_forces` (broadcasts over array arguments).

    Steps: (1) turn into the frame of the line of centres (angle a from it); (2) the
    short-bearing pressure p = (3 mu / h^3)(z^2 - L^2/4) G is positive where
    G(a) = A sin(a) - B cos(a) < 0, A = w e - 2 v_t, B = 2 v_r, i.e. on a1 < a < a1 + pi with
    a1 = atan2(B, A) + pi; (3) with Sommerfeld's angle g, 1 - eps cos a = k^2/(1 + eps cos g),
    the arc integrals become trigonometric polynomials in g, evaluated at both arc ends;
    (4) force = (mu R L^3 / (2 C^2)) [a I_sc - b I_cc, a I_ss - b I_sc] in that frame, turned
    back; torques = Couette + Poiseuille parts.

    Returns
    -------
    fx, fy, torque_inner, torque_outer : ndarray
        NaN where the eccentricity ratio is >= 1.
    """
    x, y, vx, vy, wi, wo = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in
                                                  (x, y, vx, vy, omega_inner, omega_outer)))
    R, L, C, mu = (np.asarray(v, dtype=float) for v in (radius, length, clearance, viscosity))
    e = np.hypot(x, y)
    eps = e / C
    inside = eps < 1.0
    eps = np.where(inside, eps, np.nan)
    phi0 = np.arctan2(y, x)
    c0, s0 = np.cos(phi0), np.sin(phi0)
    v_r = c0 * vx + s0 * vy  # radial (along the line of centres) and tangential velocity
    v_t = -s0 * vx + c0 * vy
    w = wi + wo
    a = w * eps - 2.0 * v_t / C  # G / C = a sin(alpha) - b cos(alpha)
    b = 2.0 * v_r / C
    a1 = np.arctan2(b, a) + np.pi  # start of the pressurised half-turn
    a2 = a1 + np.pi
    k = np.sqrt(1.0 - eps**2)

    def sommerfeld(alpha):
        return np.arctan2(k * np.sin(alpha), np.cos(alpha) - eps)

    g1 = sommerfeld(a1)
    g2 = g1 + np.mod(sommerfeld(a2) - g1, 2.0 * np.pi)  # g grows with alpha

    # antiderivatives in g of the three arc integrands (times k^5, k^3, k^4)
    def cc(g):  # int (cos g + eps)^2 dg
        return g / 2 + np.sin(2 * g) / 4 + 2 * eps * np.sin(g) + eps**2 * g

    def ss(g):  # int sin^2 g dg
        return g / 2 - np.sin(2 * g) / 4

    def sc(g):  # int sin g (cos g + eps) dg
        return np.sin(g) ** 2 / 2 - eps * np.cos(g)

    i_cc = (cc(g2) - cc(g1)) / k**5
    i_ss = (ss(g2) - ss(g1)) / k**3
    i_sc = (sc(g2) - sc(g1)) / k**4
    kf = mu * R * L**3 / (2.0 * C**2)
    f_r = kf * (a * i_sc - b * i_cc)
    f_t = kf * (a * i_ss - b * i_sc)
    fx = c0 * f_r - s0 * f_t
    fy = s0 * f_r + c0 * f_t
    if int(couette_arc) == CouetteArc.FULL:
        j_arc = 2.0 * np.pi / k  # int_0^2pi da / (1 - eps cos a)
    else:
        j_arc = (g2 - g1) / k  # d(alpha) / (1 - eps cos alpha) = d(g) / k
    r_out = R if int(torque_radius) == TorqueRadius.FILM else R + C
    couette = mu * L * (wo - wi) * j_arc / C
    poiseuille = -0.5 * (x * fy - y * fx)
    t_in = R**3 * couette + poiseuille
    t_out = -(r_out**3) * couette + poiseuille
    nan = np.where(inside, 1.0, np.nan)
    return fx * nan, fy * nan, t_in * nan, t_out * nan


def film_model_forces_reference(film, x, y, vx, vy, omega_inner, omega_outer,
                                couette_arc: int = CouetteArc.FULL,
                                torque_radius: int = TorqueRadius.FILM):
    """Numpy twin of `_film_kernels.film_model_forces` for a row of the film table
    (`film_table.FilmEntry`): the dispatch on its film model (broadcasts over arrays)."""
    from .film_table import FilmModel
    from .reynolds_table import nondimensional_feed, reynolds_table, table_forces_reference
    if film.model == FilmModel.SHORT:
        return film_forces_reference(x, y, vx, vy, omega_inner, omega_outer, *film.geometry,
                                     couette_arc, torque_radius)
    if film.model == FilmModel.REYNOLDS and film.tabulated:
        table = reynolds_table(film.length_m / (2.0 * film.radius_m), film.cavitation, film.mesh,
                               nondimensional_feed(getattr(film, "feed", None), film.radius_m))
        return table_forces_reference(table, x, y, vx, vy, omega_inner, omega_outer,
                                      *film.geometry, couette_arc, torque_radius,
                                      getattr(film, "supply_pressure_pa", 0.0),
                                      getattr(film, "centrifugal_head_kg_m", 0.0))
    raise AnalysisInputError(f"{film.path}: a Reynolds film with cavitation = "
                             f"{film.cavitation!r} has no interpolation table, so neither the "
                             f"compiled kernels nor this twin evaluate it (solved film by film "
                             f"by turbodyn.bearings.reynolds.solve_reynolds only)")


def ocvirk_load(eps, omega_sum: float, film: FilmGeometry):
    """Static short-bearing load capacity [N] at eccentricity ratio `eps`:
    W = mu |w| R L^3/(4 C^2) eps/(1-eps^2)^2 sqrt(pi^2 (1-eps^2) + 16 eps^2) (Friswell 5.5)."""
    eps = np.asarray(eps, dtype=float)
    scale = film.viscosity_pa_s * abs(omega_sum) * film.radius_m * film.length_m**3 / (
        4.0 * film.clearance_m**2)
    k2 = 1.0 - eps**2
    return scale * eps / k2**2 * np.sqrt(np.pi**2 * k2 + 16.0 * eps**2)


def ocvirk_attitude_angle(eps):
    """Short-bearing attitude angle [rad]: tan(phi) = pi sqrt(1-eps^2) / (4 eps)."""
    eps = np.asarray(eps, dtype=float)
    return np.arctan2(np.pi * np.sqrt(1.0 - eps**2), 4.0 * eps)


def ocvirk_eccentricity(load_n: float, omega_sum: float, film: FilmGeometry) -> float:
    """Eccentricity ratio at which a static short film carries `load_n` [N] (inverse of
    `ocvirk_load`). Raises AnalysisInputError when the surfaces do not move."""
    k = compiled(_KERNELS)
    scale = float(ocvirk_load(0.5, omega_sum, film)) / float(k.ocvirk_load_function(0.5))
    if not scale > 0.0:
        raise AnalysisInputError("a short film with zero surface-speed sum carries no static load")
    return float(k.ocvirk_eccentricity(float(load_n) / scale))
