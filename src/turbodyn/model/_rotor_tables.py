"""Readers of the rotor's tables of a model file (part of `schema`): ``[materials.NAME]``,
``[[shaft.sections]]``, ``[disks.NAME]`` and ``[point_masses.NAME]``.
"""
from __future__ import annotations

from typing import Mapping

from ._messages import format_value, num as _num
from .mesher import Mesh
from ._file_units import _GPA, _MM
from .components import Disk, Material, PointMass, ShaftSection, disk_from_geometry
from ._reader import Table as _Table
from ._reader import between as _between
from ._reader import open_interval as _open
from ._reader import positive_at_most as _positive_at_most
from .fields import DISK_GEOMETRY_KEYS, DISK_MASS_KEYS
from .limits import MAX_DENSITY_KG_M3, MAX_ELEMENTS, MAX_MODULUS_GPA, MIN_SIZE_MM
from ._common_fields import _SIZE, _MASS, _INERTIA, _node_of, _diameters, _material_ref


def _material(tbl: _Table, name: str) -> Material | None:
    # 0 is a massless shaft (the textbook idealisation of Friswell et al. 2010, ch. 5: all the
    # mass in the disks); no plausibility warning then
    rho = tbl.number("density_kg_m3", check=_between(0.0, MAX_DENSITY_KG_M3, "kg/m^3"))
    e_gpa = tbl.number("youngs_modulus_gpa", check=_positive_at_most(MAX_MODULUS_GPA, "GPa"))
    given = tbl.one_of("shear_modulus_gpa", "poisson_ratio")
    g = None
    if given == "poisson_ratio":
        nu = tbl.number("poisson_ratio", check=_open(0.0, 0.5))
        if nu is not None and e_gpa is not None:
            g = _GPA(e_gpa) / (2.0 * (1.0 + nu))
    elif given == "shear_modulus_gpa":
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


def _disk(tbl: _Table, name: str, mesh: Mesh | None, materials: Mapping[str, Material | None]
          ) -> Disk | None:
    node, pos = _node_of(tbl, mesh)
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
        return Disk(name, node, m, ip, it, pos)
    w = tbl.number("width_mm", check=_SIZE)
    do, di = _diameters(tbl)
    mat = _material_ref(tbl, "material", materials)
    if None in (node, w, do, di, mat):
        return None
    return disk_from_geometry(name, node, _MM(w), do, di, mat.density_kg_m3, pos)


def _point_mass(tbl: _Table, name: str, mesh: Mesh | None) -> PointMass | None:
    node, pos = _node_of(tbl, mesh)
    m = tbl.number("mass_kg", check=_MASS)
    return None if node is None or m is None else PointMass(name, node, m, pos)
