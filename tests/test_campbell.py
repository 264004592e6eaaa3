"""Campbell diagram: shape tracking, critical speeds, instability onset; critical speed map.

References:
* The test rotor is a rigid dumbbell: two disks of m/2 at the ends of a short, stiff shaft of
  negligible mass (density 1e-6 kg/m^3, E = 10x steel), a bearing of half the coefficients under
  each disk. Its four modes are rigid translation and rigid tilt in x and in y:
  w_t^2 = k/m, w_r^2 = k (L/2)^2 / I, I = m (L/2)^2 + 2 I_d (+ the shaft's rigid-body terms,
  which the consistent mass matrix reproduces exactly); without polar inertia no gyroscopics.
* Crossing: kxx rises with speed while kyy stays constant, so the x modes cross the y modes
  (x tilt crosses y tilt and y translation, x translation crosses y translation and y tilt).
  Sorting by frequency would swap them at every crossing; tracking by shape must not.
* Jeffcott: on isotropic supports the critical speeds are w_r and w_t (each forward and backward).
* Cross-coupled stiffness: with K = [[k, q], [-q, k]], damping c, a mass m in complex
  coordinates z = x + i y obeys m z'' + c z' + (k - i q) z = 0; at the stability limit
  z = e^{i w t}: w^2 = k/m and q = c w. The tilt mode obeys the same equation with
  m -> I / (L/2)^2, so its limit is q = c w_r, reached first (w_r < w_t for the dumbbell). With
  q = q1 W tabulated against speed the onset is at W* = c w_r / q1, whirling forward at w_r.
* Friswell 5.9.1 (gyroscopic): forward frequencies above backward ones; Campbell crossings equal
  the independent critical-speed-map solution (a Hermitian eigenproblem, no speed sweep).
"""
from __future__ import annotations

import numpy as np
import pytest

from turbodyn.analysis.campbell import campbell
from turbodyn.analysis.critical_map import critical_speed_map
from turbodyn.errors import AnalysisInputError
from turbodyn.model.components import Disk, LinearBearing, Material, Model, ShaftSection
from turbodyn.model.io import load_model

STIFF = Material("stiff", 1e-6, 2.11e12, 8.12e11)
MASS, L, D, ID = 10.0, 0.1, 0.05, 1e-4


def rigid_rotor(bearings_k, bearings_c, speeds=None) -> tuple[Model, float, float]:
    """Returns (model, translating mass m, tilting inertia I about the centre)."""
    shaft = (ShaftSection(L, D, 0.0, STIFF, 1),)
    disks = (Disk("d1", 1, MASS / 2, 0.0, ID), Disk("d2", 2, MASS / 2, 0.0, ID))
    kw = {} if speeds is None else {"speeds_rad_s": np.asarray(speeds, dtype=float)}
    bearings = tuple(LinearBearing(f"b{i}", i, np.asarray(bearings_k) / 2,
                                   np.asarray(bearings_c) / 2, **kw) for i in (1, 2))
    rho, area, i_area = STIFF.density_kg_m3, np.pi / 4 * D**2, np.pi / 64 * D**4
    m = MASS + rho * area * L
    inertia = MASS * (L / 2) ** 2 + 2 * ID + rho * area * L**3 / 12 + rho * i_area * L
    return Model("rigid", shaft, disks=disks, bearings=bearings), m, inertia


def test_crossing_modes_keep_their_identity_by_shape():
    table = np.array([0.0, 1000.0])
    kxx = np.array([0.5e6, 2.0e6])
    K = np.stack([np.diag([kxx[0], 1e6]), np.diag([kxx[1], 1e6])])
    model, m, inertia = rigid_rotor(K, np.zeros((2, 2, 2)), speeds=table)
    speeds = np.linspace(0.0, 1000.0, 41)
    ds = campbell(model, speeds, n_modes=4)
    kx = np.interp(speeds, table, kxx)
    r2 = (L / 2) ** 2 / inertia
    expected = np.stack([np.sqrt(kx * r2), np.sqrt(1e6 * r2) + 0 * kx,   # tilt x, tilt y
                         np.sqrt(kx / m), np.sqrt(1e6 / m) + 0 * kx], axis=1) / (2 * np.pi)
    f = ds["frequency_hz"].values
    # the branches start in frequency order: tilt x (215 rad/s), x translation (224), tilt y
    # (304), y translation (316), and keep their shapes through all four crossings
    order = np.argsort(expected[0])
    np.testing.assert_allclose(f, expected[:, order], rtol=1e-8)
    assert not np.all(np.diff(f[-1]) > 0)  # no longer sorted at the end
    assert np.all(ds["tracking_mac"].values > 0.999)


