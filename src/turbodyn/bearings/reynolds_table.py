"""Interpolation tables of the finite-length Reynolds film: the fast path of every analysis.

For the ``half_sommerfeld`` and ``reynolds_swift_stieber`` cavitation models (feed at ambient
pressure) the discrete Reynolds problem of `turbodyn.bearings.reynolds` reduces to two
variables per film geometry and mesh (docs/film_model.md section 7.8):

* Its right-hand side, the Couette and squeeze terms of every cell, is
  (R dt dz C / 2)(a sin t' - b cos t') in the frame of the line of centres (angle t' from it),
  a = w eps s_d - 2 v_t / C, b = 2 v_r / C, w = omega_inner + omega_outer,
  s_d = sin(dt/2) / (dt/2) (the exact face difference of h). In complex numbers, with the
  eccentricity eps_c = (x + i y) / C, the drive is d = w s_d eps_c + 2 i (vx + i vy) / C.
* The full-film solution is linear in d; the half-Sommerfeld clip max(p, 0) and the
  Swift-Stieber complementarity problem are positively homogeneous. So the pressure is |d|
  times the solution for a unit drive, and by the rotational symmetry of the film

      F = fx + i fy = (mu R L^3 / (2 C^2)) d Psi(eps, theta),   theta = arg(eps_c) - arg(d),

  with Psi depending only on L/D, the cavitation model and the mesh. The shear torque over the
  pressurised cells only (`CouetteArc.PRESSURISED`) is mu R^3 L (omega_o - omega_i) / C times
  J(eps, theta), the same reduction; over the full circumference it is 2 pi / sqrt(1 - eps^2)
  in closed form (f = 1 everywhere).

`build_table` solves the discrete problem at the nodes of a (chi, theta) grid, eps = cos(chi),
u = log(chi) uniform on [log(acos(EPS_MAX)), log(pi / 2)] (nodes crowd towards eps -> 1, where
the force grows like (1 - eps^2)^-2), theta uniform and periodic; it stores (1 - eps^2)^(M/2)
Psi (M = `M_REGULAR`) and sqrt(1 - eps^2) J, which stay bounded, with the node derivatives of
their tensor-product cubic spline (not-a-knot in u, periodic in theta), so that the compiled
evaluation (`_film_kernels.reynolds_table_forces`) is a bicubic Hermite patch with analytic
derivatives. Beyond EPS_MAX the regular parts continue linearly in u.

The mass-conserving (JFO) film, quasi-static in the frame that turns with the line of centres
(docs/film_model.md section 7.11), reduces the same way with the same drive d; its table has a
fourth output (the fill-weighted Couette integral J_fill, `TB_FILL`), holds only the drives
with a forward Couette part (theta in [-pi/2, pi/2], `TB_HALF`: the others are mirror images,
Psi(theta) = -conj(Psi(-pi - theta))), and its direction coordinate is stretched
(`reynolds.jfo_sigma`, `TB_KAPPA`) to resolve the layer about pure squeeze. Its node solves are
the compiled semismooth Newton of `_reynolds_jfo`. With a supply pressure (a feed: groove or
holes) the problem is homogeneous in (drive, supply) jointly: the supply ratio
s = sigma / (|d| + sigma) is a third variable (`_reynolds_fed`; the fed Swift-Stieber and
mass-conserving node solves in `_reynolds_fed_nodes.nodes_fed`).

Tables are built once per (L/D, cavitation, mesh) and cached in memory and on disk
(`cache_dir()`: ``$TURBODYN_CACHE_DIR`` or ``$XDG_CACHE_HOME/turbodyn`` or
``~/.cache/turbodyn``, subfolder ``reynolds_tables``; a folder that cannot be written only
costs the rebuild). This module uses numpy and scipy only (no film kernels), so the film table
can pack a table into a film's parameter block.
"""
from __future__ import annotations

import hashlib
import logging
import math
import os
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.sparse as sp
from scipy.interpolate import CubicHermiteSpline, CubicSpline
from scipy.sparse.linalg import splu

from ..errors import AnalysisInputError
from ._reynolds_fed import (N_HOLE_AVG, N_HOLE_AVG_CAV, N_S, N_S_CAV, S_RULE_CAV,  # noqa: F401
                            _fed_row, _map_rows, _nodes_half_sommerfeld_fed, _s_slopes,
                            _threads,
                            feed_key, nondimensional_feed, s_nodes_cav, s_nodes_of,
                            supply_force)
from ._reynolds_grid import (JFO_EPS_MIN, JFO_KAPPA, JFO_Z_MIN, _forces, _grid, _unit_drives,
                             jfo_sigma, jfo_theta_of_sigma)
