"""Steady-state synchronous response to unbalance.

An unbalance m e at a disk with phase delta, on a rotor spinning counter-clockwise about +z at
Omega, exerts the rotating force

    F_x = m e Omega^2 cos(Omega t + delta) = Re(m e Omega^2 e^{i delta} e^{i Omega t}),
    F_y = m e Omega^2 sin(Omega t + delta) = Re(-i m e Omega^2 e^{i delta} e^{i Omega t}).

With q(t) = Re(Q e^{i Omega t}) the response amplitudes solve

    (K(Omega) - Omega^2 M + i Omega C(Omega)) Q = F,   C = C_bearings + Omega G,

one complex linear system per speed. With speed-independent bearings (constant linear
coefficients) Z(Omega) = K + i Omega C_b + Omega^2 (i G - M) is a matrix polynomial in Omega; its
companion linearisation (L0 + Omega L1) y = b, y = (q, Omega q), is diagonalised once,
L1^-1 L0 = W diag(mu) W^-1, after which every speed costs O(n^2):
y = W diag(1 / (mu + Omega)) W^-1 L1^-1 b. Each solution's residual in the original equation is
checked and speeds that fail (ill-conditioned W) are re-solved directly. Otherwise (tabulated or
film coefficients) all speeds are solved in one batched `numpy.linalg.solve` call. The x
and y amplitudes of a node are independent complex numbers (the bearings may be anisotropic or
cross-coupled), so each node traces an ellipse (`whirl.orbit_ellipse`). Phases follow
x(t) = |X| cos(Omega t + phase).
"""
from __future__ import annotations

from typing import Sequence

import numpy as np
import xarray as xr

from ..errors import AnalysisInputError
from ..fe.assemble import DOFS_PER_NODE, assemble_rotor
from ..model.components import LinearBearing, Model, Unbalance
from ..units import RPM_PER_RAD_S
from .linear_system import dof_map, linear_systems
from .modal import DIRECTIONS, _base_attrs, check_film_speeds, check_speeds, translation_indices
from .threads import batched
from .whirl import BACKWARD, FORWARD, orbit_ellipse


def _unbalance_nodes(model: Model, unbalances: Sequence[Unbalance]) -> list[tuple[int, complex]]:
    """(node, complex magnitude m e e^{i delta}) of every unbalance, validated."""
    out = []
    names = [d.name for d in model.disks]
    for i, u in enumerate(unbalances):
        if not isinstance(u, Unbalance):
            raise AnalysisInputError(f"unbalances[{i}]: must be a turbodyn Unbalance "
                                     f"(got {type(u).__name__})")
        if u.disk not in names:
            raise AnalysisInputError(f"unbalances[{i}].disk: no disk named {u.disk!r} in model "
                                     f"{model.name!r} (disks: {', '.join(names) or 'none'})")
        node = model.disk(u.disk).node
        if not 1 <= node <= model.n_nodes:
            raise AnalysisInputError(f"unbalances[{i}]: disk {u.disk!r} is at node {node}, "
                                     f"not in 1..{model.n_nodes}")
        if not np.isfinite(u.magnitude_kg_m) or u.magnitude_kg_m < 0:
            raise AnalysisInputError(f"unbalances[{i}].magnitude_kg_m: must be finite and >= 0 "
                                     f"(got {u.magnitude_kg_m!r})")
        if not np.isfinite(u.phase_rad):
            raise AnalysisInputError(f"unbalances[{i}].phase_rad: must be finite "
                                     f"(got {u.phase_rad!r})")
        out.append((node, u.magnitude_kg_m * np.exp(1j * u.phase_rad)))
    return out


def unbalance_response(model: Model, speeds_rad_s, unbalances: Sequence[Unbalance] | None = None
                       ) -> xr.Dataset:
    """Synchronous steady-state response to the model's (or the given) unbalances.

    Parameters
    ----------
    model : Model
    speeds_rad_s : array_like
        Rotor speeds [rad/s], >= 0 (> 0 with film bearings, linearised at each speed).
    unbalances : sequence of Unbalance, optional
        Replaces `model.unbalances` (each refers to a disk by name).

    Returns
    -------
    xarray.Dataset
        Dims speed, node, direction [, ring]; complex `response` [m] and derived amplitude,
        phase, orbit ellipse and whirl; see docs/datasets.md.
    """
    speeds = check_speeds(speeds_rad_s)
    if unbalances is not None and (isinstance(unbalances, (str, bytes, Unbalance))
                                   or not hasattr(unbalances, "__iter__")):
        raise AnalysisInputError(f"unbalances: must be a sequence of turbodyn Unbalance "
                                 f"(got {unbalances!r})")
    unb = tuple(model.unbalances if unbalances is None else unbalances)
    if not unb:
        raise AnalysisInputError(f"unbalances: model {model.name!r} has no unbalance and none "
                                 f"was given")
    loads = _unbalance_nodes(model, unb)
    check_film_speeds(model, speeds, "speeds_rad_s")
    dofs = dof_map(model)
    n = dofs.n_dof
    F0 = np.zeros(n, dtype=complex)  # force per Omega^2
    for node, me in loads:
        i = DOFS_PER_NODE * (node - 1)
        F0[i] += me
        F0[i + 1] += -1j * me
    if _constant_coefficients(model):
        Q = _solve_polynomial(model, speeds, F0)
    else:
        Q = _solve_direct(linear_systems(model, speeds), speeds, F0)
    nodes_i, rings_i = translation_indices(dofs)
    data = _orbit_vars("", ("speed", "node"), Q[:, nodes_i])
    coords = {
        "speed": ("speed", speeds, {"units": "rad/s", "long_name": "rotor speed"}),
        "speed_rpm": ("speed", speeds * RPM_PER_RAD_S, {"units": "rpm"}),
        "node": ("node", np.arange(1, model.n_nodes + 1), {"units": "1"}),
        "direction": ("direction", list(DIRECTIONS)),
        "z_m": ("node", model.node_positions_m, {"units": "m"}),
    }
    if dofs.ring_names:
        coords["ring"] = ("ring", list(dofs.ring_names))
        data |= _orbit_vars("ring_", ("speed", "ring"), Q[:, rings_i])
    described = "; ".join(
        f"{u.name}: {u.magnitude_kg_m * 1e6:.6g} g mm at {np.degrees(u.phase_rad):.6g} deg on disk "
        f"{u.disk} (node {model.disk(u.disk).node})" for u in unb)
    return xr.Dataset(data, coords=coords, attrs=_base_attrs(model, "unbalance") | {
        "unbalances": described,
        "phase_convention": "x(t) = |X| cos(Omega t + phase); rotor spins counter-clockwise "
                            "about +z",
        "solver": "polynomial eigen decomposition" if _constant_coefficients(model)
        else "batched direct solve",
    })


