"""`turbodyn equilibrium`: JSON keys and types, agreement with the API, physical sense
(eccentricities in (0, 1), ring speed ratio in (0, 1) and at the Petroff value when the films are
lightly loaded), the text table, plain bearings, and the error paths (exit 2 and 3)."""
from __future__ import annotations

import json
import math

import numpy as np

import pytest

from turbodyn.bearings.equilibrium import static_equilibrium
from turbodyn.bearings.ring import petroff_ring_speed_ratio
from turbodyn.cli.main import main
from turbodyn.fe.assemble import rotor_mass_properties
from turbodyn.model.io import load_model, read_builtin_text

FILM_KEYS = {"eccentricity_ratio", "attitude_angle_deg", "min_film_thickness_um"}


def _json(capsys, *args) -> dict:
    assert main(["equilibrium", *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


@pytest.fixture(scope="module")
def plain_model_file(tmp_path_factory):
    """The seed rotor on two plain journal bearings (the FRB inner films, fixed to the housing)."""
    text = read_builtin_text("seed")
    head, rest = text.split("# Full-floating ring bearings", 1)
    tail = rest[rest.index("# Unbalance"):]
    plain = "".join(f"""
[bearings.{name}]
type = "plain"
node = {node}
journal_radius_mm = 5.5

[bearings.{name}.film]
clearance_um = 34.0
length_mm = 6.5
viscosity_pa_s = 6.4e-3
""" for name, node in (("PJB1", 2), ("PJB2", 3)))
    path = tmp_path_factory.mktemp("models") / "seed_plain.toml"
    path.write_text(head + plain + "\n" + tail, encoding="utf-8")
    return path


def test_json_keys_and_types(capsys):
    d = _json(capsys, "seed", "--speed-rpm", "100000")
    assert d["model"] == "seed"
    assert d["speed_rpm"] == 100000.0
    assert [b["name"] for b in d["bearings"]] == ["FRB1", "FRB2"]
    for b in d["bearings"]:
        assert {"name", "node", "ring_speed_ratio", "power_loss_w", "load_n", "inner",
                "outer"} <= set(b)
        assert isinstance(b["node"], int)
        for k in ("ring_speed_ratio", "power_loss_w", "load_n"):
            assert isinstance(b[k], float) and math.isfinite(b[k])
        for film in ("inner", "outer"):
            assert FILM_KEYS <= set(b[film])
            assert all(isinstance(b[film][k], float) for k in FILM_KEYS)
    assert [b["node"] for b in d["bearings"]] == [2, 3]


def test_json_matches_api(capsys):
    d = _json(capsys, "seed", "--speed-rpm", "60000",
              "--set", "bearings.FRB2.inner.viscosity_pa_s=4.9e-3")
    model = load_model("seed", overrides=["bearings.FRB2.inner.viscosity_pa_s=4.9e-3"])
    eq = static_equilibrium(model, 60000 * math.pi / 30)
    for b in d["bearings"]:
        st = eq[b["name"]]
        assert b["ring_speed_ratio"] == pytest.approx(st.ring_speed_ratio, rel=1e-9)
        assert b["power_loss_w"] == pytest.approx(st.power_loss_w, rel=1e-9)
        assert b["load_n"] == pytest.approx(st.load_n, rel=1e-9)
        for film in ("inner", "outer"):
            fs = getattr(st, film)
            assert b[film]["eccentricity_ratio"] == pytest.approx(fs.eccentricity_ratio, rel=1e-9)
            assert b[film]["attitude_angle_deg"] == pytest.approx(fs.attitude_angle_deg, rel=1e-9)
            assert b[film]["min_film_thickness_um"] == pytest.approx(
                fs.min_film_thickness_m * 1e6, rel=1e-9)


@pytest.mark.parametrize("rpm", ["20000", "100000", "200000"])
def test_physically_sensible(capsys, rpm):
    d = _json(capsys, "seed", "--speed-rpm", rpm)
    model = load_model("seed")
    for b in d["bearings"]:
        assert 0.0 < b["ring_speed_ratio"] < 1.0
        assert b["power_loss_w"] > 0.0
        for film, c_um in (("inner", 34.0), ("outer", 74.0)):
            f = b[film]
            assert 0.0 < f["eccentricity_ratio"] < 1.0
            assert 0.0 < f["attitude_angle_deg"] <= 90.0
            # h_min = C (1 - eps)
            assert f["min_film_thickness_um"] == pytest.approx(
                c_um * (1.0 - f["eccentricity_ratio"]), rel=1e-9)
    # statics: the two bearing forces on the journals carry the rotor's weight; FRB1 pulls
    # down (the turbine overhang outweighs the compressor), so |F2| - |F1| = m g
    weight = rotor_mass_properties(model)["mass_kg"] * 9.80665
    f1, f2 = (b["load_n"] for b in d["bearings"])
    assert f2 - f1 == pytest.approx(weight, rel=1e-6)
    # FRB1 carries almost no load (the compressor overhang nearly balances the turbine):
    # its films are nearly concentric and the ring turns at the Petroff ratio (0.338)
    frb1 = d["bearings"][0]
    assert frb1["inner"]["eccentricity_ratio"] < 0.05
    petroff = petroff_ring_speed_ratio(model.bearing("FRB1"))
    assert petroff == pytest.approx(0.338, abs=5e-4)
    assert frb1["ring_speed_ratio"] == pytest.approx(petroff, rel=1e-2)


def test_loaded_ring_turns_slower_than_petroff(capsys):
    """The more loaded FRB2 films are eccentric; the ring speed drops below the Petroff value,
    and more so at low speed where the eccentricity is largest."""
    lo = _json(capsys, "seed", "--speed-rpm", "20000")["bearings"][1]
    hi = _json(capsys, "seed", "--speed-rpm", "200000")["bearings"][1]
    assert lo["inner"]["eccentricity_ratio"] > hi["inner"]["eccentricity_ratio"]
    assert lo["ring_speed_ratio"] < hi["ring_speed_ratio"] < 0.338


def test_plain_bearings(capsys, plain_model_file):
    d = _json(capsys, str(plain_model_file), "--speed-rpm", "50000")
    assert [b["name"] for b in d["bearings"]] == ["PJB1", "PJB2"]
    for b in d["bearings"]:
        assert b["outer"] is None
        assert b["ring_speed_ratio"] is None
        assert 0.0 < b["inner"]["eccentricity_ratio"] < 1.0


def test_text_table(capsys):
    assert main(["equilibrium", "seed", "--speed-rpm", "100000"]) == 0
    out = capsys.readouterr().out
    assert "static equilibrium of model seed at 100000 rpm" in out
    for word in ("FRB1", "FRB2", "inner", "outer", "eccentricity", "h_min [um]"):
        assert word in out


def test_zero_speed_is_analysis_failure(capsys):
    assert main(["equilibrium", "seed", "--speed-rpm", "0"]) == 3
    err = capsys.readouterr().err
    assert "no hydrodynamic static equilibrium at 0 rpm" in err
    assert "'FRB1'" in err and "inner film" in err
    assert "Traceback" not in err


@pytest.mark.parametrize("bad", ["-100", "fast", "nan"])
def test_bad_speed_is_input_error(capsys, bad):
    assert main(["equilibrium", "seed", "--speed-rpm", bad]) == 2
    err = capsys.readouterr().err
    assert "--speed-rpm" in err and repr(bad) in err


def test_invalid_override_is_input_error(capsys):
    assert main(["equilibrium", "seed", "--speed-rpm", "1000",
                 "--set", "bearings.FRB1.inner.viscosity_pa_s=-1"]) == 2
    assert "bearings.FRB1.inner.viscosity_pa_s" in capsys.readouterr().err


def test_signed_loads_match_hand_statics(capsys):
    """load_vector_n = minus the bearing's force on the journal; by moments about the bearings
    (statically determinate), the overhung turbine lifts the compressor end: FRB1 is pulled up."""
    from turbodyn.cli.main import main
    from turbodyn.model.io import load_model

    m = load_model("seed")
    z = m.node_positions_m
    g = m.gravity.acceleration_m_s2
    shaft = 7860.0 * np.pi / 4 * 0.011**2 * z[-1]
    masses = [(0.118, z[0]), (0.326, z[3]), (shaft, z[-1] / 2)]
    r2 = sum(mm * g * (zz - z[1]) for mm, zz in masses) / (z[2] - z[1])  # support force up
    r1 = sum(mm * g for mm, _ in masses) - r2
    assert main(["equilibrium", "seed", "--speed-rpm", "100000", "--json"]) == 0
    d = {b["name"]: b for b in json.loads(capsys.readouterr().out)["bearings"]}
    for name, r in (("FRB1", r1), ("FRB2", r2)):
        lx, ly = d[name]["load_vector_n"]
        assert ly == pytest.approx(-r, rel=1e-9) and abs(lx) < 1e-9 * abs(r)
        assert d[name]["load_n"] == pytest.approx(abs(r), rel=1e-9)
    assert d["FRB1"]["load_direction"] == "up" and d["FRB2"]["load_direction"] == "down"
    assert main(["equilibrium", "seed", "--speed-rpm", "100000"]) == 0
    assert "pulled up: the journal presses on the top of FRB1" in capsys.readouterr().out
