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
    ``name`` (required), ``description`` (default ""), ``shear_coefficient`` ("cowper", "none"
    for no shear deformation (Euler-Bernoulli / Rayleigh elements) or a number 0 < kappa <= 1;
    default "cowper").
``[materials.NAME]``
    ``density_kg_m3``, ``youngs_modulus_gpa`` and exactly one of ``shear_modulus_gpa`` or
    ``poisson_ratio`` (then G = E / (2 (1 + nu))).
``[[shaft.sections]]`` (at least one)
    ``length_mm``, ``outer_diameter_mm``, ``inner_diameter_mm`` (default 0), ``material``,
    ``elements`` (equal elements per section, default 1: a minimum, see below). Nodes are
    numbered 1..N from the start of the first section (the compressor end, z = 0).
Placement: every disk, point mass and bearing gives exactly one of ``position_mm`` (the axial
    position from the compressor end, on the shaft: 0 .. its length within
    `POSITION_TOLERANCE_M`) or ``node`` (a node number of the model's mesh, kept for existing
    files; it moves with the mesh when ``elements`` change). The mesher
    (`turbodyn.model.mesher`) divides each section into its ``elements`` equal elements and
    puts a node at every component position: an element with a position inside is split there
    (a position within 1 um of a node of the equal division moves that node onto it; one within
    1 um of a section boundary sits on the boundary). So refining ``elements`` moves no part.
``[disks.NAME]``
    ``node`` or ``position_mm``, and either ``mass_kg``, ``polar_inertia_kg_m2``,
    ``transverse_inertia_kg_m2`` or the geometry ``width_mm``, ``outer_diameter_mm``,
    ``inner_diameter_mm`` (default 0), ``material`` (see `disk_from_geometry`).
``[point_masses.NAME]``
    ``node`` or ``position_mm``, ``mass_kg``.
