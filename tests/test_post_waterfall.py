"""Waterfall, sub-synchronous tracking and labels on synthetic run-ups of known content."""
from __future__ import annotations

import numpy as np
import pytest

from test_post_synthetic import make_runup, set_motion
from turbodyn.errors import AnalysisInputError
from turbodyn.post import dominant_subsynchronous, subsynchronous_components, waterfall
from turbodyn.post import _dataset as _d


def _t_theta(ds):
    return _d.time_s(ds), _d.rotor_angle_rad(ds)


def test_chirp_run_up_1x_and_fixed_subsynchronous_component():
    ds = make_runup(1.0, 20e3, 500.0, 1500.0)
    t, th = _t_theta(ds)
    set_motion(ds, "x_m", 2, 10e-6 * np.cos(th + 0.2) + 3e-6 * np.cos(2 * np.pi * 300.0 * t))
    wf = waterfall(ds, node=2, direction="x", window_s=0.05, overlap=0.5)
    assert wf["amplitude_m"].dims == ("slice", "frequency_hz")
    assert wf.attrs["resolution_hz"] == pytest.approx(20.0)
    # slice speed = mean speed over the slice = speed at its centre (linear ramp)
    assert np.allclose(wf["speed_hz"], 500.0 + 1000.0 * wf["time_s"], rtol=1e-9)
    assert wf.sizes["slice"] == 39
    # order-tracked 1X: amplitude within 1 % in every slice although the speed moves 50 Hz
    assert np.allclose(wf["amplitude_1x_m"], 10e-6, rtol=0.01)
    assert np.allclose(wf["phase_1x_rad"], 0.2, atol=0.01)
    # frequency axis cut at max_order x max speed
    assert wf["frequency_hz"].max() <= 3 * 1500.0 + 2 * 5.0
    comps = subsynchronous_components(wf)
    assert np.allclose(comps["dominant_frequency_hz"], 300.0, atol=20.0 / 4)
    assert np.allclose(comps["dominant_amplitude_m"], 3e-6, rtol=0.01)
    assert np.allclose(comps["dominant_fraction"], 300.0 / comps["speed_hz"], rtol=0.02)
    # the only significant sub-synchronous peak; one continuous track across the run-up
    assert int(np.isfinite(comps["frequency_hz"]).sum()) == wf.sizes["slice"]
    assert comps.sizes["track"] == 1
    assert int(comps["track_n_slices"][0]) == wf.sizes["slice"]


def test_full_spectrum_separates_forward_and_backward_whirl():
    ds = make_runup(0.5, 20e3, 1000.0)
    t, th = _t_theta(ds)
    z = (5e-6 * np.exp(1j * th) + 2e-6 * np.exp(2j * np.pi * 400.0 * t)
         + 1e-6 * np.exp(-2j * np.pi * 300.0 * t))
    set_motion(ds, "x_m", 1, z.real)
    set_motion(ds, "y_m", 1, z.imag)
    wf = waterfall(ds, node=1, direction="r", full_spectrum=True)
    amp = wf["amplitude_m"]
    assert np.allclose(amp.sel(frequency_hz=400.0), 2e-6, rtol=1e-6)
    assert np.allclose(amp.sel(frequency_hz=-300.0), 1e-6, rtol=1e-6)
    assert np.all(amp.sel(frequency_hz=-400.0) < 1e-8)     # no backward 400 Hz
    assert np.all(amp.sel(frequency_hz=300.0) < 1e-8)      # no forward 300 Hz
    assert np.allclose(wf["amplitude_1x_forward_m"], 5e-6, rtol=1e-6)
    assert np.all(wf["amplitude_1x_backward_m"] < 1e-9)
    comps = subsynchronous_components(wf)
    fr = comps["fraction"].isel(slice=3).values
    assert np.allclose(np.sort(fr[np.isfinite(fr)]), [-0.3, 0.4], atol=1e-4)
    # the one-sided 'r' spectrum adds forward and backward at |f|
    wr = waterfall(ds, node=1, direction="r")
    assert np.allclose(wr["amplitude_m"].sel(frequency_hz=300.0), 1e-6, rtol=1e-6)
    assert np.allclose(wr["amplitude_1x_m"], 5e-6, rtol=1e-6)


