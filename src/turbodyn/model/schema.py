"""The TOML model schema: a raw dict (as `tomllib` reads it) -> a validated, frozen `Model` (SI).

Every field name carries its unit (``length_mm``, ``clearance_um``, ``youngs_modulus_gpa``,
``speeds_rpm``, ``phase_deg``...); values are converted to SI once, here, by the functions in
`UNITS`. Validation collects *every* problem of a file and raises them together as one
`~turbodyn.errors.ModelError`; each `~turbodyn.errors.Problem` names

* the path of the field in TOML notation: tables joined by dots, array entries indexed from
  **0** in file order (``shaft.sections[0]`` is the first ``[[shaft.sections]]``), names that are
  not bare TOML keys quoted (``disks."my disk".mass_kg``);
* the rule that was broken, and the value given: ``must be > 0 (got -1)``.

Tables and fields
-----------------
``[model]``
    ``name`` (required), ``description`` (default ""), ``shear_coefficient`` ("cowper" or a
    number > 0; default "cowper").
``[materials.NAME]``
    ``density_kg_m3``, ``youngs_modulus_gpa`` and exactly one of ``shear_modulus_gpa`` or
    ``poisson_ratio`` (then G = E / (2 (1 + nu))).
``[[shaft.sections]]`` (at least one)
    ``length_mm``, ``outer_diameter_mm``, ``inner_diameter_mm`` (default 0), ``material``,
    ``elements`` (equal elements per section, default 1). Nodes are numbered 1..N from the
    start of the first section, N = 1 + total number of elements.
``[disks.NAME]``
    ``node`` or ``position_mm`` (axial position from node 1; must lie on a node within
    `POSITION_TOLERANCE_M`), and either ``mass_kg``, ``polar_inertia_kg_m2``,
    ``transverse_inertia_kg_m2`` or the geometry ``width_mm``, ``outer_diameter_mm``,
    ``inner_diameter_mm`` (default 0), ``material`` (see `disk_from_geometry`).
``[point_masses.NAME]``
    ``node`` or ``position_mm``, ``mass_kg``.
``[bearings.NAME]`` with ``type`` one of
    ``"linear"``: ``node``, ``kxx_n_m``, ``kyy_n_m``, ``cxx_n_s_m``, ``cyy_n_s_m`` (required),
    ``kxy_n_m``, ``kyx_n_m``, ``cxy_n_s_m``, ``cyx_n_s_m`` (default 0); optionally
    ``speeds_rpm`` (strictly increasing), and then each coefficient may be an array of the
    same length (a number is held constant over speed).
    ``"floating_ring"``: ``kind`` ("full_floating" | "semi_floating"), ``node``,
    ``journal_radius_mm``, ``ring_outer_radius_mm``, ``ring_mass_kg``, optional
    ``ring_polar_inertia_kg_m2`` (default: the geometric m (Ri^2 + Ro^2) / 2 with
    Ri = journal radius + inner clearance), films ``[bearings.NAME.inner]`` and
    ``[bearings.NAME.outer]``. Only for kind "semi_floating" (the pinned ring, whose outer
    squeeze film carries no static load): the prescribed static ring position
    ``outer_static_eccentricity_ratio`` (0 <= value < 1, default 0: centred) and
    ``outer_static_angle_deg`` (from +x towards +y, default -90: at the bottom; used when the
    ratio is > 0).
    ``"plain"``: ``node``, ``journal_radius_mm``, film ``[bearings.NAME.film]``.
    A film has ``clearance_um``, ``length_mm`` and ``viscosity_pa_s`` (default: the oil's).
``[unbalances.NAME]``
    ``disk`` (a disk name), exactly one of ``offset_um`` (magnitude = disk mass * offset) or
    ``magnitude_g_mm``, ``phase_deg`` (default 0).
``[gravity]``
    ``enabled`` (default true), ``acceleration_m_s2`` (default 9.80665), ``direction``
    (default [0, -1]).
``[oil]``
    ``name``, ``viscosity_pa_s``, ``density_kg_m3`` (defaults of `~turbodyn.model.components.Oil`).

Disks, point masses, bearings and unbalances keep their file order.

Limits and plausibility
-----------------------
The limits are the constants of `turbodyn.model.limits`; rules across tables and the
plausibility warnings are in `turbodyn.model.checks`. Sizes lie in `MIN_SIZE_MM` ..
`MAX_SIZE_MM` (1 um .. 100 m), clearances in `MIN_CLEARANCE_UM` .. `MAX_CLEARANCE_UM` and below
their film radius, walls (shaft, disk, ring) are >= 1 um, the
whole shaft has at most `MAX_ELEMENTS` elements (checked before the mesh is built); a journal
radius is not below the shaft radius at its node, a film not longer than the rotor; there is one
film bearing per node, and film bearings need supports at two or more nodes. Implausible values
(`PLAUSIBLE_MODULUS_GPA`, `PLAUSIBLE_DENSITY_KG_M3`, `PLAUSIBLE_CLEARANCE_RATIO`, a journal more
than `JOURNAL_RADIUS_TOLERANCE` above the shaft radius, a rotor shorter than
`MIN_PLAUSIBLE_ROTOR_LENGTH_MM`) are not errors: they become ``Model.warnings`` (Problems with
path, rule and value), which `turbodyn.model.io` logs and the CLI prints (``--strict``: errors).
"""
from __future__ import annotations