def test_jeffcott_critical_speeds():
    model, m, inertia = rigid_rotor(1e6 * np.eye(2), np.zeros((2, 2)))
    wt, wr = np.sqrt(1e6 / m), np.sqrt(1e6 * (L / 2) ** 2 / inertia)
    for refine in (True, False):  # the frequencies do not depend on speed: both are exact
        ds = campbell(model, np.linspace(0.0, 600.0, 7), n_modes=4, refine=refine)
        # 2e-9: the disks' transverse inertia needs a moment through the (not quite rigid) shaft
        np.testing.assert_allclose(ds["critical_speed_rad_s"].values, [wr, wr, wt, wt],
                                   rtol=1e-8)
        np.testing.assert_allclose(ds["critical_speeds_rpm"].values,
                                   np.array([wr, wr, wt, wt]) * 30 / np.pi, rtol=1e-8)
        assert set(ds["critical_harmonic"].values) == {1.0}
    # damped: the branch is the damped frequency w_d = w_t sqrt(1 - zeta^2), and the crossing
    # (found by Brent's method on a coarse grid) is where w_d(W) = W
    c = 100.0
    model, m, _ = rigid_rotor(1e6 * np.eye(2), c * np.eye(2))
    wd = wt * np.sqrt(1 - (c / (2 * np.sqrt(1e6 * m))) ** 2)
    ds = campbell(model, np.linspace(0.0, 600.0, 7), n_modes=4)
    np.testing.assert_allclose(ds["critical_speed_rad_s"].values[2:], [wd, wd], rtol=1e-10)


def cross_coupled_rotor(q1, c=200.0, k=1e6):
    table = np.array([0.0, 2000.0])
    q = q1 * 2000.0
    K = np.stack([k * np.eye(2), np.array([[k, q], [-q, k]])])
    C = np.stack([c * np.eye(2)] * 2)
    return rigid_rotor(K, C, speeds=table)


def test_instability_onset_by_bisection_matches_closed_form():
    q1, c, k = 500.0, 200.0, 1e6  # q = 500 N/m per rad/s of rotor speed
    model, m, inertia = cross_coupled_rotor(q1, c, k)
    wr = np.sqrt(k * (L / 2) ** 2 / inertia)
    onset = c * wr / q1  # 121.6 rad/s (the translation modes follow at c w_t / q1 = 126.5)
    ds = campbell(model, np.linspace(0.0, 300.0, 7), n_modes=4)  # a coarse 50 rad/s grid
    a = ds.attrs
    assert a["instability_onset_rad_s"] == pytest.approx(onset, rel=1e-8)
    assert a["instability_onset_rpm"] == pytest.approx(onset * 30 / np.pi, rel=1e-8)
    assert a["instability_onset_frequency_hz"] == pytest.approx(wr / (2 * np.pi), rel=1e-8)
    assert "Brent" in a["instability_note"]
    branch = a["instability_onset_mode"]
    assert branch in ds["mode"].values
    assert ds["whirl"].sel(mode=branch).values[-1] == "forward"
    assert bool(ds["stable"].sel(mode=branch).values[-1]) is False
    assert ds["log_decrement"].sel(mode=branch).values[-1] < 0
    np.testing.assert_array_equal(ds["system_stable"].values, ds["speed"].values < onset)


def test_instability_reported_at_first_speed_and_stable_case():
    model, _, _ = cross_coupled_rotor(500.0)
    ds = campbell(model, np.linspace(200.0, 300.0, 3), n_modes=2)
    assert ds.attrs["instability_onset_rad_s"] == 200.0
    assert ds.attrs["instability_note"].startswith("unstable already at the first speed")
    ds = campbell(model, np.linspace(0.0, 100.0, 3), n_modes=2)
    assert np.isnan(ds.attrs["instability_onset_rpm"])
    assert ds.attrs["instability_note"] == "stable at every speed of the sweep"


def test_friswell_forward_above_backward_and_criticals_match_the_map():
    model = load_model("friswell_5_9_1")
    speeds = np.linspace(0.0, 4000 * np.pi / 30, 41)
    ds = campbell(model, speeds, n_modes=6, harmonics=(1, 2))
    f, whirl = ds["frequency_hz"].values, ds["whirl"].values
    for pair in ((0, 1), (2, 3), (4, 5)):
        fw = np.where(whirl[1:, pair[0]] == "forward", f[1:, pair[0]], f[1:, pair[1]])
        bw = np.where(whirl[1:, pair[0]] == "forward", f[1:, pair[1]], f[1:, pair[0]])
        assert np.all(fw > bw)
        assert set(whirl[1:, pair[0]]) | set(whirl[1:, pair[1]]) == {"forward", "backward"}
        assert len(set(whirl[1:, pair[0]])) == 1  # a branch keeps its whirl sense
    cmap = critical_speed_map(model, [1e6], n_modes=2)
    one = ds["critical_harmonic"].values == 1.0
    crit, cw = ds["critical_speeds_rpm"].values[one], ds["critical_whirl"].values[one]
    np.testing.assert_allclose(crit[cw == "forward"],
                               cmap["forward_critical_speed_rpm"].values[0], rtol=1e-8)
    np.testing.assert_allclose(crit[cw == "backward"],
                               cmap["backward_critical_speed_rpm"].values[0], rtol=1e-8)
    # 2X crossings exist and lie below the 1X ones of the same branch
    assert np.any(ds["critical_harmonic"].values == 2.0)
    for v in ds.variables.values():
        assert v.dtype.kind in "OU" or "units" in v.attrs


