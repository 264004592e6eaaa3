"""Compiled node solvers of the Reynolds film tables: the banded primal-dual active set of the
Swift-Stieber film (`_pdas_banded`) and the banded semismooth Newton of the mass-conserving
(JFO) film (`FoldedJFO`, `nodes_mass_conserving`).

The readable reference is `bearings.reynolds._jfo_newton` (scipy.sparse, the full grid); this
module solves the same discrete equations (docs/film_model.md sections 7.2 and 7.8) at the
table nodes, faster:

* the film is solved in the frame of the line of centres with R = C = mu = 1 for a unit drive
  d' = a + i b (a = cos beta, b = sin beta): mean surface speed U' = a / (2 eps s_d) and
  squeeze dh/dt = -(b / 2) cos t' (the reference solver at x = eps, y = 0, vx = b / 2,
  vy = -a / 2, both surfaces still);
* the solution is symmetric about the mid-plane, so the problem is folded (z >= 0 only; the
  Galerkin fold P^T A P is exact for symmetric fields), the fed column (t' = pi, p = 0, f = 1)
  is removed and the cells are ordered column by column from the feed around, so every
  operator is banded with half bandwidth n_axial / 2;
* Elrod-Adams switch variable u per cell, p = max(u, 0), f = 1 + min(u, 0); residual
  r(u) = D p + E (f - 1) + c (c: the full-film imbalance, f = 1 everywhere, the feed's inflow
  included); generalised Jacobian column j = D[:, j] where u_j > 0, E[:, j] elsewhere; each
  Newton step (full steps) one banded LU with partial pivoting (`_reynolds_band_lu`, numba,
  nogil), after the first step of a node restarted from the last checkpoint before the
  first switched cell (the same factor, bit for bit); where that does not converge in
  FULL_STEPS steps, pseudo-transient continuation (`FoldedJFO.solve_pseudo_time`), as the
  reference.

`receding_branches`: the film's two quasi-static branches near pure receding squeeze (the
model's, from the Swift-Stieber film, and the continued one), for benchmarks/jfo_branches.py
and the transient film's test.

numpy, scipy.sparse and numba; imported by `reynolds_table` only.
"""
from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sp
from numba import njit

from ..errors import AnalysisInputError
from ._reynolds_band_lu import (BandLUWork, band_lu_factor, band_lu_substitute,
                                checkpoint_interval, restart_step)
from ._reynolds_grid import (JFO_EPS_MIN, _forces, _grid, jfo_sigma,  # noqa: F401
                             jfo_theta_of_sigma)
from ._reynolds_grid import JFO_FULL_STEPS as FULL_STEPS
from ._reynolds_grid import jfo_pseudo_time_sigmas as pseudo_time_sigmas

__all__ = ["FoldedJFO", "jfo_newton_banded", "nodes_mass_conserving", "receding_branches"]

_MAX_ITER = 200


def _band(A: sp.spmatrix, bw: int) -> np.ndarray:
    """Row band storage B[i, k] = A[i, i + k - bw], k = 0 .. 2 bw."""
    A = sp.csr_matrix(A)
    n = A.shape[0]
    B = np.zeros((n, 2 * bw + 1))
    for k in range(-bw, bw + 1):
        d = A.diagonal(k)
        if k >= 0:
            B[:n - k, k + bw] = d
        else:
            B[-k:, k + bw] = d
    return B


