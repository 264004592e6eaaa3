"""Node solves of the tables of fed Swift-Stieber and mass-conserving films (a groove or holes
held at the supply pressure; docs/film_model.md sections 7.8 and 7.11): the banded operators
of a film without a cut column (`FedFoldedJFO`: zig-zag column order, fed cells removed, folded
where the feed is symmetric about the mid-plane) and the per-eccentricity node loop over
(direction, supply ratio) (`nodes_fed`), on the compiled kernels of `_reynolds_jfo` (banded
active set, banded semismooth Newton). numpy, scipy.sparse; imported by `_reynolds_fed`."""
from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sp

from ..errors import AnalysisInputError
from ._reynolds_grid import JFO_EPS_MIN, JFO_PRESSURE_FLOOR, _forces, _grid
from ._reynolds_band_lu import BandLUWork
from ._reynolds_jfo import (_MAX_ITER, FULL_STEPS, FoldedJFO, _band, _band_lu_solve, _continued,
                            _pdas_banded, scaled_drive_band)

__all__ = ["FedFoldedJFO", "nodes_fed", "LAYER_Z"]


def _zigzag_columns(nt: int) -> np.ndarray:
    """Column positions 0, 1, nt-1, 2, nt-2, ..: a periodic neighbour is at most two positions
    away, so a film without a cut column (no feed line at h_max) stays banded."""
    order = [0]
    for k in range(1, nt // 2 + 1):
        order.append(k)
        if nt - k != k:
            order.append(nt - k)
    pos = np.empty(nt, dtype=np.int64)
    pos[np.array(order)] = np.arange(nt)
    return pos


class FedFoldedJFO(FoldedJFO):
    """The banded operators of one grid (R = C = mu = 1) whose feed cells `fed` ((nt, nz)
    mask: a groove or holes at one position) are held at the supply pressure with f = 1, at
    supply ratio `s` (attribute): pressure per (|d| + sigma), the drive scaled by 1 - s, the
    fed cells at p = s. No cut column: the columns are ordered zig-zag (`_zigzag_columns`,
    half bandwidth about twice the cells per column); folded about the mid-plane where the
    feed is symmetric there. The fed cells are not unknowns; their pressure enters the
    imbalance through cD = D 1_fed."""

    def __init__(self, l_over_d: float, eps: float, nt: int, nz: int, fed: np.ndarray):
        g = _grid(1.0, 2.0 * l_over_d, 1.0, 1.0, eps, nt, nz)
        self.g = g
        self.eps = eps
        self.sinc = math.sin(g.dt / 2.0) / (g.dt / 2.0)
        fed = np.asarray(fed, dtype=bool).reshape(nt, nz)
        self.folded = bool(np.array_equal(fed, fed[:, ::-1]))
        nzc = (nz + 1) // 2 if self.folded else nz
        jj = (np.minimum(np.arange(nz), nz - 1 - np.arange(nz)) if self.folded
              else np.arange(nz))
        m = _zigzag_columns(nt)[:, None] * nzc + jj[None, :]
        m = np.where(fed, -1, m)
        kept = np.unique(m[m >= 0])
        rank = -np.ones(nt * nzc, dtype=np.int64)
        rank[kept] = np.arange(kept.size)
        m = np.where(m >= 0, rank[np.maximum(m, 0)], -1).ravel()
        keep = m >= 0
        self.nh = int(kept.size)
        self.P = sp.csr_matrix((np.ones(int(keep.sum())), (np.flatnonzero(keep), m[keep])),
                               shape=(g.n, self.nh))
        self.fedvec = fed.ravel().astype(float)
        PT = sp.csr_matrix(self.P.T)
        Dh = sp.coo_matrix(PT @ g.D @ self.P)
        bw = int(np.max(np.abs(Dh.row - Dh.col)))
        q1 = np.repeat(g.hf, nz) * g.dz
        ones = np.ones(g.n)
        Ecs = [(sp.csr_matrix((q1, (g.a_c, up)), shape=(g.n, g.n))
                - sp.csr_matrix((q1, (g.b_c, up)), shape=(g.n, g.n))) for up in (g.a_c, g.b_c)]
        for Ec in Ecs:
            Eh = sp.coo_matrix(PT @ Ec @ self.P)
            if Eh.nnz:
                bw = max(bw, int(np.max(np.abs(Eh.row - Eh.col))))
        self.bw = bw
        self.D = _band(Dh, bw)
        self.E = [_band(PT @ Ec @ self.P, bw) for Ec in Ecs]
        self.c = [PT @ (Ec @ ones) for Ec in Ecs]
        Sd = sp.diags(g.area * np.repeat(-np.cos(g.tc), nz))
        self.S = _band(PT @ Sd @ self.P, bw)
        self._Ebuf = np.empty_like(self.S)
        self.cS = PT @ (Sd @ ones)
        self.cD = PT @ (g.D @ self.fedvec)
        self.store = PT @ (g.area * np.repeat(g.hc, nz))
        self.lu = BandLUWork(self.nh, bw)
        self.vec = np.empty((2, self.nh))
        self.s = 0.0
        ab = np.zeros((self.nh, bw + 1))           # lower band of D: ab[j, k] = D[j + k, j]
        ab[:, 0] = self.D[:, bw]
        for k in range(1, bw + 1):
            ab[:self.nh - k, k] = self.D[k:, bw - k]
        self.ab = ab

    def operators(self, beta: float):
        """(E band, c) of the unit drive at angle beta scaled by 1 - s, with the fed cells at
        p = s. The band is this object's buffer, overwritten by the next call (a node uses
        it before it asks for another)."""
        uc, k, b = self.drive(beta)
        w = 1.0 - self.s
        E = scaled_drive_band(self.E[k], self.S, uc, 0.5 * b, w, self._Ebuf)
        return E, w * (uc * self.c[k] + 0.5 * b * self.cS) + self.s * self.cD

    def linear(self, c: np.ndarray) -> np.ndarray:
        """The full film's switch variable: D u = -c (every cell pressurised, any sign)."""
        u = np.ones(self.nh)
        x = np.empty(self.nh)
        w = self.lu
        if not _band_lu_solve(self.D, self.D, u, -c, w.W, w.piv, w.ext, x, w.ck, w.ck_ext):
            raise AnalysisInputError("fed film table: singular pressure operator")
        return x

    def fields(self, u: np.ndarray, s: float):
        """Full-grid pressure (per |d| + sigma) and fill of a folded solution u at ratio s."""
        return self.P @ np.maximum(u, 0.0) + s * self.fedvec, 1.0 + self.P @ np.minimum(u, 0.0)


def _continued_fed(fo, u_th, th0, th1, u_s, s0, s1):
    """The last resort of a fed node (direction th1, ratio s1) where Newton and pseudo time
    fail (a few nodes of strong receding squeeze at large eps): continuation in the direction
    from the previous direction's solution u_th (at th0), else in s from the previous s
    node's solution u_s (at s0), in 2, 4 .. 32 equal steps; None if all fail."""
    if u_th is not None and th0 is not None:
        u = _continued(fo, u_th, th0, th1)
        if u is not None:
            return u
    if u_s is None:
        return None
    for n in (2, 4, 8, 16, 32):
        u = u_s.copy()
        for j in range(1, n + 1):
            fo.s = s0 + (s1 - s0) * j / n
            if fo.solve(-th1, u) < 0:
                break
        else:
            return u
    fo.s = s1
    return None


#: receding squeeze with |a| < LAYER_Z eps |b| (z = a / (eps |b|), docs 7.11: two quasi-static
#: solutions for |z| below about 0.25 unfed, and up to about 0.5 for a film fed at small s): a
#: fed table's node starts from the Swift-Stieber film there, as the direct solver does (0.5
#: left the groove-fed film at eps 0.117, z = -0.51, s 0 and 0.0013 on another branch than the
#: direct solver's, 100 % and 14 % off; with 0.75 no node of the rows probed on 48 x 16)
LAYER_Z = 0.75


def nodes_fed(l_over_d, eps, nt, nz, theta, s_nodes, fed, cavitation):
    """A fed Swift-Stieber or mass-conserving film at one feed position (`fed`: the mask of
    its cells) and eccentricity, at the drive directions theta (= -arg d) times the supply
    ratios s_nodes (ascending, the last 1). Per node the pressure per (|d| + sigma): where the
    full film (1 - s) p_d + s p_q is nowhere negative it is the solution of both models
    (no Newton); else the Swift-Stieber solution (banded active set, warm from the previous
    direction's set at the same s) and, mass-conserving, the semismooth Newton started from the
    previous directions' solutions at the same s, linearly extrapolated in theta (the switch
    pattern changes little), plus that prediction's error at the previous s node of this
    direction (13 % fewer steps than the extrapolation alone), or, in the receding squeeze
    layer (two
    quasi-static solutions, docs 7.11) and where that fails, from the Swift-Stieber solution,
    as the direct solver does; then pseudo-time continuation. Returns the total force Phi
    (line-of-centres frame) and J, J_fill per (theta, s), and the supply field's force Phi_q
    (the s = 1 column holds the drive's full-film force, the limit of the drive part)."""
    jfo = cavitation == "mass_conserving"
    e_eff = max(eps, JFO_EPS_MIN)
    fo = FedFoldedJFO(l_over_d, e_eff, nt, nz, fed)
    g = fo.g
    n, ns = theta.size, s_nodes.size
    fo.s = 1.0
    uq = fo.linear(fo.cD)
    pq = fo.P @ uq + fo.fedvec
    phi_q = _forces(g, pq[None, :], l_over_d)[0][0]
    Pf = np.empty((n, ns, g.n))
    Ff = np.ones((n, ns, g.n))
    # per s node its own active set and banded factor (the previous direction's are close)
    actives = np.zeros((ns, fo.nh), dtype=bool)
    facts = np.zeros((ns, fo.nh + 1), dtype=np.int64)
    works = np.empty((ns,) + fo.ab.shape)
    p_ss = np.empty(fo.nh)
    lam = np.empty(fo.nh)
    full = np.zeros((n, ns), dtype=bool)
    u_last = [None] * ns       # the last direction's solution per s (the warm start) ..
    u_last2 = [None] * ns      # .. and the one before (linear extrapolation in theta)
    for j in range(n):
        beta = -theta[j]
        a, b = math.cos(beta), math.sin(beta)
        fo.s = 0.0
        ud = fo.linear(fo.operators(beta)[1])           # the unit drive's full film, fed at 0
        Pf[j, ns - 1] = fo.P @ ud                        # s = 1: the drive part's limit
        full[j, ns - 1] = True
        layer = b < 0.0 and abs(a) < LAYER_Z * e_eff * abs(b)
        u_s = None                                  # the previous (larger) s node's solution
        pred_s = None                               # .. and its prediction from theta
        for k in range(ns - 2, -1, -1):
            s = float(s_nodes[k])
            fo.s = s
            # the prediction from the previous directions: linear extrapolation in theta
            pred = None
            if jfo and u_last[k] is not None:
                pred = u_last[k].copy()
                if u_last2[k] is not None:
                    pred += (u_last[k] - u_last2[k]) * ((theta[j] - theta[j - 1])
                                                        / (theta[j - 1] - theta[j - 2]))
            uf = (1.0 - s) * ud + s * uq
            if np.min(uf) > 0.0:
                Pf[j, k] = fo.fields(uf, s)[0]
                full[j, k] = True
                u_last2[k], u_last[k] = u_last[k], uf
                u_s, pred_s = uf, pred
                continue
            E, c = fo.operators(beta)
            u = None
            if jfo and pred is not None and not layer:
                # the start: the prediction from theta, corrected by its error at the previous
                # s node of this direction (13 % fewer Newton steps than without)
                u = pred.copy() if pred_s is None else pred + (u_s - pred_s)
                if fo._newton(E, c, u, 1e-10, FULL_STEPS) < 0:
                    u = None
            if u is None:
                active, work, fact = actives[k], works[k], facts[k]
                if _pdas_banded(fo.ab, -c, active, p_ss, work, fact, lam, _MAX_ITER) < 0:
                    active[:] = False
                    if _pdas_banded(fo.ab, -c, active, p_ss, work, fact, lam, _MAX_ITER) < 0:
                        raise AnalysisInputError(
                            f"{cavitation} table (fed film): the Swift-Stieber active set did "
                            f"not settle in {_MAX_ITER} iterations")
                u = p_ss.copy()
                if jfo and fo._newton(E, c, u, 1e-10, FULL_STEPS) < 0:
                    u = p_ss.copy()
                    if fo.solve_pseudo_time(beta, u) < 0:
                        u = _continued_fed(fo, u_last[k], theta[j - 1] if j else None,
                                           theta[j], u_s, s_nodes[k + 1], s)
                    if u is None:
                        raise AnalysisInputError(
                            f"mass_conserving table (fed film): the semismooth Newton did not "
                            f"converge at eps {eps:.4g}, drive direction {beta:.4g} rad, "
                            f"supply ratio {s:.4g}")
            u_last2[k], u_last[k] = u_last[k], u
            u_s, pred_s = u, pred
            Pf[j, k], Ff[j, k] = fo.fields(u, s)
    # pressures at the solver's round-off are no pressurised cells (`JFO_PRESSURE_FLOOR`; the
    # scale: the row's largest pressure per |d| + sigma, about 1 or more, the fed cells at
    # s -> 1): else a film fed through a groove at ambient pressure (s = 0) under pure rotation
    # (theta = 0, every static state), which has no pressure at all, would get a pressurised
    # arc J that depends on the start of the Newton (not the s = 1 column: the drive's full
    # film, of any sign)
    fedp = Pf[:, :ns - 1]
    fedp[fedp < JFO_PRESSURE_FLOOR * np.max(Pf)] = 0.0
    phi, jp = _forces(g, Pf.reshape(n * ns, g.n), l_over_d)
    phi, jp = phi.reshape(n, ns), jp.reshape(n, ns)
    # J of the s = 1 column: the supply keeps every cell pressurised
    jp[:, ns - 1] = _forces(g, pq[None, :], l_over_d)[1][0]
    L = 2.0 * l_over_d
    jf = ((Ff.reshape(n, ns, nt, nz) / g.hc[None, None, :, None]).sum(axis=(2, 3))
          * g.dt * g.dz / L)
    return phi, jp, jf, phi_q
