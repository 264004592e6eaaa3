"""Static equilibrium of the whole rotor: residuals, hand statics, Ocvirk, error messages."""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from turbodyn.bearings.equilibrium import equilibrium_sweep, static_equilibrium
from turbodyn.bearings.film import CouetteArc, FilmOptions, bearing_films, film_forces_reference
from turbodyn.errors import AnalysisInputError, EquilibriumError
from turbodyn.fe.assemble import assemble_rotor, gravity_load
from turbodyn.model.components import (Film, Gravity, Material, Model,
                                       PlainJournalBearing, PointMass, ShaftSection)

RPM = np.pi / 30.0
G0 = 9.80665


def _seed() -> Model:
    """The built-in seed turbocharger (checked against the dissertation tables in
    tests/test_seed_model.py)."""
    from turbodyn.model.io import load_model
    return load_model("seed")


def _film_arrays(b, state):
    """(position, velocity 0, omega_i, omega_o, film geometry) of each film of a bearing state."""
    films = bearing_films(b)
    out = {}
    for key in ("inner", "outer"):
        fs = getattr(state, key)
        if fs is None:
            continue
        out[key] = (fs.position_m, fs.omega_inner_rad_s, fs.omega_outer_rad_s,
                    films[key].as_tuple())
    return out


def _twin(pos, wi, wo, film, options=FilmOptions()):
    return np.array(film_forces_reference(pos[0], pos[1], 0.0, 0.0, wi, wo, *film,
                                          int(options.couette_arc), int(options.torque_radius)),
                    dtype=float)


@pytest.mark.parametrize("options", [FilmOptions(), FilmOptions(CouetteArc.PRESSURISED)])
def test_seed_residuals_at_solver_tolerance(options):
    """Recompute every equation with the numpy twin at the solution: FE rotor equilibrium
    K q = f_g + bearing forces, ring force balance, ring torque balance."""
    m = _seed()
    w = 100e3 * RPM
    eq = static_equilibrium(m, w, tol=1e-11, options=options)
    assert eq.residual <= 1e-11
    rot = assemble_rotor(m)
    f = gravity_load(m, rot.M)
    weight = (f[1::4]).sum()
    rhs = f.copy()
    for b in m.bearings:
        st = eq[b.name]
        films = _film_arrays(b, st)
        fi = _twin(*films["inner"], options)
        fo = _twin(*films["outer"], options)
        rhs[4 * (b.node - 1):4 * (b.node - 1) + 2] += fi[:2]
        np.testing.assert_allclose(st.journal_position_m, st.inner.position_m + st.ring_position_m,
                                   rtol=1e-12, atol=1e-20)
        # ring: outer film + (minus inner film) + weight = 0
        ring = fo[:2] - fi[:2] + b.ring_mass_kg * np.array([0.0, -G0])
        assert np.max(np.abs(ring)) <= 1e-10 * abs(weight)
        # torque on the ring: inner film's outer-body torque + outer film's inner-body torque
        petroff = 2 * np.pi * b.inner.viscosity_pa_s * b.journal_radius_m**3 * b.inner.length_m \
            * w / b.inner.clearance_m
        assert abs(fi[3] + fo[2]) <= 1e-10 * petroff
        assert st.ring_speed_rad_s == pytest.approx(st.ring_speed_ratio * w, rel=1e-12)
    res = rot.K @ eq.rotor_displacement_m - rhs
    assert np.max(np.abs(res)) <= 1e-9 * abs(weight)


