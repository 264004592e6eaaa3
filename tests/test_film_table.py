"""The film table (turbodyn.bearings.film_table) and the one source of a film's viscosity."""
from __future__ import annotations

import copy
import dataclasses
import math

import numpy as np
import pytest

from turbodyn.bearings import _film_kernels as FK
from turbodyn.bearings import film_table as ft
from turbodyn.bearings.equilibrium import static_equilibrium
from turbodyn.bearings.film_table import BearingKind, Body, FilmModel, Speed, film_table
from turbodyn.model.components import (FloatingRingBearing, LinearBearing, Oil,
                                       PlainJournalBearing, film_viscosity)
from turbodyn.model.io import builtin_models, dump_model, load_model, loads_model, model_from_dict
from turbodyn.transient import _system_kernels as SK
from turbodyn.transient.system import build_system

MODELS = builtin_models()


def _expected(br):
    """(film, radius, inner body, outer body, inner speed, outer speed, model film) by hand."""
    if isinstance(br, PlainJournalBearing):
        return [("inner", br.journal_radius_m, Body.JOURNAL, Body.HOUSING, Speed.ROTOR,
                 Speed.ZERO, br.film)]
    ring = Speed.RING if br.kind == "full_floating" else Speed.ZERO
    return [("inner", br.journal_radius_m, Body.JOURNAL, Body.RING, Speed.ROTOR, ring, br.inner),
            ("outer", br.ring_outer_radius_m, Body.RING, Body.HOUSING, ring, Speed.ZERO,
             br.outer)]


@pytest.mark.parametrize("name", MODELS)
def test_table_of_every_builtin_model_lists_bodies_speeds_geometry_and_viscosity(name):
    model = load_model(name)
    table = film_table(model)
    assert table.names == tuple(b.name for b in model.bearings)
    rows = iter(table.films)
    n_ring = n_spin = 0
    for b, br in enumerate(model.bearings):
        if isinstance(br, LinearBearing):
            assert table.kinds[b] == BearingKind.LINEAR and table.of_bearing(b) == ()
            continue
        if isinstance(br, FloatingRingBearing):
            ring = table.ring_of(b)
            assert (ring.bearing, ring.mass_kg, ring.polar_inertia_kg_m2) == (
                br.name, br.ring_mass_kg, br.ring_polar_inertia_kg_m2)
            assert ring is table.rings[n_ring]
            spin = n_spin if br.kind == "full_floating" else -1
            assert ring.spin == spin
            n_ring += 1
            n_spin += spin >= 0
        for film, radius, bi, bo, si, so, fm in _expected(br):
            f = next(rows)
            assert (f.bearing, f.bearing_index, f.node, f.film) == (br.name, b, br.node, film)
            assert (f.inner_body, f.outer_body, f.inner_speed, f.outer_speed) == (bi, bo, si, so)
            assert f.model == FilmModel.SHORT
            assert (f.radius_m, f.length_m, f.clearance_m) == (radius, fm.length_m,
                                                               fm.clearance_m)
            assert f.viscosity_pa_s == film_viscosity(fm, model.oil)
            assert f.viscosity_source == ("oil" if fm.viscosity_pa_s is None else "film")
            assert f.ring == (n_ring - 1 if bi == Body.RING or bo == Body.RING else -1)
    assert next(rows, None) is None
    assert len(table.rings) == n_ring == len(model.floating_ring_bearings)


@pytest.mark.parametrize("name", MODELS)
def test_packed_rows_and_parameter_blocks_match_the_entries(name):
    table = film_table(load_model(name))
    assert table.ints.shape == (table.n_films, ft.FI_N) and not table.ints.flags.writeable
    assert not table.params.flags.writeable
    pos = 0
    for k, f in enumerate(table.films):
        row = table.ints[k]
        assert (row[ft.FI_BEARING], row[ft.FI_SLOT], row[ft.FI_MODEL]) == (
            f.bearing_index, f.slot, f.model)
        assert (row[ft.FI_INNER], row[ft.FI_OUTER], row[ft.FI_SPEED_INNER],
                row[ft.FI_SPEED_OUTER], row[ft.FI_RING], row[ft.FI_SPIN]) == (
            f.inner_body, f.outer_body, f.inner_speed, f.outer_speed, f.ring, f.spin)
        assert row[ft.FI_PAR] == pos and row[ft.FI_NPAR] == ft.SP_N  # blocks back to back
        block = table.params[pos:pos + row[ft.FI_NPAR]]
        assert block[ft.SP_RADIUS] == f.radius_m and block[ft.SP_LENGTH] == f.length_m
        assert block[ft.SP_CLEARANCE] == f.clearance_m
        assert block[ft.SP_VISCOSITY] == f.viscosity_pa_s
        pos += row[ft.FI_NPAR]
    assert pos == table.params.size


