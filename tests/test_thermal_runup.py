"""Run-ups of the lumped thermal model (issue 11; docs/thermal.md, "Run-ups").

The default is the quasi-static thermal state: the films' clearances and viscosities follow the
rotor speed along cubic splines through the thermal equilibria on a speed grid. Checks: the
compiled right-hand side at a speed between grid nodes equals that of the hot (frozen,
isothermal) model of that speed, to the splines' interpolation error, and differs from the hot
model of another speed by far more; the Jacobian, with its time-derivative row (which carries
the speed dependence of the film properties), against central differences; the stop event
follows the hot clearance; the energy balance of a quasi-static run closes; frozen on request
(`thermal_speed_rad_s`) it is the run-up of the hot model, bit for bit; an isothermal model
packs no thermal block.
"""
from __future__ import annotations

import numpy as np
import pytest

from _rhs_fd import rhs_differences

from turbodyn.bearings.equilibrium import hot_film_properties, hot_model, static_equilibrium
from turbodyn.model.io import load_model
from turbodyn.transient import LinearProfile, run_up
from turbodyn.transient._system_kernels import O_FPAR
from turbodyn.transient._thermal_kernels import (P_NTH, eccentricity_event_thermal,
                                                 rotor_jac_thermal, rotor_rhs_thermal)
from turbodyn.transient.runup import equilibrium_state
from turbodyn.transient.thermal import thermal_grid, thermal_state
from turbodyn.transient.system import build_system, rotor_jac, rotor_rhs
from turbodyn.units import rpm

W0, W1, DURATION = rpm(80000.0), rpm(140000.0), 0.01
PROFILE = LinearProfile(W0, W1, DURATION)


@pytest.fixture(scope="module")
def model():
    return load_model("seed_thermal")


@pytest.fixture(scope="module")
def qs_system(model):
    tk, wk, pk = PROFILE.arrays(DURATION)
    m, qs, note = thermal_state(model, wk, None, None)
    assert qs is not None and "quasi-static" in note
    s = build_system(m, n_knots=tk.size, thermal=qs)
    s.set_profile(tk, wk, pk)
    return s


def _time_of(speed):
    return (speed - W0) / (W1 - W0) * DURATION


def _system_of(model_, n_knots=2):
    tk, wk, pk = PROFILE.arrays(DURATION)
    s = build_system(model_, n_knots=tk.size)
    s.set_profile(tk, wk, pk)
    return s


def test_grid_covers_the_run_and_interpolates_the_equilibria(model, qs_system):
    qs = qs_system.thermal
    g = qs.speeds_rad_s
    assert g[0] == pytest.approx(W0, rel=1e-12) and g[-1] == pytest.approx(W1, rel=1e-12)
    assert np.all(np.diff(g) <= 500.0 + 1e-9) and qs_system.pi[P_NTH] == g.size
    assert np.array_equal(thermal_grid(W0, W1), g)
    # between two grid nodes: the splines against the equilibrium solved there
    mid = 0.5 * (g[3] + g[4])
    c, mu = hot_film_properties(model, [mid])
    ci, mui = qs.at([mid])
    assert np.allclose(ci, c, rtol=1e-6, atol=0)
    assert np.allclose(mui, mu, rtol=1e-5, atol=0)
    # and the spread the interpolation has to follow is much larger than its error
    assert np.ptp(qs.viscosity_pa_s, axis=0).min() > 1e3 * np.abs(mui - mu).max()


def test_rhs_at_a_speed_is_the_hot_model_of_that_speed(model, qs_system):
    """The quasi-static right-hand side at time t (speed w(t) between grid nodes) against the
    right-hand side of the isothermal hot model of w(t), at the same state."""
    g = qs_system.thermal.speeds_rad_s
    w = 0.5 * (g[5] + g[6])
    t = _time_of(w)
    ref = _system_of(hot_model(model, w))
    y = equilibrium_state(ref, w)
    y[qs_system.sl_v] = 1e-3
    n = qs_system.n_state
    f_qs, f_hot = np.empty(n), np.empty(n)
    rotor_rhs_thermal(t, y, qs_system.pf, qs_system.pi, 0, f_qs)
    rotor_rhs(t, y, ref.pf, ref.pi, 0, f_hot)
    scale = np.abs(f_hot).max()
    assert np.abs(f_qs - f_hot).max() < 1e-6 * scale
    # the hot model of the run's top speed gives a clearly different right-hand side
    top = _system_of(hot_model(model, W1))
    f_top = np.empty(n)
    rotor_rhs(t, y, top.pf, top.pi, 0, f_top)
    assert np.abs(f_top - f_hot).max() > 1e3 * np.abs(f_qs - f_hot).max()
    # the film blocks now hold the hot properties of w (written by the kernel)
    o = int(qs_system.pi[O_FPAR])
    assert np.allclose(qs_system.pf[o:o + ref.films.params.size], ref.pf[o:o + ref.films.params.size],
                       rtol=1e-6)


