"""Rules across tables (once the shaft is valid) and plausibility warnings of a model.

`check_layout` adds errors: one film bearing per node, film bearings on two or more nodes, a
journal not smaller than the shaft at its node, films not longer than the rotor.
`plausibility` adds warnings: values that are possible but most likely a unit mistake or a typo
(the ranges of `turbodyn.model.limits`).
"""
from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from ._messages import Problems, format_value, join_path, limit, num, quote_key
from .mesher import Mesh
from .components import FloatingRingBearing, LinearBearing, PlainJournalBearing
from .fields import DAMPING_KEYS, STIFFNESS_KEYS  # the order of [[xx, xy], [yx, yy]]
from .limits import (JOURNAL_RADIUS_TOLERANCE, MIN_PLAUSIBLE_ROTOR_LENGTH_MM, MIN_SIZE_MM,
                     PLAUSIBLE_CLEARANCE_RATIO, PLAUSIBLE_DAMPING_N_S_M, PLAUSIBLE_DENSITY_KG_M3,
                     PLAUSIBLE_MODULUS_GPA, PLAUSIBLE_STIFFNESS_N_M, PLAUSIBLE_VISCOSITY_PA_S)



def _mm(x: float) -> float:
    return float(x) * 1e3


_FILM_BEARINGS = (FloatingRingBearing, PlainJournalBearing)


def _names(bs) -> str:
    return ", ".join(quote_key(b.name) for b in bs)


def _check_supports(problems: Problems, bearings: list, raw: Mapping[str, Mapping]) -> None:
    """One film bearing per node; film bearings need supports at two or more nodes."""
    by_node: dict[int, list] = {}
    for b in bearings:
        by_node.setdefault(b.node, []).append(b)
    for node, here in by_node.items():
        films = [b for b in here if isinstance(b, _FILM_BEARINGS)]
        for b in films[1:]:
            key = _placement_key(b)
            problems.rule(join_path(join_path("bearings", b.name), key),
                          f"must differ from the node of bearing {quote_key(films[0].name)} "
                          f"(one film bearing per journal)"
                          + (f": both at node {node}" if key != "node" else ""),
                          raw.get(b.name, {}).get(key, node))
    if any(isinstance(b, _FILM_BEARINGS) for b in bearings) and len(by_node) == 1:
        (node,) = by_node
        problems.add("bearings", f"must support the rotor at two or more distinct nodes (a "
                                 f"static equilibrium on film bearings needs it; a single support "
                                 f"cannot resist the moment of the weight) (got bearings "
                                 f"{_names(bearings)} all at node {node})",
                     "must support the rotor at two or more distinct nodes", node)


def _placement_key(b) -> str:
    """The file field that placed a component: position_mm or node."""
    return "node" if b.position_m is None else "position_mm"


def _shaft_radii_mm(sections: list, mesh: Mesh, node: int) -> list[float]:
    """Outer radii [mm] of the sections on either side of a node (1 or 2 values)."""
    return [_mm(sections[i].outer_diameter_m) / 2 for i in mesh.sections_at(node)]


def _journal_warnings(warnings: Problems, sections: list, mesh: Mesh, bearings: list,
                      raw: Mapping[str, Mapping]) -> None:
    """A journal radius well above the shaft radius at its node."""
    for b in bearings:
        if not isinstance(b, _FILM_BEARINGS):
            continue
        radii = _shaft_radii_mm(sections, mesh, b.node)
        if all(_mm(b.journal_radius_m) > r * (1 + JOURNAL_RADIUS_TOLERANCE) for r in radii):
            warnings.rule(join_path(join_path("bearings", b.name), "journal_radius_mm"),
                          f"should equal the shaft radius at node {b.node} (outer_diameter_mm / 2 "
                          f"= {', '.join(num(r) for r in radii)} mm) within "
                          f"{JOURNAL_RADIUS_TOLERANCE:.0%} (a sleeve? a typo?)",
                          raw[b.name].get("journal_radius_mm"))


