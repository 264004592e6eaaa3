"""Readers of the ``[bearings.NAME]`` tables of a model file (part of `schema`): linear,
floating ring and plain bearings (their films: `turbodyn.model._film_tables`).
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any, Mapping, Sequence

import numpy as np

from ._messages import Problems as _Problems
from ._messages import format_value, join_path, num as _num
from .mesher import Mesh
from ._file_units import _DEG, _MM, _RPM
from .components import FloatingRingBearing, LinearBearing, PlainJournalBearing
from ._reader import MISSING as _MISSING
from ._reader import MISSING_FIELD
from ._reader import Table as _Table
from ._reader import check_number as _check_number
from ._reader import half_open as _half_open
from ._reader import number_list as _number_list
from ._reader import positive_at_most as _positive_at_most
from .fields import (BUILTIN_TYPES, DAMPING_KEYS, FLOATING_RING_KEYS, LINEAR_KEYS, PLAIN_KEYS,
                     RING_KINDS, SEMI_FLOATING_KEYS, STIFFNESS_KEYS)
from .limits import MAX_MASS_KG, MIN_SIZE_MM
from ._common_fields import _SIZE, _coefficient_rule, _node_of, _m_to_mm
from ._film_tables import _film


def _read_only(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


def _linear_bearing(tbl: _Table, name: str, mesh: Mesh | None) -> LinearBearing | None:
    node, pos = _node_of(tbl, mesh)
    ok = node is not None
    speeds = None
    if tbl.has("speeds_rpm"):
        speeds = _number_list(tbl.problems, tbl.at("speeds_rpm"), tbl.raw("speeds_rpm"))
        if speeds is not None:
            if any(s < 0 for s in speeds):
                tbl.problems.add(tbl.at("speeds_rpm"),
                                 f"must be >= 0 (got {format_value(tbl.raw('speeds_rpm'))})")
                speeds = None
            elif any(b <= a for a, b in zip(speeds, speeds[1:])):
                tbl.problems.add(tbl.at("speeds_rpm"), "must be strictly increasing "
                                 f"(got {format_value(tbl.raw('speeds_rpm'))})")
                speeds = None
        ok = ok and speeds is not None
    values = {}
    for key in STIFFNESS_KEYS + DAMPING_KEYS:
        direct = key[1] == key[2]
        v = tbl.raw(key) if tbl.has(key) else _MISSING
        if v is _MISSING:
            if direct:
                tbl.problems.add(tbl.at(key), MISSING_FIELD)
                ok = False
            values[key] = 0.0
        elif isinstance(v, list):
            if not tbl.has("speeds_rpm"):
                tbl.problems.add(tbl.at(key), "an array needs speeds_rpm to tabulate against "
                                              f"(got {format_value(v)})")
                ok = False
                continue
            arr = _number_list(tbl.problems, tbl.at(key), v, _coefficient_rule)
            if arr is not None and speeds is not None and len(arr) != len(speeds):
                tbl.problems.add(tbl.at(key), f"must have the same length as speeds_rpm "
                                              f"({len(speeds)} values) (got {len(arr)} values)")
                arr = None
            ok = ok and arr is not None
            values[key] = arr
        else:
            x = _check_number(tbl.problems, tbl.at(key), v, _coefficient_rule)
            ok = ok and x is not None
            values[key] = x
    if not ok:
        return None

    def stack(keys: Sequence[str]) -> np.ndarray:
        n = None if speeds is None else len(speeds)
        cols = [np.asarray(values[k], dtype=float)
                if n is None or isinstance(values[k], list) else np.full(n, values[k], dtype=float)
                for k in keys]
        return _read_only(np.stack(cols, axis=-1).reshape(cols[0].shape + (2, 2)))

    s = None if speeds is None else _read_only(np.array([_RPM(x) for x in speeds], dtype=float))
    return LinearBearing(name, node, stack(STIFFNESS_KEYS), stack(DAMPING_KEYS), s,
                         position_m=pos)


def _floating_ring_bearing(tbl: _Table, name: str, mesh: Mesh | None, oil_viscosity: float | None
                           ) -> FloatingRingBearing | None:
    kind = tbl.string("kind", choices=RING_KINDS)
    node, pos = _node_of(tbl, mesh)
    rj = tbl.number("journal_radius_mm", check=_SIZE)
    ro = tbl.number("ring_outer_radius_mm", check=_SIZE)
    m = tbl.number("ring_mass_kg", check=_positive_at_most(MAX_MASS_KG, "kg"))
    j = (tbl.number("ring_polar_inertia_kg_m2", check=_positive_at_most(MAX_MASS_KG, "kg m^2"))
         if tbl.has("ring_polar_inertia_kg_m2") else None)
    bad_j = tbl.has("ring_polar_inertia_kg_m2") and j is None
    ecc = tbl.number("outer_static_eccentricity_ratio", default=0.0, check=_half_open(0, 1))
    ang = tbl.number("outer_static_angle_deg", default=-90.0)
    bad_static = ecc is None or ang is None
    if kind == "full_floating":
        for key in SEMI_FLOATING_KEYS:
            if tbl.has(key):
                tbl.problems.add(tbl.at(key), 'only for kind = "semi_floating" (the position of a '
                                              "full-floating ring follows from its force balance)")
                bad_static = True
    inner = _film(tbl, "inner", oil_viscosity)
    outer = _film(tbl, "outer", oil_viscosity)
    if rj is not None and ro is not None and inner is not None:
        ri_m = _MM(rj) + inner.clearance_m
        rule = ("must be larger than the ring inner radius journal_radius_mm + "
                "inner.clearance_um/1000")
        if not _MM(ro) > ri_m:
            tbl.problems.add(tbl.at("ring_outer_radius_mm"),
                             f"{rule} (got {format_value(tbl.raw('ring_outer_radius_mm'))} <= "
                             f"{_num(_m_to_mm(ri_m))})", rule, tbl.raw("ring_outer_radius_mm"))
            ro = None
        elif _m_to_mm(_MM(ro) - ri_m) < MIN_SIZE_MM:
            tbl.problems.rule(tbl.at("ring_outer_radius_mm"),
                              f"{rule} by at least {format_value(MIN_SIZE_MM)} mm (the ring wall)",
                              tbl.raw("ring_outer_radius_mm"),
                              f"ring wall {_m_to_mm(_MM(ro) - ri_m):.6g} mm")
            ro = None
    for key, film, radius in (("inner", inner, rj), ("outer", outer, ro)):
        if film is not None and radius is not None and film.clearance_m >= _MM(radius):
            name = "journal_radius_mm" if key == "inner" else "ring_outer_radius_mm"
            tbl.problems.rule(join_path(tbl.at(key), "clearance_um"),
                              f"must be smaller than the film radius {name} = "
                              f"{format_value(tbl.raw(name))} mm", tbl.data[key]["clearance_um"])
            ro = None
    if None in (kind, node, rj, ro, m, inner, outer) or bad_j or bad_static:
        return None
    b = FloatingRingBearing(name, node, _MM(rj), _MM(ro), inner, outer, m, math.nan, kind,
                            outer_static_eccentricity_ratio=ecc,
                            outer_static_angle_rad=_DEG(ang), position_m=pos)
    return dataclasses.replace(
        b, ring_polar_inertia_kg_m2=b.geometric_ring_polar_inertia_kg_m2 if j is None else j)


def _plain_bearing(tbl: _Table, name: str, mesh: Mesh | None, oil_viscosity: float | None
                   ) -> PlainJournalBearing | None:
    node, pos = _node_of(tbl, mesh)
    rj = tbl.number("journal_radius_mm", check=_SIZE)
    film = _film(tbl, "film", oil_viscosity)
    if film is not None and rj is not None and film.clearance_m >= _MM(rj):
        tbl.problems.rule(tbl.at("film") + ".clearance_um",
                          f"must be smaller than the film radius journal_radius_mm = "
                          f"{format_value(tbl.raw('journal_radius_mm'))} mm",
                          tbl.data["film"]["clearance_um"])
        film = None
    if None in (node, rj, film):
        return None
    return PlainJournalBearing(name, node, _MM(rj), film, position_m=pos)


_BEARING_KEYS = {"linear": LINEAR_KEYS, "floating_ring": FLOATING_RING_KEYS, "plain": PLAIN_KEYS}


def _bearing(problems: _Problems, path: str, name: str, data: Mapping[str, Any],
             mesh: Mesh | None,
             oil_viscosity: float | None):
    t = data.get("type", _MISSING)
    if t is _MISSING:
        problems.add(join_path(path, "type"), MISSING_FIELD)
        return None
    if t not in BUILTIN_TYPES:
        opts = ", ".join(f'"{c}"' for c in BUILTIN_TYPES)
        problems.add(join_path(path, "type"), f"must be one of {opts} (got {format_value(t)})")
        return None
    tbl = _Table(problems, path, data, _BEARING_KEYS[t])
    if t == "linear":
        return _linear_bearing(tbl, name, mesh)
    if t == "floating_ring":
        return _floating_ring_bearing(tbl, name, mesh, oil_viscosity)
    return _plain_bearing(tbl, name, mesh, oil_viscosity)
