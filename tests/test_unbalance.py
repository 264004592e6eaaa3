"""Unbalance response against closed forms.

1. Rigid rotor on springs and dampers: a stiff (E = 10x steel), very light shaft carrying
   two equal disks at its ends, a bearing of half the stiffness and damping under each disk and
   the unbalance shared equally between the disks. By symmetry the motion is a pure translation
   of a rigid mass m (disks plus shaft), so the FE model reproduces the 2-DOF closed form
       X = m e W^2 / (kx - m W^2 + i c W),   Y = -i m e W^2 / (ky - m W^2 + i c W)
   to 1e-9 (the shaft bending is ~1e-10 of the motion; a stiffer shaft only adds rounding).
2. Jeffcott rotor: a 20 kg disk at midspan of a steel shaft (2.3 kg) on stiff supports. The
   shaft's midspan stiffness is exact in the FE model (Timoshenko: 1/k = L^3/(48 E I) +
   L/(4 kappa G A), in series with the two supports), but its distributed mass is not a point
   mass: the 1-DOF reference uses Rayleigh's effective mass m_disk + (17/35) m_shaft, which is
   why the comparison is to 1 % (away from the critical speed, where the error is amplified).
"""
from __future__ import annotations

import numpy as np
import pytest

from turbodyn.analysis.unbalance import unbalance_response
from turbodyn.errors import AnalysisInputError
from turbodyn.fe.timoshenko import cowper_shear_coefficient
from turbodyn.model.components import (Disk, LinearBearing, Material, Model, ShaftSection,
                                       Unbalance)

STIFF = Material("stiff", 1.0, 2.11e12, 8.12e11)
STEEL = Material("steel", 7810.0, 211e9, 81.2e9)
MASS, ME = 10.0, 2e-4  # total disk mass [kg], total unbalance [kg m]


def rigid_rotor(kx=1e6, ky=1e6, c=400.0, phase=0.0, tabulated=False) -> tuple[Model, float]:
    shaft = (ShaftSection(0.1, 0.05, 0.0, STIFF, 1),)
    disks = (Disk("d1", 1, MASS / 2, 0.0, 1e-3), Disk("d2", 2, MASS / 2, 0.0, 1e-3))
    k = np.diag([kx / 2, ky / 2])
    cc = np.diag([c / 2, c / 2])
    if tabulated:  # same constant coefficients through the tabulated (direct solve) path
        kw = dict(speeds_rad_s=np.array([0.0, 1e4]))
        bearings = tuple(LinearBearing(f"b{i}", i, np.stack([k, k]), np.stack([cc, cc]), **kw)
                         for i in (1, 2))
    else:
        bearings = tuple(LinearBearing(f"b{i}", i, k, cc) for i in (1, 2))
    unb = (Unbalance("u1", "d1", ME / 2, phase), Unbalance("u2", "d2", ME / 2, phase))
    m_total = MASS + STIFF.density_kg_m3 * np.pi / 4 * 0.05**2 * 0.1
    return Model("rigid", shaft, disks=disks, bearings=bearings, unbalances=unb), m_total


def closed_form(w, k, m, c, phase=0.0):
    return ME * np.exp(1j * phase) * w**2 / (k - m * w**2 + 1j * c * w)


SPEEDS = np.linspace(0.0, 1000.0, 201)  # critical at sqrt(1e6 / 10) = 316 rad/s


@pytest.mark.parametrize("tabulated", [False, True], ids=["polynomial", "direct"])
def test_rigid_rotor_isotropic_closed_form(tabulated):
    model, m = rigid_rotor(tabulated=tabulated)
    ds = unbalance_response(model, SPEEDS)
    X = closed_form(SPEEDS, 1e6, m, 400.0)
    for node in (1, 2):
        r = ds["response"].sel(node=node)
        np.testing.assert_allclose(r.sel(direction="x"), X, rtol=1e-9, atol=1e-15)
        np.testing.assert_allclose(r.sel(direction="y"), -1j * X, rtol=1e-9, atol=1e-15)
    # amplitude, phase convention x = |X| cos(W t + phase), circular forward orbit
    i = 80
    assert ds["amplitude_m"].values[i, 0, 0] == pytest.approx(abs(X[i]), rel=1e-9)
    assert ds["phase_deg"].values[i, 0, 0] == pytest.approx(np.degrees(np.angle(X[i])), abs=1e-6)
    lag = (ds["phase_deg"].values[i, 0, 0] - ds["phase_deg"].values[i, 0, 1]) % 360.0
    assert lag == pytest.approx(90.0, abs=1e-6)  # y lags x by 90 degrees: forward circle
    np.testing.assert_allclose(ds["semi_major_m"].values[1:, 0], np.abs(X[1:]), rtol=1e-9)
    np.testing.assert_allclose(ds["semi_minor_m"].values[1:, 0], np.abs(X[1:]), rtol=1e-6)
    assert set(ds["whirl"].values[1:].ravel()) == {"forward"}
    # at resonance the phase lags the force by 90 degrees
    wn = np.sqrt(1e6 / m)
    res = unbalance_response(model, [wn])
    assert res["phase_deg"].values[0, 0, 0] == pytest.approx(-90.0, abs=1e-6)


