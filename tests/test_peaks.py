"""Resonance peaks of the unbalance response with the API 684 verdict (turbodyn.analysis.peaks),
the film-relative response, the `[operating]` model table and `turbodyn unbalance`'s peaks.

Independent references: the closed-form unbalance response of a damped single-DOF rotor (its
half-power points solved by root finding), the API 684 separation-margin rules worked by hand,
the Campbell diagram's critical speed, and the linear system's eigenvalues.
"""
from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from turbodyn.analysis.campbell import campbell, system_stable
from turbodyn.analysis.peaks import (api684_required_margin_pct, film_relative_response,
                                     find_peaks, half_power_amplification,
                                     separation_margin_pct, unbalance_peaks)
from turbodyn.analysis.unbalance import unbalance_response
from turbodyn.analysis.whirl import orbit_ellipse
from turbodyn.cli.main import main
from turbodyn.errors import ModelError
from turbodyn.model.io import dump_model, load_model, loads_model
from turbodyn.units import rpm
from test_cli_linear import seed_linear


def _sdof(r, zeta):
    """Unbalance response of a damped single-DOF rotor, |X| / e against r = Omega / omega_n."""
    return r**2 / np.sqrt((1 - r**2) ** 2 + (2 * zeta * r) ** 2)


@pytest.mark.parametrize("zeta", [0.02, 0.05, 0.1])
def test_half_power_amplification_of_a_single_dof_rotor(zeta):
    r = np.linspace(0.3, 2.0, 4001)
    a = _sdof(r, zeta)
    (i,) = find_peaks(a)
    r_pk = 1 / math.sqrt(1 - 2 * zeta**2)  # the peak of an unbalance-excited response
    assert r[i] == pytest.approx(r_pk, abs=r[1] - r[0])
    af, lo, hi = half_power_amplification(r, a, int(i))
    level = _sdof(r_pk, zeta) / math.sqrt(2)
    r1 = brentq(lambda x: _sdof(x, zeta) - level, 0.3, r_pk)
    r2 = brentq(lambda x: _sdof(x, zeta) - level, r_pk, 2.0)
    assert lo == pytest.approx(r1, rel=1e-5) and hi == pytest.approx(r2, rel=1e-5)
    assert af == pytest.approx(r[i] / (r2 - r1), rel=1e-3)
    assert af == pytest.approx(1 / (2 * zeta), rel=0.05)  # the light-damping estimate Q = 1/2zeta


def test_find_peaks_interior_strict_flat_and_nan():
    assert list(find_peaks([3, 2, 1, 2, 3])) == []  # ends never peak
    assert list(find_peaks([0, 1, 2, 2, 2, 1, 0])) == [3]  # a flat top once, at its middle
    assert list(find_peaks([0, 1, np.nan, 1, 0])) == []
    assert list(find_peaks([0, 2, 1, 3, 1])) == [1, 3]
    # a shallow hump that never falls to the half-power level: no AF
    y = np.array([1.0, 1.2, 1.1, 1.3, 1.0])
    assert half_power_amplification(np.arange(5.0), y, 1)[0] is None


def test_api684_margins_worked_by_hand():
    assert api684_required_margin_pct(5.0, above=False) == pytest.approx(17 * (1 - 1 / 3.5))
    assert api684_required_margin_pct(5.0, above=True) == pytest.approx(10 + 17 * (1 - 1 / 3.5))
    assert api684_required_margin_pct(2.4, above=True) == 0.0  # critically damped
    assert api684_required_margin_pct(None, above=True) is None
    assert separation_margin_pct(8000.0, (10000.0, 20000.0)) == (pytest.approx(20.0), "below")
    assert separation_margin_pct(25000.0, (10000.0, 20000.0)) == (pytest.approx(25.0), "above")
    assert separation_margin_pct(12000.0, (10000.0, 20000.0)) == (pytest.approx(-20.0), "inside")
    assert separation_margin_pct(19000.0, (10000.0, 20000.0)) == (pytest.approx(-5.0), "inside")


def test_peak_of_a_linear_bearing_rotor_is_its_campbell_critical_speed():
    """seed rotor on linear bearings (k 1 MN/m, c 100 N s/m): the unbalance peaks of the
    bearing nodes lie at the forward critical speeds of the Campbell diagram (within the
    small shift of damping: 1 %)."""
    m = seed_linear()
    speeds = rpm(np.linspace(1e3, 60e3, 1200))
    ds = unbalance_response(m, speeds)
    cd = campbell(m, speeds, n_modes=8)
    fwd = [float(s) for s, w in zip(cd["critical_speeds_rpm"].values,
                                   cd["critical_whirl"].values.astype(str)) if w == "forward"]
    assert fwd
    peaks = [p for p in unbalance_peaks(m, ds) if p.get("node") == 2]
    assert peaks
    for p in peaks:
        nearest = min(fwd, key=lambda s: abs(s - p["speed_rpm"]))
        assert p["speed_rpm"] == pytest.approx(nearest, rel=0.01)
        assert p["fraction_of_clearance"] is None  # a node, not a film
        assert p["amplification_factor"] is None or p["amplification_factor"] > 0


