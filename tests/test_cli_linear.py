"""The linear-analysis commands: modes, campbell, unbalance, static, critical-map.

Results are checked against the printed Friswell values and the API; files written with --out are
read back (provenance, complex round trip); every user error exits with status 2 and a message
that names the option, the value and the rule.
"""
from __future__ import annotations

import json

import numpy as np
import pytest

from turbodyn.analysis.campbell import campbell
from turbodyn.analysis.unbalance import unbalance_response
from turbodyn.cli.main import main
from turbodyn.model.components import (Disk, LinearBearing, Material, Model, ShaftSection,
                                       Unbalance)
from turbodyn.model.io import load_model, save_model
from turbodyn.results_io import load_dataset


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def seed_linear() -> Model:
    """The seed rotor on linear bearings (k = 1e6 N/m, c = 100 N s/m at nodes 2 and 3)."""
    steel = Material("steel", 7860.0, 200e9, 200e9 / 2.6)
    sections = tuple(ShaftSection(L, 0.011, 0.0, steel, 1) for L in (0.033, 0.039, 0.033))
    disks = (Disk("compressor", 1, 0.118, 44e-6, 32.7e-6), Disk("turbine", 4, 0.326, 81e-6, 77e-6))
    bearings = tuple(LinearBearing(f"B{n}", n, 1e6 * np.eye(2), 100.0 * np.eye(2)) for n in (2, 3))
    unb = (Unbalance("compressor", "compressor", 0.118 * 5e-6),
           Unbalance("turbine", "turbine", 0.326 * 5e-6, np.pi / 2))
    return Model("seed_linear", sections, disks=disks, bearings=bearings, unbalances=unb)


def test_modes_json_friswell(capsys):
    code, out, _ = run(capsys, "modes", "friswell_5_9_1", "--speed-rpm", "4000", "--modes", "6",
                       "--json")
    assert code == 0
    doc = json.loads(out)
    assert doc["model"] == "friswell_5_9_1" and doc["speed_rpm"] == pytest.approx(4000.0)
    w = np.array([m["frequency_hz"] for m in doc["modes"]]) * 2 * np.pi
    np.testing.assert_allclose(w[:5], [85.39, 87.80, 251.78, 294.71, 600.18], atol=0.005)
    assert [m["whirl"] for m in doc["modes"][:2]] == ["backward", "forward"]
    assert set(doc["modes"][0]) == {"mode", "frequency_hz", "natural_frequency_hz",
                                    "log_decrement", "damping_ratio", "whirl", "stable",
                                    "mesh_converged", "mesh_change"}
    # Friswell's 6-element mesh resolves the five modes compared above
    assert all(m["mesh_converged"] for m in doc["modes"][:5])
    code, out, _ = run(capsys, "modes", "friswell_5_9_1", "--speed-rpm", "4000")
    assert code == 0 and "85.39" not in out and "13.5902" in out  # table in Hz


