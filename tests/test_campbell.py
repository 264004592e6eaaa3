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
* Birth and death: with damping c(W) in x only, the x translation obeys m x'' + c x' + k x = 0,
  oscillating exactly where c < 2 sqrt(k m), at w_d = sqrt(k/m - (c/2m)^2); the x tilt likewise
  with m -> I/(L/2)^2. Where c dips below critical damping twice, each x mode appears and
  disappears twice, on one branch (the second time it is recognised by its shape).
* Seed: every oscillating eigenvalue below 400 Hz of `modes` at each speed (an independent
  single-speed solve) lies on a reported branch.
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


def test_branches_are_born_and_die_where_the_damping_crosses_critical():
    k = 1e6
    table = np.array([0.0, 250.0, 500.0, 750.0, 1000.0])
    cx = np.array([2e4, 2e3, 2e4, 2e3, 2e4])  # x damping dips below critical twice
    C = np.zeros((5, 2, 2))
    C[:, 0, 0] = cx
    model, m, inertia = rigid_rotor(np.stack([k * np.eye(2)] * 5), C, speeds=table)
    speeds = np.linspace(0.0, 1000.0, 81)
    ds = campbell(model, speeds, n_modes=4)
    c = np.interp(speeds, table, cx)
    r2 = (L / 2) ** 2 / inertia
    f = ds["frequency_hz"].values
    wn = np.sqrt(k / m)
    found = []
    for c_crit, w2 in ((2 * np.sqrt(k * m), k / m - (c / (2 * m)) ** 2),          # x translation
                       (2 * np.sqrt(k / r2), k * r2 - (c * r2 / 2) ** 2)):       # x tilt
        exists = c < c_crit
        assert np.min(np.abs(c / c_crit - 1)) > 0.01  # no grid speed at critical damping
        assert 0 < exists.sum() < exists.size - 10 and np.all(w2[exists] > 0)
        fd = np.sqrt(np.where(exists, w2, np.nan)) / (2 * np.pi)
        err = np.nanmax(np.abs(f - fd[:, None]), axis=0)
        b = int(np.argmin(err))  # the branch that follows this mode
        found.append(b)
        assert err[b] < 1e-8 * wn
        np.testing.assert_array_equal(np.isfinite(f[:, b]), exists)  # born, died, re-born, died
        absent = ~exists
        assert np.all(np.isnan(ds["eigenvalue_imag_rad_s"].values[absent, b]))  # NaN, not 0
        assert np.all(np.isnan(ds["tracking_mac"].values[absent, b]))
        assert set(ds["whirl"].values[absent, b]) == {""}
        assert not ds["stable"].values[absent, b].any()
        assert np.all(ds["tracking_mac"].values[exists, b] > 0.999)
    assert found[0] != found[1]
    # the y modes (undamped) exist everywhere at their undamped frequencies
    for w in (np.sqrt(k / m), np.sqrt(k * r2)):
        assert np.any(np.all(np.abs(f - w / (2 * np.pi)) < 1e-8 * wn, axis=0))


def test_seed_campbell_holds_every_low_mode_at_every_speed():
    """Modes that start oscillating mid-sweep (overdamped pairs of the ring films turning into
    oscillating modes) are branches of their own."""
    from turbodyn.analysis.modal import modes
    model = load_model("seed")
    speeds = np.linspace(1000, 200000, 60) * np.pi / 30
    ds = campbell(model, speeds, n_modes=6)
    lam = ds["eigenvalue_real_1_s"].values + 1j * ds["eigenvalue_imag_rad_s"].values
    born = ~np.isfinite(lam[0]) & np.isfinite(lam[-1])
    assert born.sum() >= 3  # e.g. the ~5 Hz backward mode and a branch born near 140 krpm
    for i, w in enumerate(speeds):
        md = modes(model, float(w))
        ref = (md["eigenvalue_real_1_s"].values + 1j * md["eigenvalue_imag_rad_s"].values)
        for x in ref[md["frequency_hz"].values < 400.0]:
            assert np.nanmin(np.abs(lam[i] - x)) < 1e-8 * abs(x), (w * 30 / np.pi, x)
        # and the reporting rule: the 6 lowest modes at every speed are on branches
        assert np.sum(np.isfinite(lam[i])) >= 6
        for x in ref[:6]:
            assert np.nanmin(np.abs(lam[i] - x)) < 1e-8 * abs(x)