import dataclasses
import difflib
import math
from dataclasses import dataclass
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from ..errors import ModelError, Problem
from ._messages import Problems as _Problems
from ._messages import format_value, join_path, limit as _limit, num as _num, quote_key
from .checks import check_layout, plausibility
from .components import (Disk, Film, FloatingRingBearing, Gravity, LinearBearing, Material, Model,
                         Oil, PlainJournalBearing, PointMass, ShaftSection, Unbalance)
from .limits import (MAX_CLEARANCE_UM, MAX_COEFFICIENT, MAX_DENSITY_KG_M3, MAX_ELEMENTS,
                     MAX_MASS_KG, MAX_MODULUS_GPA, MAX_OFFSET_UM, MAX_SIZE_MM, MAX_TABLE,
                     MAX_UNBALANCE_G_MM, MAX_VISCOSITY_PA_S, MIN_CLEARANCE_UM, MIN_SIZE_MM)

__all__ = ["POSITION_TOLERANCE_M", "UNITS", "BUILTIN_TYPES", "MAX_ELEMENTS", "MIN_SIZE_MM",
           "model_from_dict", "disk_from_geometry", "format_value", "join_path", "quote_key"]

POSITION_TOLERANCE_M = 1e-6
"""How close [m] a ``position_mm`` must be to a node."""

@dataclass(frozen=True)
class Unit:
    """A unit suffix of TOML field names: ``to_si`` is the one conversion the loader applies;
    ``from_si`` is its (approximate) inverse, refined by `turbodyn.model.io` to an exact one."""

    suffix: str
    to_si: Callable[[float], float]
    from_si: Callable[[float], float]


# Divisions by exact powers of ten: every SI float then has a file value that maps onto it.
UNITS: dict[str, Unit] = {
    "mm": Unit("mm", lambda v: v / 1e3, lambda s: s * 1e3),
    "um": Unit("um", lambda v: v / 1e6, lambda s: s * 1e6),
    "gpa": Unit("gpa", lambda v: v * 1e9, lambda s: s / 1e9),
    "g_mm": Unit("g_mm", lambda v: v / 1e6, lambda s: s * 1e6),
    "rpm": Unit("rpm", lambda v: v * (math.pi / 30.0), lambda s: s * (30.0 / math.pi)),
    "deg": Unit("deg", lambda v: v * (math.pi / 180.0), lambda s: s * (180.0 / math.pi)),
}
_MM, _UM, _GPA, _G_MM, _RPM, _DEG = (UNITS[k].to_si for k in ("mm", "um", "gpa", "g_mm", "rpm",
                                                              "deg"))

BUILTIN_TYPES = ("linear", "floating_ring", "plain")
RING_KINDS = ("full_floating", "semi_floating")

# ---- known fields of each table (also the schema that overrides are checked against) ---------
TOP_KEYS = ("model", "materials", "shaft", "disks", "point_masses", "bearings", "unbalances",
            "gravity", "oil")
MODEL_KEYS = ("name", "description", "shear_coefficient")
MATERIAL_KEYS = ("density_kg_m3", "youngs_modulus_gpa", "shear_modulus_gpa", "poisson_ratio")
SHAFT_KEYS = ("sections",)
SECTION_KEYS = ("length_mm", "outer_diameter_mm", "inner_diameter_mm", "material", "elements")
DISK_MASS_KEYS = ("mass_kg", "polar_inertia_kg_m2", "transverse_inertia_kg_m2")
DISK_GEOMETRY_KEYS = ("width_mm", "outer_diameter_mm", "inner_diameter_mm", "material")
DISK_KEYS = ("node", "position_mm") + DISK_MASS_KEYS + DISK_GEOMETRY_KEYS
POINT_MASS_KEYS = ("node", "position_mm", "mass_kg")
STIFFNESS_KEYS = ("kxx_n_m", "kxy_n_m", "kyx_n_m", "kyy_n_m")
DAMPING_KEYS = ("cxx_n_s_m", "cxy_n_s_m", "cyx_n_s_m", "cyy_n_s_m")
LINEAR_KEYS = ("type", "node", "speeds_rpm") + STIFFNESS_KEYS + DAMPING_KEYS
FILM_KEYS = ("clearance_um", "length_mm", "viscosity_pa_s")
FLOATING_RING_KEYS = ("type", "kind", "node", "journal_radius_mm", "ring_outer_radius_mm",
                      "ring_mass_kg", "ring_polar_inertia_kg_m2", "outer_static_eccentricity_ratio",
                      "outer_static_angle_deg", "inner", "outer")
