"""Orbit extraction, orbit radius and film eccentricity maxima on closed-form orbits."""
from __future__ import annotations

import numpy as np
import pytest

from test_post_synthetic import make_runup, set_motion
from turbodyn.errors import AnalysisInputError
from turbodyn.post import max_film_eccentricity, orbit, orbit_radius
from turbodyn.post import _dataset as _d


def test_orbit_radius_of_a_circle_is_its_radius():
    ds = make_runup(0.2, 50e3, 1000.0)
    t = _d.time_s(ds)
    r = 7e-6
    w = 2 * np.pi * 400.0
    # circle of radius r about a static offset (gravity sag), preceded by a larger transient
    x = 2e-6 + r * np.cos(w * t) + 20e-6 * np.exp(-t / 0.01) * np.cos(3 * w * t)
    y = -5e-6 + r * np.sin(w * t)
    set_motion(ds, "x_m", 2, x)
    set_motion(ds, "y_m", 2, y)
    # 10 ms = 4 whirl periods: the mean is the centre; sampled max within r (1 - cos(pi f/fs))
    assert orbit_radius(ds, 2, window_s=0.01) == pytest.approx(r, rel=1e-4)
    # an ellipse gives its semi-major axis
    set_motion(ds, "y_m", 2, 0.5 * r * np.sin(w * t))
    assert orbit_radius(ds, 2, window_s=0.01) == pytest.approx(r, rel=1e-4)


def test_orbit_extraction_and_film_orbit():
    ds = make_runup(0.1, 10e3, 500.0, 600.0)
    t = _d.time_s(ds)
    set_motion(ds, "journal_rel_x_m", "compressor", np.sin(t))
    o = orbit(ds, t0=0.02, t1=0.05, signal="inner_film", bearing="compressor")
    assert o["time_s"].values[0] == pytest.approx(0.02)
    assert o["time_s"].values[-1] == pytest.approx(0.05)
    assert o.sizes["time"] == 301
    assert np.allclose(o["x_m"], np.sin(o["time_s"]))
    assert np.allclose(o["speed_hz"], 500.0 + 1000.0 * o["time_s"])
    assert "inner film" in o.attrs["where"]


def test_max_film_eccentricity():
    ds = make_runup(0.1, 10e3, 500.0, 600.0)
    t = _d.time_s(ds)
    bump = 0.5 + 0.4 * np.exp(-((t - 0.03) / 0.005) ** 2)
    set_motion(ds, "inner_eccentricity_ratio", "turbine", bump)
    set_motion(ds, "outer_eccentricity_ratio", "compressor", 0.2 + 0.5 * t)
    m = max_film_eccentricity(ds)
    assert m["inner_max"].sel(bearing="turbine") == pytest.approx(0.9)
    assert m["inner_time_s"].sel(bearing="turbine") == pytest.approx(0.03)
    assert m["inner_speed_hz"].sel(bearing="turbine") == pytest.approx(530.0)
    assert m["outer_max"].sel(bearing="compressor") == pytest.approx(0.2 + 0.5 * 0.0999)
    late = max_film_eccentricity(ds, t0=0.06)
    assert late["inner_max"].sel(bearing="turbine") < 0.51


def test_orbit_errors():
    ds = make_runup(0.1, 10e3, 500.0)
    with pytest.raises(AnalysisInputError, match="window_s must be > 0"):
        orbit_radius(ds, 1, window_s=0.0)
    with pytest.raises(AnalysisInputError, match=r"the time window \[0.5, 0.6\] s holds 0 sample"):
        orbit(ds, 1, 0.5, 0.6)
    with pytest.raises(AnalysisInputError, match="max_film_eccentricity needs the run-up variable"):
        max_film_eccentricity(ds.drop_vars("inner_eccentricity_ratio"))
