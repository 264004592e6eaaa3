"""Readers of a film table of a model file (part of `schema`): ``[bearings.NAME.inner]``,
``.outer`` or ``.film`` with its film model, cavitation and mesh, and its feed geometry.
"""
from __future__ import annotations

from ._messages import format_value
from ._file_units import _DEG, _MM, _UM
from .components import Feed, Film
from ._reader import Table as _Table
from ._reader import gt as _gt
from .fields import FEED_KEYS, FEED_KINDS, FILM_KEYS
from ._common_fields import _SIZE, _CLEARANCE, _VISCOSITY


def _film(parent: _Table, key: str, oil_viscosity: float | None) -> Film | None:
    tbl = parent.table(key, FILM_KEYS)
    if tbl is None:
        return None
    c = tbl.number("clearance_um", check=_CLEARANCE)
    length = tbl.number("length_mm", check=_SIZE)
    # no viscosity_pa_s: None, "the oil's" (resolved by components.film_viscosity, not copied)
    mu = tbl.number("viscosity_pa_s", check=_VISCOSITY) if tbl.has("viscosity_pa_s") else None
    model, cavitation, mesh, ok = _film_model(tbl)
    feed, feed_ok = _feed(tbl, model, length)
    if None in (c, length) or (mu is None and tbl.has("viscosity_pa_s")) or not ok \
            or not feed_ok:
        return None
    return Film(_UM(c), _MM(length), mu, model, cavitation, mesh, feed)


MAX_FEED_HOLES = 64


def _feed(tbl: _Table, model: str, length_mm: float | None) -> tuple[Feed | None, bool]:
    """The feed geometry of a film table (`Feed`; None: no feed) and whether it reads."""
    given = [k for k in FEED_KEYS if tbl.has(k)]
    if not given:
        return None, True
    if model != "reynolds":
        for k in given:
            tbl.problems.add(tbl.at(k), 'needs film_model = "reynolds" (the short film has '
                             'no feed geometry: its closed form cannot see a supply)')
        return None, False
    kind = tbl.string("feed", default="none", choices=FEED_KINDS)
    if kind is None:
        return None, False
    own = {"none": (), "groove": ("feed_axial_position_mm", "feed_groove_width_mm"),
           "holes": ("feed_axial_position_mm", "feed_holes", "feed_hole_diameter_mm",
                     "feed_hole_angle_deg")}[kind]
    ok = True
    for k in given:
        if k != "feed" and k not in own:
            tbl.problems.add(tbl.at(k), f'not used with feed = "{kind}" (groove: '
                             'feed_axial_position_mm, feed_groove_width_mm; holes: '
                             'feed_axial_position_mm, feed_holes, feed_hole_diameter_mm, '
                             'feed_hole_angle_deg)')
            ok = False
    if kind == "none":
        return None, ok
    pos = tbl.number("feed_axial_position_mm", default=0.0)
    if kind == "groove":
        width = tbl.number("feed_groove_width_mm", check=_gt(0.0))
        holes, diameter, angle = None, None, 0.0
    else:
        width = None
        holes = tbl.integer("feed_holes", check=lambda n: None if 1 <= n <= MAX_FEED_HOLES
                            else f"must be an integer in 1 .. {MAX_FEED_HOLES}")
        diameter = tbl.number("feed_hole_diameter_mm", check=_gt(0.0))
        angle = tbl.number("feed_hole_angle_deg", default=0.0)
    size = width if kind == "groove" else diameter
    if None in (pos, size, angle) or (kind == "holes" and holes is None) or not ok:
        return None, False
    if length_mm is not None and not abs(pos) + 0.5 * size < 0.5 * length_mm:
        key = "feed_groove_width_mm" if kind == "groove" else "feed_hole_diameter_mm"
        rule = ("the feed must lie inside the film: |feed_axial_position_mm| + "
                f"{key} / 2 < length_mm / 2")
        tbl.problems.add(tbl.at(key), f"{rule} (got position {format_value(pos)} mm, "
                         f"{key.removeprefix('feed_').removesuffix('_mm')} {format_value(size)} "
                         f"mm, length {format_value(length_mm)} mm)", rule, size)
        return None, False
    return Feed(kind, _MM(pos), None if width is None else _MM(width), holes,
                None if diameter is None else _MM(diameter), _DEG(angle)), True


FILM_MODELS = ("short", "reynolds")
CAVITATIONS = ("mass_conserving", "half_sommerfeld", "reynolds_swift_stieber")
MESH_CIRCUMFERENTIAL = (8, 720)   # even
MESH_AXIAL = (2, 200)
MESH_MAX_CELLS = 40000


def _film_model(tbl: _Table) -> tuple[str, str | None, tuple[int, int] | None, bool]:
    """film_model, cavitation and mesh of a film table (checked together)."""
    model = tbl.string("film_model", default="short", choices=FILM_MODELS)
    cav = tbl.string("cavitation", choices=CAVITATIONS) if tbl.has("cavitation") else None
    ok = model is not None and (cav is not None or not tbl.has("cavitation"))
    if model == "short" and cav not in (None, "half_sommerfeld"):
        tbl.problems.add(tbl.at("cavitation"), f'"{cav}" needs film_model = "reynolds" (the '
                         'short film is half-Sommerfeld only)')
        ok = False
    mesh = None
    if tbl.has("mesh"):
        v = tbl.raw("mesh")
        lo_t, hi_t = MESH_CIRCUMFERENTIAL
        lo_z, hi_z = MESH_AXIAL
        rule = (f"must be [n_circumferential, n_axial]: two integers, n_circumferential even "
                f"in {lo_t} .. {hi_t}, n_axial in {lo_z} .. {hi_z}, at most {MESH_MAX_CELLS} "
                "cells")
        if model == "short":
            tbl.problems.add(tbl.at("mesh"), 'needs film_model = "reynolds" (the short film '
                             'has no mesh)')
            ok = False
        elif (not isinstance(v, list) or len(v) != 2
              or not all(isinstance(n, int) and not isinstance(n, bool) for n in v)
              or not (lo_t <= v[0] <= hi_t and v[0] % 2 == 0 and lo_z <= v[1] <= hi_z
                      and v[0] * v[1] <= MESH_MAX_CELLS)):
            tbl.problems.rule(tbl.at("mesh"), rule, v)
            ok = False
        else:
            mesh = (int(v[0]), int(v[1]))
    return model or "short", cav, mesh, ok