``[bearings.NAME]`` with ``type`` one of
    ``"linear"``: ``node`` or ``position_mm``, ``kxx_n_m``, ``kyy_n_m``, ``cxx_n_s_m``, ``cyy_n_s_m`` (required),
    ``kxy_n_m``, ``kyx_n_m``, ``cxy_n_s_m``, ``cyx_n_s_m`` (default 0); optionally
    ``speeds_rpm`` (strictly increasing), and then each coefficient may be an array of the
    same length (a number is held constant over speed).
    ``"floating_ring"``: ``kind`` ("full_floating" | "semi_floating"), ``node`` or
    ``position_mm``,
    ``journal_radius_mm``, ``ring_outer_radius_mm``, ``ring_mass_kg``, optional
    ``ring_polar_inertia_kg_m2`` (default: the geometric m (Ri^2 + Ro^2) / 2 with
    Ri = journal radius + inner clearance), films ``[bearings.NAME.inner]`` and
    ``[bearings.NAME.outer]``. Only for kind "semi_floating" (the pinned ring, whose outer
    squeeze film carries no static load): the prescribed static ring position
    ``outer_static_eccentricity_ratio`` (0 <= value < 1, default 0: centred) and
    ``outer_static_angle_deg`` (from +x towards +y, default -90: at the bottom; used when the
    ratio is > 0).
    ``"plain"``: ``node`` or ``position_mm``, ``journal_radius_mm``, film ``[bearings.NAME.film]``.
    A film has ``clearance_um``, ``length_mm`` and ``viscosity_pa_s`` (default: the oil's).
``[unbalances.NAME]``
    ``disk`` (a disk name), exactly one of ``offset_um`` (magnitude = disk mass * offset) or
    ``magnitude_g_mm``, ``phase_deg`` (default 0).
``[gravity]``
    ``enabled`` (default true), ``acceleration_m_s2`` (default 9.80665), ``direction``
    (default [0, -1]).
``[oil]``
    ``name``, ``viscosity_pa_s``, ``density_kg_m3`` (defaults of `~turbodyn.model.components.Oil`);
    against temperature (`turbodyn.model.oils`): ``grade`` (a built-in grade, e.g. "5W-30") or
    explicit ``kinematic_viscosity_40c_mm2_s`` and ``kinematic_viscosity_100c_mm2_s`` (both;
    explicit values win over the grade's), ``specific_heat_j_kg_k``,
    ``thermal_conductivity_w_m_k``, ``supply_temperature_c``, ``supply_pressure_bar``,
    ``shear_thinning`` (Cross law, default false) and ``hths_viscosity_mpa_s``. With the law and
    no ``viscosity_pa_s``, the isothermal viscosity is the law's at the supply temperature.
``[thermal]``
    ``model`` ("isothermal" (default) or "lumped"), ``reference_temperature_c``,
    ``shaft_temperature_c``, ``housing_temperature_c`` (default: the oil supply temperature),
    ``shaft_heat_transfer_w_m2_k``, ``ring_heat_transfer_w_m2_k``,
    ``housing_heat_transfer_w_m2_k``, ``shaft_expansion_um_m_k``, ``ring_expansion_um_m_k``,
    ``housing_expansion_um_m_k``, ``ring_specific_heat_j_kg_k`` (defaults of
    `~turbodyn.model.components.Thermal`). "lumped" needs the oil's viscosity law and films without their own ``viscosity_pa_s``.

Disks, point masses, bearings and unbalances keep their file order.

Limits and plausibility
-----------------------
The limits are the constants of `turbodyn.model.limits`; rules across tables and the
plausibility warnings are in `turbodyn.model.checks`. Sizes lie in `MIN_SIZE_MM` ..
`MAX_SIZE_MM` (1 um .. 100 m), clearances in `MIN_CLEARANCE_UM` .. `MAX_CLEARANCE_UM` and below
their film radius, walls (shaft, disk, ring) are >= 1 um, the
whole shaft has at most `MAX_ELEMENTS` elements (checked before the mesh is built, and again
with the splits at component positions); a journal
radius is not below the shaft radius at its node, a film not longer than the rotor; there is one
film bearing per node, and film bearings need supports at two or more nodes. Implausible values
(`PLAUSIBLE_MODULUS_GPA`, `PLAUSIBLE_DENSITY_KG_M3`, `PLAUSIBLE_CLEARANCE_RATIO`, a journal more
than `JOURNAL_RADIUS_TOLERANCE` above the shaft radius, a rotor shorter than
`MIN_PLAUSIBLE_ROTOR_LENGTH_MM`) are not errors: they become ``Model.warnings`` (Problems with
path, rule and value), which `turbodyn.model.io` logs and the CLI prints (``--strict``: errors).

Layout: the file format, read table by table. This module holds the format above,
`model_from_dict` and the readers of the small tables (``[unbalances]``, ``[gravity]``,
``[operating]``, the model's ``shear_coefficient``); the other readers are modules of their own,
one per part of the format: the rotor's tables (``[materials]``, ``[[shaft.sections]]``,
``[disks]``, ``[point_masses]``) `turbodyn.model._rotor_tables`, the ``[bearings]`` tables
`turbodyn.model._bearing_tables` and their films `turbodyn.model._film_tables`, the ``[oil]``
and ``[thermal]`` tables `turbodyn.model._oil_tables`; the rules of single fields and the
readers that several tables share (placement by ``node`` or ``position_mm``, diameters,
material references) are `turbodyn.model._common_fields`, the unit suffixes
`turbodyn.model._file_units`, the known keys `turbodyn.model.fields`, the generic reader (typed
getters that collect problems, range rules) `turbodyn.model._reader`, the messages
`turbodyn.model._messages`.
Models built in Python are checked by the same code (`turbodyn.model.validation`).
"""
from __future__ import annotations

import difflib
import math
from typing import Any, Mapping, Sequence

from ..errors import ModelError, Problem
from ._messages import Problems as _Problems
from ._messages import format_value, join_path, num as _num, quote_key
from .checks import check_layout, plausibility
from .mesher import POSITION_TOLERANCE_M, Mesh, build_mesh
from ._file_units import _DEG, _G_MM, _RPM, _UM, UNITS
from ._oil_tables import _check_thermal, _oil, _thermal
from .components import (Disk, Gravity, Material, Model, ShaftSection, Unbalance,
                         disk_from_geometry, trusted_construction)
from ._reader import MISSING as _MISSING
from ._reader import MISSING_FIELD
from ._reader import Table as _Table
from ._reader import between as _between
from ._reader import ge as _ge
from ._reader import is_number as _is_number
from .fields import (BUILTIN_TYPES, DISK_KEYS, GRAVITY_KEYS, MATERIAL_KEYS, MODEL_KEYS, OIL_KEYS,
                     POINT_MASS_KEYS, SECTION_KEYS, SHAFT_KEYS, THERMAL_KEYS, TOP_KEYS,
                     UNBALANCE_KEYS, OPERATING_KEYS)
from .limits import MAX_ELEMENTS, MAX_OFFSET_UM, MAX_UNBALANCE_G_MM, MIN_SIZE_MM
from ._common_fields import _m_to_mm, _raw_positions, _tables_of
from ._rotor_tables import _disk, _material, _point_mass, _section
from ._bearing_tables import _bearing
# re-exported: importable from here as before the table readers moved out
from ._film_tables import (CAVITATIONS, FILM_MODELS, MAX_FEED_HOLES,  # noqa: F401
                           MESH_AXIAL, MESH_CIRCUMFERENTIAL, MESH_MAX_CELLS)
from .fields import DAMPING_KEYS, STIFFNESS_KEYS  # noqa: F401 (re-exported)

__all__ = ["POSITION_TOLERANCE_M", "UNITS", "BUILTIN_TYPES", "MAX_ELEMENTS", "MIN_SIZE_MM",
           "model_from_dict", "disk_from_geometry", "format_value", "join_path", "quote_key"]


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
    given = tbl.one_of("offset_um", "magnitude_g_mm")
    magnitude = None
    if given == "magnitude_g_mm":
        u = tbl.number("magnitude_g_mm", check=_between(0, MAX_UNBALANCE_G_MM, "g mm",
                                                              "| (1 kg m)"))
        magnitude = None if u is None else _G_MM(u)
    elif given == "offset_um":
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


#: highest operating speed a model file may state [rpm] (the command-line speed limit)
MAX_OPERATING_RPM = 1e7


def _operating(tbl: _Table) -> tuple[float, float] | None:
    """[operating] speed_range_rpm = [min, max] -> (min, max) [rad/s]."""
    v = tbl.raw("speed_range_rpm")
    if v is None:  # no [operating] table, or no range in it
        return None
    rule = (f"must be [min, max] in rpm with 0 <= min < max <= {MAX_OPERATING_RPM:.0e}")
    if (isinstance(v, list) and len(v) == 2 and all(_is_number(x) and math.isfinite(x)
                                                   for x in v)
            and 0 <= v[0] < v[1] <= MAX_OPERATING_RPM):
        return (_RPM(float(v[0])), _RPM(float(v[1])))
    tbl.problems.add(tbl.at("speed_range_rpm"), f"{rule} (got {format_value(v)})", rule, v)
    return None


def _shear_coefficient(tbl: _Table) -> str | float | None:
    v = tbl.data.get("shear_coefficient", "cowper")
    if v in ("cowper", "none"):
        return v
    if _is_number(v) and math.isfinite(v) and 0 < v <= 1:
        return float(v)
    tbl.problems.rule(tbl.at("shear_coefficient"),
                      'must be "cowper", "none" (no shear deformation) or a number > 0 and <= 1 '
                      '(a shear coefficient kappa, not the form factor 1/kappa)', v)
    return None


def _warn_node_numbers(warnings: _Problems, sections: Sequence[ShaftSection], mesh: Mesh,
                       groups: Mapping[str, Sequence]) -> None:
    """A part placed by ``node`` in a mesh with nodes added at component positions: its node
    number counts them (a warning: the number may have been meant for the equal division)."""
    added = mesh.n_elements - sum(s.elements for s in sections)
    if added <= 0:
        return
    z = mesh.node_positions_m
    for group, parts in groups.items():
        for c in parts:
            if c is None or c.position_m is not None:
                continue
            rule = (f"counts the nodes of the mesh with the {added} node(s) added at component "
                    f"positions inside sections; position_mm places a part independently of the "
                    f"mesh")
            warnings.add(join_path(join_path(group, c.name), "node"),
                         f"{rule} (got {c.node}, at z = {_num(_m_to_mm(z[c.node - 1]))} mm)",
                         rule, c.node)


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
    mesh: Mesh | None = None  # once the shaft is valid: with a node at every component position
    if sections and all(s is not None for s in sections):
        mesh = build_mesh(sections, _raw_positions(data))
        if mesh.n_elements > MAX_ELEMENTS:
            rule = (f"must have at most {MAX_ELEMENTS} elements in all, counting the elements "
                    f"split at component positions (the mesh limit: every analysis uses dense "
                    f"matrices of 4 DOFs per node)")
            problems.add(shaft.at("sections"), f"{rule} (got {mesh.n_elements} elements)", rule,
                         mesh.n_elements)
            mesh = None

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
    op_tbl = root.table("operating", OPERATING_KEYS, required=False)
    operating = _operating(op_tbl) if op_tbl is not None else None
    grav_tbl = root.table("gravity", GRAVITY_KEYS, required=False)
    gravity = _gravity(grav_tbl) if grav_tbl is not None else None
    th_tbl = root.table("thermal", THERMAL_KEYS, required=False)
    thermal = _thermal(th_tbl) if th_tbl is not None else None
    _check_thermal(problems, thermal, oil, bearings, oil_tbl is not None)

    warnings = _Problems()
    if mesh is not None:
        raw_bearings, raw_materials = _tables_of(data, "bearings"), _tables_of(data, "materials")
        check_layout(problems, sections, mesh, bearings, raw_bearings)
        plausibility(warnings, data, sections, mesh, bearings, raw_bearings, raw_materials)
        _warn_node_numbers(warnings, sections, mesh, {"disks": disks, "point_masses": point_masses,
                                                      "bearings": bearings})
    if problems:
        raise ModelError(list(problems), source)
    with trusted_construction():  # validated above
        return Model(name=name, sections=tuple(sections), disks=tuple(disks),
                     point_masses=tuple(point_masses), bearings=tuple(bearings),
                     unbalances=tuple(unbalances), gravity=gravity, oil=oil, thermal=thermal,
                     shear_coefficient=shear, description=description,
                     operating_speed_range_rad_s=operating, warnings=tuple(warnings))