def test_unbalance_phase_rotates_the_response():
    model, m = rigid_rotor(phase=np.radians(30.0))
    ds = unbalance_response(model, SPEEDS[1:])
    X = closed_form(SPEEDS[1:], 1e6, m, 400.0, np.radians(30.0))
    np.testing.assert_allclose(ds["response"].sel(node=1, direction="x"), X, rtol=1e-9)


def test_anisotropic_supports_independent_x_y_and_backward_whirl_between_criticals():
    model, m = rigid_rotor(kx=1e6, ky=2e6, c=50.0)
    ds = unbalance_response(model, SPEEDS[1:])
    w = SPEEDS[1:]
    # light damping (Q ~ 90) amplifies the 1e-10 shaft-bending difference near resonance
    np.testing.assert_allclose(ds["response"].sel(node=1, direction="x"),
                               closed_form(w, 1e6, m, 50.0), rtol=2e-8)
    np.testing.assert_allclose(ds["response"].sel(node=1, direction="y"),
                               -1j * closed_form(w, 2e6, m, 50.0), rtol=2e-8)
    # classic result: between the x and y criticals the synchronous orbit whirls backward
    wx, wy = np.sqrt(1e6 / m), np.sqrt(2e6 / m)
    whirl = ds["whirl"].sel(node=1).values
    assert set(whirl[(w > wx * 1.05) & (w < wy * 0.95)]) == {"backward"}
    assert set(whirl[(w < wx * 0.95) | (w > wy * 1.05)]) == {"forward"}


def test_jeffcott_rotor_with_flexible_shaft_within_one_percent():
    L, d, md, kb = 0.6, 0.025, 20.0, 1e10
    shaft = (ShaftSection(L, d, 0.0, STEEL, 4),)
    model = Model("jeffcott", shaft, disks=(Disk("d", 3, md, 0.2, 0.1),),
                  bearings=tuple(LinearBearing(f"b{i}", i, kb * np.eye(2), np.zeros((2, 2)))
                                 for i in (1, 5)),
                  unbalances=(Unbalance("u", "d", ME),))
    A, I = np.pi / 4 * d**2, np.pi / 64 * d**4
    kappa = cowper_shear_coefficient(STEEL.poisson_ratio, d, 0.0)
    k_shaft = 1.0 / (L**3 / (48 * STEEL.youngs_modulus_pa * I)
                     + L / (4 * kappa * STEEL.shear_modulus_pa * A))
    k = 1.0 / (1.0 / k_shaft + 1.0 / (2 * kb))
    m = md + 17.0 / 35.0 * STEEL.density_kg_m3 * A * L
    wc = np.sqrt(k / m)
    w = wc * np.array([0.3, 0.6, 0.8, 1.25, 1.6, 2.5])
    ds = unbalance_response(model, w)
    X = ME * w**2 / (k - m * w**2)
    np.testing.assert_allclose(ds["response"].sel(node=3, direction="x").values, X, rtol=0.01)
    np.testing.assert_allclose(ds["response"].sel(node=3, direction="y").values, -1j * X,
                               rtol=0.01)


def test_unbalances_argument_replaces_the_model_ones():
    model, m = rigid_rotor()
    ds = unbalance_response(model, [100.0, 200.0], unbalances=[Unbalance("u", "d1", 1e-4)])
    assert "u: 100 g mm" in ds.attrs["unbalances"]  # 1e-4 kg m; g mm like the model files
    assert ds["response"].dims == ("speed", "node", "direction")
    for v in ds.variables.values():
        assert v.dtype.kind in "OU" or "units" in v.attrs


@pytest.mark.parametrize("speeds,message", [
    ([-1.0, 10.0], "speeds_rad_s: speeds must be finite and >= 0 rad/s (got -1.0)"),
    ([np.nan], "speeds_rad_s: speeds must be finite and >= 0 rad/s (got nan)"),
    ([], "speeds_rad_s: must be a non-empty 1-D sequence of speeds in rad/s (got shape (0,))"),
])
def test_invalid_speeds(speeds, message):
    model, _ = rigid_rotor()
    with pytest.raises(AnalysisInputError) as exc:
        unbalance_response(model, speeds)
    assert str(exc.value) == message


def test_unknown_disk_and_missing_unbalance():
    model, _ = rigid_rotor()
    with pytest.raises(AnalysisInputError) as exc:
        unbalance_response(model, [10.0], unbalances=[Unbalance("u", "nope", 1e-4)])
    assert str(exc.value) == ("unbalances[0].disk: no disk named 'nope' in model 'rigid' "
                              "(disks: d1, d2)")
    with pytest.raises(AnalysisInputError) as exc:
        unbalance_response(model, [10.0], unbalances=[])
    assert str(exc.value) == "unbalances: model 'rigid' has no unbalance and none was given"
    with pytest.raises(AnalysisInputError) as exc:
        unbalance_response(model, [10.0], unbalances=[Unbalance("u", "d1", -1.0)])
    assert str(exc.value) == "unbalances[0].magnitude_kg_m: must be finite and >= 0 (got -1.0)"
