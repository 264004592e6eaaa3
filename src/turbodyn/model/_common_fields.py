"""Readers and rules of the model file's fields that several tables share (part of `schema`):
the range rules of single fields, a part's place on the shaft (``node`` or ``position_mm``)
and the component positions the mesher needs, diameters, material references, and the named
tables of a group.
"""
from __future__ import annotations

import difflib
from typing import Any, Mapping

from ._messages import format_value, limit as _limit, num as _num
from .mesher import POSITION_TOLERANCE_M, Mesh
from ._file_units import _MM
from .components import Material
from ._reader import Table as _Table
from ._reader import between as _between
from ._reader import ge as _ge
from ._reader import is_number as _is_number
from ._reader import positive_at_most as _positive_at_most
from .limits import (MAX_CLEARANCE_UM, MAX_COEFFICIENT, MAX_MASS_KG, MAX_SIZE_MM,
                     MAX_VISCOSITY_PA_S, MIN_CLEARANCE_UM, MIN_SIZE_MM)


# ---- rules of this file's fields -------------------------------------------------------------
_SIZE = _between(MIN_SIZE_MM, MAX_SIZE_MM, "mm", " (1 um)| (100 m)")
_CLEARANCE = _between(MIN_CLEARANCE_UM, MAX_CLEARANCE_UM, "um", "| (100 mm)")
_MASS = _between(0.0, MAX_MASS_KG, "kg")
_INERTIA = _between(0.0, MAX_MASS_KG, "kg m^2")


_VISCOSITY = _positive_at_most(MAX_VISCOSITY_PA_S, "Pa s")


def _coefficient_rule(x: float) -> str | None:
    if abs(x) <= MAX_COEFFICIENT:
        return None
    return f"must be within +-{_limit(MAX_COEFFICIENT)}"


# ---- geometry helpers ------------------------------------------------------------------------
def _node_of(tbl: _Table, mesh: Mesh | None) -> tuple[int | None, float | None]:
    """(node, position [m]) of a disk, point mass or bearing: exactly one of ``node`` (a node
    of the model's mesh) or ``position_mm`` (on the shaft; the mesh has a node there). The node
    is None after a problem (or without a mesh), the position None when placed by node."""
    has_node, has_pos = tbl.has("node"), tbl.has("position_mm")
    if has_node and has_pos:
        tbl.problems.add(tbl.path, "must give exactly one of node or position_mm (got both)")
        return None, None
    if not has_node and not has_pos:
        tbl.problems.add(tbl.path, "must give exactly one of node or position_mm (got neither)")
        return None, None
    if has_node:
        def in_mesh(n: int) -> str | None:
            if mesh is None or 1 <= n <= mesh.n_nodes:
                return None
            return f"must be a node in 1..{mesh.n_nodes}"
        node = tbl.integer("node", check=in_mesh)
        return (None if mesh is None else node), None
    length_mm = None if mesh is None else _m_to_mm(mesh.node_positions_m[-1])

    def on_shaft(x: float) -> str | None:
        if length_mm is None or _on_shaft(_MM(x), mesh):
            return None
        return (f"must lie on the shaft: 0 <= position_mm <= {_num(length_mm)} mm, the "
                f"shaft's length (within {_num(_m_to_mm(POSITION_TOLERANCE_M))} mm), measured "
                f"from the compressor end")
    p_mm = tbl.number("position_mm", check=on_shaft)
    if p_mm is None or mesh is None:
        return None, None
    return mesh.node_at(_MM(p_mm)), _MM(p_mm)


def _on_shaft(p: float, mesh: Mesh) -> bool:
    return -POSITION_TOLERANCE_M <= p <= mesh.node_positions_m[-1] + POSITION_TOLERANCE_M


def _raw_positions(data: Mapping[str, Any]) -> list[float]:
    """The ``position_mm`` values [m] of the component tables that give one (and no node), as
    numbers; their problems are reported when the tables are read."""
    out = []
    for key in ("disks", "point_masses", "bearings"):
        for d in _tables_of(data, key).values():
            v = d.get("position_mm")
            if "node" not in d and _is_number(v):
                try:
                    out.append(_MM(float(v)))
                except OverflowError:
                    pass
    return out


def _m_to_mm(x: float) -> float:
    return float(x) * 1e3


def _diameters(tbl: _Table) -> tuple[float | None, float | None]:
    """(outer, inner) diameters [m]: outer a size, 0 <= inner, wall (outer - inner)/2 >= 1 um."""
    do = tbl.number("outer_diameter_mm", check=_SIZE)
    di = tbl.number("inner_diameter_mm", default=0.0, check=_ge(0))
    if do is not None and di is not None and di >= do:
        tbl.problems.add(tbl.at("inner_diameter_mm"),
                         "must be smaller than outer_diameter_mm (got "
                         f"{format_value(tbl.data.get('inner_diameter_mm', 0.0))} >= "
                         f"{format_value(tbl.raw('outer_diameter_mm'))})",
                         "must be smaller than outer_diameter_mm",
                         tbl.data.get("inner_diameter_mm", 0.0))
        return None, None
    if do is not None and di is not None and di > 0 and (do - di) / 2 < MIN_SIZE_MM:
        tbl.problems.rule(tbl.at("inner_diameter_mm"),
                          f"must leave a wall (outer_diameter_mm - inner_diameter_mm) / 2 of at "
                          f"least {format_value(MIN_SIZE_MM)} mm (1 um)",
                          tbl.raw("inner_diameter_mm"),
                          f"wall {(do - di) / 2:.6g} mm")
        return None, None
    return (None if do is None else _MM(do)), (None if di is None else _MM(di))


def _material_ref(tbl: _Table, key: str,
                  materials: Mapping[str, Material | None]) -> Material | None:
    name = tbl.string(key)
    if name is None:
        return None
    if name not in materials:
        known = ", ".join(materials) or "none"
        close = difflib.get_close_matches(name, list(materials), n=1, cutoff=0.6)
        hint = f'; did you mean "{close[0]}"?' if close else ""
        tbl.problems.add(tbl.at(key), f"must name a material of [materials] (known: {known}){hint} "
                                      f"(got {format_value(name)})")
        return None
    return materials[name]


def _tables_of(data: Mapping[str, Any], key: str) -> dict[str, Mapping]:
    """The named tables under `key` (``[bearings.NAME]``) without reporting anything again."""
    v = data.get(key)
    return {n: d for n, d in v.items() if isinstance(d, dict)} if isinstance(v, dict) else {}
