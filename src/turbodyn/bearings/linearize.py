"""Linearised stiffness and damping of every film about the static equilibrium.

Per film, in its own relative coordinates q = (x, y) of the inner body relative to the outer
body (journal - ring for the inner film, ring - housing for the outer film, journal - housing
for a plain bearing):

    K_ij = -dF_i/dq_j,   C_ij = -dF_i/dqdot_j,

F the film force on the inner body, evaluated analytically (`_film_kernels.film_jacobian`) at the
equilibrium with the ring speed frozen at its equilibrium value. These are the types and the
conventions of `turbodyn.analysis.linear_system`, which assembles them.

The outer film of a semi-floating ring (ring pinned, omega_ring = 0) is a squeeze-film damper
linearised about the ring's prescribed static position (`_film_kernels.squeeze_film_coefficients`):
K = 0 (no surface motion, no pressure at rest) and the direction-averaged half-Sommerfeld
damping, exactly pi mu R L^3 / (2 C^3) for a centred ring. Such a ring has no static stiffness
to ground, so the linear model has zero eigenvalues: the rotor and its rings float as a rigid
body on the squeeze films (`turbodyn.analysis.modal` sets these rigid-body eigenvalues apart).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from .._args import check_solver_settings
from ..errors import AnalysisInputError
from .coefficients import BearingCoefficients, FilmCoefficients
from ..model.components import Model
from ..numerics.jit import kernels
from .equilibrium import (_INTERPRETED_S_PER_FILM, _KERNELS, DEFAULT_MAX_ECCENTRICITY,
                          DEFAULT_TOL, Equilibrium, EquilibriumSweep, _check_raw, _check_speeds,
                          _finish_sweep, _k, _prepare, _solve_raw, _start_vector)
from .film import FilmOptions

__all__ = ["bearing_coefficients", "bearing_coefficients_sweep", "coefficient_arrays",
           "CoefficientSweep"]


@dataclass(frozen=True)
class CoefficientSweep:
    """Film coefficients over many speeds.

    Attributes
    ----------
    speeds_rad_s : (ns,)
    names : tuple of str
        Bearings in `model.bearings` order.
    stiffness_n_m, damping_n_s_m : (ns, nb, 2, 2, 2)
        [speed, bearing, film (0 inner / plain film, 1 outer), i, j]; NaN where a bearing has no
        such film (linear bearings, the outer film of a plain bearing) or a speed failed.
    equilibrium : EquilibriumSweep
    """

    speeds_rad_s: np.ndarray
    names: tuple[str, ...]
    stiffness_n_m: np.ndarray
    damping_n_s_m: np.ndarray
    equilibrium: EquilibriumSweep
    _types: tuple[str, ...] = field(default=(), repr=False)

    def at(self, i: int) -> dict[str, BearingCoefficients]:
        """The `bearing_coefficients` dictionary of speed index i (film bearings only)."""
        return _as_dict(self.names, self._types, self.stiffness_n_m[i], self.damping_n_s_m[i])


def _as_dict(names, types, K, Cd) -> dict[str, BearingCoefficients]:
    out = {}
    for b, (name, t) in enumerate(zip(names, types)):
        if t == "linear":
            continue
        inner = FilmCoefficients(K[b, 0].copy(), Cd[b, 0].copy())
        outer = FilmCoefficients(K[b, 1].copy(), Cd[b, 1].copy()) if t == "floating_ring" else None
        out[name] = BearingCoefficients(name, inner, outer)
    return out


def _mask(prep, K, Cd):
    K = K.copy()
    Cd = Cd.copy()
    for b, bt in enumerate(prep.btype):
        if bt == _k.B_LINEAR:
            K[..., b, :, :, :] = np.nan
            Cd[..., b, :, :, :] = np.nan
        elif bt == _k.B_PLAIN:
            K[..., b, 1, :, :] = np.nan
            Cd[..., b, 1, :, :] = np.nan
    return K, Cd


def bearing_coefficients(model: Model, speed_rad_s: float,
                         equilibrium: Equilibrium | None = None, *,
                         options: FilmOptions | None = None,
                         tol: float = DEFAULT_TOL,
                         max_eccentricity: float = DEFAULT_MAX_ECCENTRICITY
                         ) -> dict[str, BearingCoefficients]:
    """Film stiffness [N/m] and damping [N s/m] of every film bearing at one speed.

    Parameters
    ----------
    model : Model
    speed_rad_s : float
        Rotor speed [rad/s].
    equilibrium : Equilibrium, optional
        Static equilibrium at this speed (solved if not given).
    options : FilmOptions, optional
        Torque modelling choices (they move the ring speed and so the coefficients); defaults to
        the equilibrium's options, else `FilmOptions()`.
    tol, max_eccentricity
        Passed to `static_equilibrium` when it is solved here.

    Returns
    -------
    dict
        name -> BearingCoefficients; for a floating ring bearing `inner` is the film between
        journal and ring and `outer` the film between ring and housing, for a plain bearing
        `inner` is its film and `outer` None. Linear bearings are not included (their
        coefficients are part of the model).

    Raises
    ------
    EquilibriumError
        When no static equilibrium exists (see `static_equilibrium`).
    """
    if options is None:
        options = equilibrium.options if equilibrium is not None else FilmOptions()
    if equilibrium is not None and not np.isclose(equilibrium.speed_rad_s, speed_rad_s,
                                                  rtol=1e-12, atol=1e-12):
        raise AnalysisInputError(
            f"equilibrium was solved at {equilibrium.speed_rad_s:.6g} rad/s, not at the requested "
            f"{float(speed_rad_s):.6g} rad/s")
    check_solver_settings(tol, None, max_eccentricity)
    prep = _prepare(model)
    if equilibrium is None:  # lean path: no result objects
        raw = _solve_raw(prep, _check_speeds([speed_rad_s]), None, tol, 50, options)
        _check_raw(prep, raw, max_eccentricity, "raise")
        return _as_dict(prep.names, prep.types, raw.K[0], raw.Cd[0])
    nb = len(prep.names)
    K = np.empty((nb, 2, 2, 2))
    Cd = np.empty((nb, 2, 2, 2))
    # the film parameters the equilibrium was solved with (hot ones with the thermal model)
    params = prep.table.params if equilibrium.film_params is None else equilibrium.film_params
    work_s = _INTERPRETED_S_PER_FILM * len(prep.table.ints) / 10  # one Jacobian per film
    kernels(_KERNELS, work_s).film_coefficients(
        np.asarray(equilibrium.unknowns, dtype=float), prep.bx, prep.table.ints,
        np.ascontiguousarray(params), float(speed_rad_s), int(options.couette_arc),
        int(options.torque_radius), K, Cd)
    return _as_dict(prep.names, prep.types, K, Cd)


def bearing_coefficients_sweep(model: Model, speeds_rad_s: Sequence[float], *,
                               options: FilmOptions = FilmOptions(), tol: float = DEFAULT_TOL,
                               max_iterations: int = 50,
                               max_eccentricity: float = DEFAULT_MAX_ECCENTRICITY,
                               initial=None, on_error: str = "raise") -> CoefficientSweep:
    """Equilibrium and film coefficients at many speeds in one compiled pass.

    Each speed's Newton iteration starts from the previous speed's solution; cost per speed
    is some tens of microseconds for the seed once compiled.

    Parameters
    ----------
    model : Model
    speeds_rad_s : sequence of float
        Rotor speeds [rad/s].
    options, tol, max_iterations, max_eccentricity, initial, on_error
        As in `turbodyn.bearings.equilibrium.equilibrium_sweep`.

    Returns
    -------
    CoefficientSweep
    """
    check_solver_settings(tol, max_iterations, max_eccentricity)
    prep = _prepare(model)
    speeds = _check_speeds(speeds_rad_s)
    raw = _solve_raw(prep, speeds, _start_vector(prep, initial), tol, max_iterations, options)
    eq = _finish_sweep(prep, raw, max_eccentricity, options, on_error, model.name)
    K, Cd = _mask(prep, raw.K, raw.Cd)
    K[~eq.converged] = np.nan
    Cd[~eq.converged] = np.nan
    return CoefficientSweep(speeds, prep.names, K, Cd, eq, prep.types)


def coefficient_arrays(model: Model, speeds_rad_s: Sequence[float], *,
                       options: FilmOptions = FilmOptions(), tol: float = DEFAULT_TOL,
                       max_iterations: int = 50,
                       max_eccentricity: float = DEFAULT_MAX_ECCENTRICITY
                       ) -> tuple[tuple[str, ...], np.ndarray, np.ndarray]:
    """The lean path of `bearing_coefficients_sweep`: only the coefficient arrays.

    Same compiled pass (equilibrium continued from speed to speed, then the linearisation), but
    no equilibrium result objects are built, for the analyses that need the coefficients only
    (`turbodyn.analysis.modal.linear_systems`, many times per Campbell diagram).

    Returns
    -------
    names : tuple of str
        Bearings in `model.bearings` order.
    stiffness_n_m, damping_n_s_m : ndarray (ns, nb, 2, 2, 2)
        As in `CoefficientSweep`, except that entries of absent films are 0 (not NaN).

    Raises
    ------
    EquilibriumError
        At the first speed without an acceptable equilibrium.
    """
    check_solver_settings(tol, max_iterations, max_eccentricity)
    prep = _prepare(model)
    raw = _solve_raw(prep, _check_speeds(speeds_rad_s), None, tol, max_iterations, options)
    _check_raw(prep, raw, max_eccentricity, "raise")
    return prep.names, raw.K, raw.Cd
