"""Frequency jumps and Total Instability on synthetic run-ups whose events are known."""
from __future__ import annotations

import numpy as np
import pytest

from test_post_synthetic import make_runup, set_motion
from turbodyn.errors import AnalysisInputError
from turbodyn.post import (detect_jumps, detect_total_instability, subsynchronous_components,
                           waterfall)
from turbodyn.post import _dataset as _d

RATE = 1000.0        # run-up rate [Hz/s] of the 500 -> 1500 Hz, 1 s runs below
HOP_HZ = 0.025 * RATE  # speed step between slices (0.05 s slices, 50 % overlap)


def _jump_run():
    ds = make_runup(1.0, 20e3, 500.0, 1500.0)
    t, th = _d.time_s(ds), _d.rotor_angle_rad(ds)
    sub = np.where(t < 0.5, np.cos(0.42 * th), np.cos(0.15 * th))  # jump at 1000 Hz
    set_motion(ds, "x_m", 2, 10e-6 * np.cos(th) + 3e-6 * sub)
    return ds


def test_frequency_jump_detected_within_one_slice():
    wf = waterfall(_jump_run(), node=2)
    jumps = detect_jumps(wf)
    assert len(jumps) == 1
    j = jumps[0]
    assert abs(j["speed_hz"] - 1000.0) <= HOP_HZ + 1.0
    assert j["from_fraction"] == pytest.approx(0.42, abs=0.01)
    assert j["to_fraction"] == pytest.approx(0.15, abs=0.01)
    assert j["kind"] == "down"
    assert j["speed_before_hz"] < j["speed_hz"]
    # with rho = 0.3: 0.15 x is the outer-film whirl; 0.42 x is neither
    assert (j["from_label"], j["to_label"]) == ("other", "outer-film whirl")
    # the same from precomputed tracks
    assert detect_jumps(subsynchronous_components(wf))[0]["slice"] == j["slice"]


def test_no_jump_for_a_slowly_drifting_whirl():
    ds = make_runup(1.0, 20e3, 500.0, 1500.0)
    t, th = _d.time_s(ds), _d.rotor_angle_rad(ds)
    set_motion(ds, "x_m", 1, 10e-6 * np.cos(th) + 3e-6 * np.cos(2 * np.pi * 300.0 * t))
    assert detect_jumps(waterfall(ds, node=1)) == []


def test_persistence_filters_a_short_burst():
    ds = make_runup(1.0, 20e3, 1000.0)
    t, th = _d.time_s(ds), _d.rotor_angle_rad(ds)
    burst = np.where((t >= 0.3) & (t < 0.325), 20e-6 * np.cos(0.2 * th), 0.0)
    set_motion(ds, "x_m", 1, 10e-6 * np.cos(th) + 3e-6 * np.cos(0.4 * th) + burst)
    wf = waterfall(ds, node=1)
    kinds = [j["kind"] for j in detect_jumps(wf)]
    assert kinds == ["down", "up"]
    assert detect_jumps(wf, min_persist_slices=5) == []


C_IN, C_OUT = 15e-6, 40e-6
ONSET_T, ONSET_HZ = 0.6, 1100.0


def _ti_run(*, locked=True, large=True, duration_s=None):
    """Turbine bearing: before ONSET_T inner-film whirl 0.9 x 0.5 (1 + rho) x and outer-film
    whirl 0.9 x 0.5 rho x at moderate eccentricity; after it both films whirl at one frequency
    (280 Hz, a rotor mode) near the wall (or not, per the flags)."""
    ds = make_runup(1.0, 20e3, 500.0, 1500.0, ring_speed_ratio=0.3)
    t, th = _d.time_s(ds), _d.rotor_angle_rad(ds)
    end = 1.0 if duration_s is None else ONSET_T + duration_s
    after = (t >= ONSET_T) & (t < end)
    mode = np.exp(2j * np.pi * 280.0 * t)
    e_in = np.where(after, 0.95 if large else 0.5, 0.5)
    e_out = np.where(after, 0.93 if large else 0.4, 0.4)
    inner = e_in * C_IN * np.where(after, mode, np.exp(1j * 0.585 * th))
    outer = e_out * C_OUT * np.where(after & locked, mode, np.exp(1j * 0.135 * th))
    set_motion(ds, "journal_rel_x_m", "turbine", inner.real)
    set_motion(ds, "journal_rel_y_m", "turbine", inner.imag)
    set_motion(ds, "ring_x_m", "turbine", outer.real)
    set_motion(ds, "ring_y_m", "turbine", outer.imag)
    set_motion(ds, "inner_eccentricity_ratio", "turbine", e_in)
    set_motion(ds, "outer_eccentricity_ratio", "turbine", e_out)
    rotor = 5e-6 * np.exp(1j * th) + np.where(after, 20e-6 * mode, 0.0)
    set_motion(ds, "x_m", 3, rotor.real)
    set_motion(ds, "y_m", 3, rotor.imag)
    return ds


