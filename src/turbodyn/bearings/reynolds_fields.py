"""Per-film outputs of the finite-length films at the static equilibrium: pressure fields.

`film_pressure_fields(model, speed)` solves the static equilibrium (through the films'
tables), then every ``film_model = "reynolds"`` film once more with the direct solver
(`turbodyn.bearings.reynolds.solve_reynolds`) at its equilibrium state, with its cavitation
model, mesh, feed and the oil's supply pressure, and returns one xarray Dataset per film:
the pressure, fill fraction and fed cells on the unwrapped film, the film thickness, and the
film's integral outputs (force, minimum film thickness, side leakage and supply flow in
l/min, friction torques, power loss, cavitated share). docs/film_model.md section 7.9.

Holes through a floating ring turn with it: the equilibrium (a table) averages over their
passage, the field is drawn at one ring angle (`ring_angle_rad`, default 0: the holes at their
``feed_hole_angle_deg``), so its force differs from the equilibrium's by the hole-passage
ripple (both are in the dataset).
"""
from __future__ import annotations

import math

import numpy as np

from ..model.components import Model
from .film import FilmGeometry, FilmOptions
from .film_table import Body, FilmModel, Speed, film_table

__all__ = ["film_pressure_fields", "L_MIN_PER_M3_S"]

#: l/min per m^3/s
L_MIN_PER_M3_S = 60.0e3


def film_pressure_fields(model: Model, speed_rad_s: float, *, equilibrium=None,
                         ring_angle_rad: float = 0.0,
                         options: FilmOptions = FilmOptions()) -> dict:
    """Pressure field and outputs of every Reynolds film at the static equilibrium.

    Parameters
    ----------
    model : Model
    speed_rad_s : float
        Rotor speed [rad/s].
    equilibrium : Equilibrium, optional
        A static equilibrium of `model` at this speed (solved when not given).
    ring_angle_rad : float
        Angle of the floating rings for the holes through them [rad].
    options : FilmOptions

    Returns
    -------
    dict
        ``{"FRB1.inner": xarray.Dataset, ...}``, one per ``film_model = "reynolds"`` film, in
        model order (empty when the model has none). Dataset: coordinates ``angle_deg`` (from
        +x towards +y, ascending in [0, 360)) and ``z_mm`` (from the film's mid-plane);
        variables ``pressure_pa`` (gauge), ``fill``, ``fed`` (angle_deg, z_mm),
        ``film_thickness_um`` (angle_deg) and the scalars listed in the module docstring.
    """
    import xarray as xr

    from .equilibrium import static_equilibrium
    from .reynolds import solve_reynolds
    if equilibrium is None:
        equilibrium = static_equilibrium(model, speed_rad_s, options=options)
    table = film_table(model)
    out = {}
    for f in table.films:
        if f.model != FilmModel.REYNOLDS:
            continue
        st = getattr(equilibrium.bearings[f.bearing], f.film)
        x, y = (float(v) for v in st.position_m)
        wi, wo = float(st.omega_inner_rad_s), float(st.omega_outer_rad_s)
        geo = FilmGeometry(f.radius_m, f.length_m, f.clearance_m,
                           float(st.viscosity_pa_s or f.viscosity_pa_s))
        ring_holes = f.outer_body == Body.RING and f.outer_speed == Speed.RING
        angle = ring_angle_rad if ring_holes else 0.0
        s = solve_reynolds(x, y, 0.0, 0.0, wi, wo, geo, cavitation=f.cavitation, mesh=f.mesh,
                           feed=f.feed, supply_pressure_pa=float(f.supply_pressure_at(wo)),
                           feed_angle_rad=angle, options=options)
        deg = np.mod(np.degrees(s.angle_rad), 360.0)
        order = np.argsort(deg)
        scalar = {
            "force_x_n": (s.fx_n, "N", "pressure force on the inner body, x"),
            "force_y_n": (s.fy_n, "N", "pressure force on the inner body, y"),
            "equilibrium_force_x_n": (float(st.force_n[0]), "N",
                                      "the equilibrium's film force (table), x"),
            "equilibrium_force_y_n": (float(st.force_n[1]), "N",
                                      "the equilibrium's film force (table), y"),
            "eccentricity_ratio": (math.hypot(x, y) / f.clearance_m, "1", "e / C"),
            "min_film_thickness_um": (s.min_film_thickness_m * 1e6, "um", "C - e"),
            "max_pressure_pa": (float(np.max(s.pressure_pa)), "Pa", "peak gauge pressure"),
            "side_leakage_l_min": (s.side_leakage_m3_s * L_MIN_PER_M3_S, "l/min",
                                   "flow out of both film ends"),
            "supply_flow_l_min": (s.supply_flow_m3_s * L_MIN_PER_M3_S, "l/min",
                                  "flow out of the feed into the film"),
            "torque_inner_n_m": (s.torque_inner_n_m, "N m",
                                 "viscous torque on the inner body about +z"),
            "torque_outer_n_m": (s.torque_outer_n_m, "N m",
                                 "viscous torque on the outer body about +z"),
            "power_loss_w": (s.power_loss_w, "W", "power dissipated in the film"),
            "cavitated_fraction": (s.cavitated_fraction, "1",
                                   "share of the film area with p = 0 (and f < 1)"),
        }
        ds = xr.Dataset(
            {"pressure_pa": (("angle_deg", "z_mm"), s.pressure_pa[order],
                             {"units": "Pa", "long_name": "gauge pressure"}),
             "fill": (("angle_deg", "z_mm"), s.fill[order],
                      {"units": "1", "long_name": "fill fraction"}),
             "fed": (("angle_deg", "z_mm"), s.fed[order].astype(np.int8),
                     {"units": "1", "long_name": "cell held at the supply pressure (1)"}),
             "film_thickness_um": (("angle_deg",), s.film_thickness_m[order] * 1e6,
                                   {"units": "um", "long_name": "film thickness"})}
            | {k: ((), v, {"units": u, "long_name": d}) for k, (v, u, d) in scalar.items()},
            coords={"angle_deg": ("angle_deg", deg[order], {"units": "deg",
                                                            "long_name": "angle from +x"}),
                    "z_mm": ("z_mm", s.z_m * 1e3, {"units": "mm",
                                                   "long_name": "axial, from the mid-plane"})},
            attrs={"bearing": f.bearing, "film": f.film, "cavitation": f.cavitation,
                   "mesh": list(f.mesh), "feed": "none" if f.feed is None else f.feed.kind,
                   "supply_pressure_pa": float(f.supply_pressure_pa),
                   "feed_pressure_pa": float(f.supply_pressure_at(wo)),
                   "speed_rad_s": float(speed_rad_s), "radius_m": f.radius_m,
                   "ring_angle_rad": float(angle),
                   "cell_area_m2": f.radius_m * (2.0 * math.pi / f.mesh[0])
                   * f.length_m / f.mesh[1]})
        out[f"{f.bearing}.{f.film}"] = ds
    return out
