"""Campbell diagram: modes against rotor speed, tracked by shape; critical speeds; stability onset.

Method
------
1. The rotor is assembled once; the system matrices at all speeds are stacked
   (`linear_system.linear_systems`; film bearings through `bearing_coefficients_sweep`) and all
   eigenproblems are solved in one batched `numpy.linalg.eig` call.
2. Tracking: at each speed the lowest ``2 n_modes + 2`` oscillating modes are candidates. The
   branches start as the candidates at the first speed and are continued from speed to speed by
   shape: the mass-weighted modal assurance criterion
   MAC(a, b) = |a^H M b|^2 / ((a^H M a)(b^H M b)) of the complex displacement shapes (all DOFs:
   translations, rotations and rings, made commensurate by the mass matrix) between the
   branch's shape at the previous speed and every candidate, assigned one-to-one with the
   Hungarian method (`scipy.optimize.linear_sum_assignment`, cost 1 - MAC plus a small
   frequency-difference tie-breaker). Crossing modes therefore keep their identity, and forward
   and backward partners (MAC = 0 between them for an axisymmetric rotor) are never swapped.
   Branches are born and die: a candidate that matches no branch for a cost below BIRTH_COST
   (MAC above about 0.25) starts a new branch (an overdamped pair turning into an oscillating
   mode as the speed rises, common with floating-ring films, or a mode entering the candidate
   window); a branch that no candidate matches does not exist at that speed (NaN) and is
   continued again if a later candidate matches its last shape. Degenerate modes (eigenvalues
   equal within DEGENERATE_RTOL |lambda|, e.g. the x and y modes of an isotropic rotor at rest)
   are compared through their common subspace, as their shapes are an arbitrary basis of it.
   Reported are the branches that are among the ``n_modes`` lowest oscillating modes at one
   speed of the sweep or more (each over its whole life), in order of birth (branches present
   at the first speed first, in frequency order): at every speed the ``n_modes`` lowest modes
   lie on reported branches, and there can be more than ``n_modes`` branches.
3. Critical speeds: for every branch and harmonic h, sign changes of Im(lambda) - h Omega on the
   grid, located by linear interpolation and refined (`refine=True`) by the Illinois method
   (modified regula falsi; Dowell & Jarratt 1971): at each
   trial speed the system is rebuilt and the branch's eigenpair is continued from the nearer grid
   speed by Newton's method on (A - lambda I) x = 0 (no full eigen decomposition, no mode swap).
4. Instability onset: the lowest grid speed at which any eigenvalue (ALL of them, not only the
   tracked ones; real ones included) has Re > STABILITY_RTOL |lambda| brackets the onset; the
   eigenvalue that is unstable there is followed back by Newton continuation (the system rebuilt
   at every trial speed) and the speed where its real part crosses zero is located by Brent's
   method (bisection safeguarded).
"""
from __future__ import annotations

import logging

import numpy as np
import xarray as xr
from scipy.linalg import matrix_balance
from scipy.optimize import brentq, linear_sum_assignment

from ..errors import AnalysisInputError
from ..fe.assemble import RotorMatrices, assemble_rotor
from ..model.components import Model
from ..units import RPM_PER_RAD_S
from .linear_system import linear_systems
from .modal import (STABILITY_RTOL, _base_attrs, check_film_speeds, check_n_modes, check_speeds,
                    eigen_stack, modal_quantities, oscillating, rigid_body, select_modes,
                    stable_mask, translation_indices)
from .whirl import mode_whirl_sense, sense_to_label

log = logging.getLogger(__name__)

#: weight of the relative frequency difference added to 1 - MAC in the assignment cost
FREQUENCY_TIE_BREAK = 1e-2
#: cost, in the assignment, of starting a new branch: a candidate continues a branch only if
#: 1 - MAC (+ tie-breaker) is below it, i.e. MAC above about 0.25
BIRTH_COST = 0.75
#: candidates whose eigenvalues differ by less than this fraction of |lambda| are degenerate
#: (e.g. the x and y modes of an isotropic rotor without gyroscopic coupling): their shapes are
#: an arbitrary basis of a common subspace, and are compared as that subspace
DEGENERATE_RTOL = 1e-6


