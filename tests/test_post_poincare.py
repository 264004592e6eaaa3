"""Poincare sections: period-1, period-2 and quasi-periodic motion of known form."""
from __future__ import annotations

import numpy as np
import pytest

from test_post_synthetic import make_runup, set_motion
from turbodyn.errors import AnalysisInputError
from turbodyn.post import bifurcation_diagram, poincare_period, poincare_section
from turbodyn.post import _dataset as _d


def _set_xy(ds, node, z):
    set_motion(ds, "x_m", node, z.real)
    set_motion(ds, "y_m", node, z.imag)


def test_synchronous_orbit_is_one_point_even_during_a_run_up():
    ds = make_runup(0.5, 40e3, 400.0, 1200.0)  # 100 .. 33 samples per revolution
    th = _d.rotor_angle_rad(ds)
    _set_xy(ds, 2, 1e-6 * (1 + 2j) + 6e-6 * np.exp(1j * (th + 0.7)))
    sec = poincare_section(ds, 2, "x", phase0_rad=0.3)
    assert sec.sizes["revolution"] > 300
    # every point at x0 + r e^{i(phase0 + 0.7)}
    z = sec["x_m"].values + 1j * sec["y_m"].values
    expected = 1e-6 * (1 + 2j) + 6e-6 * np.exp(1j * (0.3 + 0.7))
    assert np.max(np.abs(z - expected)) < 1e-4 * 6e-6
    assert poincare_period(sec) == 1
    # instants: rotor angle 2 pi k + phase0, at the speed of that instant
    theta_k = np.interp(sec["time_s"], _d.time_s(ds), th)
    assert np.allclose(theta_k, 2 * np.pi * sec["revolution"] + 0.3)
    assert np.allclose(sec["speed_hz"], 400.0 + 1600.0 * sec["time_s"])
    # velocity of x = -r w sin(theta + 0.7) at the section
    w = 2 * np.pi * sec["speed_hz"].values
    assert np.allclose(sec["velocity_m_s"], -6e-6 * w * np.sin(1.0), rtol=2e-4)


def test_quasi_periodic_motion_gives_a_closed_curve():
    ds = make_runup(1.0, 40e3, 500.0)
    t = _d.time_s(ds)
    th = _d.rotor_angle_rad(ds)
    lam = (np.sqrt(5) - 1) / 2 * 0.7  # incommensurate whirl ratio 0.4326..
    a, b = 5e-6, 2e-6
    _set_xy(ds, 1, a * np.exp(1j * th) + b * np.exp(1j * lam * 2 * np.pi * 500.0 * t))
    sec = poincare_section(ds, 1, "r")
    z = sec["x_m"].values + 1j * sec["y_m"].values
    # the points lie on the circle of radius b about the 1X point a ...
    assert np.allclose(np.abs(z - a), b, rtol=1e-4)
    # ... and fill it: no gap in angle larger than a few times 2 pi / n
    ang = np.sort(np.angle(z - a))
    gaps = np.diff(np.concatenate([ang, [ang[0] + 2 * np.pi]]))
    assert gaps.max() < 10 * 2 * np.pi / ang.size
    assert poincare_period(sec) is None


def test_half_speed_whirl_is_period_two():
    ds = make_runup(0.2, 40e3, 500.0)
    th = _d.rotor_angle_rad(ds)
    _set_xy(ds, 1, 3e-6 * np.exp(1j * th) + 1e-6 * np.exp(0.5j * th))
    sec = poincare_section(ds, 1, "x")  # x_k = 3 + cos(pi k) um: alternately 4 and 2 um
    assert poincare_period(sec) == 2
    assert set(np.unique(np.round(sec["value_m"].values / 1e-9))) == {2000.0, 4000.0}


def test_bifurcation_diagram_from_constant_speed_runs_and_from_a_run_up():
    runs = []
    for f in (300.0, 400.0, 500.0):
        ds = make_runup(0.2, 40e3, f)
        t = _d.time_s(ds)
        th = _d.rotor_angle_rad(ds)
        z = 3e-6 * np.exp(1j * th)
        if f > 350.0:  # a whirl of fixed frequency appears above 350 Hz
            z = z + 1e-6 * np.exp(2j * np.pi * 170.3 * t)
        _set_xy(ds, 1, z)
        runs.append(ds)
    bd = bifurcation_diagram(runs, 1, "x")
    assert set(np.unique(bd["speed_hz"])) == {300.0, 400.0, 500.0}
    assert bd.attrs["discard_fraction"] == 0.5
    spread = {f: np.ptp(bd["value_m"].values[bd["speed_hz"].values == f])
              for f in (300.0, 400.0, 500.0)}
    assert spread[300.0] < 1e-12                       # period 1: one point
    assert spread[400.0] > 1.9e-6 and spread[500.0] > 1.9e-6  # whirl: a curve of width 2 um
    ramp = make_runup(0.2, 40e3, 300.0, 500.0)
    _set_xy(ramp, 1, 3e-6 * np.exp(1j * _d.rotor_angle_rad(ramp)))
    bd2 = bifurcation_diagram(ramp, 1, "x")
    assert bd2.sizes["point"] == poincare_section(ramp, 1).sizes["revolution"]
    assert np.all(np.diff(bd2["speed_hz"]) > 0)
    assert np.allclose(bd2["value_m"], 3e-6, rtol=1e-5)


def test_poincare_errors():
    ds = make_runup(0.05, 10e3, 500.0)
    with pytest.raises(AnalysisInputError, match="unknown direction 'q'"):
        poincare_section(ds, 1, "q")
    back = ds.assign_coords(rotor_angle_rad=("time", -_d.rotor_angle_rad(ds)))
    with pytest.raises(AnalysisInputError, match="strictly increasing rotor angle"):
        poincare_section(back, 1)
    with pytest.raises(AnalysisInputError, match="needs at least one dataset"):
        bifurcation_diagram([], 1)
    with pytest.raises(AnalysisInputError, match="discard_fraction must satisfy"):
        bifurcation_diagram(ds, 1, discard_fraction=1.0)
