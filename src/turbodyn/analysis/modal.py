"""Complex modal analysis of the linear(ised) rotor-bearing system at one speed.

The second-order system M q'' + C q' + K q = 0 (C = C_bearings + Omega G) is solved in its
first-order form

    d/dt [q, q'] = A [q, q'],   A = [[0, I], [-M^-1 K, -M^-1 C]],

whose eigenvalues lambda = Re + i Im come in complex-conjugate pairs for the oscillating modes.
One of each pair is kept (Im > 1e-7 |lambda|), sorted by the damped frequency Im / 2 pi. Real
eigenvalues (overdamped motions, e.g. the stiff, strongly damped ring modes of floating-ring
bearings) are not modes: `modes` reports them in a separate variable
`overdamped_eigenvalue_1_s`, and `campbell` leaves them out of the tracked branches (they do
count for the stability of the system).

Zero eigenvalues (|lambda| <= ZERO_RTOL max|lambda|, at most ZERO_ATOL_1_S: rounding noise
around 0) are rigid-body
motions, present when nothing holds the system statically: e.g. semi-floating rings, whose
outer squeeze films have damping but no stiffness, let the rotor and rings float as a rigid
body (2 translations, 2 tilts: 4 zero eigenvalues). They are neither modes nor overdamped
motions; `modes` counts them (attribute `n_rigid_body_eigenvalues`), `campbell` per speed, and
they count as marginally stable.

The module also holds the batched eigen solve used by `campbell` (`eigen_stack`, on the stacked
system matrices of `turbodyn.analysis.linear_system.linear_systems`; the per-speed problems are
spread over threads by `turbodyn.analysis.threads.batched`) and the input checks and mode
classification shared by the linear analyses.
"""
from __future__ import annotations

import logging
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from .._args import as_int
from ..errors import AnalysisInputError
from ..fe.assemble import DOFS_PER_NODE, DofMap
from ..model.components import Model
from ..units import RPM_PER_RAD_S
from .linear_system import linear_systems, needs_film_coefficients
from .threads import batched
from .whirl import mode_whirl_sense, orbit_ellipse, sense_to_label, whirl_sense

if TYPE_CHECKING:  # xarray (with pandas) takes 0.3-0.6 s to import: only where a dataset is built
    import xarray as xr

log = logging.getLogger(__name__)

DIRECTIONS = ("x", "y")
ROTATIONS = ("alpha", "beta")
#: an eigenvalue counts as unstable when Re > STABILITY_RTOL |lambda| (undamped noise is ~1e-13)
STABILITY_RTOL = 1e-8
#: |Re(lambda)| below this fraction of |lambda| is rounding noise: zero damping
ROUNDING_RTOL = 1e-10
#: eigenvalues with |Im| <= OSCILLATION_RTOL |lambda| are real (overdamped): LAPACK returns a
#: double real root as a conjugate pair with Im ~ 1e-15 |lambda|
OSCILLATION_RTOL = 1e-7
#: eigenvalues with |lambda| <= min(ZERO_RTOL max|lambda|, ZERO_ATOL_1_S) are zero (rigid-body
#: motions; their rounding noise is ~1e-15 max|lambda| and may come as a complex pair). The
#: absolute cap keeps the genuine low modes of very stiff (graded) models, whose max|lambda|
#: can be 1e12 1/s and more, out of it: no rotor mode has a period of hours.
ZERO_RTOL = 1e-10
ZERO_ATOL_1_S = 1e-3


def rigid_body(lam: np.ndarray) -> np.ndarray:
    """True for the zero (rigid-body) eigenvalues; the last axis holds a whole spectrum."""
    a = np.abs(lam)
    tol = np.minimum(ZERO_RTOL * np.max(a, axis=-1, keepdims=True), ZERO_ATOL_1_S)
    return a <= tol


def oscillating(lam: np.ndarray) -> np.ndarray:
    """True for the oscillating member (Im > 0) of each complex-conjugate pair (last axis: a
    whole spectrum; zero eigenvalues excluded)."""
    return (lam.imag > OSCILLATION_RTOL * np.abs(lam)) & ~rigid_body(lam)