from ._reynolds_jfo import _pdas_banded, nodes_mass_conserving
from ._reynolds_jfo_band import (JFO_Z_REG, _hermite_values, _spline_data,  # noqa: F401
                                 jfo_node_data)
from ._reynolds_layout import FED_TABULATED_CAVITATION as FED_CAVITATION
from ._reynolds_layout import (S_COMPLEMENT_MIN, TABULATED_CAVITATION, TB_CHI0,  # noqa: F401
                               TB_DATA, TB_DU, TB_EMIN, TB_FILL, TB_HALF, TB_KAPPA, TB_M,
                               TB_NOUT, TB_NS, TB_NTH, TB_NU, TB_NVAL, TB_SINC, TB_U0)
from ._reynolds_table_file import read_table_file, write_table_file

__all__ = ["TABULATED_CAVITATION", "N_U", "N_THETA", "EPS_MAX", "M_REGULAR", "JFO_Z_REG",
           "ReynoldsTable", "build_table", "reynolds_table", "reynolds_block", "cache_dir",
           "table_block", "table_values", "table_forces_reference", "clear_memory_cache",
           "jfo_node_data"]

log = logging.getLogger(__name__)

#: cavitation models with a table (the others stay with the reference solver)
N_U = 32            # eccentricity nodes
N_THETA = 96       # drive-direction nodes (periodic)
EPS_MAX = 0.99      # last eccentricity node
M_REGULAR = 3.0     # the table holds (1 - eps^2)^(M/2) Psi
TABLE_VERSION = 3   # bump when the node values or the layout change (names the cache files)
JFO_TABLE_VERSION = 1  # the same for the mass-conserving tables (their own name and version)
FED_CAV_TABLE_VERSION = 4  # the same for the fed Swift-Stieber and mass-conserving tables
HOLE_RULE = "offsets"   # the rule of the hole positions a fed table averages over (its key)
_MAX_ITER = 200

# the layout of the block `table_block` returns (offsets TB_* from its start): _reynolds_layout


@dataclass(frozen=True)
class ReynoldsTable:
    """Node values of one table (see the module docstring)."""

    l_over_d: float
    cavitation: str
    mesh: tuple[int, int]
    u: np.ndarray          # (N_U,) log(chi), uniform, ascending (eps from EPS_MAX down to 0)
    theta: np.ndarray      # (N_THETA,) uniform on [0, 2 pi)
    g: np.ndarray          # (N_U, N_THETA) complex: (1 - eps^2)^(M/2) Psi
    kj: np.ndarray         # (N_U, N_THETA): sqrt(1 - eps^2) J
    sinc: float            # s_d of the mesh
    m: float               # M_REGULAR
    build_s: float         # seconds the node solves took (0.0 when read from the cache)
    # a fed film (feed groove / holes): the supply-ratio nodes s (uniform on [0, 1]); g and kj
    # then have a third axis over s. None: no feed (g, kj are (N_U, N_THETA))
    s: np.ndarray | None = None
    feed: str = ""         # the feed's key (`feed_key`), "" without feed
    q: np.ndarray | None = None  # (N_U,) complex: Phi_q, the supply field's force (fed film)
    kjf: np.ndarray | None = None  # (N_U, N_THETA) sqrt(1 - eps^2) J_fill (mass-conserving only)
    kappa: float = 0.0     # stretch of the direction coordinate (0: the nodes are theta itself)
    half: bool = False     # nodes on [-pi/2, pi/2] only (the rest: mirror images), not periodic

    @property
    def eps(self) -> np.ndarray:
        return np.cos(np.exp(self.u))


def _check(l_over_d, cavitation, mesh):
    if cavitation not in TABULATED_CAVITATION:
        raise AnalysisInputError(
            f"cavitation {cavitation!r} has no interpolation table (only "
            f"{', '.join(repr(c) for c in TABULATED_CAVITATION)} reduce to eccentricity and "
            f"drive direction); it is evaluated by bearings.reynolds.solve_reynolds only")
    if not (math.isfinite(l_over_d) and l_over_d > 0.0):
        raise AnalysisInputError(f"l_over_d: got {l_over_d!r}, must be finite and > 0")
    nt, nz = (int(v) for v in mesh)
    if nt < 8 or nt % 2 or nz < 2:
        raise AnalysisInputError(f"mesh: got {mesh!r}, must be two integers, n_circumferential "
                                 f"even and >= 8, n_axial >= 2")
    return nt, nz