def test_critical_speed_map_limits():
    model = load_model("friswell_5_9_1")
    ds = critical_speed_map(model, np.logspace(3, 10, 8), n_modes=3)
    fw = ds["forward_critical_speed_rpm"].values
    assert np.all(np.diff(fw, axis=0) > 0)  # criticals rise with the support stiffness
    # soft supports (the shaft is ~1e6 N/m): rigid-body modes on the springs, rising as sqrt(k)
    np.testing.assert_allclose(fw[1, 0] / fw[0, 0], np.sqrt(10.0), rtol=0.01)
    # stiff supports: the pinned-pinned rotor, independent of k
    np.testing.assert_allclose(fw[-1] / fw[-2], 1.0, rtol=0.01)
    assert set(ds["whirl"].values.ravel()) <= {"forward", "backward"}
    rigid, m, inertia = rigid_rotor(np.eye(2), np.zeros((2, 2)))
    d = critical_speed_map(rigid, [1e6], n_modes=2)
    # the map puts k at each bearing node: 2 k in total
    w = np.sqrt(2e6 * np.array([(L / 2) ** 2 / inertia, 1 / m])) * 30 / np.pi
    np.testing.assert_allclose(d["forward_critical_speed_rpm"].values[0], w, rtol=1e-8)
    np.testing.assert_allclose(d["backward_critical_speed_rpm"].values[0], w, rtol=1e-8)


@pytest.mark.parametrize("kwargs,message", [
    ({"speeds_rad_s": [0.0, 10.0, 5.0]},
     "speeds_rad_s: speeds must be strictly increasing (got 10.0 then 5.0)"),
    ({"speeds_rad_s": [-5.0, 10.0]},
     "speeds_rad_s: speeds must be finite and >= 0 rad/s (got -5.0)"),
    ({"speeds_rad_s": [0.0, 10.0], "n_modes": 0}, "n_modes: must be an integer >= 1 (got 0)"),
    ({"speeds_rad_s": [0.0, 10.0], "harmonics": (1, -2)},
     "harmonics: must be positive numbers (got (1, -2))"),
])
def test_invalid_input(kwargs, message):
    model, _, _ = rigid_rotor(1e6 * np.eye(2), np.zeros((2, 2)))
    with pytest.raises(AnalysisInputError) as exc:
        campbell(model, **kwargs)
    assert str(exc.value) == message


@pytest.mark.parametrize("kwargs,message", [
    ({"stiffness_n_m": [1e6, -1.0]},
     "stiffness_n_m: must be a non-empty 1-D sequence of finite stiffnesses > 0 N/m "
     "(got [1000000.0, -1.0])"),
    ({"n_modes": 0}, "n_modes: must be an integer >= 1 (got 0)"),
])
def test_critical_map_invalid_input(kwargs, message):
    model, _, _ = rigid_rotor(1e6 * np.eye(2), np.zeros((2, 2)))
    with pytest.raises(AnalysisInputError) as exc:
        critical_speed_map(model, **kwargs)
    assert str(exc.value) == message


def test_critical_map_needs_two_bearing_nodes():
    import dataclasses
    model = load_model("friswell_5_9_1")
    one = dataclasses.replace(model, bearings=model.bearings[:1])
    with pytest.raises(AnalysisInputError) as exc:
        critical_speed_map(one)
    assert str(exc.value) == ("model 'friswell_5_9_1': a critical speed map needs bearings at "
                              "two or more distinct nodes to support the rotor (got bearing "
                              "nodes [1])")


def test_floating_ring_seed_rotor_is_unstable_from_the_start():
    """Linearised, a floating-ring rotor is unstable over almost its whole speed range
    (PHYSICS_NOTES 3); the film coefficients come from the equilibrium sweep."""
    model = load_model("seed")
    speeds = np.linspace(20000, 200000, 31) * np.pi / 30
    ds = campbell(model, speeds, n_modes=6)
    assert ds.attrs["instability_onset_rpm"] == pytest.approx(20000.0)
    assert ds.attrs["instability_note"].startswith("unstable already at the first speed")
    assert not ds["system_stable"].values.any()
    assert np.all(np.isfinite(ds["frequency_hz"].values))
    unstable = ~ds["stable"].values
    assert unstable.any() and set(ds["whirl"].values[unstable]) == {"forward"}