def overdamped(lam: np.ndarray) -> np.ndarray:
    """True for the real (overdamped) eigenvalues, numerically split double roots included
    (last axis: a whole spectrum; zero eigenvalues excluded)."""
    return (np.abs(lam.imag) <= OSCILLATION_RTOL * np.abs(lam)) & ~rigid_body(lam)


# --------------------------------------------------------------------------- input checks
def check_speeds(speeds, name: str = "speeds_rad_s", *, increasing: bool = False) -> np.ndarray:
    """Validate rotor speeds [rad/s]: a non-empty 1-D array of finite values >= 0."""
    try:
        s = np.atleast_1d(np.asarray(speeds, dtype=float))
    except (TypeError, ValueError):
        raise AnalysisInputError(f"{name}: must be numbers in rad/s (got {speeds!r})") from None
    if s.ndim != 1 or s.size == 0:
        raise AnalysisInputError(f"{name}: must be a non-empty 1-D sequence of speeds in rad/s "
                                 f"(got shape {s.shape})")
    bad = ~np.isfinite(s) | (s < 0)
    if np.any(bad):
        raise AnalysisInputError(f"{name}: speeds must be finite and >= 0 rad/s "
                                 f"(got {float(s[bad][0])!r})")
    if increasing and s.size > 1 and np.any(np.diff(s) <= 0):
        i = int(np.argmax(np.diff(s) <= 0))
        raise AnalysisInputError(f"{name}: speeds must be strictly increasing "
                                 f"(got {float(s[i])!r} then {float(s[i + 1])!r})")
    return s


def check_speed(speed, name: str = "speed_rad_s") -> float:
    """Validate one rotor speed [rad/s]."""
    if np.ndim(speed) != 0:
        raise AnalysisInputError(f"{name}: must be one speed in rad/s (got {speed!r})")
    return float(check_speeds([speed], name)[0])


def check_n_modes(n_modes, name: str = "n_modes") -> int:
    """Validate a mode count: an integer >= 1."""
    return as_int(n_modes, name)


def check_film_speeds(model: Model, speeds: np.ndarray, name: str) -> None:
    """Film bearings carry no load at standstill: their linearisation needs speed > 0."""
    if needs_film_coefficients(model) and np.any(speeds <= 0):
        raise AnalysisInputError(
            f"{name}: model {model.name!r} has film bearings, which need a rotor speed > 0 "
            f"rad/s to be linearised (got {float(np.min(speeds))!r})")


# --------------------------------------------------------------------------- eigen solve
def translation_indices(dofs: DofMap) -> tuple[np.ndarray, np.ndarray]:
    """Global indices of (x, y) of every node, shape (N, 2), and of every ring, shape (R, 2)."""
    nodes = DOFS_PER_NODE * np.arange(dofs.n_nodes)[:, None] + np.array([0, 1])
    rings = dofs.n_rotor + 2 * np.arange(len(dofs.ring_names))[:, None] + np.array([0, 1])
    return nodes, rings.reshape(-1, 2)


