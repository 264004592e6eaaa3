"""The linear(ised) rotor-bearing system at one rotor speed.

    M q'' + C(Omega) q' + K(Omega) q = f,   C = C_bearings + Omega G,   K = K_rotor + K_bearings

on the DOFs of `fe.assemble.DofMap` (rotor nodes, then 2 DOFs per floating ring).

Bearing coefficients follow K_ij = -dF_i/dq_j, C_ij = -dF_i/dqdot_j, F the film force on the
inner body, q the displacement of the inner body relative to the outer one. A linear bearing
connects its node to ground; a plain journal bearing likewise (coefficients from the film at its
static equilibrium); a floating ring bearing puts its ring (mass m_r on x, y) between the journal
(inner film) and the housing (outer film).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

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
    about their static equilibrium at this speed (`turbodyn.bearings.linearize`).
    """
    rotor = rotor if rotor is not None else assemble_rotor(model)
    dofs = dof_map(model)
    n, nr = dofs.n_dof, dofs.n_rotor
    M = np.zeros((n, n))
    C = np.zeros((n, n))
    K = np.zeros((n, n))
    M[:nr, :nr] = rotor.M
    K[:nr, :nr] = rotor.K
    C[:nr, :nr] = speed_rad_s * rotor.G
    if coefficients is None and needs_film_coefficients(model):
        from ..bearings.linearize import bearing_coefficients  # film physics, issue 3
        coefficients = bearing_coefficients(model, speed_rad_s)
    for b in model.bearings:
        j = slice(DOFS_PER_NODE * (b.node - 1), DOFS_PER_NODE * (b.node - 1) + 2)
        if isinstance(b, LinearBearing):
            kb, cb = b.coefficients(speed_rad_s)
            K[j, j] += kb
            C[j, j] += cb
        elif isinstance(b, PlainJournalBearing):
            co = coefficients[b.name]
            K[j, j] += co.inner.stiffness_n_m
            C[j, j] += co.inner.damping_n_s_m
        elif isinstance(b, FloatingRingBearing):
            co = coefficients[b.name]
            r0 = dofs.ring_dof(b.name, "x")
            r = slice(r0, r0 + 2)
            M[r, r] += b.ring_mass_kg * np.eye(2)
            ki, ci = co.inner.stiffness_n_m, co.inner.damping_n_s_m
            ko, c_o = co.outer.stiffness_n_m, co.outer.damping_n_s_m
            for mat, fi, fo in ((K, ki, ko), (C, ci, c_o)):
                mat[j, j] += fi
                mat[j, r] -= fi
                mat[r, j] -= fi
                mat[r, r] += fi + fo
        else:  # pragma: no cover - the schema admits no other type
            raise TypeError(f"unknown bearing type {type(b).__name__}")
    return LinearSystem(M, C, K, dofs, float(speed_rad_s))