def test_labels_from_the_ring_speed_ratio():
    ds = make_runup(0.5, 20e3, 1000.0, ring_speed_ratio=0.3)
    t, th = _t_theta(ds)
    # inner-film whirl 0.95 x 0.5 (1 + rho) = 0.6175 x, outer-film 0.95 x 0.5 rho = 0.1425 x,
    # and 0.35 x, which is neither (46 % off the inner, 133 % off the outer prediction)
    x = (5e-6 * np.cos(th) + 3e-6 * np.cos(2 * np.pi * 617.5 * t)
         + 2e-6 * np.cos(2 * np.pi * 142.5 * t) + 1e-6 * np.cos(2 * np.pi * 350.0 * t))
    set_motion(ds, "x_m", 1, x)
    comps = subsynchronous_components(waterfall(ds, node=1))
    assert comps.sizes["track"] == 3
    by_fraction = {round(float(f), 2): str(lb) for f, lb in
                   zip(comps["track_mean_fraction"].values, comps["track_label"].values)}
    assert by_fraction == {0.62: "inner-film whirl", 0.14: "outer-film whirl", 0.35: "other"}
    assert set(comps["dominant_label"].values) == {"inner-film whirl"}
    assert np.allclose(comps["dominant_amplitude_m"], 3e-6, rtol=1e-3)
    assert np.allclose(comps["inner_whirl_fraction"], 0.65)
    assert np.allclose(comps["outer_whirl_fraction"], 0.15)
    # the same peaks without any ring speed ratio are unlabelled
    wf = waterfall(ds, node=1).drop_vars("ring_speed_ratio")
    assert set(subsynchronous_components(wf)["track_label"].values) == {"unknown"}
    # and an explicit ratio overrides the dataset's: rho = 0.7 makes 0.35 x the outer whirl
    c7 = subsynchronous_components(wf, ring_speed_ratio=0.7)
    lab = dict(zip(np.round(c7["track_mean_fraction"].values, 2), c7["track_label"].values))
    assert lab[0.35] == "outer-film whirl"


def test_dominant_subsynchronous_over_the_last_fifth():
    ds = make_runup(0.5, 20e3, 1000.0)
    t, th = _t_theta(ds)
    x = (5e-6 * np.cos(th) + 2e-6 * np.cos(2 * np.pi * 417.3 * t)
         + 1e-6 * np.cos(2 * np.pi * 150.0 * t))
    x[t < 0.3] += 4e-6 * np.cos(2 * np.pi * 200.0 * t[t < 0.3])  # gone before the last 20 %
    set_motion(ds, "x_m", 3, x)
    d = dominant_subsynchronous(ds, 0.2, node=3)
    assert d["frequency_hz"] == pytest.approx(417.3, abs=0.01)
    assert d["fraction_of_speed"] == pytest.approx(0.4173, abs=1e-5)
    assert d["amplitude_m"] == pytest.approx(2e-6, rel=5e-3)
    assert d["amplitude_1x_m"] == pytest.approx(5e-6, rel=1e-3)
    assert d["speed_hz"] == pytest.approx(1000.0)
    assert d["t_start_s"] == pytest.approx(0.4)
    quiet = make_runup(0.5, 20e3, 1000.0)
    set_motion(quiet, "x_m", 3, 5e-6 * np.cos(th))
    none = dominant_subsynchronous(quiet, node=3)  # only 1X and its leakage: no component
    assert np.isnan(none["frequency_hz"]) and np.isnan(none["amplitude_m"])