def test_campbell_out_files_and_provenance(capsys, tmp_path):
    code, out, _ = run(capsys, "campbell", "friswell_5_9_1", "--speeds-rpm", "0:4000:21",
                       "--modes", "4", "--harmonics", "1,2", "--json", "--out", str(tmp_path))
    assert code == 0
    doc = json.loads(out)
    assert doc["instability_onset_rpm"] is None
    np.testing.assert_allclose(sorted(c["speed_rpm"] for c in doc["critical_speeds"]
                                      if c["harmonic"] == 1),
                               [825.1338, 829.8745, 2487.7588, 2756.0876], rtol=1e-6)
    assert doc["critical_speeds_rpm"] == sorted(doc["critical_speeds_rpm"])
    # listed apart: gyroscopic stiffening lifts the forward branch, so on this isotropic rotor
    # each backward crossing of 1X lies below its forward critical speed
    fwd = [c["speed_rpm"] for c in doc["forward_critical_speeds"] if c["harmonic"] == 1]
    back = [c["speed_rpm"] for c in doc["backward_crossings"] if c["harmonic"] == 1]
    np.testing.assert_allclose(sorted(fwd), [829.8745, 2756.0876], rtol=1e-6)
    np.testing.assert_allclose(sorted(back), [825.1338, 2487.7588], rtol=1e-6)
    assert all(c["whirl"] == "backward" for c in doc["backward_crossings"])
    for name in ("campbell.csv", "campbell_critical.csv", "campbell_speed.csv", "campbell.nc"):
        assert (tmp_path / name).is_file(), name
    header = (tmp_path / "campbell.csv").read_text().splitlines()[0].split(",")
    assert header[:5] == ["speed_rad_s", "mode", "speed_rpm", "frequency_hz",
                          "natural_frequency_hz"]
    assert "log_decrement" in header and "whirl" in header
    ds = load_dataset(tmp_path / "campbell.nc")
    for key in ("turbodyn_version", "created_utc", "model_toml", "model_sha256",
                "analysis_settings"):
        assert ds.attrs[key], key
    assert 'name = "friswell_5_9_1"' in ds.attrs["model_toml"]
    assert json.loads(ds.attrs["analysis_settings"])["harmonics"] == [1.0, 2.0]
    ref = campbell(load_model("friswell_5_9_1"), np.linspace(0, 4000, 21) * np.pi / 30, 4, (1, 2))
    np.testing.assert_allclose(ds["frequency_hz"], ref["frequency_hz"], rtol=1e-12)
    assert ds["stable"].dtype == bool and ds["whirl"].dtype.kind == "U"
    np.testing.assert_array_equal(ds["whirl"].values, ref["whirl"].values)


def test_unbalance_from_a_model_file_complex_round_trip(capsys, tmp_path):
    model = seed_linear()
    path = save_model(model, tmp_path / "seed_linear.toml")
    code, out, _ = run(capsys, "unbalance", str(path), "--speeds-rpm", "0:150000:31", "--json",
                       "--out", str(tmp_path / "out"))
    assert code == 0
    doc = json.loads(out)
    assert [n["node"] for n in doc["nodes"]] == [1, 2, 3, 4]
    ds = load_dataset(tmp_path / "out" / "unbalance.nc")
    ref = unbalance_response(load_model(path), np.linspace(0, 150000, 31) * np.pi / 30)
    assert ds["response"].dtype == complex
    np.testing.assert_allclose(ds["response"].values, ref["response"].values, rtol=1e-12,
                               atol=1e-20)
    table = (tmp_path / "out" / "unbalance.csv").read_text().splitlines()
    assert table[0].startswith("speed_rad_s,node,direction,speed_rpm,z_m,response_real_m,"
                               "response_imag_m,amplitude_m,phase_deg")
    assert len(table) == 1 + 31 * 4 * 2


def test_static_and_critical_map(capsys):
    code, out, _ = run(capsys, "static", "friswell_5_9_1", "--json")
    assert code == 0
    doc = json.loads(out)
    assert doc["method"].startswith("linear bearings")
    assert len(doc["nodes"]) == 7 and len(doc["bearings"]) == 2
    code, out, _ = run(capsys, "critical-map", "friswell_5_9_1", "--stiffness-n-m", "1e6",
                       "--modes", "2", "--json")
    assert code == 0
    doc = json.loads(out)
    np.testing.assert_allclose(doc["forward_critical_speeds_rpm"][0], [829.8745, 2756.0876],
                               rtol=1e-6)
    np.testing.assert_allclose(doc["backward_critical_speeds_rpm"][0], [825.1338, 2487.7588],
                               rtol=1e-6)