class FoldedJFO:
    """The folded, banded operators of one grid (eccentricity eps, R = C = mu = 1, L = 2 L/D):
    D (pressure flow), E+ / E- (unit Couette flux with the fill upwinded for U' > 0 / < 0), S
    (unit squeeze storage, dh/dt = -cos t') and their full-film imbalances; `P` maps a folded
    field to the full grid (cell numbers of `_reynolds_grid`)."""

    def __init__(self, l_over_d: float, eps: float, nt: int, nz: int):
        g = _grid(1.0, 2.0 * l_over_d, 1.0, 1.0, eps, nt, nz)
        self.g = g
        self.eps = eps
        self.sinc = math.sin(g.dt / 2.0) / (g.dt / 2.0)
        nzh = (nz + 1) // 2
        jh = np.minimum(np.arange(nz), nz - 1 - np.arange(nz))
        order = [(nt // 2 + 1 + k) % nt for k in range(nt - 1)]
        colpos = -np.ones(nt, dtype=np.int64)
        colpos[order] = np.arange(nt - 1)
        m = (colpos[:, None] * nzh + jh[None, :])
        m[nt // 2, :] = -1
        m = m.ravel()
        keep = m >= 0
        self.nh = (nt - 1) * nzh
        self.bw = nzh
        self.P = sp.csr_matrix((np.ones(int(keep.sum())), (np.flatnonzero(keep), m[keep])),
                               shape=(g.n, self.nh))
        PT = sp.csr_matrix(self.P.T)
        q1 = np.repeat(g.hf, nz) * g.dz
        ones = np.ones(g.n)
        self.D = _band(PT @ g.D @ self.P, nzh)
        self.E = []
        self.c = []
        for up in (g.a_c, g.b_c):      # U' > 0: fill of the cell behind the face; U' < 0: ahead
            Ec = (sp.csr_matrix((q1, (g.a_c, up)), shape=(g.n, g.n))
                  - sp.csr_matrix((q1, (g.b_c, up)), shape=(g.n, g.n)))
            self.E.append(_band(PT @ Ec @ self.P, nzh))
            self.c.append(PT @ (Ec @ ones))
        Sd = sp.diags(g.area * np.repeat(-np.cos(g.tc), nz))
        self.S = _band(PT @ Sd @ self.P, nzh)
        self.cS = PT @ (Sd @ ones)
        self.store = PT @ (g.area * np.repeat(g.hc, nz))   # oil volume of a full cell (folded)
        self.lu = BandLUWork(self.nh, nzh)
        self.vec = np.empty((2, self.nh))

    def drive(self, beta: float):
        """(uc, k, b) of the unit drive at angle beta from the line of centres: the mean
        surface speed U' = uc, the upwind side k (0: U' >= 0) and the squeeze rate b."""
        a, b = math.cos(beta), math.sin(beta)
        if abs(a) < 1e-12:   # pure squeeze: no Couette (and no upwind direction to choose)
            a = 0.0
        uc = a / (2.0 * self.eps * self.sinc)
        return uc, (0 if uc >= 0.0 else 1), b

    def operators(self, beta: float):
        """(E band, c) of the unit drive at angle beta from the line of centres."""
        uc, k, b = self.drive(beta)
        return uc * self.E[k] + 0.5 * b * self.S, uc * self.c[k] + 0.5 * b * self.cS

    def solve(self, beta: float, u: np.ndarray, tol: float = 1e-10,
              max_iter: int = FULL_STEPS) -> int:
        """Solve the node of direction beta in place from the start `u` (folded switch
        variable) by full Newton steps; returns the steps (-1: no convergence)."""
        E, c = self.operators(beta)
        return self._newton(E, c, u, tol, max_iter)

    def _newton(self, E, c, u, tol, max_iter):
        scale = max(float(np.max(np.abs(c))), 1e-300)
        w = self.lu
        return jfo_newton_banded(self.D, E, c, u, tol * scale, max_iter, w.W, w.piv, w.ext,
                                 self.vec, w.pat, w.ck, w.ck_ext)

    def solve_pseudo_time(self, beta: float, u: np.ndarray, tol: float = 1e-10) -> int:
        """The node by pseudo-transient continuation from `u` (in place): implicit Euler steps
        of the film's own fill dynamics d(f h)/dtau (the term the quasi-static model drops),
        the pseudo time step growing geometrically (sigma = 1/dtau: `pseudo_time_sigmas`),
        each solved by full Newton steps; the last is the quasi-static problem itself. For the
        few nodes (strong squeeze, weak Couette) where Newton from the Swift-Stieber start
        does not converge: the storage term makes the cavitated columns diagonally dominant.
        Returns the Newton steps of the last solve (-1: no convergence)."""
        E, c = self.operators(beta)
        it = -1
        for sigma in pseudo_time_sigmas(float(np.max(np.abs(E[:, self.bw])))
                                        / float(np.max(self.store))):
            Et = E.copy()
            Et[:, self.bw] += sigma * self.store
            trial = u.copy()
            it = self._newton(Et, c - sigma * self.store * np.minimum(u, 0.0), trial, tol,
                              FULL_STEPS)
            if it >= 0:
                u[:] = trial
        return it


@njit(cache=True, nogil=True)
def scaled_drive_band(Ek, S, uc, hb, w, out):
    """out = w (uc Ek + hb S), element by element in that order (the numpy expression's
    operations, without its three temporaries); returns out."""
    n, m = Ek.shape
    for i in range(n):
        for k in range(m):
            out[i, k] = w * (uc * Ek[i, k] + hb * S[i, k])
    return out


@njit(cache=True, nogil=True)
def _residual(D, E, c, u, r):
    """r = D max(u, 0) + E min(u, 0) + c (row band storage); returns max |r|."""
    n = u.size
    bw = (D.shape[1] - 1) // 2
    big = 0.0
    for i in range(n):
        s = c[i]
        for k in range(2 * bw + 1):
            j = i + k - bw
            if 0 <= j < n:
                uj = u[j]
                if uj > 0.0:
                    s += D[i, k] * uj
                else:
                    s += E[i, k] * uj
        r[i] = s
        if abs(s) > big:
            big = abs(s)
    return big


@njit(cache=True, nogil=True)
def _band_lu_solve(D, E, u, rhs, W, piv, ext, x, ck, ck_ext):
    """Solve J x = rhs, J[:, j] = D[:, j] where u_j > 0 else E[:, j] (row band storage, half
    bandwidth bw), by Gaussian elimination with partial pivoting in the band
    (`_reynolds_band_lu`, from scratch). Returns False if singular."""
    K = checkpoint_interval((D.shape[1] - 1) // 2)
    if not band_lu_factor(D, E, u, W, piv, ext, 0, ck, ck_ext, K):
        return False
    band_lu_substitute(W, piv, ext, rhs, x)
    return True


@njit(cache=True, nogil=True)
def jfo_newton_banded(D, E, c, u, tol, max_iter, W, piv, ext, vec, pat, ck, ck_ext):
    """Semismooth Newton on r(u) = D max(u, 0) + E min(u, 0) + c = 0 from `u` (updated in
    place), in full steps (r is piecewise linear: a full step solves the pattern it starts
    from exactly; a line search would crawl across the pattern changes); returns the steps
    taken, or -1 when max |r| > tol after max_iter steps (or a singular generalised
    Jacobian, or a step that is not finite). pat, ck, ck_ext: the work
    arrays of the factor's restarts (`BandLUWork`)."""
    n = u.size
    r = vec[0]
    du = vec[1]
    bw = (D.shape[1] - 1) // 2
    K = checkpoint_interval(bw)
    n_fact = 0
    norm = _residual(D, E, c, u, r)
    for it in range(max_iter + 1):
        if norm <= tol:
            return it
        if it == max_iter or not math.isfinite(norm):
            break
        for i in range(n):
            r[i] = -r[i]
        # refactor from the last checkpoint before the first switched column
        # (`_reynolds_band_lu`: the same factor, bit for bit, as one from scratch)
        k0 = restart_step(u, pat, n_fact, bw, K)
        if k0 < n:
            if not band_lu_factor(D, E, u, W, piv, ext, k0, ck, ck_ext, K):
                return -1
        n_fact += 1
        band_lu_substitute(W, piv, ext, r, du)
        for i in range(n):
            u[i] += du[i]
        norm = _residual(D, E, c, u, r)
    return -1


@njit(cache=True, nogil=True)
def _pdas_banded(ab, rhs, active, p, work, fact, lam, max_iter):
    """Primal-dual active set for p >= 0, lam = A p - rhs >= 0, p lam = 0 with A symmetric
    positive definite in lower band storage ab[j, k] = A[j + k, j]; the active cells (p = 0)
    become identity rows. Each step: a banded Cholesky factorisation (`work`, L[j + k, j] at
    work[j, k]) and two triangular solves. The factor is kept between calls with the active
    set it belongs to (`fact`; fact[n] = 1 once a factor exists): only the columns from the
    first changed cell minus the bandwidth on are factorised again. Updates `active` and `p`
    in place; returns the number of steps, or -1 if it did not settle in max_iter."""
    bw = ab.shape[1] - 1
    n = rhs.size
    for it in range(1, max_iter + 1):
        j0 = n
        if fact[n] == 0:
            j0 = 0
        else:
            for j in range(n):
                if (fact[j] == 1) != active[j]:
                    j0 = max(j - bw, 0)
                    break
        for j in range(j0, n):  # the modified matrix
            for k in range(bw + 1):
                if j + k >= n:
                    work[j, k] = 0.0
                elif active[j] or active[j + k]:
                    work[j, k] = 1.0 if k == 0 else 0.0
                else:
                    work[j, k] = ab[j, k]
        for j in range(j0, n):  # Cholesky in place (left-looking)
            # row j of the band minus the earlier columns' parts, column by column: per
            # element the same sums in the same order as an element-wise loop, but each
            # update a contiguous loop, which the compiler vectorises
            imax = min(bw, n - 1 - j)
            for k in range(1, min(bw, j) + 1):
                lk = work[j - k, k]
                m = min(bw - k, imax) + 1
                src = work[j - k, k:k + m]
                dst = work[j, 0:m]
                for i in range(m):
                    dst[i] -= lk * src[i]
            d = math.sqrt(work[j, 0])
            work[j, 0] = d
            for i in range(1, imax + 1):
                work[j, i] = work[j, i] / d
        for j in range(n):
            fact[j] = 1 if active[j] else 0
        fact[n] = 1
        for j in range(n):  # L y = r
            s = 0.0 if active[j] else rhs[j]
            for k in range(1, min(bw, j) + 1):
                s -= work[j - k, k] * p[j - k]
            p[j] = s / work[j, 0]
        for j in range(n - 1, -1, -1):  # L^T p = y
            s = p[j]
            for k in range(1, min(bw, n - 1 - j) + 1):
                s -= work[j, k] * p[j + k]
            p[j] = s / work[j, 0]
        for j in range(n):
            if active[j]:
                p[j] = 0.0
        for j in range(n):  # lam = A p - rhs
            s = ab[j, 0] * p[j] - rhs[j]
            for k in range(1, min(bw, n - 1 - j) + 1):
                s += ab[j, k] * p[j + k]
            for k in range(1, min(bw, j) + 1):
                s += ab[j - k, k] * p[j - k]
            lam[j] = s
        changed = False
        for j in range(n):  # the new active set
            new = (p[j] < 0.0) or (active[j] and lam[j] > 0.0)
            if new != active[j]:
                changed = True
                active[j] = new
        if not changed:
            for j in range(n):
                if p[j] < 0.0:
                    p[j] = 0.0
            return it
    return -1


def _continued(fo, u0, th0, th1):
    """The solution at direction th1 by continuation from the solution u0 at th0 in 2, 4 .. 32
    equal steps of sigma (full Newton steps from the last one each); None if all fail."""
    s0, s1 = float(jfo_sigma(fo.eps, th0)), float(jfo_sigma(fo.eps, th1))
    for n in (2, 4, 8, 16, 32):
        u = u0.copy()
        for j in range(1, n + 1):
            th = th1 if j == n else float(jfo_theta_of_sigma(fo.eps, s0 + (s1 - s0) * j / n))
            if fo.solve(-th, u) < 0:
                break
        else:
            return u
    return None


def nodes_mass_conserving(l_over_d, eps, nt, nz, theta):
    """Mass-conserving (JFO) film in the frame of the line of centres at the drive directions
    theta (= -arg d, ascending on [-pi/2, pi/2]: the drives with a forward Couette part; the
    table mirrors the rest). Per direction, as the reference solver: the Swift-Stieber
    solution (the banded active set of `_pdas_banded`, started from the previous direction's
    active set), the compiled semismooth Newton of `_reynolds_jfo` from it, where that does
    not converge its pseudo-time continuation; else (never met on the default tables)
    continuation in the direction from the previous one. At the centre (eps = 0) the limit,
    taken at `reynolds.JFO_EPS_MIN` as the direct solver does. Returns Phi, J (pressurised
    cells) and J_fill (fill-weighted) per direction."""
    n = theta.size
    fo = FoldedJFO(l_over_d, max(eps, JFO_EPS_MIN), nt, nz)
    nh, bw = fo.nh, fo.bw
    ab = np.zeros((nh, bw + 1))           # lower band of D: ab[j, k] = D[j + k, j]
    ab[:, 0] = fo.D[:, bw]
    for k in range(1, bw + 1):
        ab[:nh - k, k] = fo.D[k:, bw - k]
    work = np.empty_like(ab)
    fact = np.zeros(nh + 1, dtype=np.int64)
    lam = np.empty(nh)
    active = np.zeros(nh, dtype=bool)
    p_ss = np.empty(nh)
    U = np.empty((n, nh))
    for j in range(n):
        _, c = fo.operators(-theta[j])
        if _pdas_banded(ab, -c, active, p_ss, work, fact, lam, _MAX_ITER) < 0:
            active[:] = False
            if _pdas_banded(ab, -c, active, p_ss, work, fact, lam, _MAX_ITER) < 0:
                raise AnalysisInputError("mass_conserving table: the Swift-Stieber start did "
                                         f"not settle in {_MAX_ITER} iterations")
        u = p_ss.copy()
        if fo.solve(-theta[j], u) < 0:
            u = p_ss.copy()
            if fo.solve_pseudo_time(-theta[j], u) < 0:
                u = None if j == 0 else _continued(fo, U[j - 1], theta[j - 1], theta[j])
                if u is None:
                    raise AnalysisInputError(
                        f"mass_conserving table: the semismooth Newton did not converge at "
                        f"eps {eps:.4g}, drive direction {-theta[j]:.4g} rad")
        U[j] = u
    P = (fo.P @ np.maximum(U, 0.0).T).T
    F = 1.0 + (fo.P @ np.minimum(U, 0.0).T).T      # the fed column: f = 1
    phi, jp = _forces(fo.g, P, l_over_d)
    L = 2.0 * l_over_d
    jf = (F.reshape(n, nt, nz) / fo.g.hc[None, :, None]).sum(axis=(1, 2)) * fo.g.dt * fo.g.dz / L
    return phi, jp, jf


def receding_branches(l_over_d: float, eps: float, nt: int, nz: int, zs):
    """The two quasi-static branches of the unfed mass-conserving film near pure receding
    squeeze (docs/film_model.md section 7.11): Phi (line-of-centres frame, unit drive, the
    `_forces` scaling) at the receding drives z = a / (eps |b|) in `zs` (descending), (1) the
    model's, Newton from the Swift-Stieber film at every z (as the direct solver and the
    tables), (2) by continuation in z, each z started from the previous one's solution (the
    first from its Swift-Stieber film): what a film whose Couette part falls slowly follows.
    Returns (Phi_model, Phi_continued), complex arrays like zs."""
    fo = FoldedJFO(l_over_d, max(eps, JFO_EPS_MIN), nt, nz)
    nh, bw = fo.nh, fo.bw
    ab = np.zeros((nh, bw + 1))            # lower band of D, as nodes_mass_conserving
    ab[:, 0] = fo.D[:, bw]
    for k in range(1, bw + 1):
        ab[:nh - k, k] = fo.D[k:, bw - k]
    work, lam = np.empty_like(ab), np.empty(nh)
    fact = np.zeros(nh + 1, dtype=np.int64)
    active, p_ss = np.zeros(nh, dtype=bool), np.empty(nh)

    def phi(u):
        return _forces(fo.g, (fo.P @ np.maximum(u, 0.0))[None, :], l_over_d)[0][0]

    def from_swift_stieber(beta):
        _, c = fo.operators(beta)
        active[:] = False
        if _pdas_banded(ab, -c, active, p_ss, work, fact, lam, _MAX_ITER) < 0:
            raise AnalysisInputError("receding_branches: the Swift-Stieber active set did not "
                                     "settle")
        u = p_ss.copy()
        if fo.solve(beta, u) < 0:
            u = p_ss.copy()
            fo.solve_pseudo_time(beta, u)
        return u

    model, cont = [], []
    u_c = None
    for z in zs:
        beta = math.atan2(-1.0, z * max(eps, JFO_EPS_MIN))   # a = z eps |b|, b < 0
        u_s = from_swift_stieber(beta)
        if u_c is None:
            u_c = u_s.copy()
        else:
            trial = u_c.copy()
            if fo.solve(beta, trial) >= 0:
                u_c = trial
        model.append(phi(u_s))
        cont.append(phi(u_c))
    return np.array(model), np.array(cont)