def _constant_coefficients(model: Model) -> bool:
    return all(isinstance(b, LinearBearing) and b.speeds_rad_s is None for b in model.bearings)


def _solve_direct(sysm, speeds: np.ndarray, F0: np.ndarray, index=None) -> np.ndarray:
    """Batched direct solve of Z(Omega) Q = Omega^2 F0 (optionally at speeds[index] only)."""
    if index is None:
        index = slice(None)
    w = speeds[index]
    K = sysm.K[index] if sysm.K.shape[0] > 1 else sysm.K
    C = sysm.C[index] if sysm.C.shape[0] > 1 else sysm.C
    Z = K - (w**2)[:, None, None] * sysm.M + 1j * w[:, None, None] * C
    Q = np.zeros((w.size, F0.size), dtype=complex)
    moving = w > 0  # at standstill the unbalance force and the response vanish
    if np.any(moving):
        rhs = np.ascontiguousarray(((w[moving] ** 2)[:, None] * F0)[..., None])
        Q[moving] = batched(np.linalg.solve, Z[moving], rhs)[..., 0]
    return Q


#: relative residual above which a polynomial-method solution is recomputed directly
RESIDUAL_RTOL = 1e-9


def _solve_polynomial(model: Model, speeds: np.ndarray, F0: np.ndarray) -> np.ndarray:
    """Z(Omega) Q = Omega^2 F0 for constant coefficients by one eigen decomposition."""
    rotor = assemble_rotor(model)
    base = linear_systems(model, [0.0], rotor=rotor)  # K and C_b (C at zero speed)
    rotor_g = np.zeros_like(base.M)
    nr = base.dofs.n_rotor
    rotor_g[:nr, :nr] = rotor.G
    A0 = base.K[0].astype(complex)
    A1 = 1j * base.C[0]
    A2 = 1j * rotor_g - base.M
    n = F0.size
    eye = np.eye(n)
    L0 = np.block([[A0, np.zeros((n, n))], [np.zeros((n, n)), eye]])
    L1 = np.block([[A1, A2], [-eye, np.zeros((n, n))]])
    w = speeds
    try:
        T = np.linalg.solve(L1, L0)
        rhs = np.linalg.solve(L1, np.concatenate([F0, np.zeros(n)]))
        mu, W = np.linalg.eig(T)
        g = np.linalg.solve(W, rhs)
        with np.errstate(divide="ignore", invalid="ignore"):
            Q = (w**2)[:, None] * ((g / (mu + w[:, None])) @ W[:n].T)
        Q[w == 0] = 0.0
        # residual of every speed in the original equation: three (n, n) @ (n, S) products
        R = (Q @ A0.T + w[:, None] * (Q @ A1.T) + (w**2)[:, None] * (Q @ A2.T)
             - (w**2)[:, None] * F0)
        scale = (np.linalg.norm(A0, 2) + w * np.linalg.norm(A1, 2) + w**2 * np.linalg.norm(A2, 2)
                 ) * np.linalg.norm(Q, axis=1) + (w**2) * np.linalg.norm(F0)
        bad = ~(np.linalg.norm(R, axis=1) <= RESIDUAL_RTOL * scale)
    except np.linalg.LinAlgError:
        Q, bad = np.zeros((w.size, n), dtype=complex), np.ones(w.size, dtype=bool)
    if np.any(bad):
        sysm = linear_systems(model, w[bad], rotor=rotor)
        Q[bad] = _solve_direct(sysm, w[bad], F0)
    return Q


def _orbit_vars(prefix: str, dims: tuple[str, str], resp: np.ndarray) -> dict:
    smaj, smin, incl, rf, rb = orbit_ellipse(resp[..., 0], resp[..., 1])
    whirl = np.where(rf >= rb, FORWARD, BACKWARD)
    return {
        f"{prefix}response": (dims + ("direction",), resp, {
            "units": "m", "long_name": "complex amplitude: x(t) = Re(X e^{i Omega t})"}),
        f"{prefix}amplitude_m": (dims + ("direction",), np.abs(resp), {"units": "m"}),
        f"{prefix}phase_deg": (dims + ("direction",), np.degrees(np.angle(resp)),
                               {"units": "deg", "long_name": "x(t) = |X| cos(Omega t + phase)"}),
        f"{prefix}semi_major_m": (dims, smaj, {"units": "m"}),
        f"{prefix}semi_minor_m": (dims, smin, {"units": "m"}),
        f"{prefix}inclination_rad": (dims, incl, {"units": "rad",
                                     "long_name": "major axis angle from +x towards +y"}),
        f"{prefix}whirl": (dims, whirl, {"units": "1", "long_name": "forward | backward orbit"}),
    }
