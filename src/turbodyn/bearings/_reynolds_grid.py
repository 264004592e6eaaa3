"""The finite-volume grid of a finite-length film (shared by `reynolds` and `reynolds_table`).

Cell-centred grid in the frame of the line of centres, the film thickness at the cell centres
and faces, and the two-point-flux Poiseuille operator D (an SPD M-matrix); the discretisation is
described in `turbodyn.bearings.reynolds` and docs/film_model.md section 7.4; `feed_cells`: the
cells a feed covers. numpy and scipy.sparse only (no other turbodyn module), so that the film
table can build interpolation tables without importing the film kernels. Also the constants
and the direction coordinate of the mass-conserving film (JFO_*, jfo_sigma), shared by the
solver, its table and their twins.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp


@dataclass(frozen=True)
class _Grid:
    """The finite-volume grid of one film in the frame of the line of centres."""

    dt: float
    dz: float
    n: int
    tc: np.ndarray     # cell centres t' [rad]
    hc: np.ndarray     # h at the cell centres [m]
    hf: np.ndarray     # h at the faces t' + dt/2 [m]
    area: float        # cell area R dt dz [m^2]
    idx: np.ndarray    # (nt, nz) cell numbers, i * nz + j
    a_c: np.ndarray    # cells ...
    b_c: np.ndarray    # ... and their +t neighbours (periodic)
    g_t: np.ndarray    # conductance of the face i+1/2 of every cell [m^3/(s Pa)]
    g_end: np.ndarray  # (nt,) conductance of a cell at a film end to the ambient
    D: sp.csr_matrix   # pressure-flow operator: (D p)_c = net Poiseuille outflow of cell c


def _grid(R, L, C, mu, eps, nt, nz) -> _Grid:
    """Grid, film thickness and the two-point-flux Poiseuille operator (SPD M-matrix)."""
    dt = 2.0 * math.pi / nt
    dz = L / nz
    tc = dt * np.arange(nt)                      # cell centres, t' from the line of centres
    tf = tc + 0.5 * dt                           # face i+1/2
    hc = C * (1.0 - eps * np.cos(tc))
    hf = C * (1.0 - eps * np.cos(tf))
    area = R * dt * dz
    n = nt * nz
    idx = np.arange(n).reshape(nt, nz)           # cell (i, j) -> i * nz + j
    # conductances [m^3/(s Pa)]: circumferential faces, axial faces, the two end faces
    g_t = np.repeat(hf ** 3 / (12.0 * mu) * dz / (R * dt), nz)          # face i+1/2, per j
    g_z = hc ** 3 / (12.0 * mu) * R * dt / dz
    rows, cols, vals = [], [], []
    a_c = idx.ravel()
    b_c = np.roll(idx, -1, axis=0).ravel()       # neighbour in +t (periodic)
    pairs = [(a_c, b_c, g_t)]
    if nz > 1:
        pairs.append((idx[:, :-1].ravel(), idx[:, 1:].ravel(), np.repeat(g_z, nz - 1)))
    for a, b, g in pairs:  # two-point flux g (p_a - p_b) out of a, into b
        rows.extend([a, a, b, b])
        cols.extend([a, b, b, a])
        vals.extend([g, -g, g, -g])
    diag_end = np.zeros(n)
    g_end = 2.0 * g_z                            # half a cell to the ambient end
    diag_end[idx[:, 0]] += g_end
    diag_end[idx[:, -1]] += g_end
    D = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(n, n)) + sp.diags(diag_end)
    return _Grid(dt, dz, n, tc, hc, hf, area, idx, a_c, b_c, g_t, g_end, sp.csr_matrix(D))


def feed_cells(feed, R: float, L: float, nt: int, nz: int, phi: float = 0.0,
               feed_angle_rad: float = 0.0) -> np.ndarray:
    """(nt, nz) mask of the cells a groove or holes cover on the grid of `solve_reynolds`.

    The grid's cell centres are at t = phi + i 2 pi / nt (phi: the angle of the line of
    centres), z = -L/2 + (j + 1/2) L / nz. A groove covers the cells whose centre has
    |z - z_feed| <= width / 2 (at least the nearest axial row); a hole k, centred at
    (hole_angle + feed_angle + 2 pi k / n, z_feed), covers the cells whose centre lies inside
    its circle on the unwrapped film, (R dt)^2 + dz^2 <= (d / 2)^2, and at least the nearest one:
    a hole smaller than a cell is one cell (refine the mesh until R 2 pi / nt and L / nz are
    below the hole's diameter for its area to be resolved, docs/film_model.md section 7.3).
    """
    dt, dz = 2.0 * math.pi / nt, L / nz
    tc = phi + dt * np.arange(nt)
    zc = -0.5 * L + dz * (np.arange(nz) + 0.5)
    dzf = zc - feed.axial_position_m
    mask = np.zeros((nt, nz), dtype=bool)
    if feed.kind == "groove":
        band = np.abs(dzf) <= 0.5 * feed.groove_width_m * (1.0 + 1e-12)
        if not band.any():
            band[np.argmin(np.abs(dzf))] = True
        mask[:, band] = True
        return mask
    r2 = (0.5 * feed.hole_diameter_m) ** 2 * (1.0 + 1e-12)
    for k in range(int(feed.holes)):
        a = feed.hole_angle_rad + feed_angle_rad + 2.0 * math.pi * k / feed.holes
        dtf = np.angle(np.exp(1j * (tc - a)))            # wrapped to (-pi, pi]
        d2 = (R * dtf)[:, None] ** 2 + dzf[None, :] ** 2
        inside = d2 <= r2
        if not inside.any():
            inside[np.unravel_index(np.argmin(d2), d2.shape)] = True
        mask |= inside
    return mask


def _unit_drives(g, nz):
    """Right-hand sides of the drives (a, b) = (1, 0) and (0, 1): -(R dt dz C/2) sin t',
    +(R dt dz C/2) cos t' per cell (R = C = 1)."""
    kc = g.dt * g.dz / 2.0
    return (-kc * np.repeat(np.sin(g.tc), nz), kc * np.repeat(np.cos(g.tc), nz))


# --- the mass-conserving film (bearings.reynolds, its table and their compiled twins) -------

#: the mass-conserving film at eps below this is solved at this eps (its limit at the centre)
JFO_EPS_MIN = 1e-4
JFO_FULL_STEPS = 30    # mass-conserving Newton: steps before a solve counts as not converged
#: a mass-conserving film's cell counts as pressurised where its pressure exceeds this share of
#: the film's pressure scale: below it, the Newton's round-off (a film fed at ambient pressure
#: through a groove under pure rotation has no pressure at all, and its solution leaves
#: 1e-15 .. 1e-11 of the scale in some cells, which would decide the pressurised arc and the
#: cavitated share)
JFO_PRESSURE_FLOOR = 1e-12
JFO_PSEUDO_STEPS = 20  # pseudo-time continuation: steps before the quasi-static solve


JFO_KAPPA = 0.25       # stretch of the direction coordinate (jfo_sigma)
JFO_Z_MIN = 1e-3       # drives with a Couette part below JFO_Z_MIN eps |b|: solved at that ratio


def jfo_sigma(eps, theta):
    """The direction coordinate of the mass-conserving film: sigma = (theta + psi) / 2 with
    tan psi = lam tan theta (same quadrant), lam = JFO_KAPPA max(eps, JFO_EPS_MIN). The film
    changes across a layer of width ~ eps about the pure-squeeze directions theta = +-pi/2
    (there the surfaces no longer carry the fill of the cavitated zone round); sigma resolves
    it (d sigma / d theta = (1 + 1/lam) / 2 there, (1 + lam) / 2 at theta = 0, pi) and, in
    (eps, sigma), the layer sits still as eps changes. Odd in theta, sigma(theta + pi) =
    sigma(theta) + pi; broadcasts. The compiled twin is `_reynolds_patches._sigma`."""
    theta = np.asarray(theta, dtype=float)
    lam = JFO_KAPPA * np.maximum(np.asarray(eps, dtype=float), JFO_EPS_MIN)
    c, s = np.cos(theta), np.sin(theta)
    return theta + 0.5 * np.arctan2((lam - 1.0) * s * c, c * c + lam * s * s)


def jfo_theta_of_sigma(eps: float, sigma):
    """The inverse of `jfo_sigma` at one eps (safeguarded Newton on the monotone map)."""
    sigma = np.asarray(sigma, dtype=float)
    lam = JFO_KAPPA * max(eps, JFO_EPS_MIN)
    th = sigma.copy()
    lo, hi = sigma - 0.5 * math.pi, sigma + 0.5 * math.pi   # |sigma - theta| < pi / 4
    for _ in range(200):
        f = jfo_sigma(eps, th) - sigma
        if np.max(np.abs(f)) < 1e-15:
            break
        lo = np.where(f < 0.0, th, lo)
        hi = np.where(f > 0.0, th, hi)
        c, s = np.cos(th), np.sin(th)
        step = th - f / (0.5 * (1.0 + lam / (c * c + lam * lam * s * s)))
        th = np.where((step > lo) & (step < hi), step, 0.5 * (lo + hi))
    return th


def jfo_pseudo_time_sigmas(sigma0: float) -> np.ndarray:
    """1/dtau of the pseudo-time continuation of the mass-conserving Newton (shared with the
    compiled twin `_reynolds_jfo`): 16 sigma0, 4 sigma0, .. (factor 4, JFO_PSEUDO_STEPS
    steps), then 0 (the quasi-static problem itself); sigma0: the largest Couette diagonal
    over the largest cell volume."""
    return np.append(16.0 * sigma0 * 0.25 ** np.arange(JFO_PSEUDO_STEPS), 0.0)


def _forces(g, P, ld):
    """Psi (complex, line-of-centres frame, per unit drive) and J of pressure rows P (m, n)."""
    nt = g.tc.size
    L = 2.0 * ld
    Pm = P.reshape(P.shape[0], nt, -1)
    fr = -np.einsum("kij,i->k", Pm, np.cos(g.tc)) * g.area
    ft = -np.einsum("kij,i->k", Pm, np.sin(g.tc)) * g.area
    jp = np.einsum("kij,i->k", (Pm > 0.0).astype(float), 1.0 / g.hc) * g.dt * g.dz / L
    return (fr + 1j * ft) / (L ** 3 / 2.0), jp
