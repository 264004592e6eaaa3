"""`turbodyn coefficients`: the film stiffness and damping through the CLI, checked against
Friswell et al. (2010) Example 5.5.1 (printed digits) and the closed-form short-bearing
coefficients (docs/film_model.md section 4); CSV and NetCDF outputs read back; every user error exits 2
with a message naming the option and the rule."""
from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest

from turbodyn.cli.main import main
from turbodyn.model.io import save_model
from turbodyn.results_io import load_dataset
from turbodyn.model.components import Film, Material, Model, PlainJournalBearing, PointMass, \
    ShaftSection
from test_film import _closed_form_ab, _within_printed

K_BOOK = [["12.80796", "16.393593"], ["-25.060393", "8.815303"]]  # MN/m, 1500 rpm
C_BOOK = [["232.89693", "-81.924371"], ["-81.924371", "294.911619"]]  # kN s/m
W, CR = 525.0, 1e-4  # load per bearing [N], radial clearance [m]


def _friswell_5_5_1() -> Model:
    """Friswell Example 5.5.1 as a model file can hold it: two identical plain bearings
    (R 50 mm, L 30 mm, C 0.1 mm, mu 0.1 Pa s) at the ends of a symmetric steel shaft with a
    central point mass, shaft + mass = 1050 N, so each bearing carries W = 525 N (statically
    determinate, symmetric). Model files need a density > 0: the book's rotor is massless."""
    steel = Material("steel", 7810.0, 211e9, 81.2e9)
    shaft_kg = 7810.0 * math.pi / 4 * 0.05**2 * 1.0
    film = Film(clearance_m=CR, length_m=0.03, viscosity_pa_s=0.1)
    return Model("friswell_5_5_1", (ShaftSection(1.0, 0.05, 0.0, steel, 2),),
                 point_masses=(PointMass("load", 2, 2 * W / 9.80665 - shaft_kg),),
                 bearings=(PlainJournalBearing("B1", 1, 0.05, film),
                           PlainJournalBearing("B2", 3, 0.05, film)))


@pytest.fixture(scope="module")
def friswell_file(tmp_path_factory):
    return str(save_model(_friswell_5_5_1(), tmp_path_factory.mktemp("m") / "friswell_5_5_1.toml"))


def _run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_friswell_example_5_5_1_through_the_cli(friswell_file, capsys):
    code, out, _ = _run(capsys, "coefficients", friswell_file, "--speed-rpm", "1500", "--json")
    assert code == 0
    d = json.loads(out)
    assert d["speed_rpm"] == 1500.0 and "F = F0 - K dq - C dq'" in d["convention"]
    assert [b["name"] for b in d["bearings"]] == ["B1", "B2"]
    for b in d["bearings"]:
        assert b["type"] == "plain" and b["outer"] is None and b["ring_speed_ratio"] is None
        f = b["inner"]
        assert _within_printed(f["eccentricity_ratio"], "0.266298")
        for i, a in enumerate("xy"):
            for j, c in enumerate("xy"):
                assert _within_printed(f[f"k{a}{c}_n_m"] / 1e6, K_BOOK[i][j])
                assert _within_printed(f[f"c{a}{c}_n_s_m"] / 1e3, C_BOOK[i][j])


def test_sweep_matches_the_closed_form_and_writes_csv_and_netcdf(friswell_file, tmp_path,
                                                                capsys):
    out_dir = tmp_path / "co"
    code, out, _ = _run(capsys, "coefficients", friswell_file, "--speeds-rpm", "1000,1500,2000",
                        "--json", "--out", str(out_dir))
    assert code == 0
    d = json.loads(out)
    assert [s["speed_rpm"] for s in d["speeds"]] == [1000.0, 1500.0, 2000.0]
    for s in d["speeds"]:
        w = s["speed_rpm"] * math.pi / 30
        for b in s["bearings"]:
            f = b["inner"]
            assert f["load_n"] == pytest.approx(W, rel=1e-9)
            a, bb = _closed_form_ab(f["eccentricity_ratio"])
            k = np.array([[f["kxx_n_m"], f["kxy_n_m"]], [f["kyx_n_m"], f["kyy_n_m"]]])
            c = np.array([[f["cxx_n_s_m"], f["cxy_n_s_m"]], [f["cyx_n_s_m"], f["cyy_n_s_m"]]])
            np.testing.assert_allclose(k, W / CR * a, rtol=1e-9, atol=1e-9 * W / CR)
            np.testing.assert_allclose(c, W / (CR * w) * bb, rtol=1e-9,
                                       atol=1e-9 * W / (CR * w))
    # the CSV: one row per speed, bearing and film, full precision; the NetCDF: same numbers
    with open(out_dir / "coefficients.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 3 * 2 * 2
    assert {"speed_rpm", "bearing", "film", "bearing_node", "kxy_n_m", "cyy_n_s_m"} <= set(rows[0])
    r = next(r for r in rows if r["bearing"] == "B2" and r["film"] == "inner"
             and float(r["speed_rpm"]) == pytest.approx(1500.0))
    js = d["speeds"][1]["bearings"][1]["inner"]
    assert float(r["kxy_n_m"]) == js["kxy_n_m"] and float(r["cyx_n_s_m"]) == js["cyx_n_s_m"]
    assert all(r["kxx_n_m"] == "" for r in rows if r["film"] == "outer")  # a plain bearing
    ds = load_dataset(out_dir / "coefficients.nc")
    assert ds.attrs["convention"].startswith("F = F0 - K dq")
    assert float(ds["kxy_n_m"].sel(bearing="B2", film="inner").values[1]) == js["kxy_n_m"]


def test_floating_ring_bearings_give_two_films(capsys):
    code, out, _ = _run(capsys, "coefficients", "seed", "--speed-rpm", "100000", "--json")
    assert code == 0
    d = json.loads(out)
    for b in d["bearings"]:
        assert b["type"] == "floating_ring" and 0.2 < b["ring_speed_ratio"] < 0.5
        for film in ("inner", "outer"):
            f = b[film]
            # short-bearing films: symmetric damping, positive direct damping
            assert f["cxy_n_s_m"] == pytest.approx(f["cyx_n_s_m"], rel=1e-9)
            assert f["cxx_n_s_m"] > 0 and f["cyy_n_s_m"] > 0


@pytest.mark.parametrize("argv,needle", [
    (["seed", "--speed-rpm", "0"], "--speed-rpm: film coefficients need speeds > 0 rpm"),
    (["seed", "--speeds-rpm", "0:1000:3"], "--speeds-rpm: film coefficients need speeds > 0"),
    (["seed", "--speed-rpm", "fast"], "--speed-rpm: expected a number of rpm (got 'fast')"),
    (["friswell_5_9_1", "--speed-rpm", "1000"], "no film bearing"),
])
def test_bad_input_exits_2_naming_the_option(capsys, argv, needle):
    code, _, err = _run(capsys, "coefficients", *argv)
    assert code == 2
    assert needle in err and "Traceback" not in err


def test_one_of_the_speed_options_is_required(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["coefficients", "seed"])
    assert exc.value.code == 2
    assert "--speed-rpm" in capsys.readouterr().err


def test_out_naming_a_file_exits_2_naming_the_path(tmp_path, capsys):
    target = tmp_path / "taken"
    target.write_text("x")
    code, _, err = _run(capsys, "coefficients", "seed", "--speed-rpm", "1e5", "--out", str(target))
    assert code == 2 and str(target) in err and "Traceback" not in err
