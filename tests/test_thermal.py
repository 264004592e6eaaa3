"""The oil viscosity law, the built-in grades, and the lumped thermal model of the films
(issue 11; docs/thermal.md).

Checks: Walther (ASTM D341) through its two points and against an independent worked value;
the grades against the SAE J300 bands and their data sheets' viscosity index (ASTM D2270,
itself checked against the standard's worked examples); the Cross law at its HTHS anchor; the
energy balance of every film closing at every speed; the limits (walls at one temperature with
very large conductances: the films at that temperature and the isothermal result; zero
expansion: the cold clearances; vanishing shear: the supply temperature, the rise growing as
the power loss, speed squared); a closed-form check of the concentric (gravity-free) state;
the trends (ring speed ratio falling with speed, inner film hotter than outer; a hotter
supply: its two opposing causes, viscosity and thermal growth, each checked by its
mechanism); the reader's rules (the run-ups: tests/test_thermal_runup.py).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from turbodyn.bearings import equilibrium as eqm
from turbodyn.bearings.equilibrium import equilibrium_sweep, hot_model, static_equilibrium
from turbodyn.bearings.linearize import bearing_coefficients, coefficient_arrays
from turbodyn.errors import EquilibriumError, ModelError
from turbodyn.model import oils
from turbodyn.model.components import Gravity, Thermal
from turbodyn.model.io import dump_model, load_model, loads_model
from turbodyn.units import rpm

SPEEDS = rpm(np.array([1000.0, 20000.0, 60000.0, 100000.0, 150000.0, 200000.0]))


@pytest.fixture(scope="module")
def thermal_seed():
    return load_model("seed_thermal")


@pytest.fixture(scope="module")
def sweep(thermal_seed):
    return equilibrium_sweep(thermal_seed, SPEEDS)


# ---- oil -----------------------------------------------------------------------------------
@pytest.mark.parametrize("grade", sorted(oils.GRADES))
def test_walther_reproduces_its_two_points(grade):
    g = oils.GRADES[grade]
    a, b = oils.walther_constants(g.kinematic_viscosity_40c_mm2_s,
                                  g.kinematic_viscosity_100c_mm2_s)
    assert oils.kinematic_viscosity_mm2_s(40.0, a, b) == pytest.approx(
        g.kinematic_viscosity_40c_mm2_s, rel=1e-12)
    assert oils.kinematic_viscosity_mm2_s(100.0, a, b) == pytest.approx(
        g.kinematic_viscosity_100c_mm2_s, rel=1e-12)


def test_walther_third_point_worked_value():
    """An oil of 32 / 5.4 mm^2/s at 40 / 100 C has 8.53 mm^2/s at 80 C (the worked ASTM D341
    check of docs/PHYSICS_NOTES, to its three digits); computed here by hand on the law's
    straight line in (log10 T, log10 log10 (nu + 0.7))."""
    a, b = oils.walther_constants(32.0, 5.4)
    nu80 = oils.kinematic_viscosity_mm2_s(80.0, a, b)
    assert nu80 == pytest.approx(8.53, abs=0.005)
    x = [math.log10(t + 273.15) for t in (40.0, 100.0, 80.0)]
    y = [math.log10(math.log10(v + 0.7)) for v in (32.0, 5.4)]
    y80 = y[0] + (y[1] - y[0]) * (x[2] - x[0]) / (x[1] - x[0])
    assert nu80 == pytest.approx(10 ** 10 ** y80 - 0.7, rel=1e-10)
    # the notes' constants use T = C + 273 (A = 9.5259, B = 3.7449); with 273.15 they are
    # A = 9.5308, B = 3.7466, the same line in (log T) to within 0.05 % of nu at 80 C
    assert (a, b) == pytest.approx((9.5308, 3.7466), abs=2e-4)


# Essotherm 650 (an Esso heat-transfer oil) as tabulated in the Modelica Standard Library,
# Modelica.Media.Incompressible.Examples.Essotherm650 (tableDensity [kg/m^3] and
# tableViscosity against t [C]); the viscosity column is a dynamic viscosity in mPa s (424 at
# 40 C; read as Pa s it would be a paste, and in the library's other medium of that package,
# Glycol47, the column is in Pa s)
ESSOTHERM_650 = {  # t [C]: (density [kg/m^3], dynamic viscosity [mPa s])
    0.0: (909.0, 14370.0), 20.0: (897.0, 1917.0), 40.0: (884.0, 424.0), 60.0: (871.0, 134.0),
    80.0: (859.0, 54.5), 100.0: (846.0, 26.64), 150.0: (813.0, 7.47)}


def test_walther_reproduces_a_named_oil_at_five_more_temperatures():
    """Walther through the oil's two kinematic viscosities at 40 and 100 C (nu = eta / rho from
    the table) predicts its tabulated viscosity at 0, 20, 60, 80 and 150 C within 1 %: the
    table gives 3 to 4 digits (rounding <= 0.2 %), the law is a two-parameter fit over a
    factor of 1700 in viscosity; misreading the column as kinematic misses by up to 12 %."""
    nu = {t: eta / rho * 1e3 for t, (rho, eta) in ESSOTHERM_650.items()}  # mm^2/s
    a, b = oils.walther_constants(nu[40.0], nu[100.0])
    assert oils.kinematic_viscosity_mm2_s(40.0, a, b) == pytest.approx(nu[40.0], rel=1e-12)
    assert oils.kinematic_viscosity_mm2_s(100.0, a, b) == pytest.approx(nu[100.0], rel=1e-12)
    for t in (0.0, 20.0, 60.0, 80.0, 150.0):
        assert oils.kinematic_viscosity_mm2_s(t, a, b) == pytest.approx(nu[t], rel=0.01), t
    wrong = oils.walther_constants(ESSOTHERM_650[40.0][1], ESSOTHERM_650[100.0][1])
    assert abs(oils.kinematic_viscosity_mm2_s(0.0, *wrong) / ESSOTHERM_650[0.0][1] - 1) > 0.05


SAE_J300_100C = {"20": (6.9, 9.3), "30": (9.3, 12.5), "40": (12.5, 16.3)}
SAE_J300_HTHS = {"0W-20": 2.6, "5W-30": 2.9, "10W-40": 3.5, "15W-40": 3.7}


@pytest.mark.parametrize("grade", sorted(oils.GRADES))
def test_grades_inside_their_sae_j300_bands(grade):
    g = oils.GRADES[grade]
    lo, hi = SAE_J300_100C[grade.split("-")[1]]
    assert lo <= g.kinematic_viscosity_100c_mm2_s < hi
    assert g.hths_viscosity_mpa_s >= SAE_J300_HTHS[grade]
    # multigrades shear-thin: HTHS below the low-shear viscosity at 150 C, by 5..30 %
    a, b = oils.walther_constants(g.kinematic_viscosity_40c_mm2_s,
                                  g.kinematic_viscosity_100c_mm2_s)
    mu150 = oils.dynamic_viscosity_pa_s(150.0, a, b, g.density_15c_kg_m3) * 1e3
    # the data-sheet oils by this law: 0.82 (10W-40) .. 0.95 (the mineral 15W-40); the Cross
    # law needs the HTHS value below the law's low-shear one (its ratio r in [0, 1))
    assert 0.7 < g.hths_viscosity_mpa_s / mu150 < 1.0
    assert 0.0 <= oils.cross_ratio(g.hths_viscosity_mpa_s * 1e-3, a, b, g.density_15c_kg_m3) < 1.0


# Half a unit of the last digit each data sheet gives (KV40, KV100) [mm^2/s]: the sheets'
# values are rounded (e.g. Mobil Super 2000 X2 10W-40: "96" and "14.4")
SHEET_ROUNDING = {"0W-20": (0.05, 0.05), "5W-30": (0.05, 0.05), "10W-40": (0.5, 0.05),
                  "15W-40": (0.5, 0.005)}


@pytest.mark.parametrize("grade", sorted(oils.GRADES))
def test_grade_reproduces_its_data_sheet_viscosity_index(grade):
    """ASTM D2270 from the grade's two viscosities gives the data sheet's own VI, within the
    sheet's rounding: the VI over the corners of the rounding box of (KV40, KV100) brackets
    the sheet's whole-number VI (+-0.5). Checks the transcription of the three values and
    `viscosity_index` together (a 15W-40 VI of 151 instead of 137, or a 40 C value off by 2 %,
    fails)."""
    g = oils.GRADES[grade]
    d40, d100 = SHEET_ROUNDING[grade]
    vis = [oils.viscosity_index(g.kinematic_viscosity_40c_mm2_s + s40 * d40,
                                g.kinematic_viscosity_100c_mm2_s + s100 * d100)
           for s40 in (-1, 0, 1) for s100 in (-1, 0, 1)]
    assert min(vis) - 0.5 <= g.viscosity_index <= max(vis) + 0.5
    assert max(vis) - min(vis) < 4.0  # the box is narrow: the check has teeth
    assert abs(vis[4] - g.viscosity_index) < 1.5


def test_viscosity_index_reproduces_the_astm_d2270_worked_examples():
    """ASTM D2270 5.1.4 and 6.1.4 (as reproduced at dgaequipment.com, "ASTM D2270 for
    calculating viscosity index from kinematic viscosity at 40 and 100 C", sections 5 and 6):
    procedure A: 73.30 / 8.86 mm^2/s, Table 1 interpolated L = 119.94, H = 69.48, VI = 92.43
    -> 92; procedure B: 22.83 / 5.05 mm^2/s, H = 28.97, VI = 156.37 -> 156 (the standard
    carries H to 4 digits; H = 28.975 unrounded gives 156.42)."""
    big_l, big_h = oils._d2270_l_h(8.86)
    assert big_l == pytest.approx(119.94, abs=0.006)
    assert big_h == pytest.approx(69.48, abs=0.006)
    assert oils.viscosity_index(73.30, 8.86) == pytest.approx(92.43, abs=0.005)
    assert round(oils.viscosity_index(73.30, 8.86)) == 92
    assert oils._d2270_l_h(5.05)[1] == pytest.approx(28.97, abs=0.006)
    vi_b = oils.viscosity_index(22.83, 5.05)
    assert vi_b == pytest.approx(156.37, abs=0.1) and round(vi_b) == 156
    # an oil exactly on the VI 100 line (U = H) is 100 by both procedures
    assert oils.viscosity_index(big_h, 8.86) == pytest.approx(100.0, abs=1e-9)
    assert oils.viscosity_index(big_h * (1 - 1e-9), 8.86) == pytest.approx(100.0, abs=1e-5)


def test_viscosity_index_table_is_smooth_and_joins_the_closed_forms():
    """Table 1 (model/_astm_d2270.py): L and H rise with Y, each interior entry lies within
    0.3 % of the chord through its neighbours (they are smooth functions of Y: a wrong
    leading digit in a transcription breaks this), and the standard's closed forms for
    Y > 70 mm^2/s meet the table's last row within 0.03 %."""
    from turbodyn.model import _astm_d2270 as t
    y = np.array(t.KV100_MM2_S)
    assert y[0] == 2.0 and y[-1] == 70.0 and np.all(np.diff(y) > 0)
    for v in (np.array(t.L_MM2_S), np.array(t.H_MM2_S)):
        assert np.all(np.diff(v) > 0)
        chord = v[:-2] + (v[2:] - v[:-2]) * (y[1:-1] - y[:-2]) / (y[2:] - y[:-2])
        assert np.max(np.abs(v[1:-1] - chord) / v[1:-1]) < 3e-3
    assert np.all(np.array(t.L_MM2_S) > np.array(t.H_MM2_S))
    lo, hi = oils._d2270_l_h(70.0), oils._d2270_l_h(70.0 + 1e-9)
    assert hi[0] == pytest.approx(lo[0], rel=3e-4) and hi[1] == pytest.approx(lo[1], rel=3e-4)


@pytest.mark.parametrize("kv40, kv100, needle", [
    (50.0, 1.9, "kv100_mm2_s: the viscosity index (ASTM D2270) is defined for a kinematic "
                "viscosity at 100 C of at least 2 mm^2/s (got 1.9)"),
    (50.0, float("nan"), "kv100_mm2_s"),
    (0.0, 8.0, "kv40_mm2_s: must be finite and > 0 mm^2/s (got 0.0)")])
def test_viscosity_index_rejects_undefined_input(kv40, kv100, needle):
    with pytest.raises(ValueError) as e:
        oils.viscosity_index(kv40, kv100)
    assert needle in str(e.value)


def test_density_and_cross_law():
    assert oils.density_kg_m3(15.0, 850.0) == 850.0
    assert oils.density_kg_m3(115.0, 850.0) == pytest.approx(850.0 * (1 - 0.065), rel=1e-12)
    a, b = oils.walther_constants(66.0, 11.0)
    r = oils.cross_ratio(3.2e-3, a, b, 850.0)
    mu0 = oils.dynamic_viscosity_pa_s(150.0, a, b, 850.0)
    assert mu0 * oils.shear_thinning_factor(1e6, r) == pytest.approx(3.2e-3, rel=1e-12)
    assert oils.shear_thinning_factor(1.0, r) == pytest.approx(1.0, abs=1e-5)
    assert oils.shear_thinning_factor(1e12, r) == pytest.approx(r, rel=1e-5)
    with pytest.raises(ValueError, match="HTHS"):
        oils.cross_ratio(10e-3, a, b, 850.0)


# ---- the energy balance -------------------------------------------------------------------
def test_energy_balance_closes_at_every_speed(sweep):
    """Generated = carried by the oil + conducted, per film, to the solver tolerance: the
    temperatures are converged to 1e-6 K, the conductances are below 30 W/K."""
    assert sweep.converged.all()
    gen = sweep.power_loss_w
    out = sweep.heat_to_oil_w + sweep.heat_conducted_w
    assert np.all(np.abs(gen - out) <= 30.0 * 1e-6 + 1e-9 * np.abs(gen)), np.abs(gen - out).max()
    # and the power loss is the film's: torque x surface speeds
    p = -(sweep.torque_inner_n_m * sweep.omega_film_rad_s[..., 0]
          + sweep.torque_outer_n_m * sweep.omega_film_rad_s[..., 1])
    assert np.allclose(gen, p, rtol=1e-12)
    # the ring takes from its inner film what it gives to its outer one: whole bearing,
    # generated = carried + (to shaft) + (to housing); ring terms cancel inside the network
    assert np.all(np.isfinite(sweep.ring_temperature_c))


def _prep_with(model, h=None, **net_changes):
    """The prepared model with its thermal network changed (beyond the file's limits: the
    heat-transfer coefficients `h` everywhere, the oil's conductivity)."""
    prep = eqm._prepare(model)
    net = prep.thermal_net
    if h is not None:
        net_changes.update(h_in=np.full(net.nf, h), h_out=np.full(net.nf, h))
    return dataclasses.replace(prep, thermal_net=dataclasses.replace(net, **net_changes))


def test_huge_conductances_put_the_films_at_the_wall_temperature(thermal_seed):
    """Shaft, housing at 120 C, heat-transfer coefficients 1e12 W/(m^2 K) and no film
    resistance: films and rings at 120 C (to P / H ~ 1e-6 K); a hotter supply changes
    nothing then."""
    model = dataclasses.replace(thermal_seed, thermal=dataclasses.replace(
        thermal_seed.thermal, shaft_temperature_c=120.0, housing_temperature_c=120.0))
    prep = _prep_with(model, h=1e12, k_oil=1e15)
    raw = eqm._solve_raw(prep, SPEEDS[2:4], None, 1e-10, 50, eqm.FilmOptions())
    for res in raw.thermal:
        assert np.allclose(res.temperature_c, 120.0, atol=1e-3)


def test_walls_at_supply_temperature_and_huge_conductances_give_the_isothermal_result(
        thermal_seed):
    """Infinite conductances, all walls at the supply temperature, no expansion: the
    isothermal model with the law's viscosity at the supply temperature (to the ~1e-6 K left)."""
    th = dataclasses.replace(thermal_seed.thermal, shaft_temperature_c=None,
                             housing_temperature_c=None, shaft_expansion_per_k=0.0, ring_expansion_per_k=0.0,
                             housing_expansion_per_k=0.0)
    model = dataclasses.replace(thermal_seed, thermal=th)
    prep = _prep_with(model, h=1e12, k_oil=1e15)
    w = SPEEDS[3:5]
    raw = eqm._solve_raw(prep, w, None, 1e-10, 50, eqm.FilmOptions())
    iso = dataclasses.replace(model, thermal=Thermal())  # oil.viscosity_pa_s: the law at T_s
    o = model.oil
    mu_s = oils.dynamic_viscosity_pa_s(o.supply_temperature_c, *oils.walther_constants(
        o.kinematic_viscosity_40c_m2_s * 1e6, o.kinematic_viscosity_100c_m2_s * 1e6),
        o.density_kg_m3)
    assert iso.oil.viscosity_pa_s == pytest.approx(mu_s, rel=1e-12)
    ref = equilibrium_sweep(iso, w)
    ratio = raw.U[:, eqm._prepare(iso).sidx[0]]
    assert ratio == pytest.approx(ref.ring_speed_ratio[:, 0], rel=1e-6)
    assert raw.U == pytest.approx(ref.unknowns, rel=1e-5, abs=1e-12)


def test_infinite_oil_flow_gives_the_isothermal_result(thermal_seed):
    """An infinite heat capacity flow (c_p -> 1e15 J/(kg K): G = rho c_p Q -> infinity) holds
    every film at the supply temperature and the rings with them, whatever the walls' own
    temperatures (the file's shaft at 110 C stays); without expansion that is the isothermal
    model at the law's supply viscosity (to the ~1e-9 K left)."""
    th = dataclasses.replace(thermal_seed.thermal, shaft_expansion_per_k=0.0,
                             ring_expansion_per_k=0.0, housing_expansion_per_k=0.0)
    model = dataclasses.replace(thermal_seed, thermal=th)
    assert th.shaft_temperature_c != model.oil.supply_temperature_c
    prep = _prep_with(model, cp=1e15)
    w = SPEEDS[2:4]
    raw = eqm._solve_raw(prep, w, None, 1e-10, 50, eqm.FilmOptions())
    for res in raw.thermal:
        assert np.allclose(res.temperature_c, model.oil.supply_temperature_c, atol=1e-6)
    ref = equilibrium_sweep(dataclasses.replace(model, thermal=Thermal()), w)
    assert raw.U == pytest.approx(ref.unknowns, rel=1e-6, abs=1e-12)


def test_zero_expansion_gives_the_cold_clearances(thermal_seed):
    th = dataclasses.replace(thermal_seed.thermal, shaft_expansion_per_k=0.0,
                             ring_expansion_per_k=0.0, housing_expansion_per_k=0.0)
    sw = equilibrium_sweep(dataclasses.replace(thermal_seed, thermal=th), SPEEDS[1:3])
    cold = np.array([[[b.inner.clearance_m, b.outer.clearance_m] for b in thermal_seed.bearings]])
    assert np.array_equal(sw.clearance_m, np.broadcast_to(cold, sw.clearance_m.shape))
    assert np.all(sw.temperature_c > thermal_seed.oil.supply_temperature_c)


def _concentric(model):
    """The thermal seed without gravity and unbalance: concentric films (Petroff)."""
    return dataclasses.replace(model, gravity=Gravity(enabled=False), unbalances=())


def test_vanishing_shear_gives_the_supply_temperature(thermal_seed):
    """Walls at the supply temperature: the temperature rise is the power loss over fixed
    conductances, so it vanishes with the speed as speed^2 (the concentric Petroff power at a
    constant ring speed ratio)."""
    th = dataclasses.replace(thermal_seed.thermal, shaft_temperature_c=None,
                             housing_temperature_c=None)
    model = _concentric(dataclasses.replace(thermal_seed, thermal=th))
    sw = equilibrium_sweep(model, rpm(np.array([250.0, 500.0])))
    rise = sw.temperature_c - model.oil.supply_temperature_c
    assert np.all(rise > 0) and np.all(rise[0] < 1e-3)
    assert rise[1] / rise[0] == pytest.approx(4.0, rel=1e-3)


def test_concentric_state_against_a_closed_form(thermal_seed):
    """Without gravity every film is concentric: Petroff power, the feed flow of a centred
    film (the inner film's at the supply pressure less the ring's centrifugal drop
    rho (r_o^2 - r_b^2) w_r^2 / 2), the network solved here by hand (3 x 3 per bearing) with
    the viscosities and hot clearances recomputed from the solution's temperatures."""
    model = _concentric(thermal_seed)
    eq = static_equilibrium(model, rpm(150000.0))
    o, th = model.oil, model.thermal
    ab = oils.walther_constants(o.kinematic_viscosity_40c_m2_s * 1e6,
                                o.kinematic_viscosity_100c_m2_s * 1e6)
    w = rpm(150000.0)
    for b in model.bearings:
        st = eq.bearings[b.name]
        ti, to, tr = st.inner.temperature_c, st.outer.temperature_c, st.ring_temperature_c
        ts, tj, th_ = o.supply_temperature_c, th.shaft_temperature_c, th.housing_temperature_c
        rj, ro = b.journal_radius_m, b.ring_outer_radius_m
        ci = (b.inner.clearance_m + th.ring_expansion_per_k * (rj + b.inner.clearance_m) * (tr - 20)
              - th.shaft_expansion_per_k * rj * (tj - 20))
        co = (b.outer.clearance_m + th.housing_expansion_per_k * (ro + b.outer.clearance_m)
              * (th_ - 20) - th.ring_expansion_per_k * ro * (tr - 20))
        assert st.inner.clearance_m == pytest.approx(ci, rel=1e-12)
        assert st.outer.clearance_m == pytest.approx(co, rel=1e-12)
        mui = oils.dynamic_viscosity_pa_s(ti, *ab, o.density_kg_m3)
        muo = oils.dynamic_viscosity_pa_s(to, *ab, o.density_kg_m3)
        assert st.inner.viscosity_pa_s == pytest.approx(mui, rel=1e-12)
        li, lo = b.inner.length_m, b.outer.length_m
        gi = mui * rj**3 * li / ci
        go = muo * ro**3 * lo / co
        ratio = gi / (gi + go)  # Petroff torque balance
        assert st.ring_speed_ratio == pytest.approx(ratio, rel=1e-8)
        pi_ = 2 * math.pi * mui * rj**3 * li * (w * (1 - ratio)) ** 2 / ci
        po = 2 * math.pi * muo * ro**3 * lo * (w * ratio) ** 2 / co
        assert st.inner.power_loss_w == pytest.approx(pi_, rel=1e-8)
        assert st.outer.power_loss_w == pytest.approx(po, rel=1e-8)
        p_s = o.supply_pressure_pa
        r_b = rj + b.inner.clearance_m
        p_i = p_s - 0.5 * o.density_kg_m3 * (ro**2 - r_b**2) * (w * ratio) ** 2
        assert 0.3 * p_s < p_i < 0.8 * p_s  # the ring at 150 krpm: a drop, not clipped
        qi = 2 * math.pi * rj * ci**3 * p_i / (3 * mui * li)
        qo = 2 * math.pi * ro * co**3 * p_s / (3 * muo * lo)
        assert st.inner.oil_flow_m3_s == pytest.approx(qi, rel=1e-6)  # + side flow at eps ~ 0
        k = o.thermal_conductivity_w_m_k

        def hh(h, r, c, length):
            return 2 * math.pi * r * length / (1 / h + c / (2 * k))
        g_i = oils.density_kg_m3(ti, o.density_kg_m3) * o.specific_heat_j_kg_k * qi
        g_o = oils.density_kg_m3(to, o.density_kg_m3) * o.specific_heat_j_kg_k * qo
        hij = hh(th.shaft_heat_transfer_w_m2_k, rj, ci, li)
        hir = hh(th.ring_heat_transfer_w_m2_k, rj + ci, ci, li)
        hro = hh(th.ring_heat_transfer_w_m2_k, ro, co, lo)
        hoh = hh(th.housing_heat_transfer_w_m2_k, ro + co, co, lo)
        A = np.array([[g_i + hij + hir, 0.0, -hir],
                      [0.0, g_o + hro + hoh, -hro],
                      [-hir, -hro, hir + hro]])
        rhs = np.array([pi_ + g_i * ts + hij * tj, po + g_o * ts + hoh * th_, 0.0])
        t_hand = np.linalg.solve(A, rhs)
        assert (ti, to, tr) == pytest.approx(tuple(t_hand), abs=1e-4)


def _film_flow(r, length, fs, p_feed):
    """The lumped model's oil flow of a film at its solved state `fs` (a FilmState), fed at
    p_feed: side leakage eps R |w_i + w_o| C L plus the groove's Poiseuille flow
    2 pi R C^3 (1 + 1.5 eps^2) p_feed / (3 mu L) (docs/thermal.md)."""
    e, c, mu = fs.eccentricity_ratio, fs.clearance_m, fs.viscosity_pa_s
    side = e * r * abs(fs.omega_inner_rad_s + fs.omega_outer_rad_s) * c * length
    return side + 2 * math.pi * r * c**3 * (1 + 1.5 * e**2) * p_feed / (3 * mu * length)


def test_ring_fed_inner_film_flow_takes_the_centrifugal_drop_clipped_at_zero(thermal_seed):
    """The inner film of a full-floating ring is fed through passages in the turning ring,
    where the oil turns with it: dp/dr = rho w_r^2 r from the ring's outer surface r_o (at the
    supply pressure p_s) to its bore r_b = R_j + C_i, so the feed pressure is
    max(p_s - k w_r^2, 0), k = rho (r_o^2 - r_b^2) / 2, zero above w* = sqrt(p_s / k). With a
    0.5 bar supply at 150 krpm (w* = 17.9 krpm of the ring) the solved FRB1 ring turns below
    w* (part of the supply is left) and the FRB2 ring above it (the passages run empty: side
    leakage only); every film's oil flow is the closed form at its solved state, the outer
    films fed at p_s from the still housing."""
    p_s = 0.5e5
    model = dataclasses.replace(thermal_seed, oil=dataclasses.replace(
        thermal_seed.oil, supply_pressure_pa=p_s))
    eq = static_equilibrium(model, rpm(150000.0))
    regime = {}
    for b in model.bearings:
        st = eq.bearings[b.name]
        r_b = b.journal_radius_m + b.inner.clearance_m
        k = 0.5 * model.oil.density_kg_m3 * (b.ring_outer_radius_m**2 - r_b**2)
        w_r = st.ring_speed_rad_s
        assert st.inner.omega_outer_rad_s == w_r
        drop = k * w_r**2
        regime[b.name] = drop / p_s
        q_in = _film_flow(b.journal_radius_m, b.inner.length_m, st.inner, max(p_s - drop, 0.0))
        assert st.inner.oil_flow_m3_s == pytest.approx(q_in, rel=1e-9)
        # fed at p_s it would be markedly more: the test sees the drop
        q_ps = _film_flow(b.journal_radius_m, b.inner.length_m, st.inner, p_s)
        assert q_ps > 1.2 * q_in
        q_out = _film_flow(b.ring_outer_radius_m, b.outer.length_m, st.outer, p_s)
        assert st.outer.oil_flow_m3_s == pytest.approx(q_out, rel=1e-9)
    assert 0.2 < regime["FRB1"] < 0.9      # below w*: a part of the supply is left
    assert regime["FRB2"] > 1.2            # above w*: clipped, fed at ambient pressure


def test_semi_floating_and_outer_films_are_fed_at_the_supply_pressure(thermal_seed):
    """A semi-floating ring does not turn and outer films are fed from the still housing:
    their feed is the supply pressure at any speed, and the solved flows are the closed form
    at p_s (for a plain bearing the film table gives k = 0 as well)."""
    from turbodyn.bearings.film_table import centrifugal_head_kg_m
    semi = load_model("seed_thermal", overrides=['bearings.FRB1.kind="semi_floating"',
                                                 'bearings.FRB2.kind="semi_floating"'])
    p_s = semi.oil.supply_pressure_pa
    for model in (semi, thermal_seed):
        net = eqm._prepare(model).thermal_net
        for m, f in enumerate(net.table.films):
            if f.film == "outer" or model is semi:
                assert net.feed_pressure(m, 5000.0) == p_s, f.path
    eq = static_equilibrium(semi, rpm(150000.0))
    for b in semi.bearings:
        st = eq.bearings[b.name]
        for r, length, fs in ((b.journal_radius_m, b.inner.length_m, st.inner),
                              (b.ring_outer_radius_m, b.outer.length_m, st.outer)):
            assert fs.oil_flow_m3_s == pytest.approx(_film_flow(r, length, fs, p_s), rel=1e-9)
    plain = load_model("plain_bearing_rotor")
    assert all(centrifugal_head_kg_m(plain, i, 0) == 0.0 for i in range(len(plain.bearings)))


# ---- trends (docs/thermal.md, "Trends") --------------------------------------------------
def test_ring_speed_ratio_falls_with_speed_and_inner_film_is_hotter(sweep, thermal_seed):
    ratio = sweep.ring_speed_ratio
    assert np.all(np.diff(ratio[2:], axis=0) < 0)  # from 60 krpm on, both bearings
    assert np.all(ratio[-1] < 0.8 * ratio[1])
    iso = equilibrium_sweep(load_model("seed"), SPEEDS)
    assert np.all(ratio[2:] < iso.ring_speed_ratio[2:])  # below the isothermal ~0.338
    t = sweep.temperature_c
    assert np.all(t[1:, :, 0] > t[1:, :, 1])  # inner film hotter than outer film
    assert np.all(sweep.viscosity_pa_s[1:, :, 0] < sweep.viscosity_pa_s[1:, :, 1])
    # inner clearance grows (brass ring over steel shaft), outer shrinks (ring into cast iron)
    assert np.all(sweep.clearance_m[:, :, 0] > thermal_seed.bearings[0].inner.clearance_m)
    assert np.all(sweep.clearance_m[:, :, 1] < thermal_seed.bearings[0].outer.clearance_m)


def test_hotter_supply_heats_every_film_and_ring(thermal_seed, sweep):
    """A supply 20 K hotter: every film and ring hotter, every viscosity lower, and the ring
    speed ratio moves with the two films' Petroff conductances mu R^3 L / C (its concentric
    torque balance) wherever it moves by more than the films' eccentricity can account for."""
    hot = dataclasses.replace(thermal_seed, oil=dataclasses.replace(thermal_seed.oil,
                                                                    supply_temperature_c=110.0))
    sw = equilibrium_sweep(hot, SPEEDS[3:])
    assert np.all(sw.temperature_c > sweep.temperature_c[3:])
    assert np.all(sw.ring_temperature_c > sweep.ring_temperature_c[3:])
    assert np.all(sw.viscosity_pa_s < sweep.viscosity_pa_s[3:])
    change = sw.ring_speed_ratio - sweep.ring_speed_ratio[3:]
    assert np.all(np.sign(change) == np.sign(_petroff(hot, sw) - _petroff(hot, sweep)[3:]))


def _petroff(model, s):
    """Concentric ring speed ratio G_i / (G_i + G_o), G = mu R^3 L / C, of a sweep's films."""
    radius = np.array([[b.journal_radius_m, b.ring_outer_radius_m] for b in model.bearings])
    length = np.array([[b.inner.length_m, b.outer.length_m] for b in model.bearings])
    g = s.viscosity_pa_s * radius**3 * length / s.clearance_m
    return g[..., 0] / (g[..., 0] + g[..., 1])


def _walther_sensitivity(model, t_c):
    """-d ln(mu)/dT [1/K] of the model's oil at t_c (central difference, 0.05 K)."""
    o = model.oil
    ab = oils.walther_constants(o.kinematic_viscosity_40c_m2_s * 1e6,
                                o.kinematic_viscosity_100c_m2_s * 1e6)
    mu = [oils.dynamic_viscosity_pa_s(t, *ab, o.density_kg_m3) for t in (t_c - 0.05, t_c + 0.05)]
    return -(math.log(mu[1]) - math.log(mu[0])) / 0.1


def test_supply_temperature_trend_has_two_opposing_causes(thermal_seed):
    """Why a hotter supply raises the ring speed ratio at high speed in this model and lowers
    it at low speed (docs/thermal.md, "A hotter supply"):

    * viscosity: the outer film stays near the supply temperature (the supply flow cools it),
      so it heats by about the supply's 20 K, while the inner film's rise above the supply
      shrinks (its shear heating falls with its viscosity): dT_outer > dT_inner; and Walther's
      relative sensitivity -d ln(mu)/dT falls with temperature, so it is larger in the cooler
      outer film. Both make mu_outer fall relatively more: the ratio rises (without thermal
      growth, at speed and wherever the films are nearly concentric);
    * thermal growth: the hotter bronze ring grows away from the steel shaft (inner clearance
      up) and into the cast-iron housing (outer clearance down): both lower the ratio. At low
      speed, where both films sit within ~2 K of the supply and the viscosity effect nearly
      cancels, this one wins and the hotter supply lowers the ratio."""
    w = rpm(np.array([5000.0, 150000.0]))

    def at(ts, growth):
        th = thermal_seed.thermal if growth else dataclasses.replace(
            thermal_seed.thermal, shaft_expansion_per_k=0.0, ring_expansion_per_k=0.0,
            housing_expansion_per_k=0.0)
        m = dataclasses.replace(thermal_seed, thermal=th, oil=dataclasses.replace(
            thermal_seed.oil, supply_temperature_c=ts))
        return m, equilibrium_sweep(m, w)
    (_, cold), (m_hot, hot) = at(90.0, True), at(110.0, True)
    (_, cold0), (_, hot0) = at(90.0, False), at(110.0, False)
    # the viscosity cause, alone (no growth): dT_o > dT_i at speed, s(T_o) > s(T_i), ratio up
    dt = hot0.temperature_c - cold0.temperature_c          # (speed, bearing, film)
    assert np.all(dt[1, :, 1] > dt[1, :, 0] + 1.0)
    t = hot0.temperature_c[1]
    for b in range(2):
        assert _walther_sensitivity(m_hot, t[b, 1]) > _walther_sensitivity(m_hot, t[b, 0])
    assert np.all(hot0.ring_speed_ratio[1] > cold0.ring_speed_ratio[1])
    # (at 5 krpm only for FRB1: FRB2 carries most of the weight on an eccentric outer film,
    # whose drag grows as a thinner oil lets it sink further; a third, load-driven cause)
    assert hot0.ring_speed_ratio[0, 0] > cold0.ring_speed_ratio[0, 0]
    # the growth cause: a hotter ring, inner clearance up, outer clearance down ...
    assert np.all(hot.ring_temperature_c > cold.ring_temperature_c)
    assert np.all(hot.clearance_m[..., 0] > cold.clearance_m[..., 0])
    assert np.all(hot.clearance_m[..., 1] < cold.clearance_m[..., 1])
    # ... which lowers the ratio relative to the no-growth change at every speed, and wins at
    # low speed, where the films sit within ~2 K of the supply
    d, d0 = hot.ring_speed_ratio - cold.ring_speed_ratio, hot0.ring_speed_ratio - cold0.ring_speed_ratio
    assert np.all(d < d0)
    assert np.all(np.abs(cold.temperature_c[0] - 90.0) < 2.0)
    assert np.all(d[0] < 0)
    assert np.all(d[1] > 0)


def test_shear_thinning_lowers_the_viscosity_by_the_cross_factor(thermal_seed):
    thin = dataclasses.replace(thermal_seed, oil=dataclasses.replace(thermal_seed.oil,
                                                                     shear_thinning=True))
    eq = static_equilibrium(thin, rpm(150000.0))
    o = thin.oil
    ab = oils.walther_constants(o.kinematic_viscosity_40c_m2_s * 1e6,
                                o.kinematic_viscosity_100c_m2_s * 1e6)
    r = oils.cross_ratio(o.hths_viscosity_pa_s, *ab, o.density_kg_m3)
    st = eq.bearings["FRB1"]
    f = st.inner
    gamma = thin.bearings[0].journal_radius_m * abs(f.omega_inner_rad_s - f.omega_outer_rad_s) \
        / f.clearance_m
    mu0 = oils.dynamic_viscosity_pa_s(f.temperature_c, *ab, o.density_kg_m3)
    assert f.viscosity_pa_s == pytest.approx(mu0 * oils.shear_thinning_factor(gamma, r),
                                             rel=1e-10)
    assert f.viscosity_pa_s < 0.97 * mu0


def test_linearisation_uses_the_hot_films(thermal_seed):
    w = rpm(120000.0)
    eq = static_equilibrium(thermal_seed, w)
    names, K, Cd = coefficient_arrays(thermal_seed, [w])
    co = bearing_coefficients(thermal_seed, w, eq)
    assert np.allclose(co["FRB1"].inner.stiffness_n_m, K[0, 0, 0], rtol=1e-6)
    assert np.allclose(co["FRB2"].outer.damping_n_s_m, Cd[0, 1, 1], rtol=1e-6)
    # the hot model (isothermal, films frozen) has the same equilibrium
    hm = hot_model(thermal_seed, w)
    assert hm.thermal.model == "isothermal"
    ref = static_equilibrium(hm, w)
    assert ref.bearings["FRB1"].ring_speed_ratio == pytest.approx(
        eq.bearings["FRB1"].ring_speed_ratio, rel=1e-8)


def test_isothermal_default_unchanged():
    m = load_model("seed")
    assert m.thermal == Thermal() and m.oil.grade is None
    eq = static_equilibrium(m, rpm(100000.0))
    f = eq.bearings["FRB1"].inner
    assert f.temperature_c is None and f.viscosity_pa_s == 6.4e-3 and f.clearance_m == 34e-6
    assert eq.film_params is None


# ---- the reader -----------------------------------------------------------------------------
def test_thermal_model_round_trip(thermal_seed):
    again = loads_model(dump_model(thermal_seed))
    assert again == thermal_seed
    assert again.oil.grade == "5W-30" and again.thermal.model == "lumped"


@pytest.mark.parametrize("sets, message", [
    (['thermal.model="lumped"'],
     'bearings.FRB1.inner.viscosity_pa_s: must not be given with thermal.model = "lumped"'),
    (['oil.grade="20W-50"'], 'oil.grade: must be one of "0W-20", "5W-30", "10W-40", "15W-40"'),
    (['oil.kinematic_viscosity_40c_mm2_s=60'],
     "oil.kinematic_viscosity_100c_mm2_s: required with kinematic_viscosity_40c_mm2_s"),
    (['oil.grade="5W-30"', "oil.shear_thinning=true", "oil.hths_viscosity_mpa_s=9"],
     "oil.hths_viscosity_mpa_s: an HTHS viscosity of 9 mPa s needs a low-shear viscosity"),
    (["oil.supply_temperature_c=400"], "oil.supply_temperature_c: must be >= -50 C and <= 300 C"),
    (["thermal.ring_heat_transfer_w_m2_k=0"], "thermal.ring_heat_transfer_w_m2_k: must be > 0"),
])
def test_reader_rules(sets, message):
    with pytest.raises(ModelError) as exc:
        load_model("seed", overrides=sets)
    assert message in str(exc.value), str(exc.value)


def test_lumped_needs_the_viscosity_law():
    text = load_model("seed_thermal").source_text.replace('grade = "5W-30"\n', "")
    with pytest.raises(ModelError, match='thermal.model = "lumped" needs the oil\'s viscosity '
                                         'law'):
        loads_model(text)


def test_grade_sets_the_isothermal_viscosity_at_the_supply_temperature():
    from turbodyn.model.io import read_builtin_text
    text = read_builtin_text("seed").replace(
        "viscosity_pa_s = 6.4e-3\ndensity_kg_m3 = 850.0",
        'grade = "15W-40"\nsupply_temperature_c = 100.0')
    m = loads_model(text)  # no oil.viscosity_pa_s: the law's at the supply temperature
    g = oils.GRADES["15W-40"]
    assert m.oil.viscosity_pa_s == pytest.approx(
        g.kinematic_viscosity_100c_mm2_s * 1e-6 * g.density_15c_kg_m3 * (1 - 6.5e-4 * 85),
        rel=1e-12)
    assert m.bearings[0].inner.viscosity_pa_s == 6.4e-3  # a film's own value stays


def test_closed_clearance_is_an_equilibrium_error(thermal_seed):
    th = dataclasses.replace(thermal_seed.thermal, ring_expansion_per_k=100e-6,
                             housing_expansion_per_k=0.0, reference_temperature_c=-50.0)
    with pytest.raises(EquilibriumError, match="thermal growth closes the outer film clearance "
                                               "of bearing 'FRB1'"):
        static_equilibrium(dataclasses.replace(thermal_seed, thermal=th), rpm(100000.0))
