"""Streaming of run-up samples to NetCDF and interrupted runs."""
from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from turbodyn.model.io import load_model
from turbodyn.transient import LinearProfile, run_up
from turbodyn.units import hz

PROFILE = LinearProfile(hz(1000.0), hz(3000.0), 0.5)
KW = dict(unbalance_offset_m=5e-6, sample_rate_hz=20e3, chunk_s=1e-3, chunk_wall_s=None)


@pytest.fixture(scope="module")
def seed():
    return load_model("seed")


def test_keyboard_interrupt_in_progress_leaves_a_valid_file(seed, tmp_path):
    calls = []

    def progress(info):
        calls.append(info["t_s"])
        if len(calls) == 3:
            raise KeyboardInterrupt

    path = tmp_path / "ru.nc"
    res = run_up(seed, PROFILE, duration_s=0.05, progress=progress, out_path=path,
                 keep_in_memory=False, **KW)
    assert res.status == "interrupted" and "interrupted" in res.message
    t_stop = calls[-1]
    with xr.open_dataset(path, engine="scipy") as ds:
        assert ds.attrs["status"] == "interrupted"
        assert ds.attrs["stats_n_accepted"] == res.stats["n_accepted"] > 0
        t = ds.time_s.values
        # every sample up to the interruption (3 chunks of 1 ms, ending on a step), none after
        assert t.size == int(np.floor(t_stop * 20e3 + 1e-9)) + 1
        assert t[0] == 0.0 and t[-1] <= t_stop < t[-1] + 1 / 20e3
        assert np.all(np.isfinite(ds.x_m.values)) and ds.x_m.shape == (t.size, seed.n_nodes)
        assert list(ds.bearing.values) == ["FRB1", "FRB2"]
        part = ds.load()
    # the same samples as an uninterrupted run (results do not depend on the chunking)
    full = run_up(seed, PROFILE, duration_s=0.05, **(KW | {"chunk_s": 4e-3})).dataset
    for v in ("x_m", "y_m", "ring_x_m", "ring_speed_ratio", "outer_eccentricity_ratio"):
        np.testing.assert_allclose(part[v].values, full[v].values[:t.size], rtol=1e-12,
                                   atol=1e-12 * np.nanmax(np.abs(full[v].values)))


def test_streamed_file_equals_the_in_memory_dataset(seed, tmp_path):
    path = tmp_path / "ev.nc"
    res = run_up(seed, PROFILE, duration_s=0.01, eccentricity_limit=0.5, store_state=True,
                 out_path=path, **KW)
    assert res.status == "event" and res.path == path
    mem = res.dataset
    with xr.open_dataset(path, engine="scipy") as ds:
        assert ds.attrs["status"] == "event" and ds.attrs["event_film"] == mem.attrs["event_film"]
        assert ds.attrs["message"] == res.message
        assert "model_sha256" in ds.attrs and ds.attrs["model_toml"]
        assert set(ds.variables) == set(mem.variables)
        assert set(ds.coords) == set(mem.coords)
        for v in mem.variables:
            a, b = mem[v].values, ds[v].values
            assert a.shape == b.shape, v
            if a.dtype.kind not in "OUS":
                np.testing.assert_array_equal(a, b)
        assert ds.time_s.values[-1] == pytest.approx(mem.attrs["event_time_s"])


def test_flat_memory_mode_keeps_no_samples(seed, tmp_path):
    res = run_up(seed, PROFILE, duration_s=0.004, out_path=tmp_path / "a.nc",
                 keep_in_memory=False, **KW)
    assert res.status == "completed" and res.dataset.sizes["time"] == 81
    assert res.dataset.attrs["status"] == "completed"
    res.dataset.close()
