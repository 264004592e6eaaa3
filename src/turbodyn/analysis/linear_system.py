"""The linear(ised) rotor-bearing system at one rotor speed.

    M q'' + C(Omega) q' + K(Omega) q = f,   C = C_bearings + Omega G,   K = K_rotor + K_bearings

on the DOFs of `fe.assemble.DofMap` (rotor nodes, then 2 DOFs per floating ring).

Bearing coefficients follow K_ij = -dF_i/dq_j, C_ij = -dF_i/dqdot_j, F the film force on the
inner body, q the displacement of the inner body relative to the outer one. A linear bearing
connects its node to ground; a plain journal bearing likewise (coefficients from the film at its
static equilibrium); a floating ring bearing puts its ring (mass m_r on x, y) between the journal
(inner film) and the housing (outer film).

`linear_systems(model, speeds)` assembles the matrices at many speeds at once (the rotor
assembled once, the bearing blocks added to all speeds, arrays stacked along a leading speed
axis: what `campbell` and `unbalance_response` solve); `linear_system(model, speed)` is its one
speed.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np

from ..bearings.coefficients import BearingCoefficients as BearingCoefficients  # re-export
from ..bearings.coefficients import FilmCoefficients as FilmCoefficients  # re-export
from ..fe.assemble import DOFS_PER_NODE, DofMap, RotorMatrices, assemble_rotor
from ..model.components import FloatingRingBearing, LinearBearing, Model, PlainJournalBearing


@dataclass(frozen=True)
class LinearSystem:
    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    dofs: DofMap
    speed_rad_s: float


def dof_map(model: Model) -> DofMap:
    return DofMap(model.n_nodes, tuple(b.name for b in model.floating_ring_bearings))


def needs_film_coefficients(model: Model) -> bool:
    return any(isinstance(b, (FloatingRingBearing, PlainJournalBearing)) for b in model.bearings)


def linear_system(model: Model, speed_rad_s: float, *,
                  rotor: RotorMatrices | None = None,
                  coefficients: Mapping[str, BearingCoefficients] | None = None) -> LinearSystem:
    """Assemble M, C, K at `speed_rad_s` [rad/s].

    `rotor` (from `assemble_rotor`) and `coefficients` (name -> BearingCoefficients) may be
    passed in to avoid recomputation; film bearings without given coefficients are linearised
    about their static equilibrium at this speed (`turbodyn.bearings.linearize`). The one
    speed of `linear_systems`, which holds the assembly.
    """
    s = linear_systems(model, [speed_rad_s], rotor=rotor,
                       coefficients=None if coefficients is None else [coefficients])
    return LinearSystem(s.M, s.C[0], s.K[0], s.dofs, float(speed_rad_s))


@dataclass(frozen=True)
class StackedSystems:
    """System matrices at S speeds: M (n, n) speed-independent, C and K of shape (S, n, n)."""

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    dofs: DofMap
    speeds_rad_s: np.ndarray


FilmArrays = Mapping[str, Mapping[str, tuple[np.ndarray, np.ndarray]]]
"""name -> film ('inner' | 'outer') -> (K, C), each of shape (S, 2, 2)."""


def film_coefficient_arrays(model: Model, speeds: np.ndarray) -> FilmArrays:
    """Film bearing coefficients at every speed, as arrays over the speeds.

    One compiled pass of the equilibrium and linearisation, each equilibrium continued from the
    previous speed (the lean path of `turbodyn.bearings.linearize.bearing_coefficients_sweep`:
    no equilibrium result objects). An EquilibriumError (no equilibrium at some speed)
    propagates.
    """
    from ..bearings.linearize import coefficient_arrays  # film physics, only when needed

    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    names, K, Cd = coefficient_arrays(model, speeds)
    out = {}
    for b, name in enumerate(names):
        bearing = model.bearings[b]
        if isinstance(bearing, LinearBearing):
            continue
        films = ("inner", "outer") if isinstance(bearing, FloatingRingBearing) else ("inner",)
        out[name] = {f: (K[:, b, i], Cd[:, b, i]) for i, f in enumerate(films)}
    return out


def per_speed_to_arrays(model: Model, coefs: Sequence[Mapping[str, BearingCoefficients]]
                        ) -> FilmArrays:
    """A sequence (one per speed) of name -> BearingCoefficients, stacked into FilmArrays."""
    out = {}
    for b in model.bearings:
        if isinstance(b, LinearBearing):
            continue
        films = ("inner", "outer") if isinstance(b, FloatingRingBearing) else ("inner",)
        out[b.name] = {f: (
            np.stack([np.asarray(getattr(c[b.name], f).stiffness_n_m, dtype=float) for c in coefs]),
            np.stack([np.asarray(getattr(c[b.name], f).damping_n_s_m, dtype=float) for c in coefs]))
            for f in films}
    return out


def _tabulated(b: LinearBearing, speeds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(K, C) of a linear bearing at every speed, each (S, 2, 2)."""
    S = speeds.size
    if b.speeds_rad_s is None:
        k = np.broadcast_to(np.asarray(b.stiffness_n_m, dtype=float), (S, 2, 2))
        c = np.broadcast_to(np.asarray(b.damping_n_s_m, dtype=float), (S, 2, 2))
        return k, c
    tab = np.asarray(b.speeds_rad_s, dtype=float)
    kt = np.asarray(b.stiffness_n_m, dtype=float).reshape(-1, 4)
    ct = np.asarray(b.damping_n_s_m, dtype=float).reshape(-1, 4)
    k = np.stack([np.interp(speeds, tab, kt[:, i]) for i in range(4)], axis=-1)
    c = np.stack([np.interp(speeds, tab, ct[:, i]) for i in range(4)], axis=-1)
    return k.reshape(S, 2, 2), c.reshape(S, 2, 2)