def test_seed_bearing_loads_match_hand_statics():
    """Statically determinate two-support rotor: moments about the bearings."""
    m = _seed()
    eq = static_equilibrium(m, 60e3 * RPM)
    z = m.node_positions_m
    z1, z2 = z[1], z[2]
    area = np.pi / 4 * 0.011**2
    shaft_mass = 7860.0 * area * z[-1]
    masses = [(0.118, z[0]), (0.326, z[3]), (shaft_mass, z[-1] / 2)]
    total = sum(mm for mm, _ in masses) * G0
    r2 = sum(mm * G0 * (zz - z1) for mm, zz in masses) / (z2 - z1)
    r1 = total - r2
    assert r1 < 0  # the overhung turbine lifts the compressor end: FRB1 holds the shaft down
    for name, r in (("FRB1", r1), ("FRB2", r2)):
        st = eq[name]
        np.testing.assert_allclose(st.force_n, [0.0, r], rtol=0, atol=1e-10 * total)
        assert st.load_n == pytest.approx(abs(r), rel=1e-10)
        assert st.inner.load_n == pytest.approx(abs(r), rel=1e-10)
        # the outer film carries the journal load plus the ring weight
        np.testing.assert_allclose(st.outer.force_n, [0.0, r + 7.2e-3 * G0], rtol=0,
                                   atol=1e-10 * total)
    assert eq["FRB2"].outer.load_n == pytest.approx(r2 + 7.2e-3 * G0, rel=1e-10)


def test_output_definitions_are_consistent():
    m = _seed()
    w = 80e3 * RPM
    eq = static_equilibrium(m, w)
    for b in m.bearings:
        st = eq[b.name]
        for fs, film in ((st.inner, b.inner), (st.outer, b.outer)):
            eps = np.hypot(*fs.position_m) / film.clearance_m
            assert fs.eccentricity_ratio == pytest.approx(eps, rel=1e-12)
            assert fs.min_film_thickness_m == pytest.approx(film.clearance_m * (1 - eps), rel=1e-12)
            loc = math.degrees(math.atan2(fs.position_m[1], fs.position_m[0]))
            assert fs.line_of_centres_angle_deg == pytest.approx(loc, abs=1e-12)
            load_dir = math.degrees(math.atan2(-fs.force_n[1], -fs.force_n[0]))
            att = (loc - load_dir + 180.0) % 360.0 - 180.0
            assert fs.attitude_angle_deg == pytest.approx(att, abs=1e-10)
            assert 0.0 < fs.attitude_angle_deg < 90.0  # short-bearing range, rotation +z
            power = -(fs.torque_inner_n_m * fs.omega_inner_rad_s
                      + fs.torque_outer_n_m * fs.omega_outer_rad_s)
            assert fs.power_loss_w == pytest.approx(power, rel=1e-12)
            assert fs.power_loss_w > 0
        assert st.power_loss_w == pytest.approx(st.inner.power_loss_w + st.outer.power_loss_w,
                                                rel=1e-12)
        # a concentric-film estimate of the inner film power: Petroff torque x slip
        slip = w - st.ring_speed_rad_s
        petroff = 2 * np.pi * 6.4e-3 * 5.5e-3**3 * 6.5e-3 * slip / 34e-6
        assert st.inner.power_loss_w == pytest.approx(petroff * slip, rel=0.05)


def _plain_model(offset=0.25, load_n=900.0, clearance=1e-4):
    """Massless 1 m shaft on two plain bearings (R 50 mm, L 30 mm, mu 0.1 Pa s), a point load
    at a fraction `offset` of the span: bearing loads (1-offset) W and offset W."""
    massless = Material("massless", 0.0, 211e9, 81.2e9)
    film = Film(clearance_m=clearance, length_m=0.03, viscosity_pa_s=0.1)
    sections = (ShaftSection(offset, 0.05, 0.0, massless, 1),
                ShaftSection(1.0 - offset, 0.05, 0.0, massless, 1))
    return Model("plain", sections, point_masses=(PointMass("load", 2, load_n / G0),),
                 bearings=(PlainJournalBearing("B1", 1, 0.05, film),
                           PlainJournalBearing("B2", 3, 0.05, film)))