SEMI_FLOATING_KEYS = ("outer_static_eccentricity_ratio", "outer_static_angle_deg")
PLAIN_KEYS = ("type", "node", "journal_radius_mm", "film")
UNBALANCE_KEYS = ("disk", "offset_um", "magnitude_g_mm", "phase_deg")
GRAVITY_KEYS = ("enabled", "acceleration_m_s2", "direction")
OIL_KEYS = ("name", "viscosity_pa_s", "density_kg_m3")

# ---- messages ---------------------------------------------------------------------------------
MISSING_FIELD = "required field is missing"
MISSING_TABLE = "required table is missing"

def _unknown(key: str, known: Sequence[str]) -> str:
    close = difflib.get_close_matches(key, known, n=1, cutoff=0.6)
    if close:
        return f'unknown field (did you mean "{close[0]}"?)'
    return "unknown field (known fields: " + ", ".join(known) + ")"


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


# ---- range checks: each returns the rule it broke, or None -----------------------------------
def _gt(bound: float) -> Callable[[float], str | None]:
    return lambda x: None if x > bound else f"must be > {format_value(bound)}"


def _ge(bound: float) -> Callable[[float], str | None]:
    return lambda x: None if x >= bound else f"must be >= {format_value(bound)}"


def _half_open(lo: float, hi: float) -> Callable[[float], str | None]:
    return lambda x: (None if lo <= x < hi
                      else f"must be >= {format_value(lo)} and < {format_value(hi)}")


def _between(lo: float, hi: float, unit: str = "", note: str = ""
             ) -> Callable[[float], str | None]:
    """lo <= x <= hi, the rule stated with the unit and a note: 'must be >= 0.001 mm (1 um) ...'."""
    u = f" {unit}" if unit else ""
    lo_note, hi_note = (note.split("|") + [""])[:2] if note else ("", "")
    rule = f"must be >= {_limit(lo)}{u}{lo_note} and <= {_limit(hi)}{u}{hi_note}"
    return lambda x: None if lo <= x <= hi else rule


_SIZE = _between(MIN_SIZE_MM, MAX_SIZE_MM, "mm", " (1 um)| (100 m)")
_CLEARANCE = _between(MIN_CLEARANCE_UM, MAX_CLEARANCE_UM, "um", "| (100 mm)")
_MASS = _between(0.0, MAX_MASS_KG, "kg")
_INERTIA = _between(0.0, MAX_MASS_KG, "kg m^2")


def _positive_at_most(hi: float, unit: str) -> Callable[[float], str | None]:
    return lambda x: None if 0 < x <= hi else f"must be > 0 and <= {_limit(hi)} {unit}"


_VISCOSITY = _positive_at_most(MAX_VISCOSITY_PA_S, "Pa s")


def _coefficient_rule(x: float) -> str | None:
    if abs(x) <= MAX_COEFFICIENT:
        return None
    return f"must be within +-{_limit(MAX_COEFFICIENT)}"


def _open(lo: float, hi: float) -> Callable[[float], str | None]:
    return lambda x: (None if lo < x < hi
                      else f"must be in the open interval ({format_value(lo)}, {format_value(hi)})")


_MISSING = object()


