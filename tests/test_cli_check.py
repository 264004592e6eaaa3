"""`turbodyn check`: summary text and JSON, and invalid models -> exit status 2, no traceback."""
from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from turbodyn.cli.main import main

BAD_TOML = """
[model]
name = "bad"

[materials.steel]
density_kg_m3 = 7800.0
youngs_modulus_gpa = 200.0
poisson_ratio = 0.3

[[shaft.sections]]
length_mm = 50.0
outer_diameter_mm = 5.0
inner_diameter_mm = 6.0
material = "steel"

[disks.d]
node = 3
mass_kg = -1.0
polar_inertia_kg_m2 = 0.0
transverse_inertia_kg_m2 = 0.0
"""


def test_check_seed_text(capsys):
    assert main(["check", "seed"]) == 0
    out = capsys.readouterr().out
    assert "mesh: 4 nodes, 3 elements; node positions [mm]: 0, 33, 72, 105" in out
    assert "compressor: node 1, mass 0.118 kg, Ip 4.4e-05 kg m^2, It 3.27e-05 kg m^2" in out
    assert ("FRB1: floating_ring (full_floating), node 2, journal radius 5.5 mm, ring radii "
            "5.534 / 8 mm, ring mass 7.2 g, ring polar inertia 3.407e-07 kg m^2 "
            "(geometric default)") in out
    assert "inner film: C 34 um, L 6.5 mm, mu 6.4 mPa s" in out
    assert "compressor: disk compressor (node 1), 0.59 g mm at 0 deg" in out
    assert "gravity: 9.80665 m/s^2 along (0, -1)" in out


def test_check_seed_json(capsys):
    assert main(["check", "seed", "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["n_nodes"] == 4 and s["n_elements"] == 3
    assert s["node_positions_mm"] == pytest.approx([0, 33, 72, 105], abs=1e-12)
    shaft = 7860 * math.pi / 4 * 0.011**2 * 0.105  # solid steel shaft, 105 mm
    assert s["total_mass_kg"] == pytest.approx(shaft + 0.118 + 0.326, rel=1e-12)
    ip_shaft = 7860 * math.pi / 32 * 0.011**4 * 0.105
    assert s["polar_inertia_kg_m2"] == pytest.approx(ip_shaft + 44e-6 + 81e-6, rel=1e-12)
    z = (shaft * 52.5 + 0.326 * 105) / (shaft + 0.444)
    assert s["centre_of_mass_mm"] == pytest.approx(z, rel=1e-12)
    assert [d["name"] for d in s["disks"]] == ["compressor", "turbine"]
    frb = s["bearings"][0]
    assert frb["name"] == "FRB1" and frb["type"] == "floating_ring" and frb["node"] == 2
    assert frb["ring_polar_inertia_kg_m2"] == pytest.approx(3.41e-7, rel=5e-3)
    assert frb["ring_polar_inertia_is_geometric"] is True
    assert frb["inner"]["clearance_um"] == pytest.approx(34.0)
    assert s["unbalances"][1]["magnitude_g_mm"] == pytest.approx(0.326 * 5, rel=1e-12)
    assert s["gravity"]["enabled"] is True and s["gravity"]["vector_m_s2"] == [0.0, -9.80665]


def test_check_with_overrides(capsys):
    assert main(["check", "seed", "--json",
                 "--set", "bearings.FRB1.ring_polar_inertia_kg_m2=3.3641e-7",
                 "--set", "gravity.enabled=false"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["bearings"][0]["ring_polar_inertia_is_geometric"] is False
    assert s["bearings"][0]["ring_polar_inertia_kg_m2"] == 3.3641e-7
    assert s["bearings"][1]["ring_polar_inertia_is_geometric"] is True
    assert s["gravity"]["enabled"] is False
    assert main(["check", "seed", "--set", "bearings.FRB1.ring_polar_inertia_kg_m2=3.3641e-7"]) == 0
    out = capsys.readouterr().out
    assert "3.364e-07 kg m^2 (set in the model; geometric value 3.407e-07)" in out


def test_check_friswell_linear_bearings(capsys):
    assert main(["check", "friswell_5_9_5"]) == 0
    out = capsys.readouterr().out
    assert ("left: linear, node 1, K [N/m] = [[1e+06, 0], [0, 1e+06]], C [N s/m] = [[3000, 0], "
            "[0, 3000]]") in out
    assert "disk1: node 3, mass 32.59 kg" in out and "gravity: disabled" in out


def test_check_tabulated_bearing(tmp_path, capsys):
    f = tmp_path / "tab.toml"
    text = (BAD_TOML.replace("inner_diameter_mm = 6.0", "inner_diameter_mm = 0.0")
            .replace("node = 3", "node = 2").replace("mass_kg = -1.0", "mass_kg = 1.0"))
    text += ('\n[bearings.b]\ntype = "linear"\nnode = 1\nspeeds_rpm = [0.0, 1000.0, 2000.0]\n'
             "kxx_n_m = [1e6, 2e6, 3e6]\nkyy_n_m = 1e6\ncxx_n_s_m = 10.0\ncyy_n_s_m = 10.0\n")
    f.write_text(text)
    assert main(["check", str(f), "--json"]) == 0
    b = json.loads(capsys.readouterr().out)["bearings"][0]
    assert b["tabulated"] is True and b["speeds_rpm"] == pytest.approx([0, 1000, 2000])
    assert [k[0][0] for k in b["stiffness_n_m"]] == [1e6, 2e6, 3e6]
    assert main(["check", str(f)]) == 0
    assert "b: linear, node 1, coefficients tabulated at 3 speeds 0..2000 rpm" in \
        capsys.readouterr().out


def test_check_invalid_model_exit_2(tmp_path, capsys):
    f = tmp_path / "bad.toml"
    f.write_text(BAD_TOML)
    assert main(["check", str(f)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"invalid model {f}: 2 problem(s)")
    assert "  - shaft.sections[0].inner_diameter_mm: must be smaller than outer_diameter_mm " \
           "(got 6 >= 5)" in err
    assert "  - disks.d.mass_kg: must be >= 0 kg and <= 1e9 kg (got -1)" in err
    # while the mesh is invalid, node 3 of the 2-node shaft is not checked; fix the bore and it is
    assert main(["check", str(f), "--set", "shaft.sections[0].inner_diameter_mm=0"]) == 2
    assert "disks.d.node: must be a node in 1..2 (got 3)" in capsys.readouterr().err


def test_check_bad_override_and_missing_file(capsys):
    assert main(["check", "seed", "--set", "bearings.FRB9.inner.viscosity_pa_s=4.9e-3"]) == 2
    err = capsys.readouterr().err
    assert '--set bearings.FRB9.inner.viscosity_pa_s: bearings has no entry "FRB9" (valid keys: ' \
           'FRB1, FRB2)' in err
    assert main(["check", "no_such_model.toml"]) == 2
    assert "no_such_model.toml: no such model file, and not a built-in model" in \
        capsys.readouterr().err


def test_check_subprocess_invalid_model(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text(BAD_TOML)
    exe = Path(sys.executable).with_name("turbodyn")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "turbodyn.cli.main"]
    r = subprocess.run(cmd + ["check", str(f)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    assert "shaft.sections[0].inner_diameter_mm: must be smaller than outer_diameter_mm " \
           "(got 6 >= 5)" in r.stderr
    assert "Traceback" not in r.stderr and r.stdout == ""