def test_film_signals_and_irregular_last_sample():
    ds = make_runup(0.3, 20e3, 1000.0)
    t, th = _t_theta(ds)
    set_motion(ds, "journal_rel_x_m", "turbine", 4e-6 * np.cos(2 * np.pi * 600.0 * t))
    set_motion(ds, "ring_x_m", "turbine", 1e-6 * np.cos(2 * np.pi * 140.0 * t))
    ds["housing_x_m"].values[:] = 0.5e-6 * np.cos(2 * np.pi * 140.0 * t)  # outer film: 0.5 um
    t_irr = t.copy()
    t_irr[-1] = t[-2] + 0.3 / 20e3  # a run stopped early ends off the grid (docs/runup.md)
    ds = ds.assign_coords(time_s=("time", t_irr))
    wi = waterfall(ds, direction="x", signal="inner_film", bearing="turbine")
    assert np.allclose(wi["amplitude_m"].sel(frequency_hz=600.0), 4e-6, rtol=1e-6)
    wo = waterfall(ds, direction="x", signal="outer_film", bearing="turbine")
    assert np.allclose(wo["amplitude_m"].sel(frequency_hz=140.0), 0.5e-6, rtol=1e-6)
    wr = waterfall(ds, direction="x", signal="ring", bearing="turbine")
    assert np.allclose(wr["amplitude_m"].sel(frequency_hz=140.0), 1e-6, rtol=1e-6)


def test_waterfall_errors():
    ds = make_runup(0.2, 20e3, 1000.0)
    with pytest.raises(AnalysisInputError, match="unknown node 9: the dataset has node 1, 2, 3"):
        waterfall(ds, node=9)
    with pytest.raises(AnalysisInputError, match="signal 'rotor' needs a node number"):
        waterfall(ds)
    with pytest.raises(AnalysisInputError, match="unknown direction 'z'"):
        waterfall(ds, node=1, direction="z")
    with pytest.raises(AnalysisInputError, match="full_spectrum=True needs direction='r'"):
        waterfall(ds, node=1, direction="x", full_spectrum=True)
    with pytest.raises(AnalysisInputError, match="longer than the run"):
        waterfall(ds, node=1, window_s=1.0)
    with pytest.raises(AnalysisInputError, match="at least 8 needed"):
        waterfall(ds, node=1, window_s=1e-4)
    with pytest.raises(AnalysisInputError, match="overlap must satisfy"):
        waterfall(ds, node=1, overlap=1.0)
    with pytest.raises(AnalysisInputError, match="window_s must be > 0"):
        waterfall(ds, node=1, window_s=0.0)
    with pytest.raises(AnalysisInputError, match="max_order must be > 0"):
        waterfall(ds, node=1, max_order=0.0)
    with pytest.raises(AnalysisInputError, match="needs bearing=...: the dataset has bearings"):
        waterfall(ds, signal="inner_film")
    with pytest.raises(AnalysisInputError, match="unknown bearing 'middle'"):
        waterfall(ds, signal="inner_film", bearing="middle")
    with pytest.raises(AnalysisInputError, match="is selected by bearing, not by node"):
        waterfall(ds, node=1, signal="inner_film", bearing="turbine")
    with pytest.raises(AnalysisInputError, match="unknown signal 'shaft'"):
        waterfall(ds, node=1, signal="shaft")
    bad = ds.assign_coords(time_s=("time", _d.time_s(ds) ** 1.1))
    with pytest.raises(AnalysisInputError, match="needs uniformly sampled"):
        waterfall(bad, node=1)
    with pytest.raises(AnalysisInputError, match="disagrees with the time axis"):
        waterfall(ds.assign_attrs(sample_rate_hz=10e3), node=1)
    with pytest.raises(AnalysisInputError, match="needs the run-up variable"):
        waterfall(ds.drop_vars("speed_hz"), node=1)
    nan_ring = ds.copy(deep=True)
    nan_ring["ring_x_m"].values[:] = np.nan
    with pytest.raises(AnalysisInputError, match="has no ring relative to the housing"):
        waterfall(nan_ring, signal="outer_film", bearing="turbine")
    with pytest.raises(AnalysisInputError, match="needs a waterfall Dataset"):
        subsynchronous_components(ds)
    with pytest.raises(AnalysisInputError, match="need 0 <= min_fraction < max_fraction"):
        subsynchronous_components(waterfall(ds, node=1), 0.5, 0.4)
    with pytest.raises(AnalysisInputError, match="fraction_of_run must satisfy"):
        dominant_subsynchronous(ds, 0.0, node=1)