def test_offsets_and_codes_are_distinct_and_shared_by_the_kernels():
    assert sorted(getattr(ft, n) for n in dir(ft) if n.startswith("FI_") and n != "FI_N") == \
        list(range(ft.FI_N))
    assert sorted(getattr(ft, n) for n in dir(ft) if n.startswith("SP_") and n != "SP_N") == \
        list(range(ft.SP_N))
    # the compiled kernels use the same codes (ints of the enums)
    assert FK.FM_SHORT == FilmModel.SHORT
    assert (SK.BT_LINEAR, SK.BT_PLAIN, SK.BT_FRB_FULL, SK.BT_FRB_SEMI) == tuple(BearingKind)
    assert (SK.BODY_JOURNAL, SK.BODY_RING, SK.BODY_HOUSING) == tuple(Body)
    assert (SK.SPEED_ZERO, SK.SPEED_ROTOR, SK.SPEED_RING) == tuple(Speed)
    from turbodyn.bearings import _equilibrium_kernels as EK
    assert (EK.B_LINEAR, EK.B_PLAIN, EK.B_FRB_FULL, EK.B_FRB_SEMI) == tuple(BearingKind)
    # the packed blocks of the run-up do not overlap
    p_slots = [getattr(SK, n) for n in dir(SK) if n.startswith(("P_N", "O_"))
               or n in ("P_HOUSING", "P_ARC", "P_RMODE")]
    assert len(set(p_slots)) == len(p_slots) and max(p_slots) < SK.P_BEARINGS


def test_dispatch_on_the_film_model_is_the_short_film_kernel():
    par = np.array([9.0, 5.5e-3, 6.5e-3, 3.4e-5, 6.4e-3])  # block at offset 1
    args = (1.1e-5, -0.7e-5, 0.02, -0.01, 2e3, 700.0, 0, 0)
    got = FK.film_model_forces(int(FilmModel.SHORT), par, 1, *args)
    # the same kernel, compiled into another function: equal up to the compiler's choices
    np.testing.assert_allclose(got, FK.film_forces(*args[:6], *par[1:], *args[6:]), rtol=1e-13)
    w1, w2 = np.empty((4, 7)), np.empty((4, 7))
    assert FK.film_model_jacobian(int(FilmModel.SHORT), par, 1, *args, w1)
    FK.film_jacobian(*args[:6], *par[1:], *args[6:], w2)
    np.testing.assert_allclose(w1, w2, rtol=1e-13, atol=1e-13 * np.abs(w2).max())
    assert all(math.isnan(v) for v in FK.film_model_forces(99, par, 1, *args))
    assert not FK.film_model_jacobian(99, par, 1, *args, w1) and np.isnan(w1).all()


def test_the_numpy_twin_names_a_reynolds_film_it_cannot_evaluate():
    """Every cavitation model of a Reynolds film has a table today; an entry with another
    (built by hand) gets an error naming its film table and its cavitation, not a stub."""
    from turbodyn.bearings.film import film_model_forces_reference
    from turbodyn.errors import AnalysisInputError
    m = load_model("seed", overrides=['bearings.FRB1.inner.film_model="reynolds"',
                                      "bearings.FRB1.inner.mesh=[32, 8]"])
    entry = film_table(m).film("FRB1", "inner")
    odd = dataclasses.replace(entry, cavitation="none")
    with pytest.raises(AnalysisInputError, match=r"bearings\.FRB1\.inner.*'none'"):
        film_model_forces_reference(odd, 1e-6, 0.0, 0.0, 0.0, 1e3, 300.0)


def test_run_up_packs_the_table():
    model = load_model("seed")
    s = build_system(model)
    table = s.films
    assert table == film_table(model)
    o = s.pi[SK.O_FILMS]
    assert s.pi[SK.P_NFILM] == table.n_films
    assert np.array_equal(s.pi[o:o + table.ints.size].reshape(table.ints.shape), table.ints)
    op = s.pi[SK.O_FPAR]
    assert np.array_equal(s.pf[op:op + table.params.size], table.params)
    orp = s.pi[SK.O_RING]
    for k, r in enumerate(table.rings):
        assert s.pf[orp + SK.NRPAR * k + SK.RP_INV_MASS] == 1.0 / r.mass_kg
        assert s.pf[orp + SK.NRPAR * k + SK.RP_INV_INERTIA] == 1.0 / r.polar_inertia_kg_m2


