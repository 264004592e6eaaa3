"""The static equilibrium of the film bearings over a speed grid, as a dataset.

`turbodyn.bearings.equilibrium.equilibrium_sweep` solves the equilibria and returns an
`EquilibriumSweep` (arrays over speeds and bearings); `equilibrium_dataset` lays it out as the
labelled (speed, bearing) dataset that the figures (`turbodyn.plot.plot_equilibrium`) and the
study reports take. No physics here: a rearrangement only.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from ..units import RPM_PER_RAD_S

__all__ = ["equilibrium_dataset"]


def equilibrium_dataset(sweep) -> xr.Dataset:
    """An `EquilibriumSweep` as a (speed, bearing) dataset (a rearrangement, no computation).

    Variables (dims speed, bearing): inner/outer_eccentricity_ratio, ring_speed_ratio (NaN for
    bearings without ring), power_loss_w (whole bearing), inner/outer_power_loss_w,
    inner/outer_min_film_thickness_m; coordinates speed [rad/s], speed_rpm, bearing. Speeds
    that did not converge are NaN.
    """
    ok = np.asarray(sweep.converged, bool)[:, None]

    def cut(a):
        a = np.asarray(a, float)
        return np.where(ok.reshape(ok.shape + (1,) * (a.ndim - 2)), a, np.nan)

    ecc = cut(sweep.eccentricity_ratio)
    pw = cut(sweep.power_loss_w)
    hmin = cut(sweep.min_film_thickness_m)
    dims = ("speed", "bearing")
    v = {
        "inner_eccentricity_ratio": (dims, ecc[..., 0], {"units": "1"}),
        "outer_eccentricity_ratio": (dims, ecc[..., 1], {"units": "1"}),
        "ring_speed_ratio": (dims, cut(sweep.ring_speed_ratio), {"units": "1"}),
        "power_loss_w": (dims, cut(sweep.bearing_power_loss_w), {"units": "W"}),
        "inner_power_loss_w": (dims, pw[..., 0], {"units": "W"}),
        "outer_power_loss_w": (dims, pw[..., 1], {"units": "W"}),
        "inner_min_film_thickness_m": (dims, hmin[..., 0], {"units": "m"}),
        "outer_min_film_thickness_m": (dims, hmin[..., 1], {"units": "m"}),
    }
    s = np.asarray(sweep.speeds_rad_s, float)
    return xr.Dataset(v, coords={"speed": ("speed", s, {"units": "rad/s"}),
                                 "speed_rpm": ("speed", s * RPM_PER_RAD_S, {"units": "rpm"}),
                                 "bearing": list(sweep.names)},
                      attrs={"model_name": getattr(sweep, "model_name", "")})