def test_no_oscillating_mode_at_any_speed(monkeypatch):
    import turbodyn.analysis.campbell as cb
    model, _, _ = rigid_rotor(1e6 * np.eye(2), np.zeros((2, 2)))
    monkeypatch.setattr(cb, "oscillating", lambda lam: np.zeros(lam.shape, dtype=bool))
    with pytest.raises(AnalysisInputError) as exc:
        campbell(model, [0.0, 10.0])
    assert str(exc.value) == "model 'rigid': no oscillating modes at any speed of the sweep"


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
     "stiffness_n_m: must be a non-empty 1-D sequence of finite stiffnesses > 0 and <= 1e+20 "
     "N/m (the limit of linear bearing coefficients; got [1000000.0, -1.0])"),
    # beyond the limit K0 + k Ks overflowed and scipy's eigh raised a ValueError
    ({"stiffness_n_m": [1e308]},
     "stiffness_n_m: must be a non-empty 1-D sequence of finite stiffnesses > 0 and <= 1e+20 "
     "N/m (the limit of linear bearing coefficients; got [1e+308])"),
    ({"n_modes": 0}, "n_modes: must be an integer >= 1 (got 0)"),
    # more modes than the subspace holds: was numpy's 'Maximum allowed dimension exceeded'
    ({"n_modes": 10 ** 22}, "n_modes: got 10000000000000000000000, must be <= 4, the modes of "
                            "one whirl sense of model 'rigid' (2 nodes)"),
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
    (oil whirl of the films; Tian, Wang & Peng 2011, Schweizer 2009); the film coefficients
    come from the equilibrium sweep."""
    model = load_model("seed")
    speeds = np.linspace(20000, 200000, 31) * np.pi / 30
    ds = campbell(model, speeds, n_modes=6)
    assert ds.attrs["instability_onset_rpm"] == pytest.approx(20000.0)
    assert ds.attrs["instability_note"].startswith("unstable already at the first speed")
    assert not ds["system_stable"].values.any()
    # at every speed the 6 lowest modes are on branches; branches born later are NaN before
    assert np.all(np.isfinite(ds["frequency_hz"].values).sum(axis=1) >= 6)
    unstable = ~ds["stable"].values & np.isfinite(ds["frequency_hz"].values)
    assert unstable.any() and set(ds["whirl"].values[unstable]) == {"forward"}


def test_plain_bearing_rotor_has_an_oil_whirl_threshold():
    """The built-in seed rotor on two plain short bearings through every film analysis, and
    its linear stability threshold: stable at low speed, unstable from a finite speed on,
    whirling there at about half the running speed (the classic oil whirl).

    Why about 1/2: at small eccentricity the short film's cross-coupled stiffness is
    K_xy = -K_yx = c Omega / 2 with c its direct damping (the oil in the clearance moves at half
    the journal surface speed); a circular whirl at w feeds energy in at the rate of
    K_xy - c w, so it is undamped exactly when w = Omega / 2. The nearly unloaded bearing B1
    (eps ~ 0.01) shows that relation; the loaded one, the shaft flexibility and the other
    bearing's direct stiffness pull the whirl ratio at the onset a little off 0.5, hence the
    window 0.4..0.55."""
    from turbodyn.analysis.modal import modes
    from turbodyn.analysis.unbalance import unbalance_response
    from turbodyn.bearings.equilibrium import static_equilibrium
    from turbodyn.bearings.linearize import bearing_coefficients

    rpm = np.pi / 30
    m = load_model("plain_bearing_rotor")
    w = 30e3 * rpm
    eq = static_equilibrium(m, w)
    assert eq["B1"].ring_position_m is None and eq["B1"].inner.eccentricity_ratio < 0.02
    assert eq["B2"].load_n + eq["B1"].load_n * np.sign(eq["B1"].force_n[1]) == pytest.approx(
        (0.118 + 0.326 + 7860 * np.pi / 4 * 0.011**2 * 0.105) * 9.80665, rel=1e-9)
    co = bearing_coefficients(m, w)
    assert co["B1"].outer is None
    k, c = co["B1"].inner.stiffness_n_m, co["B1"].inner.damping_n_s_m
    assert k[0, 1] == pytest.approx(c[0, 0] * w / 2, rel=1e-3)
    assert k[1, 0] == pytest.approx(-c[1, 1] * w / 2, rel=1e-3)
    md = modes(m, w, n_modes=4)
    assert "ring" not in md.dims and md.attrs["n_rigid_body_eigenvalues"] == 0
    ub = unbalance_response(m, np.linspace(1e3, 60e3, 12) * rpm)
    assert np.all(np.isfinite(ub["amplitude_m"].values)) and ub["amplitude_m"].max() > 0

    speeds = np.linspace(1e3, 20e3, 39) * rpm
    ds = campbell(m, speeds, n_modes=6)
    onset = ds.attrs["instability_onset_rpm"]
    assert ds["system_stable"].values[0] and not ds["system_stable"].values[-1]
    assert 1e3 < onset < 20e3
    assert ds.attrs["instability_note"].startswith("onset located by Brent")
    ratio = ds.attrs["instability_onset_frequency_hz"] * 60.0 / onset
    assert 0.4 < ratio < 0.55, ratio


def test_semi_floating_rotor_sets_the_rigid_body_eigenvalues_apart():
    """Pinned rings on squeeze films have no static stiffness to ground: the rotor and its
    rings float as a rigid body (2 translations, 2 tilts), 4 zero eigenvalues. modes and
    campbell count them and keep them out of the modes and the branches."""
    from dataclasses import replace

    from turbodyn.analysis.modal import modes
    seed = load_model("seed")
    semi = replace(seed, bearings=tuple(replace(b, kind="semi_floating") for b in seed.bearings))
    rpm = np.pi / 30
    md = modes(semi, 50e3 * rpm)
    assert md.attrs["n_rigid_body_eigenvalues"] == 4
    assert 2 * md.sizes["mode"] + md.sizes["overdamped"] + 4 == 2 * (4 * 4 + 2 * 2)
    assert md["frequency_hz"].values.min() > 0.1
    assert np.all(md["overdamped_eigenvalue_1_s"].values < -1.0)
    speeds = np.linspace(2e3, 200e3, 34) * rpm
    ds = campbell(semi, speeds, n_modes=6)
    assert np.all(ds["n_rigid_body_eigenvalues"].values == 4)
    assert np.nanmin(ds["frequency_hz"].values) > 0.1
    assert np.isfinite(ds.attrs["instability_onset_rpm"])
    assert campbell(seed, speeds[:3], n_modes=2)["n_rigid_body_eigenvalues"].values.max() == 0


def test_onset_between_speeds_whose_rebuilt_states_do_not_bracket_is_interpolated(caplog):
    """A film whose quasi-static state is not unique (mass-conserving films near a fold) can
    give a single-speed rebuild at the ends of the sweep interval that is not the state the
    sweep continued: no sign change to bisect. The onset is then the linear interpolation of
    the sweep's own largest real parts (here -1 at 100 and +3 at 200 rad/s -> 125 rad/s),
    with a note and a warning, never a traceback."""
    from turbodyn.analysis import campbell as cb

    class Rebuilt:  # every rebuilt state unstable (eigenvalues 1 +- 50i): no bracket
        def state_matrix(self, x):
            return np.array([[1.0, 50.0], [-50.0, 1.0]])

        def eigvals(self, x):
            return np.array([1.0 + 50.0j, 1.0 - 50.0j])

    speeds = np.array([100.0, 200.0])
    lam_all = np.array([[-1.0 + 40.0j, -1.0 - 40.0j], [3.0 + 60.0j, 3.0 - 60.0j]])
    with caplog.at_level("WARNING"):
        res = cb._instability_onset(speeds, lam_all, lam_all[:, :1], Rebuilt())
    assert res["instability_onset_rad_s"] == pytest.approx(125.0, rel=1e-3)
    assert "interpolated" in res["instability_note"]
    assert any("interpolated" in r.message for r in caplog.records)
