"""The fed film's part of the Reynolds film tables (`reynolds_table`, docs/film_model.md
section 7.8): the feed made dimensionless and its key, the supply-ratio nodes, the node solves
of a fed half-Sommerfeld film, the local slopes in s and the supply force's interpolation,
and the parallel map over a table's rows (`_map_rows`). numpy and scipy only."""
from __future__ import annotations

import logging
import math
import multiprocessing as mp
import os
import threading
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import scipy.sparse as sp
from scipy.interpolate import CubicSpline
from scipy.sparse.linalg import splu

from ._reynolds_grid import _forces, _unit_drives, feed_cells

log = logging.getLogger(__name__)

N_S = 14           # supply-ratio nodes of a fed film's table (s = sigma / (|d| + sigma))
N_HOLE_AVG = 8      # hole positions per hole pitch that a fed film's table averages over
# the same for the fed Swift-Stieber and mass-conserving tables (docs/film_model.md 7.8, 7.11)
N_S_CAV = 16
N_HOLE_AVG_CAV = 2


def feed_key(feed) -> str:
    """The key of a feed made dimensionless by the film radius (`nondimensional_feed`)."""
    if feed is None:
        return ""
    if feed.kind == "groove":
        return f"groove z={feed.axial_position_m!r} w={feed.groove_width_m!r}"
    return f"holes n={int(feed.holes)} z={feed.axial_position_m!r} d={feed.hole_diameter_m!r}"


def nondimensional_feed(feed, radius_m: float):
    """The feed with its lengths divided by the film radius (the tables' R = 1), angle 0."""
    if feed is None:
        return None
    from ..model.components import Feed
    return Feed(feed.kind, feed.axial_position_m / radius_m,
                None if feed.groove_width_m is None else feed.groove_width_m / radius_m,
                feed.holes, None if feed.hole_diameter_m is None
                else feed.hole_diameter_m / radius_m, 0.0)


def s_nodes_of(n_s: int) -> np.ndarray:
    """Supply-ratio nodes: smoothstep-spaced on [0, 1] (crowded at s = 0, where the clip first
    gives way, and at s = 1, the large supply ratios Pi = s / (1 - s))."""
    xi = np.linspace(0.0, 1.0, n_s)
    return xi * xi * (3.0 - 2.0 * xi)


def _nodes_half_sommerfeld_fed(g, nt, nz, beta, s_nodes, ld, feed):
    """A fed half-Sommerfeld film: per feed position (one for a groove; N_HOLE_AVG over one
    hole pitch by `hole_positions`, averaged) the full film with the fed cells held (0 for
    the two unit drives p_a, p_b; 1 for the supply field p_q), one LU. The pressure per
    (|d| + sigma) is clip((1 - s) p_d + s p_q), p_d = cos beta p_a + sin beta p_b; returned:
    the supply field's force Phi_q and, per (beta, s), the drive part H = force of
    (clip((1 - s) p_d + s p_q) - s p_q) / (1 - s) (at s = 1 its limit, the force of p_d: the
    supply keeps every cell pressurised), and the pressurised-arc J."""
    L = 2.0 * ld
    angles = hole_positions(feed, N_HOLE_AVG, nt)
    ra, rb = _unit_drives(g, nz)
    H = np.zeros((beta.size, s_nodes.size), dtype=complex)
    jp = np.zeros((beta.size, s_nodes.size))
    phi_q = 0.0j
    D = sp.csr_matrix(g.D)
    for a in angles:
        fed = feed_cells(feed, 1.0, L, nt, nz, 0.0, a).ravel()
        free = ~fed
        lu = splu(sp.csc_matrix(D[free][:, free]))
        pa, pb, pq = np.zeros(g.n), np.zeros(g.n), fed.astype(float)
        pa[free] = lu.solve(ra[free])
        pb[free] = lu.solve(rb[free])
        pq[free] = lu.solve(-(D[free][:, fed] @ np.ones(int(fed.sum()))))
        phi_q += _forces(g, pq[None, :], ld)[0][0] / len(angles)
        drive = np.outer(np.cos(beta), pa) + np.outer(np.sin(beta), pb)
        for k, sk in enumerate(s_nodes):
            if sk < 1.0:
                full = np.maximum((1.0 - sk) * drive + sk * pq[None, :], 0.0)
                f, j = _forces(g, (full - sk * pq[None, :]) / (1.0 - sk), ld)
                j = _forces(g, full, ld)[1]
            else:
                f, j = _forces(g, drive, ld)
                j = _forces(g, np.broadcast_to(pq, drive.shape), ld)[1]
            H[:, k] += f / len(angles)
            jp[:, k] += j / len(angles)
    return H, jp, phi_q