ERRORS = [
    (["campbell", "friswell_5_9_1", "--speeds-rpm", "abc"],
     "error: --speeds-rpm: expected START:STOP:COUNT or a comma-separated list of speeds in rpm "
     "(got 'abc')"),
    (["campbell", "friswell_5_9_1", "--speeds-rpm=-100:1000:5"],
     "error: --speeds-rpm: speeds must be finite and >= 0 rpm (got '-100:1000:5')"),
    (["campbell", "friswell_5_9_1", "--speeds-rpm", "0:1000:0"],
     "error: --speeds-rpm: COUNT must be >= 1 (got 0)"),
    (["campbell", "friswell_5_9_1", "--speeds-rpm", "1000:0:5"],
     "error: --speeds-rpm: speeds must be strictly increasing for mode tracking "
     "(got 1000 then 750)"),
    (["campbell", "friswell_5_9_1", "--speeds-rpm", "0:1000:5", "--harmonics", "1,x"],
     "error: --harmonics: expected positive numbers separated by commas (got '1,x')"),
    (["campbell", "friswell_5_9_1", "--speeds-rpm", "0:1000:5", "--modes", "0"],
     "error: --modes: expected an integer >= 1 (got '0')"),
    (["modes", "friswell_5_9_1", "--speed-rpm", "-5"],
     "error: --speed-rpm: speeds must be finite and >= 0 rpm (got '-5')"),
    (["modes", "friswell_5_9_1", "--speed-rpm", "1,2"],
     "error: --speed-rpm: expected one speed in rpm (got '1,2')"),
    (["modes", "seed", "--speed-rpm", "0"],
     "error: --speed-rpm: must be > 0 rpm: the film bearings FRB1, FRB2 of model 'seed' carry "
     "no static load at standstill (got '0')"),
    (["unbalance", "friswell_5_9_1", "--speeds-rpm", "0:1000:5"],
     "error: unbalances: model 'friswell_5_9_1' has no unbalance and none was given"),
    (["unbalance", "friswell_5_9_1", "--speeds-rpm", "nan"],
     "error: --speeds-rpm: speeds must be finite and >= 0 rpm (got 'nan')"),
    (["static", "seed"],
     "error: --speed-rpm: must be > 0 rpm: the film bearings FRB1, FRB2 of model 'seed' carry "
     "no static load at standstill (got '0')"),
    (["campbell", "seed", "--speeds-rpm", "0:1000:5"],
     "error: --speeds-rpm: must be > 0 rpm: the film bearings FRB1, FRB2 of model 'seed' carry "
     "no static load at standstill (got '0:1000:5')"),
    (["critical-map", "friswell_5_9_1", "--stiffness-n-m", "0:1e6:3"],
     "error: --stiffness-n-m: expected START:STOP:COUNT (> 0, log-spaced) or a comma-separated "
     "list of stiffnesses in N/m (got '0:1e6:3')"),
    (["critical-map", "friswell_5_9_1", "--stiffness-n-m", "1e6,-1"],
     "error: --stiffness-n-m: stiffnesses must be finite and > 0 N/m (got '1e6,-1')"),
]


@pytest.mark.parametrize("argv,message", ERRORS, ids=[" ".join(a[:1] + a[2:]) for a, _ in ERRORS])
def test_user_errors_exit_2_with_message(capsys, argv, message):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert err.strip() == message
    assert out == ""


@pytest.mark.parametrize("command", [["modes"], ["campbell", "--speeds-rpm", "0:10:2"],
                                     ["unbalance", "--speeds-rpm", "0:10:2"], ["static"],
                                     ["critical-map"]])
def test_unknown_model_file(capsys, command):
    code, _, err = run(capsys, command[0], "no_such_model.toml", *command[1:])
    assert code == 2
    assert "no_such_model.toml: no such model file, and not a built-in model" in err


def test_netcdf_round_trip_is_identical(tmp_path):
    """Complex shapes, booleans, strings, an empty dimension and int coordinates all survive."""
    from turbodyn.analysis.modal import modes
    from turbodyn.results_io import save_dataset
    import xarray as xr

    model = load_model("friswell_5_9_5")
    ds = modes(model, 2000 * np.pi / 30, n_modes=4)
    back = load_dataset(save_dataset(ds, tmp_path / "m.nc", model=model))
    xr.testing.assert_identical(back.drop_attrs(), ds.drop_attrs())
    assert back.attrs["model_toml"] == model.source_text
    for key, value in ds.attrs.items():
        assert back.attrs[key] == value