# --- node solves --------------------------------------------------------------------------

def _nodes_half_sommerfeld(g, nz, beta, ld):
    """Full film (no feed) solved once for the two unit drives; the clip for every beta."""
    lu = splu(sp.csc_matrix(g.D))
    ra, rb = _unit_drives(g, nz)
    pa, pb = lu.solve(ra), lu.solve(rb)
    P = np.maximum(np.outer(np.cos(beta), pa) + np.outer(np.sin(beta), pb), 0.0)
    return _forces(g, P, ld)


class _FoldedLCP:
    """The Swift-Stieber problem of one grid with the feed column (t' = pi, p = 0) removed,
    folded about the mid-plane z = 0 (the solution is symmetric; the Galerkin fold P^T D P is
    exact for it) and ordered column by column from the feed around to the feed, so that the
    operator is banded (half bandwidth = cells per folded column) and each active-set step is
    one banded Cholesky solve. The LCP solution is unique (D is an M-matrix), so it is the
    reference solver's, whatever the starting active set."""

    def __init__(self, g, nt, nz):
        nzh = (nz + 1) // 2
        jh = np.minimum(np.arange(nz), nz - 1 - np.arange(nz))
        order = [(nt // 2 + 1 + k) % nt for k in range(nt - 1)]
        colpos = -np.ones(nt, dtype=np.int64)
        colpos[order] = np.arange(nt - 1)
        m = colpos[:, None] * nzh + jh[None, :]
        m[nt // 2, :] = -1
        m = m.ravel()
        keep = m >= 0
        self.nh = (nt - 1) * nzh
        self.P = sp.csr_matrix((np.ones(int(keep.sum())), (np.flatnonzero(keep), m[keep])),
                               shape=(g.n, self.nh))
        self.Dh = sp.csr_matrix(self.P.T @ g.D @ self.P)
        self.ab = np.zeros((self.nh, nzh + 1))  # ab[j, k] = Dh[j + k, j]
        for k in range(nzh + 1):
            self.ab[:self.nh - k, k] = self.Dh.diagonal(-k)
        self.bw = nzh

        self.work = np.empty_like(self.ab)
        self.fact = np.zeros(self.nh + 1, dtype=np.int64)
        self.lam = np.empty(self.nh)

    def solve(self, rhs_h, warm):
        active = warm.copy()
        p = np.empty(self.nh)
        it = _pdas_banded(self.ab, rhs_h, active, p, self.work, self.fact, self.lam, _MAX_ITER)
        if it < 0:
            active[:] = False  # a warm start that wandered: start cold
            it = _pdas_banded(self.ab, rhs_h, active, p, self.work, self.fact, self.lam,
                              _MAX_ITER)
        if it < 0:
            raise AnalysisInputError("reynolds_swift_stieber table: the active-set iteration "
                                     f"did not settle in {_MAX_ITER} iterations")
        return p, active


def _nodes_swift_stieber(g, nt, nz, beta, ld):
    lcp = _FoldedLCP(g, nt, nz)
    ra, rb = _unit_drives(g, nz)
    ra_h, rb_h = lcp.P.T @ ra, lcp.P.T @ rb
    P = np.empty((beta.size, g.n))
    active = np.zeros(lcp.nh, dtype=bool)
    for k, b in enumerate(beta):  # neighbouring directions: the last active set is close
        ph, active = lcp.solve(math.cos(b) * ra_h + math.sin(b) * rb_h, active)
        P[k] = lcp.P @ ph
    return _forces(g, P, ld)


def build_table(l_over_d: float, cavitation: str, mesh=(96, 32), *, n_u: int = N_U,
                n_theta: int = N_THETA, eps_max: float = EPS_MAX, feed=None,
                n_s: int | None = None, n_avg: int | None = None) -> ReynoldsTable:
    """Solve the node values of one table (no cache; `reynolds_table` caches). `feed`: a
    groove or holes made dimensionless by the film radius (`nondimensional_feed`); the table
    then has the supply ratio s as its third variable (n_s nodes, default N_S for a
    half-Sommerfeld film, N_S_CAV otherwise; n_avg hole positions per pitch for the
    Swift-Stieber and mass-conserving films, default N_HOLE_AVG_CAV)."""
    nt, nz = _check(l_over_d, cavitation, mesh)
    if feed is not None and cavitation not in FED_CAVITATION:
        raise AnalysisInputError(
            f"cavitation {cavitation!r} with a feed (groove or holes) has no interpolation "
            f"table (only {', '.join(repr(c) for c in FED_CAVITATION)}); it is evaluated by "
            "bearings.reynolds.solve_reynolds only")
    cav_fed = feed is not None and cavitation != "half_sommerfeld"
    if cav_fed:   # the fed Swift-Stieber / mass-conserving tables: their own s and hole nodes
        n_s = N_S_CAV if n_s is None else n_s
        n_avg = N_HOLE_AVG_CAV if n_avg is None else n_avg
    else:
        n_s = N_S if n_s is None else n_s
        n_avg = N_HOLE_AVG
    s_nodes = None if feed is None else (s_nodes_cav(n_s) if cav_fed else s_nodes_of(n_s))
    q_tab = None if feed is None else np.zeros(n_u, dtype=complex)
    # half range of directions (the rest: mirror images): the mass-conserving film, and a fed
    # Swift-Stieber film (its feed is its own mirror image; halves the node solves)
    jfo = cavitation == "mass_conserving"
    half = jfo or (feed is not None and cavitation == "reynolds_swift_stieber")
    if half and n_theta % 2:
        raise AnalysisInputError(f"n_theta: got {n_theta}, must be even")
    t0 = time.perf_counter()
    u = np.linspace(math.log(math.acos(eps_max)), math.log(0.5 * math.pi), n_u)
    if half:  # sigma nodes on [-pi/2, pi/2] (the mirror images make up the rest)
        n_theta = n_theta // 2 + 1
        theta = math.pi * (np.arange(n_theta) - n_theta // 2) / (n_theta - 1)
        theta[n_theta // 2] = 0.0
    else:
        theta = 2.0 * math.pi * np.arange(n_theta) / n_theta
    kappa = JFO_KAPPA if jfo else 0.0
    m = M_REGULAR
    shape = (n_u, n_theta) if feed is None else (n_u, n_theta, n_s)
    g_tab = np.empty(shape, dtype=complex)
    kj = np.empty(shape)
    kjf = np.empty(shape) if jfo else None

    def row_nodes(i):
        """(eps, k, directions th) of row i."""
        chi = math.exp(u[i])
        eps = 0.0 if i == n_u - 1 else math.cos(chi)
        k = 1.0 if i == n_u - 1 else math.sin(chi)
        th = theta
        if jfo:  # the directions of this row's nodes; the pure-squeeze ends: their limit
            th = jfo_theta_of_sigma(eps, theta)
            cap = 0.5 * math.pi - JFO_Z_MIN * max(eps, JFO_EPS_MIN)
            th = np.clip(th, -cap, cap)
            th[n_theta // 2] = 0.0
        return eps, k, th

    def row(i):
        eps, k, th = row_nodes(i)
        g = _grid(1.0, 2.0 * l_over_d, 1.0, 1.0, eps, nt, nz)
        beta = -th  # drive direction from the line of centres
        if feed is not None and cavitation == "half_sommerfeld":
            phi, jp, q_tab[i] = _nodes_half_sommerfeld_fed(g, nt, nz, beta, s_nodes,
                                                           l_over_d, feed)
            g_tab[i] = k ** m * np.exp(1j * theta)[:, None] * phi
            kj[i] = k * jp
            return
        if cavitation == "half_sommerfeld":
            phi, jp = _nodes_half_sommerfeld(g, nz, beta, l_over_d)
        elif cavitation == "reynolds_swift_stieber":
            phi, jp = _nodes_swift_stieber(g, nt, nz, beta, l_over_d)
        else:
            phi, jp, kjf[i] = nodes_mass_conserving(l_over_d, eps, nt, nz, th)
            kjf[i] *= k
        g_tab[i] = k ** m * np.exp(1j * th) * phi   # Psi = e^{i theta} Phi (drive frame)
        kj[i] = k * jp

    if cav_fed:   # a fed Swift-Stieber or mass-conserving film: independent rows, in parallel
        from ._reynolds_fed_nodes import nodes_fed  # noqa: F401  (numba: import before a fork)
        nodes = [row_nodes(i) for i in range(n_u)]
        out = _map_rows(_fed_row, [(l_over_d, eps, nt, nz, th, s_nodes, feed, cavitation, n_avg)
                                   for eps, _, th in nodes], _threads())
        for i, ((_, k, th), (phi, jp, jf, q)) in enumerate(zip(nodes, out)):
            g_tab[i] = k ** m * np.exp(1j * th)[:, None] * phi
            kj[i] = k * jp
            q_tab[i] = q
            if kjf is not None:
                kjf[i] = k * jf
    else:   # the rows are independent; the active-set kernel releases the GIL
        with ThreadPoolExecutor(max_workers=_threads()) as pool:
            list(pool.map(row, range(n_u)))
    if cavitation == "half_sommerfeld":
        # at eps = 0 every direction is the same film: one value (the mean of the grid's
        # slightly direction-dependent ones), so that the table is smooth on the disc. Not so
        # with a feed: it sits at the max-film line, opposite the line of centres, however
        # small eps is (the film is discontinuous at the centre, as the reference solver's)
        # (a fed film: per s; the feed's supply field is axisymmetric, a groove's exactly,
        # the holes' in the average over their passage, so it does not break this)
        g_tab[-1] = g_tab[-1].mean(axis=0)
        kj[-1] = kj[-1].mean(axis=0)
        if q_tab is not None:
            q_tab[-1] = 0.0   # a concentric fed film: no supply force (the average's symmetry)
    sinc = math.sin(math.pi / nt) / (math.pi / nt)
    return ReynoldsTable(float(l_over_d), cavitation, (nt, nz), u, theta, g_tab, kj, sinc, m,
                         time.perf_counter() - t0, s_nodes, feed_key(feed), q_tab, kjf, kappa,
                         half)


# --- cache ----------------------------------------------------------------------------------

_MEMORY: dict = {}
_BLOCKS: dict = {}
_LOCK = threading.Lock()


def cache_dir() -> Path:
    """Folder of the table files: $TURBODYN_CACHE_DIR, else $XDG_CACHE_HOME/turbodyn, else
    ~/.cache/turbodyn; the tables go to its subfolder ``reynolds_tables``."""
    env = os.environ.get("TURBODYN_CACHE_DIR")
    if env:
        base = Path(env)
    else:
        xdg = os.environ.get("XDG_CACHE_HOME")
        base = (Path(xdg) if xdg else Path.home() / ".cache") / "turbodyn"
    return base / "reynolds_tables"


def _key(l_over_d, cavitation, mesh, feed=None):
    if feed is None:
        fed = ""
    elif cavitation == "half_sommerfeld":
        fed = f" feed=({feed_key(feed)}) s={N_S} avg={N_HOLE_AVG} {HOLE_RULE}"
    else:
        fed = (f" feed=({feed_key(feed)}) s={N_S_CAV} {S_RULE_CAV} avg={N_HOLE_AVG_CAV} "
               f"{HOLE_RULE} fed-v{FED_CAV_TABLE_VERSION}")
    head = (f"jfo-v{JFO_TABLE_VERSION} kappa={JFO_KAPPA!r} eps_min={JFO_EPS_MIN!r}"
            if cavitation == "mass_conserving" else f"v{TABLE_VERSION}")
    return (f"{head} ld={float(l_over_d)!r} {cavitation} mesh={mesh[0]}x{mesh[1]} "
            f"grid={N_U}x{N_THETA} eps_max={EPS_MAX!r} m={M_REGULAR!r}{fed}")


def clear_memory_cache() -> None:
    """Forget the tables held in memory (the files stay)."""
    with _LOCK:
        _MEMORY.clear()
        _BLOCKS.clear()


def reynolds_table(l_over_d: float, cavitation: str, mesh=(96, 32), feed=None
                   ) -> ReynoldsTable:
    """The table of (L/D, cavitation, mesh, dimensionless feed): from memory, else from the
    disk cache, else built (and written to the cache)."""
    mesh = tuple(int(v) for v in mesh)
    _check(l_over_d, cavitation, mesh)
    key = _key(l_over_d, cavitation, mesh, feed)
    with _LOCK:
        if key in _MEMORY:
            return _MEMORY[key]
        path = cache_dir() / (hashlib.sha1(key.encode()).hexdigest()[:20] + ".npz")
        fields = read_table_file(path, key)
        table = None if fields is None else ReynoldsTable(*fields)
        if table is None:
            table = build_table(l_over_d, cavitation, mesh, feed=feed)
            log.info("Reynolds film table %s built in %.1f s", key, table.build_s)
            write_table_file(path, key, table)
        _MEMORY[key] = table
        return table


# --- packing for compiled code, and the numpy twin of the evaluation -----------------------

def _node_data(t: ReynoldsTable) -> np.ndarray:
    """(N_U, N_THETA, TB_NOUT, TB_NVAL): value, d/du, d/dtheta, d2/(du dtheta) of the tensor
    cubic spline (not-a-knot in u, periodic in theta) of each output at each node. A fed
    film's table: (2 N_S, N_U, N_THETA, TB_NOUT, TB_NVAL), the slabs of the values at the
    s nodes, then those of their d/ds (`_s_slopes`: local, so that the clipped small-s nodes
    do not ripple the nodes where the supply keeps the film positive, and linear in the data,
    so that the patch in (u, theta) and the Hermite cubic in s commute). A mass-conserving
    table: `jfo_node_data` (its band about pure squeeze regularised)."""
    if t.s is not None:
        # the force outputs as G = (1 - s) H: below the kink s* (where the supply first keeps
        # the film full) the drive part H grows like 1 / (1 - s) up to the full film's H(1),
        # and where s* lies close to 1 (large eps: H 10, 32, 362 at s 0.92, 0.98, 1) the cubic
        # in s through H overshot to forces of the wrong sign between the last nodes; G stays
        # bounded (0 at s = 1). The kernels divide by 1 - s (`_drive_part`).
        gs = t.g * (1.0 - t.s)[None, None, :]
        outs = [gs.real, gs.imag, t.kj] + ([] if t.kjf is None else [t.kjf])
        ds = _s_slopes(t.s, np.stack(outs, axis=-1), axis=2)
        # at s = 1: dG/ds = -H(1), the full film's drive part (exact; G's limit there)
        ds[:, :, -1, 0], ds[:, :, -1, 1] = -t.g[:, :, -1].real, -t.g[:, :, -1].imag
        slabs = []
        for k in range(t.s.size):
            slabs.append(_node_data(_s_slab(t, gs[:, :, k], t.kj[:, :, k],
                                            None if t.kjf is None else t.kjf[:, :, k])))
        for k in range(t.s.size):
            slabs.append(_node_data(_s_slab(t, ds[:, :, k, 0] + 1j * ds[:, :, k, 1],
                                            ds[:, :, k, 2],
                                            None if t.kjf is None else ds[:, :, k, 3])))
        return np.stack(slabs)
    if t.half and t.kjf is not None:
        return jfo_node_data(t)
    return _spline_data(t, np.stack([t.g.real, t.g.imag, t.kj, _kjf(t)], axis=-1))


def _s_slab(t: ReynoldsTable, g, kj, kjf) -> ReynoldsTable:
    """The (u, theta) table of one s slab of a fed film's table (its direction nodes, stretch
    and half range; J_fill where the table has it)."""
    return ReynoldsTable(t.l_over_d, t.cavitation, t.mesh, t.u, t.theta, g, kj, t.sinc, t.m,
                         0.0, kjf=kjf, kappa=t.kappa, half=t.half)


def _kjf(t: ReynoldsTable) -> np.ndarray:
    """k J_fill of a table: its own (mass-conserving) or 2 pi (f = 1: the closed form)."""
    return t.kjf if t.kjf is not None else np.full(t.kj.shape, 2.0 * math.pi)


def reynolds_block(l_over_d: float, cavitation: str, mesh=(96, 32), feed=None) -> np.ndarray:
    """`table_block` of `reynolds_table(l_over_d, cavitation, mesh, feed)`, kept in memory
    (read-only)."""
    mesh = tuple(int(v) for v in mesh)
    key = _key(l_over_d, cavitation, mesh, feed)
    block = _BLOCKS.get(key)
    if block is None:
        block = table_block(reynolds_table(l_over_d, cavitation, mesh, feed))
        block.flags.writeable = False
        _BLOCKS[key] = block
    return block


def table_block(t: ReynoldsTable) -> np.ndarray:
    """The flat float block of a table for compiled code (offsets `TB_*`)."""
    nu, nth = t.g.shape[:2]
    head = np.zeros(TB_DATA)
    head[TB_NS] = 1 if t.s is None else t.s.size
    head[TB_NU], head[TB_NTH] = nu, nth
    head[TB_U0], head[TB_DU] = t.u[0], (t.u[-1] - t.u[0]) / (nu - 1)
    head[TB_SINC], head[TB_M], head[TB_CHI0] = t.sinc, t.m, math.exp(t.u[0])
    head[TB_FILL] = 0.0 if t.kjf is None else 1.0
    head[TB_KAPPA], head[TB_EMIN] = t.kappa, JFO_EPS_MIN
    head[TB_HALF] = 1.0 if t.half else 0.0
    if t.s is None:
        return np.concatenate([head, _node_data(t).ravel()])
    # a fed film: the s nodes, Phi_q (re, im, d/du re, d/du im per u node), then the slabs
    qd = CubicSpline(t.u, np.stack([t.q.real, t.q.imag], axis=-1), axis=0)(t.u, 1)
    qs = np.stack([t.q.real, t.q.imag, qd[:, 0], qd[:, 1]], axis=-1)
    return np.concatenate([head, t.s, qs.ravel(), _node_data(t).ravel()])


def table_values(t: ReynoldsTable, eps, theta, s=0.0, *, fill: bool = False,
                 z_reg: float | None = None):
    """Psi (complex) and J at (eps, theta) (and the supply ratio s of a fed film's table) by
    the tensor spline (numpy twin route: 1-D splines through the node values, periodic in
    theta then not-a-knot in u, then Hermite in s with `_s_slopes`; not the Hermite patches);
    broadcasts.
    Beyond EPS_MAX the regular parts continue linearly in u. With `fill`, also
    J_fill (the fill-weighted full-arc integral: 2 pi / sqrt(1 - eps^2) unless mass-conserving).
    A mass-conserving table (`half`): the drives with a backward Couette part are mirror
    images, the direction coordinate is `jfo_sigma`, and its band about pure squeeze is
    regularised (`jfo_node_data`; `z_reg`: its half-width, default `JFO_Z_REG`, 0: the
    quasi-static film)."""
    if t.s is not None:
        eps, theta, s = np.broadcast_arrays(*(np.asarray(v, float) for v in (eps, theta, s)))
        per = [table_values(_s_slab(t, t.g[:, :, k], t.kj[:, :, k],
                                    None if t.kjf is None else t.kjf[:, :, k]),
                            eps, theta, fill=True) for k in range(t.s.size)]
        q = np.arange(eps.size)
        sq = np.clip(s.ravel(), t.s[0], t.s[-1])
        idx = np.clip(np.searchsorted(t.s, sq, side="right") - 1, 0, t.s.size - 2)
        h = sq - t.s[idx]
        w = 1.0 - sq
        lim = w < S_COMPLEMENT_MIN           # s -> 1: H = G / (1 - s) at its limit -dG/ds
        w = np.where(lim, 1.0, w)
        out = []
        for i, f in enumerate((lambda p: p[0].real, lambda p: p[0].imag, lambda p: p[1],
                               lambda p: p[2])):
            y = np.stack([f(p).ravel() for p in per])
            if i < 2:   # the force outputs as (1 - s) H (`_node_data`), dG/ds(1) = -H(1)
                yh = y
                y = y * (1.0 - t.s)[:, None]
                sl = _s_slopes(t.s, y, axis=0)
                sl[-1] = -yh[-1]
            else:
                sl = _s_slopes(t.s, y, axis=0)
            c = CubicHermiteSpline(t.s, y, sl, axis=0).c
            v = ((c[0, idx, q] * h + c[1, idx, q]) * h + c[2, idx, q]) * h + c[3, idx, q]
            if i < 2:
                dv = (3.0 * c[0, idx, q] * h + 2.0 * c[1, idx, q]) * h + c[2, idx, q]
                v = np.where(lim, -dv, v / w)
            out.append(v.reshape(eps.shape))
        if fill:
            return out[0] + 1j * out[1], out[2], out[3]
        return out[0] + 1j * out[1], out[2]
    eps, theta = np.broadcast_arrays(np.asarray(eps, float), np.asarray(theta, float))
    shape = eps.shape
    eps, theta = eps.ravel(), np.mod(theta.ravel() + math.pi, 2.0 * math.pi) - math.pi
    mirrored = np.zeros(theta.shape, dtype=bool)
    if t.half:  # a backward Couette part: the mirror image theta' = -pi - theta
        mirrored = np.cos(theta) < 0.0
        theta = np.where(mirrored, np.mod(-theta, 2.0 * math.pi) - math.pi, theta)
        if t.kappa != 0.0:   # the stretched direction coordinate (mass-conserving)
            theta = jfo_sigma(eps, theta)
    else:
        theta = np.mod(theta, 2.0 * math.pi)
    chi = np.arccos(np.clip(eps, 0.0, 1.0))
    k = np.sin(chi)
    u = np.log(np.where(chi > 0, chi, np.nan))
    th = np.append(t.theta, 2.0 * math.pi)
    # a mass-conserving table: the bicubic Hermite patches of its node data (regularised
    # about pure squeeze, so no longer one tensor spline); the others: the tensor spline
    # (a fed Swift-Stieber table's slab: half range too, its plain spline data)
    vals = list(_hermite_values(t, jfo_node_data(t, z_reg) if t.kjf is not None
                                else _node_data(t), u, theta))[:4 if fill else 3] \
        if t.half else []
    for out in (() if t.half else (t.g.real, t.g.imag, t.kj) + ((_kjf(t),) if fill else ())):
        rows = CubicSpline(th, np.concatenate([out, out[:, :1]], axis=1), axis=1,
                           bc_type="periodic")(theta)            # (nu, nq)
        cs = CubicSpline(t.u, rows, axis=0)
        c = cs.c                                                     # (4, nu-1, nq)
        uq = np.clip(u, t.u[0], t.u[-1])
        idx = np.clip(np.searchsorted(t.u, uq, side="right") - 1, 0, t.u.size - 2)
        s = uq - t.u[idx]
        q = np.arange(uq.size)
        v = ((c[0, idx, q] * s + c[1, idx, q]) * s + c[2, idx, q]) * s + c[3, idx, q]
        slope = (3.0 * c[0, idx, q] * s + 2.0 * c[1, idx, q]) * s + c[2, idx, q]
        v = np.where(u < t.u[0], v + slope * (u - t.u[0]), v)
        vals.append(v)
    with np.errstate(divide="ignore", invalid="ignore"):   # eps >= 1 (k = 0): NaN below
        # -conj if mirrored
        psi = (np.where(mirrored, -vals[0], vals[0]) + 1j * vals[1]) / k ** t.m
        jp = vals[2] / k
        jf = vals[3] / k if fill else None
    bad = ~(eps < 1.0)
    psi[bad] = np.nan
    jp[bad] = np.nan
    if not fill:
        return psi.reshape(shape), jp.reshape(shape)
    jf[bad] = np.nan
    return psi.reshape(shape), jp.reshape(shape), jf.reshape(shape)


def table_forces_reference(t: ReynoldsTable, x, y, vx, vy, omega_inner, omega_outer, radius,
                           length, clearance, viscosity, couette_arc: int = 0,
                           torque_radius: int = 0, supply_pressure_pa: float = 0.0,
                           centrifugal_head_kg_m: float = 0.0, *, z_reg: float | None = None):
    """(fx, fy, torque_inner, torque_outer) of a tabulated film (numpy twin of the compiled
    `_film_kernels.reynolds_table_forces`; broadcasts). couette_arc 0: full circumference,
    1: pressurised cells; torque_radius 0: R for both surfaces, 1: R + C for the outer.
    A fed film's table: F = (mu R L^3 / (2 C^2)) (d H(eps, theta, s) + sigma (eps_c / eps)
    Phi_q(eps)), sigma = p C^2 / (mu R^2), s = sigma / (|d| + sigma) (H: the drive part,
    Psi), p = max(p_s - k omega_outer^2, 0) (`FilmEntry.supply_pressure_at`). `z_reg`: a
    mass-conserving table's regularised band (`table_values`)."""
    x, y, vx, vy, wi, wo = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in
                                                  (x, y, vx, vy, omega_inner, omega_outer)))
    R, L, C, mu = (float(v) for v in (radius, length, clearance, viscosity))
    ec = (x + 1j * y) / C
    e = np.abs(ec)
    d = (wi + wo) * t.sinc * ec + 2j * (vx + 1j * vy) / C
    ue = np.where(e > 0.0, ec / np.where(e > 0.0, e, 1.0), 1.0)
    ud = np.where(np.abs(d) > 0.0, d / np.where(np.abs(d) > 0.0, np.abs(d), 1.0), 1.0)
    zeta = ue * np.conj(ud)
    if t.s is None:
        psi, jp, jf = table_values(t, e, np.angle(zeta), fill=True, z_reg=z_reg)
        F = mu * R * L ** 3 / (2.0 * C ** 2) * d * psi
    else:
        p_feed = np.maximum(float(supply_pressure_pa) - float(centrifugal_head_kg_m) * wo * wo, 0)
        sig = p_feed * C ** 2 / (mu * R ** 2)
        tot = np.abs(d) + sig
        sr = np.where(tot > 0.0, sig / np.where(tot > 0.0, tot, 1.0), 0.0)
        psi, jp, jf = table_values(t, e, np.angle(zeta), sr, fill=True)
        F = mu * R * L ** 3 / (2.0 * C ** 2) * (d * psi + sig * ue * supply_force(t, e))
    k = np.sqrt(np.maximum((1.0 - e) * (1.0 + e), 0.0))
    full = jf if t.kjf is not None else 2.0 * math.pi / k
    jarc = full if int(couette_arc) == 0 else jp
    r_out = R if int(torque_radius) == 0 else R + C
    tc = mu * L * (wo - wi) * jarc / C
    tp = -0.5 * (x * F.imag - y * F.real)
    return F.real, F.imag, R ** 3 * tc + tp, -(r_out ** 3) * tc + tp