def linear_systems(model: Model, speeds_rad_s, *, rotor: RotorMatrices | None = None,
                   coefficients: FilmArrays | Sequence[Mapping[str, BearingCoefficients]]
                   | None = None) -> StackedSystems:
    """M, C(Omega), K(Omega) at many speeds, vectorised over the speeds.

    The one assembly of the linear system (`linear_system` is its single speed): the rotor is
    assembled once and the bearing blocks are added to all speeds at once.

    Parameters
    ----------
    model : Model
    speeds_rad_s : array_like, shape (S,)
    rotor : RotorMatrices, optional
        From `assemble_rotor(model)`; assembled here when not given.
    coefficients : FilmArrays or sequence of mappings, optional
        Film bearing coefficients: arrays over the speeds (as `film_coefficient_arrays` returns), or
        one mapping name -> BearingCoefficients per speed; computed with `film_coefficient_arrays`
        when the model has film bearings and none are given.
    """
    speeds = np.atleast_1d(np.asarray(speeds_rad_s, dtype=float))
    rotor = rotor if rotor is not None else assemble_rotor(model)
    dofs = dof_map(model)
    S, n, nr = speeds.size, dofs.n_dof, dofs.n_rotor
    M = np.zeros((n, n))
    M[:nr, :nr] = rotor.M
    K = np.zeros((S, n, n))
    C = np.zeros((S, n, n))
    K[:, :nr, :nr] = rotor.K
    C[:, :nr, :nr] = speeds[:, None, None] * rotor.G
    if needs_film_coefficients(model):
        if coefficients is None:
            coefficients = film_coefficient_arrays(model, speeds)
        elif not isinstance(coefficients, Mapping):
            coefficients = per_speed_to_arrays(model, coefficients)
    for b in model.bearings:
        j = slice(DOFS_PER_NODE * (b.node - 1), DOFS_PER_NODE * (b.node - 1) + 2)
        if isinstance(b, LinearBearing):
            kb, cb = _tabulated(b, speeds)
            K[:, j, j] += kb
            C[:, j, j] += cb
        elif isinstance(b, PlainJournalBearing):
            kb, cb = coefficients[b.name]["inner"]
            K[:, j, j] += kb
            C[:, j, j] += cb
        elif isinstance(b, FloatingRingBearing):
            r0 = dofs.ring_dof(b.name, "x")
            r = slice(r0, r0 + 2)
            M[r, r] += b.ring_mass_kg * np.eye(2)
            ki, ci = coefficients[b.name]["inner"]
            ko, co = coefficients[b.name]["outer"]
            for mat, fi, fo in ((K, ki, ko), (C, ci, co)):
                mat[:, j, j] += fi
                mat[:, j, r] -= fi
                mat[:, r, j] -= fi
                mat[:, r, r] += fi + fo
        else:  # pragma: no cover - the schema admits no other type
            raise TypeError(f"unknown bearing type {type(b).__name__}")
    return StackedSystems(M, C, K, dofs, speeds)