class _Table:
    """One TOML table being read: typed getters that record problems and return None."""

    def __init__(self, problems: _Problems, path: str, data: Mapping[str, Any],
                 known: Sequence[str]):
        self.problems = problems
        self.path = path
        self.data = data
        for key in data:
            if key not in known:
                problems.add(join_path(path, key), _unknown(key, known))

    def at(self, key: str | int) -> str:
        return join_path(self.path, key)

    def has(self, key: str) -> bool:
        return key in self.data

    def raw(self, key: str) -> Any:
        return self.data.get(key)

    def _get(self, key: str, default: Any) -> Any:
        v = self.data.get(key, _MISSING)
        if v is _MISSING and default is _MISSING:
            self.problems.add(self.at(key), MISSING_FIELD)
        return v

    def number(self, key: str, *, default: Any = _MISSING,
               check: Callable[[float], str | None] | None = None) -> float | None:
        """A float (ints accepted, booleans not), finite and passing `check`."""
        v = self._get(key, default)
        if v is _MISSING:
            return None if default is _MISSING else default
        return _check_number(self.problems, self.at(key), v, check)

    def integer(self, key: str, *, default: Any = _MISSING,
                check: Callable[[int], str | None] | None = None) -> int | None:
        v = self._get(key, default)
        if v is _MISSING:
            return None if default is _MISSING else default
        if not isinstance(v, int) or isinstance(v, bool):
            self.problems.add(self.at(key), f"must be an integer (got {format_value(v)})")
            return None
        msg = check(v) if check else None
        if msg:
            self.problems.rule(self.at(key), msg, v)
            return None
        return v

    def string(self, key: str, *, default: Any = _MISSING,
               choices: Sequence[str] | None = None) -> str | None:
        v = self._get(key, default)
        if v is _MISSING:
            return None if default is _MISSING else default
        if not isinstance(v, str):
            self.problems.add(self.at(key), f"must be a string (got {format_value(v)})")
            return None
        if choices is not None and v not in choices:
            opts = ", ".join(f'"{c}"' for c in choices)
            self.problems.add(self.at(key), f"must be one of {opts} (got {format_value(v)})")
            return None
        return v

    def boolean(self, key: str, *, default: Any = _MISSING) -> bool | None:
        v = self._get(key, default)
        if v is _MISSING:
            return None if default is _MISSING else default
        if not isinstance(v, bool):
            self.problems.add(self.at(key), f"must be true or false (got {format_value(v)})")
            return None
        return v

    def table(self, key: str, known: Sequence[str], *, required: bool = True) -> _Table | None:
        v = self.data.get(key, _MISSING)
        if v is _MISSING:
            if required:
                self.problems.add(self.at(key), MISSING_TABLE)
                return None
            v = {}
        if not isinstance(v, dict):
            self.problems.add(self.at(key), f"must be a table (got {format_value(v)})")
            return None
        return _Table(self.problems, self.at(key), v, known)

    def named(self, key: str) -> list[tuple[str, Mapping[str, Any]]]:
        """Entries of a table of named tables (``[disks.NAME]``), in file order."""
        v = self.data.get(key, _MISSING)
        if v is _MISSING:
            return []
        if not isinstance(v, dict):
            self.problems.add(self.at(key),
                              f"must be a table of named tables (got {format_value(v)})")
            return []
        out = []
        for name, entry in v.items():
            if not isinstance(entry, dict):
                self.problems.add(join_path(self.at(key), name),
                                  f"must be a table (got {format_value(entry)})")
                continue
            out.append((name, entry))
        return out


def _check_number(problems: _Problems, path: str, v: Any,
                  check: Callable[[float], str | None] | None) -> float | None:
    if not _is_number(v):
        problems.rule(path, "must be a number", v)
        return None
    try:
        x = float(v)
    except OverflowError:  # an integer beyond the float range
        x = math.inf
    if not math.isfinite(x):
        problems.rule(path, "must be a finite number", v)
        return None
    msg = check(x) if check else None
    if msg:
        problems.rule(path, msg, v)
        return None
    return x


def _number_list(problems: _Problems, path: str, v: Any,
                 check: Callable[[float], str | None] | None = None) -> list[float] | None:
    """A non-empty array of finite numbers (every bad entry reported)."""
    if not isinstance(v, list):
        problems.add(path, f"must be an array of numbers (got {format_value(v)})")
        return None
    if not v:
        problems.add(path, "must have at least one value (got [])")
        return None
    if len(v) > MAX_TABLE:
        problems.add(path, f"must have at most {MAX_TABLE} values (got {len(v)} values)",
                     f"must have at most {MAX_TABLE} values", len(v))
        return None
    out = [_check_number(problems, join_path(path, i), x, check) for i, x in enumerate(v)]
    return None if any(x is None for x in out) else out