def eigen_stack(M: np.ndarray, C: np.ndarray, K: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues (S, 2n) and displacement parts of the eigenvectors (S, n, 2n).

    Batched `numpy.linalg.eig` of the first-order matrices A (one LAPACK call per speed, no
    Python loop; chunks of speeds on several threads, `batched`).
    """
    n = M.shape[0]
    C = np.asarray(C).reshape(-1, n, n)
    K = np.asarray(K).reshape(-1, n, n)
    minv = np.linalg.inv(M)
    A = np.zeros((K.shape[0], 2 * n, 2 * n))
    A[:, :n, n:] = np.eye(n)
    np.matmul(-minv, K, out=A[:, n:, :n])
    np.matmul(-minv, C, out=A[:, n:, n:])
    lam, vec = batched(_eig_displacements, A)
    return lam, vec


def _eig_displacements(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    lam, vec = np.linalg.eig(A)
    return lam, np.ascontiguousarray(vec[:, :A.shape[-1] // 2, :])


def select_modes(lam: np.ndarray, vec: np.ndarray, count: int
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The `count` oscillating modes (`oscillating`) of lowest damped frequency at every speed.

    Returns eigenvalues (S, count), shapes (S, n, count) and a validity mask (S, count): a
    speed with fewer oscillating modes than `count` pads with NaN eigenvalues and zero shapes.
    """
    key = np.where(oscillating(lam), lam.imag, np.inf)
    order = np.argsort(key, axis=-1, kind="stable")[:, :count]
    valid = np.isfinite(np.take_along_axis(key, order, axis=-1))
    lam_s = np.where(valid, np.take_along_axis(lam, order, axis=-1), complex(np.nan, np.nan))
    vec_s = np.take_along_axis(vec, order[:, None, :], axis=-1)
    vec_s = np.where(valid[:, None, :], vec_s, 0.0)
    return lam_s, vec_s, valid


def normalise_shapes(vec: np.ndarray, trans: np.ndarray) -> np.ndarray:
    """Scale each shape (axis -2) so its largest translation is 1 with phase 0 (axis -1 = modes)."""
    t = vec[..., trans, :]
    i = np.argmax(np.abs(t), axis=-2)
    ref = np.take_along_axis(t, i[..., None, :], axis=-2)
    ref = np.where(np.abs(ref) > 0, ref, 1.0)
    return vec / ref


def stable_mask(lam: np.ndarray) -> np.ndarray:
    """True where Re(lambda) <= STABILITY_RTOL |lambda| (marginal = undamped counts as stable)."""
    return lam.real <= STABILITY_RTOL * np.abs(lam)


def modal_quantities(lam: np.ndarray) -> dict[str, np.ndarray]:
    """frequency_hz, natural_frequency_hz, damping_ratio, log_decrement of eigenvalues.

    Real parts below ROUNDING_RTOL |lambda| (the rounding noise of an undamped system, ~1e-13)
    count as zero damping; the eigenvalue itself is reported unchanged.
    """
    with np.errstate(invalid="ignore", divide="ignore"):
        a = np.abs(lam)
        re = np.where(np.abs(lam.real) <= ROUNDING_RTOL * a, 0.0, lam.real)
        return {
            "frequency_hz": lam.imag / (2 * np.pi),
            "natural_frequency_hz": a / (2 * np.pi),
            "damping_ratio": -re / a,
            "log_decrement": -2 * np.pi * re / lam.imag,
        }


# --------------------------------------------------------------------------- modes
def modes(model: Model, speed_rad_s: float, n_modes: int | None = None) -> xr.Dataset:
    """Complex modes of the rotor-bearing system at one rotor speed.

    Parameters
    ----------
    model : Model
    speed_rad_s : float
        Rotor speed [rad/s], >= 0 (> 0 for models with film bearings).
    n_modes : int, optional
        Keep the lowest `n_modes` modes by damped frequency (all oscillating modes if None).

    Returns
    -------
    xarray.Dataset
        Dims mode, node, direction (x, y), rotation (alpha, beta) [, ring, overdamped]; see
        docs/datasets.md. Shapes are normalised so that the largest translation of each mode
        (over nodes and rings) is 1 with phase 0.
    """
    return _modes_dataset(model, _solve_modes(model, speed_rad_s, n_modes))


#: the per-mode variables of `mode_table` (and of the `modes` dataset)
MODE_TABLE_KEYS = ("mode", "frequency_hz", "natural_frequency_hz", "damping_ratio",
                   "log_decrement", "stable", "whirl", "eigenvalue_real_1_s",
                   "eigenvalue_imag_rad_s")


def mode_table(model: Model, speed_rad_s: float, n_modes: int | None = None
               ) -> dict[str, np.ndarray]:
    """The per-mode results of `modes` as plain numpy arrays, without building a dataset
    (no xarray import: for quick tables, e.g. ``turbodyn modes --json``).

    Returns
    -------
    dict
        `MODE_TABLE_KEYS` (one value per mode, modes numbered and sorted as `modes` does), plus
        ``overdamped_eigenvalue_1_s``, ``speed_rad_s``, ``speed_rpm``, ``model_name`` and
        ``n_rigid_body_eigenvalues``.
    """
    sol = _solve_modes(model, speed_rad_s, n_modes)
    fields = _mode_fields(sol)
    out = {k: fields[k] for k in MODE_TABLE_KEYS}
    out["overdamped_eigenvalue_1_s"] = sol.overdamped
    out.update(speed_rad_s=sol.speed, speed_rpm=sol.speed * RPM_PER_RAD_S,
               model_name=model.name, n_rigid_body_eigenvalues=sol.n_rigid)
    return out


class _ModeSolution(NamedTuple):
    """The selected eigenpairs of one speed (what `modes` and `mode_table` share)."""

    dofs: DofMap
    speed: float
    lam: np.ndarray  # (m,) selected eigenvalues
    vec: np.ndarray  # (n, m) their displacement vectors
    overdamped: np.ndarray  # sorted real eigenvalues
    n_rigid: int  # count of zero eigenvalues


def _solve_modes(model: Model, speed_rad_s: float, n_modes: int | None) -> _ModeSolution:
    speed = check_speed(speed_rad_s)
    if n_modes is not None:
        n_modes = check_n_modes(n_modes)
    check_film_speeds(model, np.array([speed]), "speed_rad_s")
    sysm = linear_systems(model, [speed])
    lam, vec = eigen_stack(sysm.M, sysm.C, sysm.K)
    lam, vec = lam[0], vec[0]
    osc = oscillating(lam)
    real_roots = np.sort(lam.real[overdamped(lam)])
    n_osc = int(np.count_nonzero(osc))
    count = n_osc if n_modes is None else min(n_modes, n_osc)
    if n_modes is not None and n_modes > n_osc:
        log.warning("n_modes=%d requested but the system has %d oscillating modes", n_modes, n_osc)
    lam_s, vec_s, _ = select_modes(lam[None], vec[None], count)
    return _ModeSolution(sysm.dofs, speed, lam_s[0], vec_s[0], real_roots,
                         int(np.count_nonzero(rigid_body(lam))))


def _mode_fields(sol: _ModeSolution) -> dict[str, np.ndarray]:
    """Normalised shapes, orbits, whirl and modal quantities of the selected modes."""
    nodes_i, rings_i = translation_indices(sol.dofs)
    trans = np.concatenate([nodes_i.ravel(), rings_i.ravel()])
    vec = normalise_shapes(sol.vec, trans)  # (n, m)
    shape = np.moveaxis(vec[nodes_i], -1, 0)  # (m, N, 2)
    ring = np.moveaxis(vec[rings_i], -1, 0)  # (m, R, 2)
    allx = np.concatenate([shape[..., 0], ring[..., 0]], axis=-1)
    ally = np.concatenate([shape[..., 1], ring[..., 1]], axis=-1)
    lam = sol.lam
    return modal_quantities(lam) | {
        "mode": np.arange(1, lam.size + 1), "stable": stable_mask(lam),
        "whirl": sense_to_label(mode_whirl_sense(allx, ally)),
        "eigenvalue_real_1_s": lam.real, "eigenvalue_imag_rad_s": lam.imag,
        "shape": shape, "rotation_shape": np.moveaxis(vec[nodes_i + 2], -1, 0), "ring": ring}


def _modes_dataset(model: Model, sol: _ModeSolution) -> xr.Dataset:
    import xarray as xr

    dofs, speed = sol.dofs, sol.speed
    q = _mode_fields(sol)
    shape, rot, ring = q["shape"], q["rotation_shape"], q["ring"]
    smaj, smin, incl, _, _ = orbit_ellipse(shape[..., 0], shape[..., 1])
    ds = xr.Dataset(
        {
            "frequency_hz": ("mode", q["frequency_hz"], {"units": "Hz",
                             "long_name": "damped natural frequency Im(lambda)/2pi"}),
            "natural_frequency_hz": ("mode", q["natural_frequency_hz"], {"units": "Hz",
                                     "long_name": "undamped natural frequency |lambda|/2pi"}),
            "damping_ratio": ("mode", q["damping_ratio"], {"units": "1",
                              "long_name": "-Re(lambda)/|lambda|"}),
            "log_decrement": ("mode", q["log_decrement"], {"units": "1",
                              "long_name": "-2 pi Re(lambda)/Im(lambda)"}),
            "stable": ("mode", q["stable"], {"units": "1",
                       "long_name": f"Re(lambda) <= {STABILITY_RTOL:g} |lambda|"}),
            "whirl": ("mode", q["whirl"], {"units": "1",
                      "long_name": "forward | backward | mixed (nodes disagree)"}),
            "eigenvalue_real_1_s": ("mode", q["eigenvalue_real_1_s"], {"units": "1/s"}),
            "eigenvalue_imag_rad_s": ("mode", q["eigenvalue_imag_rad_s"], {"units": "rad/s"}),
            "shape": (("mode", "node", "direction"), shape, {"units": "1",
                      "long_name": "complex mode shape, translations (normalised)"}),
            "rotation_shape": (("mode", "node", "rotation"), rot, {"units": "1/m",
                               "long_name": "complex mode shape, rotations per unit translation"}),
            "semi_major": (("mode", "node"), smaj, {"units": "1",
                           "long_name": "orbit semi-major axis (normalised)"}),
            "semi_minor": (("mode", "node"), smin, {"units": "1",
                           "long_name": "orbit semi-minor axis (normalised)"}),
            "inclination_rad": (("mode", "node"), incl, {"units": "rad",
                                "long_name": "major axis angle from +x towards +y"}),
            "node_whirl": (("mode", "node"),
                           sense_to_label(whirl_sense(shape[..., 0], shape[..., 1])),
                           {"units": "1", "long_name": "forward | backward orbit of each node"}),
            "overdamped_eigenvalue_1_s": ("overdamped", sol.overdamped, {"units": "1/s",
                                          "long_name": "real eigenvalues (overdamped motions)"}),
        },
        coords={
            "mode": ("mode", q["mode"], {"units": "1"}),
            "node": ("node", np.arange(1, dofs.n_nodes + 1), {"units": "1"}),
            "direction": ("direction", list(DIRECTIONS)),
            "rotation": ("rotation", list(ROTATIONS)),
            "z_m": ("node", model.node_positions_m, {"units": "m"}),
            "node_name": ("node", node_names(model),
                          {"long_name": "disks, point masses and bearings at the node"}),
        },
        attrs=_base_attrs(model, "modes") | {"speed_rad_s": speed,
                                              "speed_rpm": speed * RPM_PER_RAD_S},
    )
    if dofs.ring_names:
        rsmaj, rsmin, rincl, _, _ = orbit_ellipse(ring[..., 0], ring[..., 1])
        ds = ds.assign_coords(ring=("ring", list(dofs.ring_names)),
                              ring_node=("ring", [model.bearing(r).node for r in dofs.ring_names],
                                         {"long_name": "rotor node of the ring's bearing"}))
        ds["ring_shape"] = (("mode", "ring", "direction"), ring,
                            {"units": "1", "long_name": "complex ring translations (normalised)"})
        ds["ring_semi_major"] = (("mode", "ring"), rsmaj, {"units": "1"})
        ds["ring_semi_minor"] = (("mode", "ring"), rsmin, {"units": "1"})
        ds["ring_whirl"] = (("mode", "ring"),
                            sense_to_label(whirl_sense(ring[..., 0], ring[..., 1])), {"units": "1"})
    ds.attrs["n_rigid_body_eigenvalues"] = sol.n_rigid
    return ds


def node_names(model: Model) -> list[str]:
    """Per rotor node the names of the disks, point masses and bearings there, joined by ', '
    ('' where there is none): e.g. 'compressor', 'FRB1'."""
    names = [[] for _ in range(model.n_nodes)]
    for part in (*model.disks, *model.point_masses, *model.bearings):
        names[part.node - 1].append(part.name)
    return [", ".join(n) for n in names]


def _base_attrs(model: Model, analysis: str) -> dict:
    return {"analysis": analysis, "model_name": model.name,
            "model_description": model.description}