def test_total_instability_detected_on_the_locked_case():
    ds = _ti_run()
    wf = waterfall(ds, node=3, direction="r")
    ti = detect_total_instability(ds, wf)
    assert ti["detected"]
    assert ti["bearing"] == "turbine"
    assert abs(ti["onset_hz"] - ONSET_HZ) <= HOP_HZ + 1.0
    assert ti["locked_frequency_hz"] == pytest.approx(280.0, abs=1.0)
    assert ti["locked_fraction"] == pytest.approx(280.0 / ti["onset_hz"], rel=1e-6)
    assert ti["duration_s"] == pytest.approx(1.0 - ti["onset_time_s"], abs=0.05)
    assert ti["per_bearing"] == {"compressor": None, "turbine": ti["onset_hz"]}
    assert ti["rotor_amplitude_m"] > 5e-6
    ps = ti["per_slice"]
    before = ps["time_s"] < ONSET_T - 0.05
    assert not ps["locked"].sel(bearing="turbine")[before].any()
    assert np.allclose(ps["inner_frequency_hz"].sel(bearing="turbine")[before],
                       0.585 * ps["speed_hz"][before], rtol=0.03)


@pytest.mark.parametrize("case", ["unlocked", "small eccentricity", "too short"])
def test_total_instability_not_detected(case):
    ds = {"unlocked": lambda: _ti_run(locked=False),
          "small eccentricity": lambda: _ti_run(large=False),
          "too short": lambda: _ti_run(duration_s=0.06)}[case]()
    ti = detect_total_instability(ds)
    assert not ti["detected"]
    assert ti["onset_hz"] is None
    ps = ti["per_slice"].sel(bearing="turbine")
    after = ps["time_s"] > ONSET_T + 0.05
    if case == "unlocked":
        assert ps["large_eccentricity"][after].all() and not ps["locked"][after].any()
    if case == "small eccentricity":
        assert ps["locked"][after].all() and not ps["large_eccentricity"][after].any()
    if case == "too short":  # a 0.06 s episode is found with a shorter minimum duration
        assert detect_total_instability(ds, min_duration_s=0.05)["detected"]


def test_event_errors():
    ds = make_runup(0.2, 20e3, 1000.0)
    with pytest.raises(AnalysisInputError, match="detect_jumps needs a waterfall"):
        detect_jumps(ds)
    wf = waterfall(ds, node=1)
    with pytest.raises(AnalysisInputError, match="threshold must be > 0"):
        detect_jumps(wf, threshold=0.0)
    with pytest.raises(AnalysisInputError, match="min_persist_slices must be >= 1"):
        detect_jumps(wf, min_persist_slices=0)
    with pytest.raises(AnalysisInputError, match="detect_total_instability needs the run-up"):
        detect_total_instability(ds.drop_vars("outer_eccentricity_ratio"))
    with pytest.raises(AnalysisInputError, match="eccentricity_threshold must satisfy"):
        detect_total_instability(ds, eccentricity_threshold=1.5)
    with pytest.raises(AnalysisInputError, match="eccentricity_quantile must be in"):
        detect_total_instability(ds, eccentricity_quantile=2.0)
    with pytest.raises(AnalysisInputError, match="unknown bearing 'middle'"):
        detect_total_instability(ds, bearing="middle")
    no_ring = ds.copy(deep=True)
    no_ring["ring_x_m"].values[:] = np.nan
    with pytest.raises(AnalysisInputError, match="needs a floating ring bearing"):
        detect_total_instability(no_ring)