def _check_journals(problems: Problems, sections: list, mesh: Mesh, bearings: list,
                    raw: Mapping[str, Mapping]) -> None:
    """Journal radius not below the shaft at its node; film lengths against the rotor."""
    z = mesh.node_positions_m
    rotor_mm = _mm(z[-1] - z[0])
    for b in bearings:
        if not isinstance(b, _FILM_BEARINGS):
            continue
        path = join_path("bearings", b.name)
        radii = _shaft_radii_mm(sections, mesh, b.node)
        if _mm(b.journal_radius_m) < min(radii) * (1 - 1e-9) - MIN_SIZE_MM:
            problems.rule(join_path(path, "journal_radius_mm"),
                          f"must not be smaller than the shaft radius at node {b.node} "
                          f"(outer_diameter_mm / 2 = {', '.join(num(r) for r in radii)} mm): "
                          f"that shaft does not fit the bearing",
                          raw[b.name].get("journal_radius_mm"))
        films = (("inner", b.inner), ("outer", b.outer)) if isinstance(
            b, FloatingRingBearing) else (("film", b.film),)
        for key, f in films:
            if _mm(f.length_m) > rotor_mm:
                problems.rule(join_path(join_path(path, key), "length_mm"),
                              f"must not exceed the rotor length {num(rotor_mm)} mm",
                              raw[b.name][key].get("length_mm"))


def _warn_range(warnings: Problems, path: str, v: Any, x: float, lo: float, hi: float,
                what: str, unit: str, hints: tuple[str, str]) -> None:
    """A warning if x is outside [lo, hi]; hints: the likely mistake when too low, too high."""
    if not lo <= x <= hi:
        hint = hints[0] if x < lo else hints[1]
        warnings.rule(path, f"implausible {what}: expected {format_value(lo)}..{format_value(hi)}"
                            f"{unit} ({hint})", v)


_VISCOSITY_HINTS = ("a value in mPa s would be larger: check the unit",
                    "a value in mPa s typed into a _pa_s field?")


def _real(v: Any) -> bool:
    """Whether a raw value is a number (not a bool): the readers report any other as an error,
    so a plausibility warning is only judged for numbers."""
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _plausible_viscosities(warnings: Problems, data: Mapping[str, Any],
                           raw_bearings: Mapping[str, Mapping]) -> None:
    oil = data.get("oil")
    if isinstance(oil, dict) and _real(oil.get("viscosity_pa_s")):
        _warn_range(warnings, "oil.viscosity_pa_s", oil["viscosity_pa_s"],
                    float(oil["viscosity_pa_s"]), *PLAUSIBLE_VISCOSITY_PA_S, "viscosity", " Pa s",
                    _VISCOSITY_HINTS)
    for name, b in raw_bearings.items():
        for key in ("inner", "outer", "film"):
            f = b.get(key)
            if isinstance(f, dict) and _real(f.get("viscosity_pa_s")):
                _warn_range(warnings, join_path(join_path(join_path("bearings", name), key),
                                                "viscosity_pa_s"), f["viscosity_pa_s"],
                            float(f["viscosity_pa_s"]), *PLAUSIBLE_VISCOSITY_PA_S, "viscosity",
                            " Pa s", _VISCOSITY_HINTS)


def _plausible_linear(warnings: Problems, bearings: list, raw: Mapping[str, Mapping]) -> None:
    for b in bearings:
        path = join_path("bearings", b.name)
        for keys, arr, bound, unit in ((STIFFNESS_KEYS, b.stiffness_n_m, PLAUSIBLE_STIFFNESS_N_M,
                                        "N/m"),
                                       (DAMPING_KEYS, b.damping_n_s_m, PLAUSIBLE_DAMPING_N_S_M,
                                        "N s/m")):
            a = np.asarray(arr).reshape(-1, 4)
            for j, key in enumerate(keys):
                col = a[:, j]
                given = raw[b.name].get(key, 0.0)
                if float(np.max(np.abs(col))) > bound:
                    warnings.rule(join_path(path, key), f"implausible coefficient: |value| above "
                                  f"{limit(bound)} {unit} (stiffer than any bearing: a unit "
                                  f"mistake?)", given)
                elif key[1] == key[2] and float(col.min()) < 0:
                    warnings.rule(join_path(path, key), "implausible negative direct coefficient "
                                  "(an active or unstable support?)", given)


