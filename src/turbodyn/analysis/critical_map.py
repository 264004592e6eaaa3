"""Undamped critical speed map: synchronous critical speeds against an isotropic support stiffness.

Derivation
----------
Every bearing is replaced by an isotropic spring k (x and y) at its journal node; damping and
rings are left out. With M q'' + Omega G q' + K q = 0 and q = phi e^{i w t}, the eigenvalue
condition is (K - w^2 M + i w Omega G) phi = 0. A synchronous critical speed is a speed Omega at
which a mode whirls at w = Omega (in either sense: the whirl direction is carried by phi):

    K phi = Omega^2 (M - i G) phi.

K is real symmetric and M - i G Hermitian (G is skew), so this is a Hermitian problem.
For the axisymmetric rotor on isotropic supports, the circular forward subspace
(Y = -i X, alpha = i beta at every node: x + i y turns counter-clockwise) and backward subspace
(Y = i X, alpha = -i beta) are invariant under K, M and G. Projecting onto each with
P (4N x 2N) gives two Hermitian problems of half size,

    (P^H (M - i G) P) v = mu (P^H K P) v,   mu = 1 / Omega^2,

solved with `scipy.linalg.eigh` (P^H K P is positive definite once the rotor is supported).
Each mu > 0 gives a critical speed Omega = mu^-1/2 of that whirl sense; mu <= 0 means the mode's
frequency never meets the 1X line (e.g. the forward conical mode of a disk with Ip > Id, whose
effective inertia Id - Ip is negative). The split also removes the forward/backward degeneracy
of a non-gyroscopic rotor.
"""
from __future__ import annotations

import numpy as np
import xarray as xr
from scipy.linalg import eigh

from ..errors import AnalysisInputError
from ..fe.assemble import DOFS_PER_NODE, assemble_rotor
from ..model.components import Model
from ..model.limits import MAX_COEFFICIENT
from ..units import RPM_PER_RAD_S
from .modal import _base_attrs, check_n_modes

WHIRLS = ("forward", "backward")


def whirl_projection(n_nodes: int, sense: int) -> np.ndarray:
    """P (4N, 2N) onto circular whirl of the given sense (+1 forward, -1 backward).

    Columns per node: (a, b) with x = a, y = -sense i a, alpha = sense i b, beta = b.
    """
    P = np.zeros((DOFS_PER_NODE * n_nodes, 2 * n_nodes), dtype=complex)
    r = DOFS_PER_NODE * np.arange(n_nodes)
    c = 2 * np.arange(n_nodes)
    P[r, c] = 1.0
    P[r + 1, c] = -1j * sense
    P[r + 2, c + 1] = 1j * sense
    P[r + 3, c + 1] = 1.0
    return P / np.sqrt(2.0)


def critical_speed_map(model: Model, stiffness_n_m=None, n_modes: int = 4) -> xr.Dataset:
    """Undamped synchronous critical speeds against an isotropic bearing stiffness.

    Parameters
    ----------
    model : Model
        Its bearing nodes get the stiffness; bearing types and damping are ignored.
    stiffness_n_m : array_like, optional
        Support stiffnesses [N/m], > 0; default ``np.logspace(5, 9, 41)``.
    n_modes : int
        Critical speeds kept per whirl sense (and in the combined list).

    Returns
    -------
    xarray.Dataset
        Dims stiffness, mode; forward_/backward_critical_speed_rpm and the combined
        critical_speed_rpm with its whirl; NaN where fewer criticals exist.
    """
    if stiffness_n_m is None:
        stiffness_n_m = np.logspace(5, 9, 41)
    try:
        ks = np.atleast_1d(np.asarray(stiffness_n_m, dtype=float))
    except (TypeError, ValueError):
        raise AnalysisInputError(f"stiffness_n_m: must be numbers in N/m "
                                 f"(got {stiffness_n_m!r})") from None
    if ks.ndim != 1 or ks.size == 0 or np.any(~np.isfinite(ks) | (ks <= 0)
                                               | (ks > MAX_COEFFICIENT)):
        raise AnalysisInputError(f"stiffness_n_m: must be a non-empty 1-D sequence of finite "
                                 f"stiffnesses > 0 and <= {MAX_COEFFICIENT:g} N/m (the limit "
                                 f"of linear bearing coefficients; got {stiffness_n_m!r})")
    n_modes = check_n_modes(n_modes)
    nodes = sorted({b.node for b in model.bearings})
    if len(nodes) < 2:
        raise AnalysisInputError(
            f"model {model.name!r}: a critical speed map needs bearings at two or more distinct "
            f"nodes to support the rotor (got bearing nodes {nodes})")
    rotor = assemble_rotor(model)
    n = model.n_nodes
    sel = np.zeros(DOFS_PER_NODE * n)
    for node in nodes:
        sel[DOFS_PER_NODE * (node - 1):DOFS_PER_NODE * (node - 1) + 2] = 1.0
    n_dof = DOFS_PER_NODE * n // 2     # the dimension of each whirl sense's subspace
    if n_modes > n_dof:
        raise AnalysisInputError(f"n_modes: got {n_modes}, must be <= {n_dof}, the modes of one "
                                 f"whirl sense of model {model.name!r} ({n} nodes)")
    out = {}
    for sense, name in ((1, "forward"), (-1, "backward")):
        P = whirl_projection(n, sense)
        B = P.conj().T @ (rotor.M - 1j * rotor.G) @ P
        B = 0.5 * (B + B.conj().T)
        K0 = (P.conj().T @ rotor.K @ P)
        Ks = (P.conj().T * sel) @ P  # unit support stiffness in the subspace
        res = np.full((ks.size, n_modes), np.nan)
        for i, k in enumerate(ks):  # one small Hermitian eigenproblem per stiffness
            Kk = K0 + k * Ks
            mu = eigh(B, 0.5 * (Kk + Kk.conj().T), eigvals_only=True)
            mu = np.sort(mu[mu > 0])[::-1]
            w = 1.0 / np.sqrt(mu[:n_modes])
            res[i, :w.size] = w
        out[name] = res
    both = np.concatenate([out["forward"], out["backward"]], axis=1)
    labels = np.array(["forward"] * n_modes + ["backward"] * n_modes)
    order = np.argsort(np.where(np.isnan(both), np.inf, both), axis=1, kind="stable")[:, :n_modes]
    comb = np.take_along_axis(both, order, axis=1)
    whirl = np.where(np.isnan(comb), "", labels[order])
    return xr.Dataset(
        {
            "critical_speed_rpm": (("stiffness", "mode"), comb * RPM_PER_RAD_S, {
                "units": "rpm", "long_name": "lowest synchronous critical speeds, both senses"}),
            "whirl": (("stiffness", "mode"), whirl, {"units": "1"}),
            "forward_critical_speed_rpm": (("stiffness", "mode"), out["forward"] * RPM_PER_RAD_S,
                                           {"units": "rpm"}),
            "backward_critical_speed_rpm": (("stiffness", "mode"),
                                            out["backward"] * RPM_PER_RAD_S, {"units": "rpm"}),
        },
        coords={
            "stiffness": ("stiffness", ks, {"units": "N/m",
                          "long_name": "isotropic support stiffness at every bearing node"}),
            "mode": ("mode", np.arange(1, n_modes + 1), {"units": "1"}),
        },
        attrs=_base_attrs(model, "critical_map") | {
            "bearing_nodes": np.asarray(nodes),
            "method": "K phi = Omega^2 (M - iG) phi on the forward / backward circular subspaces",
        },
    )