# ---- geometry helpers ------------------------------------------------------------------------
def disk_from_geometry(name: str, node: int, width_m: float, outer_diameter_m: float,
                       inner_diameter_m: float, density_kg_m3: float) -> Disk:
    """A rigid disk from its geometry: a uniform annular cylinder.

    Parameters
    ----------
    name, node
        Disk name and the node it sits on.
    width_m, outer_diameter_m, inner_diameter_m
        Axial width w, outer diameter Do and bore Di [m].
    density_kg_m3
        Density rho of the disk material.

    Returns
    -------
    Disk
        With m = rho pi w (Do^2 - Di^2) / 4, Ip = m (Do^2 + Di^2) / 8 and
        It = Ip / 2 + m w^2 / 12 (transverse inertia about a diameter through the centre).
    """
    do2, di2 = outer_diameter_m**2, inner_diameter_m**2
    m = density_kg_m3 * math.pi * width_m * (do2 - di2) / 4.0
    ip = m * (do2 + di2) / 8.0
    it = ip / 2.0 + m * width_m**2 / 12.0
    return Disk(name, node, m, ip, it)


def _node_of(tbl: _Table, n_nodes: int | None, z_nodes: np.ndarray | None,
             allow_position: bool) -> int | None:
    """The node of a disk, point mass or bearing: ``node`` or (if allowed) ``position_mm``."""
    has_node, has_pos = tbl.has("node"), allow_position and tbl.has("position_mm")
    if has_node and has_pos:
        tbl.problems.add(tbl.path, "must give exactly one of node or position_mm (got both)")
        return None
    if not has_node and not has_pos:
        if allow_position:
            tbl.problems.add(tbl.path, "must give exactly one of node or position_mm (got neither)")
        else:
            tbl.problems.add(tbl.at("node"), MISSING_FIELD)
        return None
    if has_node:
        def in_mesh(n: int) -> str | None:
            if n_nodes is None or 1 <= n <= n_nodes:
                return None
            return f"must be a node in 1..{n_nodes}"
        return tbl.integer("node", check=in_mesh)
    p_mm = tbl.number("position_mm")
    if p_mm is None or z_nodes is None:
        return None
    p = _MM(p_mm)
    dist = np.abs(z_nodes - p)
    k = int(np.argmin(dist))
    if dist[k] <= POSITION_TOLERANCE_M:
        return k + 1
    below = np.nonzero(z_nodes < p)[0]
    above = np.nonzero(z_nodes > p)[0]
    near = ([int(below[-1])] if below.size else []) + ([int(above[0])] if above.size else [])
    where = ", ".join(f"{i + 1} at {_num(_m_to_mm(z_nodes[i]))} mm" for i in near)
    tol_mm = _num(_m_to_mm(POSITION_TOLERANCE_M))
    tbl.problems.add(tbl.at("position_mm"),
                     f"must coincide with a node (within {tol_mm} mm); "
                     f"nearest node{'s' if len(near) > 1 else ''}: {where} "
                     f"(got {format_value(tbl.raw('position_mm'))})")
    return None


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


# ---- the tables ------------------------------------------------------------------------------
def _material(tbl: _Table, name: str) -> Material | None:
    rho = tbl.number("density_kg_m3", check=_positive_at_most(MAX_DENSITY_KG_M3, "kg/m^3"))
    e_gpa = tbl.number("youngs_modulus_gpa", check=_positive_at_most(MAX_MODULUS_GPA, "GPa"))
    has_g, has_nu = tbl.has("shear_modulus_gpa"), tbl.has("poisson_ratio")
    g = None
    if has_g == has_nu:
        tbl.problems.add(tbl.path, "must give exactly one of shear_modulus_gpa or poisson_ratio "
                                   f"(got {'both' if has_g else 'neither'})")
    elif has_nu:
        nu = tbl.number("poisson_ratio", check=_open(0.0, 0.5))
        if nu is not None and e_gpa is not None:
            g = _GPA(e_gpa) / (2.0 * (1.0 + nu))
    else:
        g_gpa = tbl.number("shear_modulus_gpa", check=_positive_at_most(MAX_MODULUS_GPA, "GPa"))
        if g_gpa is not None and e_gpa is not None:
            g = _GPA(g_gpa)
            nu = _GPA(e_gpa) / (2.0 * g) - 1.0
            if not 0.0 < nu < 0.5:
                tbl.problems.add(tbl.at("shear_modulus_gpa"),
                                 "must give a Poisson ratio E/(2G) - 1 in the open interval "
                                 "(0, 0.5) "
                                 f"(got {format_value(tbl.raw('shear_modulus_gpa'))}, "
                                 f"Poisson ratio {_num(nu)})")
                g = None
    if rho is None or e_gpa is None or g is None:
        return None
    return Material(name, rho, _GPA(e_gpa), g)