# --- viscosity: one source (a film without its own viscosity has the oil's) -------------------

def _frb_model(inner_mu=None, outer_mu=5e-3, oil_mu=0.01):
    d = {"model": {"name": "v"},
         "materials": {"steel": {"density_kg_m3": 7800, "youngs_modulus_gpa": 200,
                                 "poisson_ratio": 0.3}},
         "shaft": {"sections": [{"length_mm": 100, "outer_diameter_mm": 11,
                                 "material": "steel", "elements": 2}]},
         "bearings": {},
         "oil": {"viscosity_pa_s": oil_mu}}
    for name, node in (("a", 1), ("b", 3)):
        inner = {"clearance_um": 34, "length_mm": 6.5}
        if inner_mu is not None:
            inner["viscosity_pa_s"] = inner_mu
        d["bearings"][name] = {"type": "floating_ring", "kind": "full_floating", "node": node,
                               "journal_radius_mm": 5.5,
                               "ring_outer_radius_mm": 8.0, "ring_mass_kg": 7.2e-3,
                               "inner": inner,
                               "outer": {"clearance_um": 74, "length_mm": 9,
                                         "viscosity_pa_s": outer_mu}}
    return d


def test_film_without_viscosity_keeps_none_and_takes_the_oils():
    m = model_from_dict(_frb_model())
    raw = m.bearings[0]
    assert raw.inner.viscosity_pa_s is None and raw.outer.viscosity_pa_s == 5e-3
    assert film_viscosity(raw.inner, m.oil) == 0.01
    assert m.bearing("a").inner.viscosity_pa_s == 0.01  # resolved view
    f = film_table(m).film("a", "inner")
    assert (f.viscosity_pa_s, f.viscosity_source) == (0.01, "oil")
    assert film_table(m).film("a", "outer").viscosity_source == "film"


def test_round_trip_keeps_the_film_viscosity_the_oils():
    m = model_from_dict(_frb_model())
    text = dump_model(m)
    back = loads_model(text)
    assert back == m and back.bearings[0].inner.viscosity_pa_s is None
    assert dump_model(back) == text
    # the film table says 'viscosity_pa_s' once per film that has its own
    assert text.count("viscosity_pa_s") == 1 + 2  # the oil and the two outer films


def test_set_oil_viscosity_reaches_the_films_that_have_none():
    d = _frb_model()
    base = model_from_dict(d)
    m = model_from_dict(copy.deepcopy(d), ["oil.viscosity_pa_s=0.02"])
    assert film_table(m).film("a", "inner").viscosity_pa_s == 0.02
    assert film_table(m).film("a", "outer").viscosity_pa_s == 5e-3  # its own stays
    e0 = static_equilibrium(base, 2 * np.pi * 1000)
    e1 = static_equilibrium(m, 2 * np.pi * 1000)
    assert e1["a"].inner.eccentricity_ratio < e0["a"].inner.eccentricity_ratio


def test_replacing_the_oil_reaches_every_analysis():
    m = model_from_dict(_frb_model())
    thick = dataclasses.replace(m, oil=Oil(viscosity_pa_s=0.02))
    assert film_table(thick).film("b", "inner").viscosity_pa_s == 0.02
    assert thick.bearing("b").inner.viscosity_pa_s == 0.02
    # the same as giving the films that viscosity explicitly
    explicit = model_from_dict(_frb_model(inner_mu=0.02))
    w = 2 * np.pi * 1500
    a, b = static_equilibrium(thick, w), static_equilibrium(explicit, w)
    for name in ("a", "b"):
        assert a[name].inner.eccentricity_ratio == b[name].inner.eccentricity_ratio
        assert a[name].ring_speed_ratio == b[name].ring_speed_ratio
    s_thick, s_explicit = build_system(thick), build_system(explicit)
    assert np.array_equal(s_thick.pf, s_explicit.pf)
    # and it differs from the thinner oil
    assert static_equilibrium(m, w)["a"].inner.eccentricity_ratio != \
        a["a"].inner.eccentricity_ratio


def test_bearing_films_needs_the_oil_for_a_film_without_viscosity():
    from turbodyn.bearings.film import bearing_films
    m = model_from_dict(_frb_model())
    with pytest.raises(ValueError, match="pass oil=model.oil"):
        bearing_films(m.bearings[0])
    assert bearing_films(m.bearings[0], m.oil)["inner"].viscosity_pa_s == 0.01
    assert bearing_films(m.bearing("a"))["inner"].viscosity_pa_s == 0.01
