"""Linearised film coefficients of every film bearing against rotor speed, as a dataset.

`film_coefficients(model, speeds)` solves the static equilibrium at each speed (continued from
speed to speed) and linearises every film about it (`turbodyn.bearings.linearize`). The dataset
is what `turbodyn coefficients` writes (JSON, CSV, NetCDF) and what `turbodyn.interop.ross`
exports.

Convention (stored as the ``convention`` attribute): the film force on the inner body of the
film is F = F0 - K dq - C dq', dq the displacement of the inner body relative to the outer body
(inner film: journal - ring; outer film: ring - housing; plain bearing: journal - housing),
x horizontal, y vertical up; K_ij = -dF_i/dq_j, C_ij = -dF_i/d(dq_j'), the ring spin frozen at
its equilibrium speed. Linear bearings are not films and are not listed.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np
import xarray as xr

from ..model.components import FloatingRingBearing, Model, PlainJournalBearing
from .modal import check_film_speeds, check_speeds

__all__ = ["film_coefficients", "CONVENTION", "COEFFICIENT_NAMES"]

CONVENTION = ("F = F0 - K dq - C dq' on the inner body of the film; dq = displacement of the "
              "inner body relative to the outer body (inner film: journal - ring, outer film: "
              "ring - housing, plain bearing: journal - housing); x horizontal, y vertical up; "
              "K_ij = -dF_i/dq_j, C_ij = -dF_i/d(dq_j'); ring spin frozen at its equilibrium "
              "speed")

# (name, matrix, row, column)
COEFFICIENT_NAMES = tuple((f"{kind}{a}{b}_{unit}", kind, i, j)
                          for kind, unit in (("k", "n_m"), ("c", "n_s_m"))
                          for i, a in enumerate("xy") for j, b in enumerate("xy"))


def film_coefficients(model: Model, speeds_rad_s: Sequence[float], *, options=None,
                      on_error: str = "raise") -> xr.Dataset:
    """Stiffness and damping of every film of every film bearing at each rotor speed.

    Parameters
    ----------
    model : Model
    speeds_rad_s : sequence of float
        Rotor speeds [rad/s], > 0.
    options : turbodyn.bearings.film.FilmOptions, optional
        Torque conventions of the films (ring speed); the defaults otherwise.
    on_error : {'raise', 'nan'}
        A speed without static equilibrium raises `EquilibriumError` (naming the bearing, the
        film and the speed), or gives NaN at that speed.

    Returns
    -------
    xarray.Dataset
        Dimensions ``speed``, ``bearing`` (film bearings in model order), ``film``
        (``inner``, ``outer``; a plain bearing's one film is ``inner``, its ``outer`` is NaN).
        Variables ``kxx_n_m`` .. ``kyy_n_m`` [N/m], ``cxx_n_s_m`` .. ``cyy_n_s_m`` [N s/m],
        ``eccentricity_ratio``, ``load_n`` [N] per film; ``ring_speed_ratio`` per bearing.
        Coordinates ``speed`` [rad/s], ``speed_rpm``, ``bearing_node``, ``bearing_type``.
    """
    from ..bearings.film import FilmOptions
    from ..bearings.linearize import bearing_coefficients_sweep

    films = [i for i, b in enumerate(model.bearings)
             if isinstance(b, (FloatingRingBearing, PlainJournalBearing))]
    speeds = check_speeds(speeds_rad_s)
    check_film_speeds(model, speeds, "speeds_rad_s")
    sw = bearing_coefficients_sweep(model, speeds, options=options or FilmOptions(),
                                    on_error=on_error)
    eq = sw.equilibrium
    K = sw.stiffness_n_m[:, films]
    Cd = sw.damping_n_s_m[:, films]
    bearings = [model.bearings[i] for i in films]
    kinds = ["floating_ring" if isinstance(b, FloatingRingBearing) else "plain"
             for b in bearings]
    dims = ("speed", "bearing", "film")
    data = {}
    for name, kind, i, j in COEFFICIENT_NAMES:
        arr = (K if kind == "k" else Cd)[..., i, j]
        data[name] = (dims, arr, {"units": "N/m" if kind == "k" else "N s/m",
                                  "long_name": f"{'stiffness' if kind == 'k' else 'damping'} "
                                               f"{name[1:3]}"})
    data["eccentricity_ratio"] = (dims, eq.eccentricity_ratio[:, films],
                                  {"units": "1", "long_name": "film eccentricity e / C"})
    data["load_n"] = (dims, eq.load_n[:, films], {"units": "N", "long_name": "film load"})
    data["ring_speed_ratio"] = (("speed", "bearing"), eq.ring_speed_ratio[:, films],
                                {"units": "1", "long_name": "ring speed / rotor speed"})
    coords = {
        "speed": ("speed", speeds, {"units": "rad/s", "long_name": "rotor speed"}),
        "speed_rpm": ("speed", speeds * 30.0 / np.pi, {"units": "rpm"}),
        "bearing": ("bearing", [b.name for b in bearings]),
        "bearing_node": ("bearing", np.array([b.node for b in bearings], dtype=int)),
        "bearing_type": ("bearing", kinds),
        "film": ("film", ["inner", "outer"]),
    }
    return xr.Dataset(data, coords=coords,
                      attrs={"analysis": "film_coefficients", "model_name": model.name,
                             "convention": CONVENTION})
