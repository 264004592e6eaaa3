"""The static equilibrium's data: the model condensed onto the bearing journals and prepared for
the kernels (`_Prepared`, built once per model and cached by `_prepare`), and the raw per-speed
output of the solver (`_Raw`). `turbodyn.bearings.equilibrium` (the solver driver) describes the
formulation; this module only builds and holds the arrays.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import AnalysisInputError
from ..fe.assemble import DOFS_PER_NODE, assemble_rotor, gravity_load
from ..model.components import FloatingRingBearing, Model
from ..numerics.jit import interpreted
from . import thermal as _thermal
from .film import FilmOptions
from .film_table import FilmTable, film_table, require_compiled_film_models
from .ring import petroff_ring_speed_ratio

_KERNELS = "turbodyn.bearings._equilibrium_kernels"
#: the kernel module's constants (bearing kind and status codes); the kernels themselves are
#: taken per call from `numerics.jit.kernels` (compiled, or interpreted for a few speeds)
_k = interpreted(_KERNELS)


@dataclass(frozen=True)
class _Prepared:
    names: tuple[str, ...]
    types: tuple[str, ...]
    nodes: tuple[int, ...]
    bearings: tuple
    btype: np.ndarray
    jidx: np.ndarray
    ridx: np.ndarray
    sidx: np.ndarray
    films: np.ndarray
    table: FilmTable  # the film table; its packed rows drive every film loop of the kernels
    bx: np.ndarray    # (nb, BX_N): kind, journal / ring / ring-speed index in the unknowns
    ring_mass: np.ndarray
    ring_fix: np.ndarray  # (nb, 2) prescribed position of semi-floating rings [m]
    g: np.ndarray
    master_dofs: np.ndarray
    slave_dofs: np.ndarray
    Kc: np.ndarray
    fc: np.ndarray
    S: np.ndarray  # q_s = qs0 - S q_m
    qs0: np.ndarray
    master_share: np.ndarray
    col_len: np.ndarray
    n_unknowns: int
    n_rotor: int
    linear: tuple  # (bearing index, LinearBearing)
    # lumped thermal model: its network and the model (for the hot film tables); else None
    thermal_net: object = None
    model: Model | None = field(default=None, repr=False, compare=False)


_CACHE: dict[int, tuple[Model, _Prepared]] = {}
_CACHE_SIZE = 16
_TYPE_NAME = {_k.B_LINEAR: "linear", _k.B_PLAIN: "plain", _k.B_FRB_FULL: "floating_ring",
              _k.B_FRB_SEMI: "floating_ring"}


def _prepare(model: Model) -> _Prepared:
    hit = _CACHE.get(id(model))
    if hit is not None and hit[0] is model:
        return hit[1]
    prep = _build(model)
    if len(_CACHE) >= _CACHE_SIZE:
        _CACHE.pop(next(iter(_CACHE)))
    _CACHE[id(model)] = (model, prep)
    return prep


def _build(model: Model) -> _Prepared:
    # as the analyses see them: a film without its own viscosity has the oil's
    bearings = tuple(model.bearing(b.name) for b in model.bearings)
    if not bearings:
        raise AnalysisInputError(f"model {model.name!r} has no bearings: no static equilibrium")
    nodes = []
    for b in bearings:
        if b.node not in nodes:
            nodes.append(b.node)
    if len(nodes) < 2:
        raise AnalysisInputError(
            f"model {model.name!r}: the rotor rests on bearings at node {nodes[0]} only "
            f"(bearings {', '.join(b.name for b in bearings)}: set bearings.NAME.node of one of "
            f"them to another node); a static equilibrium needs bearings at two or more distinct "
            f"nodes (a single support cannot resist the moment of the weight)")
    nb = len(bearings)
    table = film_table(model)  # bodies, speeds, geometry and viscosity of every film
    require_compiled_film_models(table, "static equilibrium and linear analyses")
    btype = np.array([int(k) for k in table.kinds], dtype=np.int64)
    jidx = np.array([2 * nodes.index(b.node) for b in bearings], dtype=np.int64)
    ridx = -np.ones(nb, dtype=np.int64)
    sidx = -np.ones(nb, dtype=np.int64)
    films = table.geometry_array()
    ring_mass = np.zeros(nb)
    ring_fix = np.zeros((nb, 2))
    nm = 2 * len(nodes)
    n_ring = len(table.rings)
    col_len = np.zeros(nm + 2 * n_ring + sum(r.spin >= 0 for r in table.rings))
    for k, r in enumerate(table.rings):  # unknowns: ring (x, y) after the journals, then speeds
        i = r.bearing_index
        ring_mass[i] = r.mass_kg
        ridx[i] = nm + 2 * k
        col_len[ridx[i]:ridx[i] + 2] = films[i, 1, 2]
        if r.spin >= 0:
            sidx[i] = nm + 2 * n_ring + r.spin
            col_len[sidx[i]] = 1.0
        else:
            ring_fix[i] = bearings[i].ring_static_position_m
    linear = [(i, b) for i, b in enumerate(bearings) if btype[i] == _k.B_LINEAR]
    for i in range(nb):
        # column scale of a journal: the largest clearance (sum) of the bearings at its node
        c = 1e-6 if btype[i] == _k.B_LINEAR else np.nansum(films[i, :, 2])
        col_len[jidx[i]:jidx[i] + 2] = np.maximum(col_len[jidx[i]:jidx[i] + 2], c)
    master_share = np.array([sum(bb.node == b.node for bb in bearings) for b in bearings],
                            dtype=float)
    rot = assemble_rotor(model)
    f = gravity_load(model, rot.M)
    n_rotor = rot.K.shape[0]
    master_dofs = np.array([DOFS_PER_NODE * (n - 1) + d for n in nodes for d in (0, 1)])
    is_slave = np.ones(n_rotor, dtype=bool)  # (not np.setdiff1d: it imports numpy.ma)
    is_slave[master_dofs] = False
    slave_dofs = np.flatnonzero(is_slave)
    K = rot.K
    Kss = K[np.ix_(slave_dofs, slave_dofs)]
    Ksm = K[np.ix_(slave_dofs, master_dofs)]
    try:
        np.linalg.cholesky(Kss)  # positive definite: the rotor is held by its bearing nodes
    except np.linalg.LinAlgError as exc:  # pragma: no cover - guarded by the node count
        raise AnalysisInputError(
            f"model {model.name!r}: the rotor is not statically supported by its bearings "
            f"at nodes {nodes}") from exc
    Sq = np.linalg.solve(Kss, np.column_stack([Ksm, f[slave_dofs]]))
    S, qs0 = Sq[:, :-1], Sq[:, -1]
    Kmm = K[np.ix_(master_dofs, master_dofs)]
    Kc = Kmm - Ksm.T @ S
    fc = f[master_dofs] - Ksm.T @ qs0
    # remove round-off: the condensed stiffness is symmetric
    Kc = 0.5 * (Kc + Kc.T)
    scale = np.abs(np.diag(Kmm)).max()
    Kc[np.abs(Kc) < 1e-12 * scale] = 0.0
    return _Prepared(
        names=tuple(b.name for b in bearings),
        types=tuple(_TYPE_NAME[int(t)] for t in btype),
        nodes=tuple(int(b.node) for b in bearings), bearings=bearings,
        btype=btype, jidx=jidx, ridx=ridx, sidx=sidx, films=films, table=table,
        bx=np.ascontiguousarray(np.stack([btype, jidx, ridx, sidx], axis=1)), ring_mass=ring_mass,
        ring_fix=ring_fix, g=np.asarray(model.gravity.vector_m_s2, dtype=float),
        master_dofs=master_dofs, slave_dofs=slave_dofs, Kc=np.ascontiguousarray(Kc),
        fc=np.ascontiguousarray(fc), S=S, qs0=qs0, master_share=master_share, col_len=col_len, n_unknowns=len(col_len),
        n_rotor=n_rotor, linear=tuple(linear),
        thermal_net=(_thermal.network(model, table) if model.thermal.model == "lumped"
                     else None), model=model)


def _klin(prep: _Prepared, speeds: np.ndarray) -> np.ndarray:
    out = np.zeros((len(speeds), len(prep.names), 2, 2))
    for i, b in prep.linear:
        if b.speeds_rad_s is None:
            out[:, i] = np.asarray(b.stiffness_n_m, dtype=float)
        else:
            for s, w in enumerate(speeds):
                out[s, i] = b.coefficients(float(w))[0]
    return out


def _ratio_guess(prep: _Prepared, options: FilmOptions) -> np.ndarray:
    out = np.zeros(len(prep.names))
    for i, b in enumerate(prep.bearings):
        if isinstance(b, FloatingRingBearing):
            out[i] = petroff_ring_speed_ratio(b, options)
    return out


@dataclass(frozen=True)
class _Raw:
    speeds: np.ndarray
    U: np.ndarray
    status: np.ndarray
    iters: np.ndarray
    resid: np.ndarray
    fail_bf: np.ndarray
    states: np.ndarray
    K: np.ndarray
    Cd: np.ndarray
    films: np.ndarray | None = None    # (ns, nb, 2, 4) per-speed film geometry (thermal); None: prep's
    params: np.ndarray | None = None   # (ns, n_params) per-speed film parameter blocks (thermal)
    thermal: tuple | None = None       # per speed: turbodyn.bearings.thermal.ThermalResult or None
    errors: tuple | None = None        # per speed: the EquilibriumError of the thermal solve or None

    def film_geometry(self, prep: "_Prepared") -> np.ndarray:
        """(ns, nb, 2, 4): (R, L, C, mu) of every film at every speed."""
        if self.films is not None:
            return self.films
        return np.broadcast_to(prep.films, (len(self.speeds),) + prep.films.shape)