def test_jacobian_and_its_time_row_match_finite_differences(model, qs_system):
    """Every column and the df/dt row (the Rosenbrock methods use it) against central
    differences of the compiled right-hand side; the film properties' speed dependence is a
    visible part of df/dt (the row of the frozen model misses it by far more than the test's
    tolerance)."""
    s = qs_system
    g = s.thermal.speeds_rad_s
    w = 0.5 * (g[2] + g[3])
    t = _time_of(w)
    y = equilibrium_state(_system_of(hot_model(model, w)), w)
    y[s.sl_v] = 1e-3
    n = s.n_state
    J = np.empty((n + 1, n))
    rotor_jac_thermal(t, y, s.pf, s.pi, 0, J)
    # the unbalance phase moves by w dt = 2e-3 rad (central-difference error ~(w dt)^2 / 6 ~ 1e-6
    # of the unbalance terms), the speed by 1.2 rad/s, inside one spline interval
    Jfd = rhs_differences(rotor_rhs_thermal, s, t, y, 2e-7)
    scale = np.abs(Jfd[:n]).max(axis=1, keepdims=True) + 1e-300
    assert (np.abs(J[:n] - Jfd[:n]) / scale).max() < 1e-5
    err_t = np.abs(J[n] - Jfd[n]).max()
    assert err_t < 1e-5 * np.abs(Jfd[n]).max()
    frozen = _system_of(hot_model(model, w))
    Jf = np.empty((n + 1, n))
    rotor_jac(t, y, frozen.pf, frozen.pi, 0, Jf)
    assert np.abs(Jf[n] - Jfd[n]).max() > 100 * err_t


def test_stop_event_follows_the_hot_clearance(model, qs_system):
    """The contact limit (1 um film) of the event at the hot clearance of the current speed:
    a film displaced to C(w) - 1 um sits on the event's zero."""
    s = qs_system
    s.set_thermal_stops(1e-6, None)
    g = s.thermal.speeds_rad_s
    w = 0.5 * (g[1] + g[2])
    t = _time_of(w)
    ref = _system_of(hot_model(model, w))
    y = equilibrium_state(ref, w)
    c = s.film_clearances_m([w])[0]
    ring = s.ring_pos_cols(0)
    # the inner film of FRB1 (node 2) is the journal relative to the ring: move the ring so
    # that the journal sits frac (C_i(w) - 1 um) below its centre
    k = [i for i, f in enumerate(s.films.films) if f.bearing_index == 0 and f.slot == 0][0]
    jx, jy = 4 * (model.bearings[0].node - 1), 4 * (model.bearings[0].node - 1) + 1
    assert c[k] != pytest.approx(model.bearings[0].inner.clearance_m, abs=2e-7)  # hot != cold
    for frac, sign in ((1.0 - 1e-3, -1.0), (1.0 + 1e-3, 1.0)):
        yy = y.copy()
        yy[ring[0]], yy[ring[1]] = y[jx], y[jy] + frac * (c[k] - 1e-6)
        assert np.sign(eccentricity_event_thermal(t, yy, s.pf, s.pi, 0)) == sign
    assert s.kernels() == (rotor_rhs_thermal, rotor_jac_thermal, eccentricity_event_thermal)


def test_quasi_static_runup_closes_its_energy_balance(model):
    from turbodyn.transient.energy import energy_balance
    prof = LinearProfile(rpm(100000.0), rpm(110000.0), 2e-3)
    r = run_up(model, prof, duration_s=2e-3, sample_rate_hz=1e5, store_state=True)
    assert r.status == "completed"
    assert "quasi-static" in r.dataset.attrs["thermal_state"]
    eb = energy_balance(r)
    assert abs(eb["residual_j"]) < 1e-6 * eb["exchanged_j"]
    # the ring speed ratio starts at the thermal equilibrium's of the first speed
    eq = static_equilibrium(model, rpm(100000.0))
    assert r.dataset.ring_speed_ratio.values[0, 0] == pytest.approx(
        eq.bearings["FRB1"].ring_speed_ratio, rel=1e-9)


def test_frozen_runup_is_the_hot_model_runup(model):
    """On request (`thermal_speed_rad_s`) the films stay at one speed's thermal state: the
    run-up of the hot isothermal model, bit for bit, and the attributes say so."""
    prof = LinearProfile(rpm(100000.0), rpm(101000.0), 5e-4)
    a = run_up(model, prof, duration_s=5e-4, sample_rate_hz=2e4, thermal_speed_rad_s=rpm(101000.0))
    b = run_up(hot_model(model, rpm(101000.0)), prof, duration_s=5e-4, sample_rate_hz=2e4)
    assert "frozen at the equilibrium temperatures of 101000 rpm" in a.dataset.attrs[
        "thermal_state"]
    assert b.dataset.attrs["thermal_state"] == "isothermal"
    assert b.system.pi[P_NTH] == 0 and b.system.thermal is None
    assert b.system.kernels()[0] is rotor_rhs
    names = [v for v in a.dataset.data_vars if a.dataset[v].dtype.kind == "f"]
    assert len(names) >= 5
    for v in names:
        assert np.array_equal(a.dataset[v].values, b.dataset[v].values), v


@pytest.mark.parametrize("bad", [float("nan"), -5.0, 0.0])
def test_frozen_speed_must_be_a_positive_speed(model, bad):
    from turbodyn.errors import AnalysisInputError
    with pytest.raises(AnalysisInputError, match="thermal_speed_rad_s: must be finite and > 0"):
        run_up(model, PROFILE, duration_s=DURATION, thermal_speed_rad_s=bad)