def check_harmonics(harmonics) -> tuple[float, ...]:
    """Validate the engine-order lines: positive finite numbers."""
    try:
        h = tuple(float(x) for x in np.atleast_1d(harmonics))
    except (TypeError, ValueError):
        raise AnalysisInputError(
            f"harmonics: must be positive numbers (got {harmonics!r})") from None
    if not h or any(not np.isfinite(x) or x <= 0 for x in h):
        raise AnalysisInputError(f"harmonics: must be positive numbers (got {harmonics!r})")
    return h


def _mass_unit(shapes: np.ndarray, M: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Shapes (axis -2 = DOFs) scaled to unit mass norm, and M times them."""
    ms = M @ shapes
    nrm = np.sqrt(np.maximum(np.real(np.sum(np.conj(shapes) * ms, axis=-2, keepdims=True)), 0.0))
    nrm = np.where(nrm > 0, nrm, 1.0)
    return shapes / nrm, ms / nrm


class _Solver:
    """Eigen solutions at single speeds for the refinement steps (rotor assembled once)."""

    def __init__(self, model: Model, rotor: RotorMatrices):
        self.model, self.rotor = model, rotor
        self.calls = 0
        self._minus_minv = None  # -M^-1: M does not depend on the speed

    def state_matrix(self, speed: float) -> np.ndarray:
        self.calls += 1
        s = linear_systems(self.model, [speed], rotor=self.rotor)
        n = s.M.shape[0]
        if self._minus_minv is None:
            self._minus_minv = -np.linalg.inv(s.M)
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        np.matmul(self._minus_minv, s.K[0], out=A[n:, :n])
        np.matmul(self._minus_minv, s.C[0], out=A[n:, n:])
        return A

    def eigvals(self, speed: float) -> np.ndarray:
        return np.linalg.eigvals(self.state_matrix(speed))

    def follow(self, speed: float, lam0: complex, v0: np.ndarray) -> tuple[complex, np.ndarray]:
        """The eigenpair at `speed` continued from (lam0, displacement part v0) by Newton."""
        return newton_eigenpair(self.state_matrix(speed), lam0, np.concatenate([v0, lam0 * v0]))


def newton_eigenpair(A: np.ndarray, lam: complex, x: np.ndarray, *, max_iter: int = 30
                     ) -> tuple[complex, np.ndarray]:
    """Newton's method on (A - lam I) x = 0, c^H x = 1 (c the start vector).

    Converges quadratically to the eigenpair nearest the start; used to follow one branch to a
    nearby speed without a full eigen decomposition. A is balanced first (as LAPACK does) so that
    graded matrices (stiff shafts) keep full accuracy. Converged when the eigenvalue update is
    below 1e-14 |lam|, or has stagnated at rounding level (below 1e-9 |lam| and no longer
    halving). Raises `_LostBranch` otherwise.
    """
    n = A.shape[0]
    Ab, (sc, perm) = matrix_balance(A, permute=False, separate=True)
    xb = np.asarray(x, dtype=complex) / sc  # x = D xb with A_b = D^-1 A D
    xb = xb / np.linalg.norm(xb)
    c = xb.copy()
    J = np.zeros((n + 1, n + 1), dtype=complex)
    J[:n, :n] = Ab
    J[n, :n] = np.conj(c)
    diag = np.arange(n)
    adiag = np.diag(Ab).astype(complex)
    r = np.empty(n + 1, dtype=complex)
    prev = np.inf
    for _ in range(max_iter):
        J[diag, diag] = adiag - lam
        J[:n, n] = -xb
        r[:n] = Ab @ xb - lam * xb
        r[n] = np.vdot(c, xb) - 1.0
        d = np.linalg.solve(J, -r)
        xb = xb + d[:n]
        lam = lam + d[n]
        step = abs(d[n])
        if step <= 1e-14 * abs(lam) or (step <= 1e-9 * abs(lam) and step > 0.5 * prev):
            return complex(lam), sc * xb
        prev = step
    raise _LostBranch


class _NoBracket(Exception):
    """The single-speed states at the ends of a sweep interval do not bracket the onset."""


class _LostBranch(Exception):
    pass


def _degenerate_groups(lam: np.ndarray, k: int) -> list[np.ndarray]:
    """Runs of (nearly) equal eigenvalues among the first k (frequency-sorted) candidates."""
    close = np.abs(np.diff(lam[:k])) <= DEGENERATE_RTOL * np.abs(lam[1:k])
    groups, j = [], 0
    while j < k - 1:
        if close[j]:
            e = j + 1
            while e < k - 1 and close[e]:
                e += 1
            groups.append(np.arange(j, e + 1))
            j = e + 1
        else:
            j += 1
    return groups


def _subspace_mac(sh: np.ndarray, msh: np.ndarray, idx: np.ndarray, msh_other: np.ndarray
                  ) -> np.ndarray:
    """MAC of the mass-unit shapes whose M-products are the columns of msh_other with the span
    of the shapes sh[:, idx] (= the ordinary MAC for a single shape)."""
    b = np.conj(sh[:, idx]).T @ msh_other
    g = np.conj(sh[:, idx]).T @ msh[:, idx]
    return np.clip(np.real(np.sum(np.conj(b) * (np.linalg.pinv(g, hermitian=True) @ b),
                                  axis=0)), 0.0, 1.0)


def _track(lam_c: np.ndarray, sh_c: np.ndarray, msh_c: np.ndarray, valid: np.ndarray):
    """Assign the candidates to branches speed by speed; branches are born and die.

    sh_c: mass-normalised candidate shapes (S, n, nc); msh_c: M times them; valid (S, nc): a
    prefix of each row (`select_modes` sorts by frequency). Every valid candidate either
    continues a branch (one-to-one, Hungarian method, cost 1 - MAC plus the frequency
    tie-breaker, against the branch's shape where it last existed: the previous speed, or an
    earlier one for a branch that has died) or, where no branch matches it for less than
    BIRTH_COST, starts a new one. A branch matched by no candidate does not exist at that speed
    (dead) until a candidate matches its last shape again.

    Returns (perm (S, B), mac (S, B)) for the B branches in order of birth (the same speed: in
    frequency order): perm = the candidate on the branch, -1 where the branch does not exist;
    mac = MAC with the branch's previous shape, 1 where the branch starts, NaN where it does
    not exist.
    """
    S, n, nc = sh_c.shape
    nv = np.count_nonzero(valid, axis=1)
    f = np.where(valid, lam_c.imag, np.nan)
    if S > 1:  # MAC and frequency tie-breaker between the candidates at speed i-1 and i, batched
        mac_x = np.abs(np.conj(sh_c[:-1]).transpose(0, 2, 1) @ msh_c[1:]) ** 2
        # degenerate groups: MAC with the group's subspace, on either side
        with np.errstate(invalid="ignore"):
            close = np.abs(np.diff(lam_c, axis=1)) <= DEGENERATE_RTOL * np.abs(lam_c[:, 1:])
        for i in np.nonzero(np.any(close & valid[:, 1:], axis=1))[0]:
            for idx in _degenerate_groups(lam_c[i], int(nv[i])):
                if i + 1 < S:  # group at i against the candidates at i + 1
                    mac_x[i][idx] = np.maximum(mac_x[i][idx], _subspace_mac(
                        sh_c[i], msh_c[i], idx, msh_c[i + 1]))
                if i > 0:  # group at i against the candidates at i - 1
                    mac_x[i - 1][:, idx] = np.maximum(mac_x[i - 1][:, idx], _subspace_mac(
                        sh_c[i], msh_c[i], idx, msh_c[i - 1])[:, None])
        with np.errstate(invalid="ignore", divide="ignore"):
            df = np.abs(f[1:, None, :] - f[:-1, :, None]) / (np.abs(f[1:, None, :])
                                                              + np.abs(f[:-1, :, None]))
        cost_x = 1.0 - mac_x + FREQUENCY_TIE_BREAK * np.where(np.isfinite(df), df, 1.0)
    cap = max(2 * nc, 1)
    perm = np.full((S, cap), -1)
    macs = np.full((S, cap), np.nan)
    last = np.full(cap, -1)  # speed index where each branch last existed
    nb = 0  # branches so far
    for i in range(S):
        k = int(nv[i])
        if k == 0:
            continue
        cost = np.full((k, nb + k), BIRTH_COST)  # candidates x (branches, births)
        if nb:  # then i > 0
            prev = perm[i - 1, :nb]
            alive = prev >= 0
            n_alive = int(np.count_nonzero(alive))
            if n_alive == nb:
                cost[:, :nb] = cost_x[i - 1][prev, :k].T
            else:
                if n_alive:
                    cost[:, np.nonzero(alive)[0]] = cost_x[i - 1][prev[alive], :k].T
                # dead branches: compare with the shape where they last existed
                d = np.nonzero(~alive)[0]
                j = perm[last[d], d]
                mac_d = np.empty((nb, k))
                mac_d[d] = np.abs(np.conj(sh_c[last[d], :, j]) @ msh_c[i, :, :k]) ** 2
                fd = f[last[d], j][:, None]
                dfd = np.abs(f[i, :k] - fd) / (np.abs(f[i, :k]) + np.abs(fd))
                cost[:, d] = (1.0 - mac_d[d] + FREQUENCY_TIE_BREAK * dfd).T
        rows, cols = linear_sum_assignment(cost)
        cont = cols < nb
        if cont.any():
            cc, rr = cols[cont], rows[cont]
            al = alive[cc]
            macs[i, cc[al]] = mac_x[i - 1][prev[cc[al]], rr[al]]
            if not al.all():
                macs[i, cc[~al]] = mac_d[cc[~al], rr[~al]]
        born = k - int(np.count_nonzero(cont))
        if nb + born > cap:  # more branches than slots: grow
            grow = max(cap, nb + born - cap)
            perm = np.concatenate([perm, np.full((S, grow), -1)], axis=1)
            macs = np.concatenate([macs, np.full((S, grow), np.nan)], axis=1)
            last = np.concatenate([last, np.full(grow, -1)])
            cap += grow
        slots = np.where(cont, cols, -1)
        slots[~cont] = np.arange(nb, nb + born)
        macs[i, slots[~cont]] = 1.0
        nb += born
        perm[i, slots] = rows
        last[slots] = i
    return perm[:, :nb], macs[:, :nb]


def _max_real(lam: np.ndarray) -> np.ndarray:
    """Largest Re(lambda) - tolerance over the last axis: > 0 means unstable.

    Tolerance: STABILITY_RTOL |lambda| per eigenvalue plus 1e-10 max|lambda| (rigid-body zeros).
    """
    a = np.abs(lam)
    tol = STABILITY_RTOL * a + 1e-10 * np.max(a, axis=-1, keepdims=True)
    return np.max(lam.real - tol, axis=-1)


def system_stable(model: Model, speeds_rad_s) -> np.ndarray:
    """True at each speed where every eigenvalue of the linear(ised) system has Re <= the
    stability tolerance of `campbell` (the same test as its `system_stable` variable).

    One batched eigenvalue solve of the state matrices [[0, I], [-M^-1 K, -M^-1 C]]."""
    speeds = check_speeds(speeds_rad_s)
    check_film_speeds(model, speeds, "speeds_rad_s")
    s = linear_systems(model, speeds)
    n = s.M.shape[0]
    minv = np.linalg.inv(s.M)
    A = np.zeros((speeds.size, 2 * n, 2 * n))
    A[:, :n, n:] = np.eye(n)
    A[:, n:, :n] = -minv @ s.K
    A[:, n:, n:] = -minv @ s.C
    return _max_real(np.linalg.eigvals(A)) <= 0


def campbell(model: Model, speeds_rad_s, n_modes: int = 12, harmonics=(1,), *,
             refine: bool = True) -> xr.Dataset:
    """Campbell diagram with shape-tracked modes, critical speeds and the instability onset.

    Parameters
    ----------
    model : Model
    speeds_rad_s : array_like
        Strictly increasing rotor speeds [rad/s], >= 0 (> 0 with film bearings).
    n_modes : int
        The branches reported are those among the `n_modes` lowest oscillating modes at one
        speed or more (see the module docstring): at least `n_modes` where the model has that
        many oscillating modes, possibly more (branches born or crossing during the sweep).
    harmonics : sequence of float
        Excitation orders h of the lines f = h Omega / 2 pi whose crossings are critical speeds.
    refine : bool
        Refine critical speeds by the Illinois method with modes recomputed between grid speeds
        (otherwise linear interpolation on the grid). The instability onset is always refined.

    Returns
    -------
    xarray.Dataset
        Dims speed, mode, critical; see docs/datasets.md.
    """
    speeds = check_speeds(speeds_rad_s, increasing=True)
    n_modes = check_n_modes(n_modes)
    harmonics = check_harmonics(harmonics)
    if not isinstance(refine, (bool, np.bool_)):
        raise AnalysisInputError(f"refine: must be True or False (got {refine!r})")
    check_film_speeds(model, speeds, "speeds_rad_s")
    rotor = assemble_rotor(model)
    sysm = linear_systems(model, speeds, rotor=rotor)
    lam_all, vec_all = eigen_stack(sysm.M, sysm.C, sysm.K)
    n = sysm.dofs.n_dof
    nodes_i, rings_i = translation_indices(sysm.dofs)
    trans = np.concatenate([nodes_i.ravel(), rings_i.ravel()])
    n_osc = int(np.max(np.count_nonzero(oscillating(lam_all), axis=-1)))
    if n_osc == 0:
        raise AnalysisInputError(f"model {model.name!r}: no oscillating modes at any speed of "
                                 f"the sweep")
    if n_osc < n_modes:
        log.warning("n_modes=%d requested; at most %d oscillating modes at any speed",
                    n_modes, n_osc)
    nc = min(n, 2 * n_modes + 2)
    lam_c, vec_c, valid = select_modes(lam_all, vec_all, nc)
    sh_c, msh_c = _mass_unit(vec_c, sysm.M)
    perm, macs = _track(lam_c, sh_c, msh_c, valid)
    # reported: the branches that are among the n_modes lowest modes at some speed
    keep = np.any((perm >= 0) & (perm < n_modes), axis=0)
    perm, macs = perm[:, keep], macs[:, keep]
    m = perm.shape[1]
    ok = perm >= 0
    perm = np.where(ok, perm, 0)
    lam = np.take_along_axis(lam_c, perm, axis=1)
    lam = np.where(ok, lam, complex(np.nan, np.nan))
    sh = np.take_along_axis(vec_c[:, trans, :], perm[:, None, :], axis=2)  # (S, T, m)
    xy = np.moveaxis(sh.reshape(speeds.size, -1, 2, m), -1, 1)  # (S, m, nodes+rings, 2)
    sense = mode_whirl_sense(xy[..., 0], xy[..., 1])
    sense = np.where(ok, sense, 0)
    q = modal_quantities(lam)

    solver = _Solver(model, rotor)
    vec = np.take_along_axis(vec_c, perm[:, None, :], axis=2)  # (S, n, m) tracked shapes
    crit = _critical_speeds(speeds, lam, vec, sense, harmonics, solver if refine else None)
    onset = _instability_onset(speeds, lam_all, lam, solver)

    whirl = np.where(ok, sense_to_label(sense), "")
    ds = xr.Dataset(
        {
            "frequency_hz": (("speed", "mode"), q["frequency_hz"], {"units": "Hz",
                             "long_name": "damped natural frequency of the tracked mode"}),
            "natural_frequency_hz": (("speed", "mode"), q["natural_frequency_hz"],
                                     {"units": "Hz", "long_name": "|lambda|/2pi"}),
            "log_decrement": (("speed", "mode"), q["log_decrement"], {"units": "1"}),
            "damping_ratio": (("speed", "mode"), q["damping_ratio"], {"units": "1"}),
            "whirl": (("speed", "mode"), whirl, {"units": "1",
                      "long_name": "forward | backward | mixed ('' where the branch is lost)"}),
            "stable": (("speed", "mode"), stable_mask(lam) & ok, {"units": "1"}),
            "eigenvalue_real_1_s": (("speed", "mode"), lam.real, {"units": "1/s"}),
            "eigenvalue_imag_rad_s": (("speed", "mode"), lam.imag, {"units": "rad/s"}),
            "tracking_mac": (("speed", "mode"), macs, {"units": "1",
                             "long_name": "MAC between the branch shapes at this and the previous "
                                          "speed (1 where the branch starts)"}),
            "system_stable": ("speed", _max_real(lam_all) <= 0, {"units": "1",
                              "long_name": "every eigenvalue of the system stable"}),
            "max_real_eigenvalue_1_s": ("speed", np.max(lam_all.real, axis=-1), {"units": "1/s",
                                        "long_name": "largest real part of all eigenvalues"}),
            "n_rigid_body_eigenvalues": ("speed", np.count_nonzero(rigid_body(lam_all), axis=-1),
                                         {"units": "1", "long_name": "zero (rigid-body) "
                                          "eigenvalues, left out of the branches"}),
            "critical_speeds_rpm": ("critical", crit["speed"] * RPM_PER_RAD_S, {"units": "rpm"}),
            "critical_speed_rad_s": ("critical", crit["speed"], {"units": "rad/s"}),
            "critical_frequency_hz": ("critical", crit["freq"], {"units": "Hz"}),
            "critical_mode": ("critical", crit["mode"], {"units": "1",
                              "long_name": "tracked branch (mode coordinate)"}),
            "critical_harmonic": ("critical", crit["harmonic"], {"units": "1"}),
            "critical_whirl": ("critical", crit["whirl"], {"units": "1"}),
        },
        coords={
            "speed": ("speed", speeds, {"units": "rad/s", "long_name": "rotor speed"}),
            "speed_rpm": ("speed", speeds * RPM_PER_RAD_S, {"units": "rpm"}),
            "mode": ("mode", np.arange(1, m + 1), {"units": "1"}),
        },
        attrs=_base_attrs(model, "campbell") | {
            "n_modes": m, "harmonics": np.asarray(harmonics), "refine": int(refine),
            "tracking": "mass-weighted MAC of the displacement shapes, Hungarian assignment",
        } | onset,
    )
    return ds


def _critical_speeds(speeds, lam, vec, sense, harmonics, solver):
    out = {k: [] for k in ("speed", "freq", "mode", "harmonic", "whirl")}
    w = lam.imag  # (S, m)
    for h in harmonics:
        g = w - h * speeds[:, None]
        for k in range(w.shape[1]):
            gk = g[:, k]
            with np.errstate(invalid="ignore"):
                hit = (gk[:-1] != 0) & (gk[:-1] * gk[1:] <= 0)
            for i in np.nonzero(hit)[0]:
                a, b = speeds[i], speeds[i + 1]
                s = a + gk[i] * (b - a) / (gk[i] - gk[i + 1])
                if solver is not None and gk[i + 1] != 0:
                    s = _refine_critical(solver, a, b, h, (lam[i, k], vec[i, :, k]),
                                         (lam[i + 1, k], vec[i + 1, :, k]), s)
                out["speed"].append(s)
                out["freq"].append(h * s / (2 * np.pi))
                out["mode"].append(k + 1)
                out["harmonic"].append(h)
                sv = sense[i, k] if abs(s - a) <= abs(b - s) else sense[i + 1, k]
                out["whirl"].append(str(sense_to_label(np.array(sv))))
    order = np.argsort(out["speed"], kind="stable")
    return {"speed": np.asarray(out["speed"], dtype=float)[order],
            "freq": np.asarray(out["freq"], dtype=float)[order],
            "mode": np.asarray(out["mode"], dtype=int)[order],
            "harmonic": np.asarray(out["harmonic"], dtype=float)[order],
            "whirl": np.asarray(out["whirl"], dtype=str)[order] if out["whirl"]
            else np.array([], dtype="<U8")}


def _refine_critical(solver, a, b, h, pair_a, pair_b, guess):
    """Root of g(s) = Im(lambda_branch(s)) - h s in [a, b], the branch followed by Newton
    continuation from the nearer grid speed.

    Illinois (modified regula falsi) iteration: bracketing like bisection, superlinear like the
    secant method. The end values g(a), g(b) come from the grid eigenvalues, so the first
    evaluation is at the interpolated guess; 2-4 evaluations reach 1e-10 relative in practice.
    """
    def g(s):
        lam0, v0 = pair_a if s - a <= b - s else pair_b
        lam, _ = solver.follow(s, lam0, v0)
        return lam.imag - h * s

    ga, gb = pair_a[0].imag - h * a, pair_b[0].imag - h * b
    tol = 1e-10 * max(b, 1.0)
    try:
        x, gx = float(guess), g(float(guess))
        side = 0
        for _ in range(60):
            if gx == 0.0:
                return x
            if (gx > 0) == (ga > 0):
                a, ga = x, gx
                if side == -1:
                    gb *= 0.5
                side = -1
            else:
                b, gb = x, gx
                if side == 1:
                    ga *= 0.5
                side = 1
            if b - a <= tol:
                break
            x = (a * gb - b * ga) / (gb - ga)
            if not a < x < b:
                x = 0.5 * (a + b)
            gx = g(x)
            if abs(gx) <= 1e-12 * max(abs(h * x), 1.0):
                return x
        return 0.5 * (a + b) if b - a <= tol else x
    except (_LostBranch, np.linalg.LinAlgError, ZeroDivisionError):
        log.debug("critical speed refinement in [%g, %g] rad/s kept the interpolation", a, b)
        return float(guess)


def _bisect_onset(solver: _Solver, a: float, b: float) -> tuple[float, complex]:
    """Speed in [a, b] where the eigenvalue that is unstable at b crosses Re = 0.

    That eigenvalue is followed from b towards a by Newton continuation (marching in small
    steps), so modes that are marginal everywhere (undamped, Re at rounding level) cannot
    create spurious roots; its real part is then zeroed by Brent's method. Falls back to the
    tolerance criterion on all eigenvalues if the continuation fails.
    """
    A = solver.state_matrix(b)
    lam, vec = np.linalg.eig(A)
    j = int(np.argmax(lam.real - STABILITY_RTOL * np.abs(lam)))
    known = [(b, complex(lam[j]), vec[:, j])]
    try:
        for x in np.linspace(b, a, 9)[1:]:  # march to a in 8 steps
            lam_x, v_x = newton_eigenpair(solver.state_matrix(x), known[-1][1], known[-1][2])
            known.append((float(x), lam_x, v_x))

        def f(x):
            _, l0, v0 = min(known, key=lambda t: abs(t[0] - x))
            lx, vx = newton_eigenpair(solver.state_matrix(x), l0, v0)
            known.append((float(x), lx, vx))
            return lx.real

        if not known[-1][1].real < 0 < known[0][1].real:
            raise _LostBranch
        s = float(brentq(f, a, b, xtol=1e-10 * max(b, 1.0), rtol=1e-13, maxiter=100))
        return s, min(known, key=lambda t: abs(t[0] - s))[1]
    except (_LostBranch, np.linalg.LinAlgError):
        log.debug("onset continuation failed in [%g, %g] rad/s: bisecting all eigenvalues", a, b)
        fa, fb = (float(_max_real(solver.eigvals(x))) for x in (a, b))
        if not fa < 0.0 < fb:  # the states rebuilt at a and b are not the sweep's
            raise _NoBracket
        s = float(brentq(lambda x: float(_max_real(solver.eigvals(x))), a, b,
                         xtol=1e-10 * max(b, 1.0), rtol=1e-13, maxiter=100))
        lam_s = solver.eigvals(s)
        return s, complex(lam_s[int(np.argmax(lam_s.real - STABILITY_RTOL * np.abs(lam_s)))])


def _instability_onset(speeds, lam_all, lam_tracked, solver) -> dict:
    """Lowest speed where the largest real part of all eigenvalues crosses zero."""
    mr = _max_real(lam_all)
    unstable = mr > 0
    res = {"instability_onset_rpm": np.nan, "instability_onset_rad_s": np.nan,
           "instability_onset_frequency_hz": np.nan, "instability_onset_mode": -1,
           "instability_note": "stable at every speed of the sweep"}
    if not np.any(unstable):
        return res
    i0 = int(np.argmax(unstable))
    if i0 == 0:
        s = float(speeds[0])
        note = ("unstable already at the first speed of the sweep: the onset is at or below "
                "this speed")
    else:
        a, b = float(speeds[i0 - 1]), float(speeds[i0])
        try:
            s, crit = _bisect_onset(solver, a, b)
            note = "onset located by Brent's method between two sweep speeds"
        except _NoBracket:
            # e.g. a mass-conserving film whose quasi-static state is not unique: the static
            # state rebuilt at one speed need not be the one the sweep continued
            s = a + (b - a) * float(-mr[i0 - 1] / (mr[i0] - mr[i0 - 1]))
            lam_b = lam_all[i0][lam_all[i0].imag >= 0]
            crit = lam_b[int(np.argmax(lam_b.real - STABILITY_RTOL * np.abs(lam_b)))]
            note = ("onset interpolated linearly between two sweep speeds: the static states "
                    "rebuilt at those speeds do not bracket the sign change (a film state that "
                    "is not unique there); refine the speed grid to narrow it")
            log.warning("instability onset: %s", note)
    if i0 == 0:
        lam0 = lam_all[0][lam_all[0].imag >= 0]
        crit = lam0[int(np.argmax(lam0.real - STABILITY_RTOL * np.abs(lam0)))]
    crit = complex(crit.real, abs(crit.imag))
    freq = crit.imag / (2 * np.pi)
    # which tracked branch: the one nearest the critical eigenvalue at the nearest grid speed
    ig = int(np.argmin(np.abs(speeds - s)))
    d = np.abs(lam_tracked[ig] - crit)
    mode = (int(np.nanargmin(d)) + 1 if np.any(np.isfinite(d))
            and np.nanmin(d) <= 0.05 * abs(crit) else -1)
    res.update({"instability_onset_rpm": s * RPM_PER_RAD_S, "instability_onset_rad_s": s,
                "instability_onset_frequency_hz": freq, "instability_onset_mode": mode,
                "instability_note": note})
    return res