@pytest.mark.parametrize("rpm", [500.0, 1500.0, 6000.0])
def test_plain_bearings_match_ocvirk(rpm):
    m = _plain_model()
    w = rpm * RPM
    eq = static_equilibrium(m, w)
    for name, load in (("B1", 0.75 * 900.0), ("B2", 0.25 * 900.0)):
        st = eq[name]
        assert st.ring_position_m is None and st.outer is None
        assert st.load_n == pytest.approx(load, rel=1e-12)
        ss = 0.1 * w * 0.1 * 0.03**3 / (8 * 1e-4**2 * load)  # D Omega mu L^3 / (8 C^2 W)
        roots = np.roots([1, -4, 6 - ss**2 * (16 - np.pi**2), -(4 + np.pi**2 * ss**2), 1])
        eps2 = [z.real for z in roots if abs(z.imag) < 1e-9 and 0 < z.real < 1]
        assert st.inner.eccentricity_ratio == pytest.approx(math.sqrt(eps2[0]), rel=1e-9)
        eps = st.inner.eccentricity_ratio
        assert math.tan(math.radians(st.inner.attitude_angle_deg)) == pytest.approx(
            np.pi * math.sqrt(1 - eps**2) / (4 * eps), rel=1e-9)
        assert np.allclose(st.journal_position_m, st.inner.position_m)


def test_continuation_and_sweep_agree_with_single_solves():
    m = _seed()
    speeds = np.array([20e3, 60e3, 120e3, 200e3]) * RPM
    sweep = equilibrium_sweep(m, speeds)
    assert sweep.converged.all() and len(sweep) == 4
    prev = None
    for i, w in enumerate(speeds):
        single = static_equilibrium(m, w)
        np.testing.assert_allclose(sweep.unknowns[i], single.unknowns, rtol=1e-8, atol=1e-14)
        cont = static_equilibrium(m, w, initial=prev) if prev is not None else single
        np.testing.assert_allclose(cont.unknowns, single.unknowns, rtol=1e-8, atol=1e-14)
        prev = single
        at = sweep.at(i)
        assert at["FRB2"].outer.eccentricity_ratio == pytest.approx(
            single["FRB2"].outer.eccentricity_ratio, rel=1e-8)
    # physics trends: films become more concentric and rings approach the Petroff ratio
    assert np.all(np.diff(sweep.eccentricity_ratio[:, 1, 1]) < 0)
    assert np.all(np.abs(sweep.ring_speed_ratio[-1] - 0.338) < 0.01)
    # continuation: few Newton steps per speed on a fine sweep
    fine = equilibrium_sweep(m, np.linspace(1e3, 200e3, 101) * RPM)
    assert fine.converged.all() and fine.iterations[1:].max() <= 6


def test_zero_speed_raises_naming_bearing_film_and_rpm():
    with pytest.raises(EquilibriumError) as exc:
        static_equilibrium(_seed(), 0.0)
    msg = str(exc.value)
    assert "'FRB1', inner film" in msg and "at 0 rpm" in msg and "no static load capacity" in msg
    assert exc.value.bearing == "FRB1" and exc.value.film == "inner"
    assert exc.value.speed_rad_s == 0.0


def _semi(model: Model, **prescribed) -> Model:
    return replace(model, bearings=tuple(replace(b, kind="semi_floating", **prescribed)
                                         for b in model.bearings))


def _ocvirk_eps(load, w, R, L, C, mu):
    """Short-bearing eccentricity for a load (Friswell et al. 2010 sec. 5.5, the quartic in
    eps^2 of the modified Sommerfeld number)."""
    ss = 2 * R * w * mu * L**3 / (8 * C**2 * load)
    roots = np.roots([1, -4, 6 - ss**2 * (16 - np.pi**2), -(4 + np.pi**2 * ss**2), 1])
    eps2 = [z.real for z in roots if abs(z.imag) < 1e-9 and 0 < z.real < 1]
    return math.sqrt(eps2[0])


