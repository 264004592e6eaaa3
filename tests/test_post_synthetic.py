"""Synthetic run-up Datasets (docs/runup.md schema) for the post-processing tests.

Other test_post_* modules import `make_runup` from here; the tests in this module check that the
builder itself follows the schema the post-processing reads.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

import turbodyn.post._dataset as _d


def make_runup(duration_s: float = 1.0, sample_rate_hz: float = 20e3, speed0_hz: float = 1000.0,
               speed1_hz: float | None = None, *, n_nodes: int = 3,
               bearings=("compressor", "turbine"), ring_speed_ratio: float = 0.3,
               eccentricity: float = 0.3) -> xr.Dataset:
    """A run-up of linearly rising speed (constant if speed1_hz is None) with zero motion.

    The rotor angle is the exact integral 2 pi (f0 t + a t^2 / 2). Tests fill in the motions.
    """
    n = int(round(duration_s * sample_rate_hz))
    t = np.arange(n) / sample_rate_hz
    f1 = speed0_hz if speed1_hz is None else speed1_hz
    a = (f1 - speed0_hz) / duration_s
    speed = speed0_hz + a * t
    angle = 2 * np.pi * (speed0_hz * t + 0.5 * a * t ** 2)
    nb = len(bearings)
    zt = np.zeros((n, n_nodes))
    zb = np.zeros((n, nb))
    ds = xr.Dataset(
        {
            "x_m": (("time", "node"), zt.copy(), {"units": "m"}),
            "y_m": (("time", "node"), zt.copy(), {"units": "m"}),
            "ring_x_m": (("time", "bearing"), zb.copy(), {"units": "m"}),
            "ring_y_m": (("time", "bearing"), zb.copy(), {"units": "m"}),
            "journal_rel_x_m": (("time", "bearing"), zb.copy(), {"units": "m"}),
            "journal_rel_y_m": (("time", "bearing"), zb.copy(), {"units": "m"}),
            "ring_speed_ratio": (("time", "bearing"), np.full((n, nb), ring_speed_ratio)),
            "inner_eccentricity_ratio": (("time", "bearing"), np.full((n, nb), eccentricity)),
            "outer_eccentricity_ratio": (("time", "bearing"), np.full((n, nb), eccentricity)),
            "housing_x_m": ("time", np.zeros(n), {"units": "m"}),
            "housing_y_m": ("time", np.zeros(n), {"units": "m"}),
        },
        coords={
            "time_s": ("time", t, {"units": "s"}),
            "speed_hz": ("time", speed, {"units": "Hz"}),
            "rotor_angle_rad": ("time", angle, {"units": "rad"}),
            "node": ("node", np.arange(1, n_nodes + 1)),
            "bearing": ("bearing", list(bearings)),
        },
        attrs={"sample_rate_hz": sample_rate_hz},
    )
    return ds.set_xindex("time_s") if "time_s" not in ds.indexes else ds


def set_motion(ds: xr.Dataset, var: str, label, values) -> None:
    """Write one column of a (time, node|bearing) variable in place."""
    dim = "node" if "node" in ds[var].dims else "bearing"
    idx = list(ds[dim].values).index(label)
    ds[var].values[:, idx] = values


def test_builder_follows_schema():
    ds = make_runup(0.1, 10e3, 100.0, 200.0)
    assert ds.sizes["time"] == 1000
    assert _d.sample_rate_hz(ds) == 10e3
    assert np.allclose(_d.speed_hz(ds)[[0, -1]], [100.0, 100.0 + 1000.0 * 0.0999])
    # angle derivative = 2 pi speed
    th = _d.rotor_angle_rad(ds)
    assert np.allclose(np.gradient(th, 1e-4)[1:-1] / (2 * np.pi), _d.speed_hz(ds)[1:-1])


def test_rotor_angle_falls_back_to_integrated_speed():
    ds = make_runup(0.1, 10e3, 100.0, 200.0)
    exact = _d.rotor_angle_rad(ds)
    approx = _d.rotor_angle_rad(ds.drop_vars("rotor_angle_rad"))
    assert np.allclose(approx, exact, atol=1e-9)