def _elements_rule(k: int) -> str | None:
    if k < 1:
        return "must be >= 1"
    if k > MAX_ELEMENTS:
        return (f"must be <= {MAX_ELEMENTS} (the mesh limit: every analysis uses dense matrices "
                f"of 4 DOFs per node)")
    return None


def _section(tbl: _Table, materials: Mapping[str, Material | None]) -> ShaftSection | None:
    length = tbl.number("length_mm", check=_SIZE)
    do, di = _diameters(tbl)
    mat = _material_ref(tbl, "material", materials)
    n = tbl.integer("elements", default=1, check=_elements_rule)
    if n is not None and length is not None and length / n < MIN_SIZE_MM:
        tbl.problems.rule(tbl.at("elements"),
                          f"must give elements of at least {format_value(MIN_SIZE_MM)} mm (1 um): "
                          f"at most {max(int(length / MIN_SIZE_MM), 1)} for length_mm = "
                          f"{format_value(tbl.raw('length_mm'))}", n,
                          f"elements of {length / n:.6g} mm")
        n = None
    if None in (length, do, di, mat, n):
        return None
    return ShaftSection(_MM(length), do, di, mat, n)


def _disk(tbl: _Table, name: str, mesh: tuple, materials: Mapping[str, Material | None]
          ) -> Disk | None:
    node = _node_of(tbl, *mesh, allow_position=True)
    by_mass = [k for k in DISK_MASS_KEYS if tbl.has(k)]
    by_geometry = [k for k in DISK_GEOMETRY_KEYS if tbl.has(k)]
    if by_mass and by_geometry:
        tbl.problems.add(tbl.path, "must give either mass_kg, polar_inertia_kg_m2 and "
                                   "transverse_inertia_kg_m2, or width_mm, outer_diameter_mm and "
                                   "material (got both: " + ", ".join(by_mass + by_geometry) + ")")
        return None
    if not by_mass and not by_geometry:
        tbl.problems.add(tbl.path, "must give either mass_kg, polar_inertia_kg_m2 and "
                                   "transverse_inertia_kg_m2, or width_mm, outer_diameter_mm and "
                                   "material (got neither)")
        return None
    if by_mass:
        m = tbl.number("mass_kg", check=_MASS)
        ip = tbl.number("polar_inertia_kg_m2", check=_INERTIA)
        it = tbl.number("transverse_inertia_kg_m2", check=_INERTIA)
        if None in (node, m, ip, it):
            return None
        return Disk(name, node, m, ip, it)
    w = tbl.number("width_mm", check=_SIZE)
    do, di = _diameters(tbl)
    mat = _material_ref(tbl, "material", materials)
    if None in (node, w, do, di, mat):
        return None
    return disk_from_geometry(name, node, _MM(w), do, di, mat.density_kg_m3)


def _point_mass(tbl: _Table, name: str, mesh: tuple) -> PointMass | None:
    node = _node_of(tbl, *mesh, allow_position=True)
    m = tbl.number("mass_kg", check=_MASS)
    return None if node is None or m is None else PointMass(name, node, m)


def _film(parent: _Table, key: str, oil_viscosity: float | None) -> Film | None:
    tbl = parent.table(key, FILM_KEYS)
    if tbl is None:
        return None
    c = tbl.number("clearance_um", check=_CLEARANCE)
    length = tbl.number("length_mm", check=_SIZE)
    # no viscosity_pa_s: None, "the oil's" (resolved by components.film_viscosity, not copied)
    mu = tbl.number("viscosity_pa_s", check=_VISCOSITY) if tbl.has("viscosity_pa_s") else None
    if None in (c, length) or (mu is None and tbl.has("viscosity_pa_s")):
        return None
    return Film(_UM(c), _MM(length), mu)


def _read_only(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


def _linear_bearing(tbl: _Table, name: str, mesh: tuple) -> LinearBearing | None:
    node = _node_of(tbl, *mesh, allow_position=False)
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
    return LinearBearing(name, node, stack(STIFFNESS_KEYS), stack(DAMPING_KEYS), s)


def _floating_ring_bearing(tbl: _Table, name: str, mesh: tuple, oil_viscosity: float | None
                           ) -> FloatingRingBearing | None:
    kind = tbl.string("kind", choices=RING_KINDS)
    node = _node_of(tbl, *mesh, allow_position=False)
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
                            outer_static_angle_rad=_DEG(ang))
    return dataclasses.replace(
        b, ring_polar_inertia_kg_m2=b.geometric_ring_polar_inertia_kg_m2 if j is None else j)


def _plain_bearing(tbl: _Table, name: str, mesh: tuple, oil_viscosity: float | None
                   ) -> PlainJournalBearing | None:
    node = _node_of(tbl, *mesh, allow_position=False)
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
    return PlainJournalBearing(name, node, _MM(rj), film)