@pytest.mark.parametrize("rpm", [5e3, 50e3, 200e3])
def test_semi_floating_ring_is_pinned_and_its_inner_film_is_a_plain_bearing(rpm):
    """A semi-floating ring does not spin and sits where the model puts it (centred by
    default); its outer squeeze film carries nothing statically (the pin does), so the inner
    film is a plain bearing at journal speed carrying the bearing load: Ocvirk."""
    semi = _semi(_seed())
    w = rpm * RPM
    eq = static_equilibrium(semi, w)
    full = static_equilibrium(_seed(), w)
    for b in semi.bearings:
        st = eq[b.name]
        assert st.ring_speed_ratio == 0.0 and st.ring_speed_rad_s == 0.0
        assert np.array_equal(st.ring_position_m, [0.0, 0.0])
        assert st.outer.eccentricity_ratio == 0.0 and st.outer.load_n == 0.0
        assert st.outer.omega_inner_rad_s == 0.0 and st.outer.power_loss_w == 0.0
        assert st.inner.omega_inner_rad_s == w and st.inner.omega_outer_rad_s == 0.0
        # the statically determinate bearing load is the same as with full-floating rings
        np.testing.assert_allclose(st.force_n, full[b.name].force_n, rtol=1e-10, atol=1e-12)
        eps = _ocvirk_eps(st.load_n, w, b.journal_radius_m, b.inner.length_m,
                          b.inner.clearance_m, b.inner.viscosity_pa_s)
        assert st.inner.eccentricity_ratio == pytest.approx(eps, rel=1e-9)
        assert math.tan(math.radians(st.inner.attitude_angle_deg)) == pytest.approx(
            np.pi * math.sqrt(1 - eps**2) / (4 * eps), rel=1e-9)
        # pin reaction on the ring: inner-film load plus the ring weight, outer film none
        np.testing.assert_allclose(st.pin_reaction_n, st.inner.force_n + [0.0, b.ring_mass_kg * G0],
                                   rtol=1e-12, atol=1e-14)
        assert full[b.name].pin_reaction_n is None
    assert eq.residual <= 1e-10


def test_semi_floating_ring_at_a_prescribed_eccentric_position():
    m = _seed()
    w = 60e3 * RPM
    centred = static_equilibrium(_semi(m), w)
    eq = static_equilibrium(_semi(m, outer_static_eccentricity_ratio=0.6,
                                  outer_static_angle_rad=math.radians(-120.0)), w)
    for b in m.bearings:
        st = eq[b.name]
        e = 0.6 * b.outer.clearance_m
        np.testing.assert_allclose(st.ring_position_m, [e * math.cos(math.radians(-120.0)),
                                                        e * math.sin(math.radians(-120.0))],
                                   rtol=1e-12, atol=1e-22)
        assert st.outer.eccentricity_ratio == pytest.approx(0.6, rel=1e-12)
        assert st.outer.load_n == 0.0  # a still film at rest generates no pressure
        # the inner film does not care where the ring is
        np.testing.assert_allclose(st.inner.position_m, centred[b.name].inner.position_m,
                                   rtol=1e-12, atol=1e-20)
        np.testing.assert_allclose(st.journal_position_m, st.ring_position_m + st.inner.position_m,
                                   rtol=1e-12, atol=1e-21)
        np.testing.assert_allclose(st.pin_reaction_n, centred[b.name].pin_reaction_n, rtol=1e-12,
                                   atol=1e-12 * st.load_n)
    sweep = equilibrium_sweep(_semi(m, outer_static_eccentricity_ratio=0.6), [w, 2 * w])
    np.testing.assert_allclose(sweep.pin_reaction_n[0], [eq[n].pin_reaction_n for n in sweep.names],
                               rtol=1e-12, atol=1e-15)
    assert np.all(sweep.ring_speed_ratio == 0.0)
    # without gravity nothing loads the films: all concentric, the pin carries nothing
    eq0 = static_equilibrium(replace(_semi(m), gravity=Gravity(enabled=False)), 50e3 * RPM)
    assert eq0["FRB1"].inner.eccentricity_ratio == 0.0
    assert np.array_equal(eq0["FRB1"].pin_reaction_n, [0.0, 0.0])


