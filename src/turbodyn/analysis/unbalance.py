"""Steady-state synchronous response to unbalance.

An unbalance m e at a disk with phase delta, on a rotor spinning counter-clockwise about +z at
Omega, exerts the rotating force

    F_x = m e Omega^2 cos(Omega t + delta) = Re(m e Omega^2 e^{i delta} e^{i Omega t}),
    F_y = m e Omega^2 sin(Omega t + delta) = Re(-i m e Omega^2 e^{i delta} e^{i Omega t}).

With q(t) = Re(Q e^{i Omega t}) the response amplitudes solve

    (K(Omega) - Omega^2 M + i Omega C(Omega)) Q = F,   C = C_bearings + Omega G,

one complex linear system per speed, all solved in one batched `numpy.linalg.solve` call. The x
and y amplitudes of a node are independent complex numbers (the bearings may be anisotropic or
cross-coupled), so each node traces an ellipse (`whirl.orbit_ellipse`). Phases follow
x(t) = |X| cos(Omega t + phase).
"""
from __future__ import annotations

from typing import Sequence

import numpy as np
import xarray as xr

from ..errors import AnalysisInputError
from ..fe.assemble import DOFS_PER_NODE
from ..model.components import Model, Unbalance
from .modal import (DIRECTIONS, RPM_PER_RAD_S, _base_attrs, check_film_speeds, check_speeds,
                    linear_systems, translation_indices)
from .whirl import orbit_ellipse, sense_to_label, whirl_sense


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
    unb = tuple(model.unbalances if unbalances is None else unbalances)
    if not unb:
        raise AnalysisInputError(f"unbalances: model {model.name!r} has no unbalance and none "
                                 f"was given")
    loads = _unbalance_nodes(model, unb)
    check_film_speeds(model, speeds, "speeds_rad_s")
    sysm = linear_systems(model, speeds)
    n = sysm.dofs.n_dof
    F = np.zeros((speeds.size, n), dtype=complex)
    w2 = speeds**2
    for node, me in loads:
        i = DOFS_PER_NODE * (node - 1)
        F[:, i] += me * w2
        F[:, i + 1] += -1j * me * w2
    Z = sysm.K - w2[:, None, None] * sysm.M + 1j * speeds[:, None, None] * sysm.C
    Q = np.linalg.solve(Z, F[..., None])[..., 0]  # (S, n)
    nodes_i, rings_i = translation_indices(sysm.dofs)
    resp = Q[:, nodes_i]  # (S, N, 2)
    ds = xr.Dataset(coords={
        "speed": ("speed", speeds, {"units": "rad/s", "long_name": "rotor speed"}),
        "speed_rpm": ("speed", speeds * RPM_PER_RAD_S, {"units": "rpm"}),
        "node": ("node", np.arange(1, model.n_nodes + 1), {"units": "1"}),
        "direction": ("direction", list(DIRECTIONS)),
        "z_m": ("node", model.node_positions_m, {"units": "m"}),
    }, attrs=_base_attrs(model, "unbalance") | {
        "unbalances": "; ".join(f"{u.name}: {u.magnitude_kg_m:.6g} kg m at {np.degrees(u.phase_rad):.6g}"
                                f" deg on disk {u.disk} (node {model.disk(u.disk).node})"
                                for u in unb),
        "phase_convention": "x(t) = |X| cos(Omega t + phase); rotor spins counter-clockwise "
                            "about +z",
    })
    _add_orbits(ds, "", ("speed", "node"), resp)
    if sysm.dofs.ring_names:
        ds = ds.assign_coords(ring=("ring", list(sysm.dofs.ring_names)))
        _add_orbits(ds, "ring_", ("speed", "ring"), Q[:, rings_i])
    return ds


def _add_orbits(ds: xr.Dataset, prefix: str, dims: tuple[str, str], resp: np.ndarray) -> None:
    smaj, smin, incl, _, _ = orbit_ellipse(resp[..., 0], resp[..., 1])
    ds[f"{prefix}response"] = (dims + ("direction",), resp, {
        "units": "m", "long_name": "complex amplitude: x(t) = Re(X e^{i Omega t})"})
    ds[f"{prefix}amplitude_m"] = (dims + ("direction",), np.abs(resp), {"units": "m"})
    ds[f"{prefix}phase_deg"] = (dims + ("direction",), np.degrees(np.angle(resp)),
                                {"units": "deg", "long_name": "x(t) = |X| cos(Omega t + phase)"})
    ds[f"{prefix}semi_major_m"] = (dims, smaj, {"units": "m"})
    ds[f"{prefix}semi_minor_m"] = (dims, smin, {"units": "m"})
    ds[f"{prefix}inclination_rad"] = (dims, incl, {"units": "rad",
                                      "long_name": "major axis angle from +x towards +y"})
    ds[f"{prefix}whirl"] = (dims, sense_to_label(whirl_sense(resp[..., 0], resp[..., 1])),
                            {"units": "1", "long_name": "forward | backward orbit"})