_BEARING_KEYS = {"linear": LINEAR_KEYS, "floating_ring": FLOATING_RING_KEYS, "plain": PLAIN_KEYS}


def _bearing(problems: _Problems, path: str, name: str, data: Mapping[str, Any], mesh: tuple,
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


def _unbalance(tbl: _Table, name: str, disk_names: Sequence[str],
               disks: Mapping[str, Disk]) -> Unbalance | None:
    disk = tbl.string("disk")
    if disk is not None and disk not in disk_names:
        close = difflib.get_close_matches(disk, list(disk_names), n=1, cutoff=0.6)
        hint = f'; did you mean "{close[0]}"?' if close else ""
        tbl.problems.add(tbl.at("disk"), "must name a disk of [disks] (known: "
                                         f"{', '.join(disk_names) or 'none'}){hint} "
                                         f"(got {format_value(disk)})")
        disk = None
    has_e, has_u = tbl.has("offset_um"), tbl.has("magnitude_g_mm")
    magnitude = None
    if has_e == has_u:
        tbl.problems.add(tbl.path, "must give exactly one of offset_um or magnitude_g_mm "
                                   f"(got {'both' if has_e else 'neither'})")
    elif has_u:
        u = tbl.number("magnitude_g_mm", check=_between(0, MAX_UNBALANCE_G_MM, "g mm",
                                                              "| (1 kg m)"))
        magnitude = None if u is None else _G_MM(u)
    else:
        e = tbl.number("offset_um", check=_between(0, MAX_OFFSET_UM, "um", "| (1 m)"))
        if e is not None and disk in disks:
            magnitude = disks[disk].mass_kg * _UM(e)
    phase = tbl.number("phase_deg", default=0.0)
    if None in (disk, magnitude, phase):
        return None
    return Unbalance(name, disk, magnitude, _DEG(phase))


def _gravity(tbl: _Table) -> Gravity | None:
    d = Gravity()
    enabled = tbl.boolean("enabled", default=d.enabled)
    g = tbl.number("acceleration_m_s2", default=d.acceleration_m_s2, check=_ge(0))
    direction = d.direction
    if tbl.has("direction"):
        v = tbl.raw("direction")
        if (isinstance(v, list) and len(v) == 2 and all(_is_number(x) and math.isfinite(x)
                                                       for x in v)
                and math.isfinite(math.hypot(*v)) and math.hypot(*v) > 0):
            direction = (float(v[0]), float(v[1]))
        else:
            tbl.problems.add(tbl.at("direction"),
                             f"must be a nonzero 2-vector [dx, dy] (got {format_value(v)})")
            direction = None
    if None in (enabled, g, direction):
        return None
    return Gravity(enabled, g, direction)


def _oil(tbl: _Table) -> tuple[Oil | None, float | None]:
    d = Oil()
    name = tbl.string("name", default=d.name)
    mu = tbl.number("viscosity_pa_s", default=d.viscosity_pa_s, check=_VISCOSITY)
    rho = tbl.number("density_kg_m3", default=d.density_kg_m3,
                     check=_positive_at_most(MAX_DENSITY_KG_M3, "kg/m^3"))
    if None in (name, mu, rho):
        return None, mu
    return Oil(name, mu, rho), mu


def _shear_coefficient(tbl: _Table) -> str | float | None:
    v = tbl.data.get("shear_coefficient", "cowper")
    if v == "cowper":
        return "cowper"
    if _is_number(v) and math.isfinite(v) and 0 < v <= 1:
        return float(v)
    tbl.problems.rule(tbl.at("shear_coefficient"),
                      'must be "cowper" or a number > 0 and <= 1 (a shear coefficient kappa, not '
                      'the form factor 1/kappa)', v)
    return None


def _tables_of(data: Mapping[str, Any], key: str) -> dict[str, Mapping]:
    """The named tables under `key` (``[bearings.NAME]``) without reporting anything again."""
    v = data.get(key)
    return {n: d for n, d in v.items() if isinstance(d, dict)} if isinstance(v, dict) else {}


def model_from_dict(data: Mapping[str, Any], *, source: str | None = None) -> Model:
    """Validate a raw model dict (as read from TOML) and build the frozen `Model` in SI units.

    Parameters
    ----------
    data
        Nested dicts/lists/scalars in the TOML layout of this module's docstring. Not modified.
    source
        Where the data came from (a file name); only used in the error message.

    Returns
    -------
    Model
        Its ``source_text`` is empty; `turbodyn.model.io` fills it in.

    Raises
    ------
    ModelError
        Listing every problem found, each with its path, rule and value.
    """
    problems = _Problems()
    if not isinstance(data, Mapping):
        raise ModelError([Problem("model", f"must be a table (got {format_value(data)})")], source)
    root = _Table(problems, "", data, TOP_KEYS)

    head = root.table("model", MODEL_KEYS)
    name = description = shear = None
    if head is not None:
        name = head.string("name")
        description = head.string("description", default="")
        shear = _shear_coefficient(head)

    oil_tbl = root.table("oil", OIL_KEYS, required=False)
    oil, oil_mu = _oil(oil_tbl) if oil_tbl is not None else (None, None)

    materials: dict[str, Material | None] = {}
    for mname, mdata in root.named("materials"):
        materials[mname] = _material(_Table(problems, join_path("materials", mname), mdata,
                                            MATERIAL_KEYS), mname)

    sections: list[ShaftSection | None] = []
    shaft = root.table("shaft", SHAFT_KEYS)
    if shaft is not None:
        raw = shaft.data.get("sections", _MISSING)
        if raw is _MISSING:
            problems.add(shaft.at("sections"), MISSING_FIELD)
        elif not isinstance(raw, list) or not all(isinstance(s, dict) for s in raw):
            bad = (raw if not isinstance(raw, list)
                   else next(s for s in raw if not isinstance(s, dict)))
            problems.add(shaft.at("sections"), f"must be an array of tables [[shaft.sections]] "
                                               f"(got {format_value(bad)})")
        elif not raw:
            problems.add(shaft.at("sections"), "must have at least one section (got [])")
        elif len(raw) > MAX_ELEMENTS:  # checked before reading them: each is >= 1 element
            problems.add(shaft.at("sections"),
                         f"must have at most {MAX_ELEMENTS} sections (the mesh limit of "
                         f"{MAX_ELEMENTS} elements) (got {len(raw)} sections)",
                         f"must have at most {MAX_ELEMENTS} sections", len(raw))
        else:
            for i, sdata in enumerate(raw):
                sections.append(_section(_Table(problems, shaft.at("sections") + f"[{i}]", sdata,
                                                SECTION_KEYS), materials))
    total = sum(s.elements for s in sections if s is not None)
    if total > MAX_ELEMENTS:
        rule = (f"must have at most {MAX_ELEMENTS} elements in all (the mesh limit: every "
                f"analysis uses dense matrices of 4 DOFs per node)")
        problems.add(shaft.at("sections"), f"{rule} (got {total} elements)", rule, total)
        sections.append(None)  # no mesh: node checks below are skipped
    mesh: tuple = (None, None)  # (number of nodes, node positions [m]) once the shaft is valid
    if sections and all(s is not None for s in sections):
        probe = Model("probe", tuple(sections))
        mesh = (probe.n_nodes, probe.node_positions_m)

    disks: list[Disk | None] = []
    disk_names: list[str] = []
    for dname, ddata in root.named("disks"):
        disk_names.append(dname)
        disks.append(_disk(_Table(problems, join_path("disks", dname), ddata, DISK_KEYS), dname,
                           mesh, materials))
    point_masses = [_point_mass(_Table(problems, join_path("point_masses", n), d, POINT_MASS_KEYS),
                                n, mesh) for n, d in root.named("point_masses")]
    bearings = [_bearing(problems, join_path("bearings", n), n, d, mesh, oil_mu)
                for n, d in root.named("bearings")]
    valid_disks = {d.name: d for d in disks if d is not None}
    unbalances = [_unbalance(_Table(problems, join_path("unbalances", n), d, UNBALANCE_KEYS), n,
                             disk_names, valid_disks) for n, d in root.named("unbalances")]
    grav_tbl = root.table("gravity", GRAVITY_KEYS, required=False)
    gravity = _gravity(grav_tbl) if grav_tbl is not None else None

    warnings = _Problems()
    if mesh[0] is not None:
        raw_bearings, raw_materials = _tables_of(data, "bearings"), _tables_of(data, "materials")
        check_layout(problems, sections, mesh[1], bearings, raw_bearings)
        plausibility(warnings, data, sections, bearings, raw_bearings, raw_materials)
    if problems:
        raise ModelError(list(problems), source)
    return Model(name=name, sections=tuple(sections), disks=tuple(disks),
                 point_masses=tuple(point_masses), bearings=tuple(bearings),
                 unbalances=tuple(unbalances), gravity=gravity, oil=oil, shear_coefficient=shear,
                 description=description, warnings=tuple(warnings))