def test_load_the_film_cannot_carry_raises():
    with pytest.raises(EquilibriumError, match=r"at 50 rpm: bearing 'FRB2', outer film cannot "
                                               r"carry its load of 5.378 N: eccentricity ratio "
                                               r"0.99\d+ exceeds the limit 0.99") as exc:
        static_equilibrium(_seed(), 50 * RPM)
    assert exc.value.bearing == "FRB2" and exc.value.film == "outer"
    # a plain bearing with a tiny clearance-to-load ratio at low speed
    with pytest.raises(EquilibriumError, match=r"bearing 'B1', film cannot carry its load of "
                                               r"675 N"):
        static_equilibrium(_plain_model(clearance=1e-3), 10 * RPM)
    # the sweep can mark such speeds instead of raising
    sw = equilibrium_sweep(_seed(), np.array([0.0, 50.0, 5e4]) * RPM, on_error="nan")
    assert list(sw.converged) == [False, False, True]
    assert np.isnan(sw.eccentricity_ratio[0]).all()
    with pytest.raises(EquilibriumError, match="no static equilibrium at 0 rpm"):
        sw.at(0)


def test_unsupported_rotor_and_bad_input_are_rejected():
    from turbodyn.errors import ModelError
    from turbodyn.model.components import trusted_construction
    m = _plain_model()
    with pytest.raises(ModelError, match="bearings: must support the rotor at two or more"):
        replace(m, bearings=(m.bearings[0],))  # invalid as a model (as its file would be)
    with trusted_construction():  # past the model's validation: the analysis guards itself
        one = replace(m, bearings=(m.bearings[0],))
    with pytest.raises(AnalysisInputError, match="bearings at node 1 only.*two or more distinct"):
        static_equilibrium(one, 100.0)
    with pytest.raises(AnalysisInputError, match="has no bearings"):
        static_equilibrium(replace(m, bearings=()), 100.0)
    with pytest.raises(AnalysisInputError, match="initial: expected an Equilibrium"):
        static_equilibrium(m, 100.0, initial=np.zeros(3))
    with pytest.raises(AnalysisInputError, match="on_error must be"):
        equilibrium_sweep(m, [100.0], on_error="skip")
    with pytest.raises(AnalysisInputError, match="finite"):
        equilibrium_sweep(m, [np.nan])


def test_indeterminate_rotor_with_linear_supports():
    """Plain bearing + two linear supports (one tabulated against speed): three supports, so
    the shaft flexibility matters; check the full FE equilibrium with the numpy twin."""
    from turbodyn.model.components import LinearBearing
    steel = Material("steel", 7810.0, 211e9, 81.2e9)
    film = Film(clearance_m=1e-4, length_m=0.03, viscosity_pa_s=0.1)
    speeds = np.array([0.0, 1000.0])
    k_tab = np.array([np.diag([1e6, 2e6]), np.diag([3e6, 4e6])])
    m = Model("mixed", (ShaftSection(1.0, 0.05, 0.0, steel, 4),),
              point_masses=(PointMass("load", 3, 60.0),),
              bearings=(PlainJournalBearing("P", 1, 0.05, film),
                        LinearBearing("L1", 3, np.diag([5e6, 5e6]), np.zeros((2, 2))),
                        LinearBearing("L2", 5, k_tab, np.zeros((2, 2, 2)), speeds)))
    w = 500.0
    eq = static_equilibrium(m, w)
    rot = assemble_rotor(m)
    q = eq.rotor_displacement_m
    rhs = gravity_load(m, rot.M)
    st = eq["P"]
    fi = _twin(st.inner.position_m, w, 0.0, bearing_films(m.bearings[0])["inner"].as_tuple())
    rhs[0:2] += fi[:2]
    k_l2 = m.bearings[2].coefficients(w)[0]
    np.testing.assert_allclose(k_l2, np.diag([2e6, 3e6]))
    for b, k in ((m.bearings[1], np.diag([5e6, 5e6])), (m.bearings[2], k_l2)):
        j = 4 * (b.node - 1)
        rhs[j:j + 2] -= k @ q[j:j + 2]
        np.testing.assert_allclose(eq[b.name].force_n, -k @ q[j:j + 2], rtol=1e-12)
        assert eq[b.name].inner is None and eq[b.name].type == "linear"
    assert np.max(np.abs(rot.K @ q - rhs)) <= 1e-9 * 60.0 * G0
    total = sum(eq[n].force_n[1] for n in ("P", "L1", "L2"))
    assert total == pytest.approx((60.0 + 7810.0 * np.pi / 4 * 0.05**2) * G0, rel=1e-10)