S_STRETCH_CAV = 1.4     # .. in xi^S_STRETCH_CAV: more nodes towards s = 0
S_RULE_CAV = f"lobatto^{S_STRETCH_CAV!r}"   # the rule of those nodes (in the cache key)


def s_nodes_cav(n_s: int) -> np.ndarray:
    """Supply-ratio nodes of a fed Swift-Stieber / mass-conserving table: Chebyshev-Lobatto
    on [0, 1] in a stretched coordinate, s = (1 - cos(pi xi^1.4)) / 2, crowded at both ends
    (s ~ xi^2.8 at 0): as s -> 0 the mass-conserving
    film changes fast (it starves at s = 0), and just below s = 1 lies the kink s* where the
    supply first keeps the whole film full (H constant above it); the nodes above the kink
    cost no iteration (docs/film_model.md sections 7.8, 7.11)."""
    xi = np.linspace(0.0, 1.0, n_s) ** S_STRETCH_CAV
    s = 0.5 * (1.0 - np.cos(math.pi * xi))
    s[0], s[-1] = 0.0, 1.0
    return s


def _s_slopes(s, y, axis):
    """d/ds of node values y along `axis` at the nodes s: the derivative of the parabola through
    each node and its two neighbours (one-sided at the ends); local, linear in y, exact for
    quadratics."""
    y = np.moveaxis(y, axis, 0)
    n = s.size
    d = np.empty_like(y)
    for k in range(n):
        i = min(max(k - 1, 0), n - 3)
        x0, x1, x2 = s[i], s[i + 1], s[i + 2]
        x = s[k]
        w0 = (2 * x - x1 - x2) / ((x0 - x1) * (x0 - x2))
        w1 = (2 * x - x0 - x2) / ((x1 - x0) * (x1 - x2))
        w2 = (2 * x - x0 - x1) / ((x2 - x0) * (x2 - x1))
        d[k] = w0 * y[i] + w1 * y[i + 1] + w2 * y[i + 2]
    return np.moveaxis(d, 0, axis)


def supply_force(t: ReynoldsTable, eps):
    """Phi_q(eps) of a fed film's table (not-a-knot spline in u, linear below the first
    node); the supply field's force is (mu R L^3 / (2 C^2)) sigma (eps_c / eps) Phi_q."""
    eps = np.asarray(eps, float)
    chi = np.arccos(np.clip(eps, 0.0, 1.0))
    u = np.log(np.where(chi > 0, chi, np.nan))
    cs = CubicSpline(t.u, np.stack([t.q.real, t.q.imag], axis=-1), axis=0)
    uq = np.clip(u, t.u[0], t.u[-1])
    v = cs(uq) + cs(uq, 1) * np.minimum(u - t.u[0], 0.0)[..., None]
    return v[..., 0] + 1j * v[..., 1]