def test_film_relative_response_is_journal_minus_ring_over_the_clearance():
    m = load_model("seed")
    ds = unbalance_response(m, rpm(np.linspace(20e3, 200e3, 7)))
    rel = film_relative_response(m, ds)
    b = m.bearing("FRB2")
    d = (ds["response"].sel(node=b.node) - ds["ring_response"].sel(ring="FRB2")
         ).transpose("speed", "direction").values
    smaj = orbit_ellipse(d[:, 0], d[:, 1])[0]
    np.testing.assert_allclose(rel["semi_major_m"].sel(bearing="FRB2", film="inner"), smaj,
                               rtol=1e-12)
    np.testing.assert_allclose(rel["fraction_of_clearance"].sel(bearing="FRB2", film="inner"),
                               smaj / b.inner.clearance_m, rtol=1e-12)
    ring = ds["ring_response"].sel(ring="FRB2").transpose("speed", "direction").values
    np.testing.assert_allclose(rel["fraction_of_clearance"].sel(bearing="FRB2", film="outer"),
                               orbit_ellipse(ring[:, 0], ring[:, 1])[0] / b.outer.clearance_m,
                               rtol=1e-12)
    # a linear response: well inside the clearance at the model's 5 um unbalance offset
    assert float(rel["fraction_of_clearance"].max()) < 1.0


def test_operating_range_in_the_model_file():
    m = load_model("seed")
    assert m.operating_speed_range_rad_s == pytest.approx(tuple(rpm(np.array([2e4, 2e5]))))
    assert load_model("plain_bearing_rotor").operating_speed_range_rad_s is None
    again = loads_model(dump_model(m))
    assert again.operating_speed_range_rad_s == m.operating_speed_range_rad_s
    for bad in ("[1000, 500]", "[1000]", "[-1, 5]", "[0, 1e8]", "\"fast\""):
        with pytest.raises(ModelError, match=r"operating.speed_range_rpm: must be \[min, max\] "
                                             r"in rpm with 0 <= min < max"):
            load_model("seed", overrides=[f"operating.speed_range_rpm={bad}"])


def test_unbalance_json_gives_peaks_verdicts_and_stability(capsys):
    code = main(["unbalance", "seed", "--speeds-rpm", "2000:200000:200", "--json"])
    assert code == 0
    d = json.loads(capsys.readouterr().out)
    assert d["operating_speed_range_rpm"] == [20000.0, 200000.0]
    assert [u["amount_g_mm"] for u in d["unbalances_g_mm"]] == pytest.approx([0.59, 1.63])
    assert "g mm" in d["unbalances"] and "kg m" not in d["unbalances"]
    stable = system_stable(load_model("seed"), rpm(np.array(d["speeds_rpm"])))
    assert d["linear_system_stable"] == stable.tolist()
    assert d["unstable_speeds_rpm"] == pytest.approx(np.array(d["speeds_rpm"])[~stable])
    assert d["note"] and "formal" in d["note"]  # the seed is unstable over most of the sweep
    films = {(f["bearing"], f["film"]) for f in d["films"]}
    assert films == {(b, f) for b in ("FRB1", "FRB2") for f in ("inner", "outer")}
    keys = {"location", "speed_rpm", "amplitude_um", "fraction_of_clearance",
            "amplification_factor", "separation_margin_pct", "required_separation_margin_pct",
            "position", "meets_api684", "linear_system_stable"}
    assert d["peaks"] and all(keys <= set(p) for p in d["peaks"])
    for p in d["peaks"]:
        if p["amplification_factor"] is not None and p["position"] != "inside":
            req = api684_required_margin_pct(p["amplification_factor"],
                                             above=p["position"] == "above")
            assert p["required_separation_margin_pct"] == pytest.approx(req)
        if "film" in p:
            assert 0 < p["fraction_of_clearance"] < 1


def test_balance_grade_sets_the_iso_21940_permissible_unbalance(capsys):
    """G 2.5 mm/s at the seed's top service speed 200 000 rpm: e_per = G / Omega_max =
    0.1194 um (the ISO 21940-11 chart value), U_per = m e_per per disk (0.118 and 0.326 kg)."""
    code = main(["unbalance", "seed", "--speeds-rpm", "20000:200000:20", "--balance-grade",
                 "2.5", "--json"])
    assert code == 0
    d = json.loads(capsys.readouterr().out)
    e_um = 2.5e-3 / (200e3 * math.pi / 30) * 1e6
    assert e_um == pytest.approx(0.1194, abs=1e-4)
    got = {u["disk"]: u["amount_g_mm"] for u in d["unbalances_g_mm"]}
    assert got == pytest.approx({"compressor": 0.118 * e_um, "turbine": 0.326 * e_um})
    assert d["balance_grade_mm_s"] == 2.5
    # the response is linear in the unbalance: 5 um offset / e_per times the model's response
    assert main(["unbalance", "seed", "--speeds-rpm", "20000:200000:20", "--json"]) == 0
    d5 = json.loads(capsys.readouterr().out)
    ratio = np.array(d5["nodes"][1]["semi_major_m"]) / np.array(d["nodes"][1]["semi_major_m"])
    np.testing.assert_allclose(ratio, 5.0 / e_um, rtol=1e-9)


@pytest.mark.parametrize("argv,needle", [
    (["plain_bearing_rotor", "--balance-grade", "2.5"], "--balance-grade: needs the maximum "
                                                         "service speed"),
    (["seed", "--balance-grade", "-1"], "--balance-grade: must be finite and > 0 mm/s"),
    (["seed", "--balance-grade", "fine"], "--balance-grade: expected a number (got 'fine')"),
])
def test_balance_grade_errors(capsys, argv, needle):
    code = main(["unbalance", argv[0], "--speeds-rpm", "20000:30000:3", *argv[1:]])
    err = capsys.readouterr().err
    assert code == 2 and needle in err and "Traceback" not in err