def _plausibility(warnings: Problems, sections: list, bearings: list,
                  raw_bearings: Mapping[str, Mapping], raw_materials: Mapping[str, Mapping]
                  ) -> None:
    """Warnings: values that are possible but most likely a unit mistake or a typo."""
    used = {s.material.name for s in sections}
    for name, m in raw_materials.items():
        if name not in used:
            continue
        path = join_path("materials", name)
        e = m.get("youngs_modulus_gpa")
        _warn_range(warnings, join_path(path, "youngs_modulus_gpa"), e, float(e),
                    *PLAUSIBLE_MODULUS_GPA, "Young's modulus", " GPa",
                    ("a value in TPa?", "a value in Pa or MPa typed into a _gpa field?"))
        rho = m.get("density_kg_m3")
        if float(rho) == 0.0:  # a massless shaft: deliberate, not a unit mistake
            continue
        _warn_range(warnings, join_path(path, "density_kg_m3"), rho, float(rho),
                    *PLAUSIBLE_DENSITY_KG_M3, "density", " kg/m^3",
                    ("a value in g/cm^3?", "a value in g/m^3 or a typo?"))
    length_mm = _mm(sum(s.length_m for s in sections))
    if length_mm < MIN_PLAUSIBLE_ROTOR_LENGTH_MM:
        rule = (f"implausible rotor length: shorter than "
                f"{format_value(MIN_PLAUSIBLE_ROTOR_LENGTH_MM)} mm (lengths in m typed into _mm "
                f"fields?)")
        warnings.add("shaft.sections", f"{rule} (got a rotor of {length_mm:.6g} mm)", rule,
                     length_mm)
    for b in bearings:
        if not isinstance(b, _FILM_BEARINGS):
            continue
        path = join_path("bearings", b.name)
        films = ((("inner", b.inner, b.journal_radius_m), ("outer", b.outer, b.ring_outer_radius_m))
                 if isinstance(b, FloatingRingBearing) else (("film", b.film, b.journal_radius_m),))
        for key, f, r in films:
            ratio = f.clearance_m / r
            lo, hi = PLAUSIBLE_CLEARANCE_RATIO
            if not lo <= ratio <= hi:
                hint = ("a clearance in mm typed into a _um field?" if ratio < lo
                        else "a diametral clearance, or the radius in the wrong unit?")
                warnings.rule(join_path(join_path(path, key), "clearance_um"),
                              f"implausible clearance ratio C/R = {ratio:.3g}: expected "
                              f"{lo:g}..{hi:g} ({hint})",
                              raw_bearings[b.name][key].get("clearance_um"))


def check_layout(problems: Problems, sections: list, mesh: Mesh, bearings: list,
                 raw_bearings: Mapping[str, Mapping]) -> None:
    """Errors across tables of a model whose shaft is valid; `bearings` may hold None for
    bearings that are invalid themselves (the support layout is then not judged)."""
    valid = [b for b in bearings if b is not None]
    if len(valid) == len(bearings):
        _check_supports(problems, valid, raw_bearings)
    _check_journals(problems, sections, mesh, valid, raw_bearings)


def plausibility(warnings: Problems, data: Mapping[str, Any], sections: list, mesh: Mesh,
                 bearings: list,
                 raw_bearings: Mapping[str, Mapping], raw_materials: Mapping[str, Mapping]
                 ) -> None:
    """Warnings of a model whose shaft is valid (see the module docstring)."""
    valid = [b for b in bearings if b is not None]
    _journal_warnings(warnings, sections, mesh, valid, raw_bearings)
    _plausibility(warnings, sections, valid, raw_bearings, raw_materials)
    _plausible_viscosities(warnings, data, raw_bearings)
    _plausible_linear(warnings, [b for b in valid if isinstance(b, LinearBearing)], raw_bearings)