def hole_positions(feed, n_avg: int, n_circumferential: int) -> list[float]:
    """The feed angles (from the line of centres, a cell centre of the grid) that a table
    averages over: 0 for a groove; for holes n_avg positions over one hole pitch, spread over
    the pitch and over the cell. On the grid a hole is the patch of cells whose centres lie
    in its circle (`feed_cells`), so the film depends on where the hole's centre falls between
    cell centres (its offset o, in cells) as much as on where it is in the pitch; positions all
    at one offset (o = 0 or 1/2, as equally spaced positions on a matching grid fall) average
    the pitch but not that quantisation. Here the positions come in mirror pairs (a, pitch - a):
    pair k near pitch (k + 1/2) / n_avg, its first angle moved to the offset
    o_k = (k + 1/2) / n_avg from the nearest cell centre (the pair's offsets are +-o_k; the
    set is its own mirror image t' -> -t', as the half-range tables need); an odd n_avg adds
    pitch / 2. The offsets are then the midpoints of n_avg / 2 equal parts of [0, 1/2]
    (mirror images give the rest): against the average over 192 positions per pitch on 96 x 32
    the 2-position set is 2-5 times closer than two positions on cell centres
    (docs/film_model.md section 7.8; `test_hole_positions_average_the_cell_quantisation`)."""
    if feed.kind == "groove":
        return [0.0]
    n = int(n_avg)
    pitch = 2.0 * math.pi / feed.holes
    cell = 2.0 * math.pi / n_circumferential
    first, second = [], []
    for k in range(n // 2):
        o = (k + 0.5) / n
        a = cell * (round(pitch * (k + 0.5) / (n * cell) - o) + o)
        first.append(a)
        second.append(pitch - a)
    middle = [0.5 * pitch] if n % 2 else []
    return first + middle + second[::-1]


def _nodes_cavitating_fed(ld, eps, nt, nz, theta, s_nodes, feed, cavitation, n_avg):
    """A fed Swift-Stieber or mass-conserving film at one eccentricity, averaged over the
    feed positions (`hole_positions`): the drive part H = (Phi - s Phi_q) / (1 - s) per
    (theta, s) (at s = 1 the drive's full-film force), J and J_fill, and Phi_q
    (`_reynolds_fed_nodes.nodes_fed`)."""
    from ._reynolds_fed_nodes import nodes_fed   # numba
    angles = hole_positions(feed, n_avg, nt)
    L = 2.0 * ld
    phi = jp = jf = 0.0
    phi_q = 0.0j
    for a in angles:
        fed = feed_cells(feed, 1.0, L, nt, nz, 0.0, a)
        p, j, f, q = nodes_fed(ld, eps, nt, nz, theta, s_nodes, fed, cavitation)
        phi = phi + p / len(angles)
        jp = jp + j / len(angles)
        jf = jf + f / len(angles)
        phi_q += q / len(angles)
    H = np.array(phi)
    sk = s_nodes[:-1]
    H[:, :-1] = (phi[:, :-1] - sk[None, :] * phi_q) / (1.0 - sk[None, :])
    return H, jp, jf, phi_q


def _fed_row(args):
    """One row (eccentricity) of a fed Swift-Stieber / mass-conserving table: its node solves
    (`_nodes_cavitating_fed`; module level, so that a process pool can run it)."""
    return _nodes_cavitating_fed(*args)


def _map_rows(fn, args, workers: int) -> list:
    """fn over the independent rows' arguments, in order, on `workers` workers: one, in this
    process; more, a process pool (fork; the fed node loops hold the GIL for much of their
    time, so threads do not scale) where this process runs a single Python thread and is no
    daemon, else a thread pool. Each row is the same call on the same inputs whichever way it
    runs, so the table does not depend on the number of workers
    (tests/test_reynolds_fed_cavitation.py)."""
    workers = max(1, min(int(workers), len(args)))
    if workers == 1:
        return [fn(a) for a in args]
    if ("fork" in mp.get_all_start_methods() and threading.active_count() == 1
            and not mp.current_process().daemon):   # a daemon may not start processes
        with ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("fork")) as pool:
            return list(pool.map(fn, args))
    with ThreadPoolExecutor(max_workers=workers) as pool:
        return list(pool.map(fn, args))


def _threads() -> int:
    """Workers of a table build: $TURBODYN_NUM_THREADS (at least 1; not an integer: a warning
    and 1), else the cores this process may run on (at most 8)."""
    env = os.environ.get("TURBODYN_NUM_THREADS", "").strip()
    if env:   # the rule of analysis.threads.worker_threads, which reads the same variable
        try:
            return max(1, int(env))
        except ValueError:
            log.warning("TURBODYN_NUM_THREADS=%r is not an integer: using 1 thread", env)
            return 1
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cores = os.cpu_count() or 1
    return max(1, min(cores, 8))
