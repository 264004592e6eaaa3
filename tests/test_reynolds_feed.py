"""Oil feed of a finite-length film: feed geometry in the model file, supply pressure as a
boundary condition of the direct solver, the fed film's table (half-Sommerfeld), every analysis
with a fed film, and the per-film pressure-field output (docs/film_model.md sections 7.3, 7.8,
7.9)."""
from __future__ import annotations

import math

import numpy as np
import pytest

import turbodyn as td
from _analyses import assert_linear_and_runup_analyses_run
from _feeds import feed_overrides, jacobian_error
from turbodyn.bearings import reynolds_table as rt
from turbodyn.bearings._reynolds_fed import hole_positions
from turbodyn.bearings.film import FilmGeometry, film_model_forces_reference
from turbodyn.bearings.film_table import FilmModel, film_table
from turbodyn.bearings.reynolds import feed_cells, solve_reynolds
from turbodyn.cli.main import main
from turbodyn.errors import ModelError
from turbodyn.model.components import Feed
from turbodyn.model.io import dump_model, load_model, loads_model
from turbodyn.numerics.jit import compiled

R, L, C, MU = 0.0055, 0.0065, 34e-6, 6.4e-3
FILM = FilmGeometry(R, L, C, MU)
MESH = (48, 16)
CAVS = ("half_sommerfeld", "reynolds_swift_stieber", "mass_conserving")
GROOVE = Feed("groove", 0.0, 1.0e-3)
HOLES = Feed("holes", 0.0, None, 4, 1.0e-3, 0.3)


def fed_overrides(films, feed="groove", cavitation="half_sommerfeld", mesh=MESH):
    return feed_overrides(films, feed, cavitation, mesh)


FRB2 = ["bearings.FRB2.inner", "bearings.FRB2.outer"]


# --- model file ---------------------------------------------------------------------------

def test_feed_fields_read_and_round_trip():
    # (mass_conserving: no table to build for the film table below)
    m = load_model("seed", overrides=fed_overrides(["bearings.FRB1.inner"], "holes",
                                                   "mass_conserving")
                   + ["bearings.FRB1.inner.feed_hole_angle_deg=30.0",
                      "bearings.FRB1.inner.feed_axial_position_mm=0.5"]
                   + fed_overrides(["bearings.FRB1.outer"], "groove", "mass_conserving"))
    inner, outer = m.bearing("FRB1").inner, m.bearing("FRB1").outer
    assert inner.feed == Feed("holes", 0.5e-3, None, 4, 1.0e-3, math.radians(30.0))
    assert outer.feed == Feed("groove", 0.0, 1.0e-3)
    back = loads_model(dump_model(m))
    assert back.bearing("FRB1").inner == inner and back.bearing("FRB1").outer == outer
    t = film_table(m)
    assert t.film("FRB1", "inner").supply_pressure_pa == m.oil.supply_pressure_pa == 3.0e5
    assert t.film("FRB2", "inner").supply_pressure_pa == 0.0  # no feed: no supply


@pytest.mark.parametrize("overrides, field, words", [
    (['bearings.FRB1.inner.feed="groove"'], "feed", 'needs film_model = "reynolds"'),
    (['bearings.FRB1.inner.film_model="reynolds"', 'bearings.FRB1.inner.feed="slot"'], "feed",
     "must be one of"),
    (['bearings.FRB1.inner.film_model="reynolds"', 'bearings.FRB1.inner.feed="groove"'],
     "feed_groove_width_mm", "required"),
    (['bearings.FRB1.inner.film_model="reynolds"', 'bearings.FRB1.inner.feed="groove"',
      "bearings.FRB1.inner.feed_groove_width_mm=1.0", "bearings.FRB1.inner.feed_holes=2"],
     "feed_holes", 'not used with feed = "groove"'),
    (['bearings.FRB1.inner.film_model="reynolds"', 'bearings.FRB1.inner.feed="holes"',
      "bearings.FRB1.inner.feed_holes=0", "bearings.FRB1.inner.feed_hole_diameter_mm=1.0"],
     "feed_holes", "1 .. 64"),
    (['bearings.FRB1.inner.film_model="reynolds"', 'bearings.FRB1.inner.feed="holes"',
      "bearings.FRB1.inner.feed_holes=2", "bearings.FRB1.inner.feed_hole_diameter_mm=-1.0"],
     "feed_hole_diameter_mm", "must be > 0"),
    (['bearings.FRB1.inner.film_model="reynolds"', 'bearings.FRB1.inner.feed="groove"',
      "bearings.FRB1.inner.feed_groove_width_mm=1.0",
      "bearings.FRB1.inner.feed_axial_position_mm=3.0"],
     "feed_groove_width_mm", "must lie inside the film"),
])
def test_bad_feed_fields_are_named(overrides, field, words):
    with pytest.raises(ModelError) as exc:
        load_model("seed", overrides=overrides)
    text = str(exc.value)
    assert f"bearings.FRB1.inner.{field}" in text and words in text, text


# --- direct solver ------------------------------------------------------------------------

@pytest.mark.parametrize("cav", CAVS)
def test_groove_flow_is_the_axial_poiseuille_flow_and_a_concentric_film_carries_nothing(cav):
    """A circumferential groove at z_g, width w, held at p_s: where nothing turns (or the film
    is concentric, h = C: the Couette flux has no divergence) p is linear in z on each land,
    and each land carries the axial Poiseuille flow
    Q = p_s / l int_0^2pi h^3 / (12 mu) R dt = 2 pi R C^3 (1 + 3 eps^2 / 2) p_s / (12 mu l),
    l = L/2 -+ z_g - w/2. The mesh puts the groove's edges at cell centres (20 axial cells,
    the groove over three), where the discrete field is exact."""
    nz = 20
    dz = L / nz
    feed = Feed("groove", 2.5 * dz, 2.0 * dz)
    ps = 2.0e5
    lands = (L / 2 - 2.5 * dz - dz, L / 2 + 2.5 * dz - dz)
    for eps, w in ((0.0, 3000.0), (0.6, 0.0)):
        s = solve_reynolds(eps * C, 0.0, 0.0, 0.0, w, 0.4 * w, FILM, cavitation=cav,
                           mesh=(48, nz), feed=feed, supply_pressure_pa=ps)
        q = 2 * math.pi * R * C ** 3 * (1 + 1.5 * eps ** 2) * ps / (12 * MU) * sum(
            1 / lnd for lnd in lands)
        assert s.supply_flow_m3_s == pytest.approx(q, rel=1e-9)
        assert s.side_leakage_m3_s == pytest.approx(q, rel=1e-9)
        # no load: symmetric about the line of centres (eccentric, at rest) or concentric
        assert abs(complex(s.fx_n, s.fy_n)) < 1e-9 * ps * 2 * math.pi * R * L


def test_a_centred_groove_in_a_coarse_mesh_converges_to_the_closed_form():
    """Groove edges between cell centres: the fed band is the cells whose centre lies inside
    the groove, so its effective edge lies up to one cell inside the true one; each land's
    effective length l_eff is in [l, l + dz) and the flow ratio l / l_eff in (1 - dz / l, 1]:
    the error is below dz / l and shrinks as the mesh is refined."""
    ps, w = 1.0e5, 1.0e-3
    q = 2 * (2 * math.pi * R * C ** 3 * ps / (12 * MU * (L / 2 - w / 2)))
    errs = []
    for nz in (16, 32, 64, 128):
        s = solve_reynolds(0.0, 0.0, 0.0, 0.0, 1000.0, 0.0, FILM, cavitation="half_sommerfeld",
                           mesh=(16, nz), feed=GROOVE, supply_pressure_pa=ps)
        err = abs(s.supply_flow_m3_s / q - 1)
        assert s.supply_flow_m3_s <= q * (1 + 1e-9)
        assert err < (L / nz) / (L / 2 - w / 2)
        errs.append(err)
    assert errs[-1] < 0.2 * errs[0]


def test_hole_cells():
    """A hole smaller than a cell is the one cell nearest its centre; a large hole covers the
    cells whose centre lies inside it, their area tends to pi d^2 / 4 as the mesh refines."""
    tiny = Feed("holes", 0.0, None, 3, 1e-6, 0.1)
    m = feed_cells(tiny, R, L, 48, 16)
    assert m.sum() == 3
    dt = 2 * math.pi / 48
    i, j = np.nonzero(m)
    assert set(i) == {round((0.1 + 2 * math.pi * k / 3) / dt) % 48 for k in range(3)}
    assert set(j) == {7}  # z = 0 is a face between rows 7 and 8: the first nearest centre
    big = Feed("holes", 0.0, None, 1, 3.0e-3, 0.0)
    errs = []
    for nt, nz in ((96, 16), (192, 32), (384, 64), (768, 128)):
        area = feed_cells(big, R, L, nt, nz).sum() * R * 2 * math.pi / nt * L / nz
        errs.append(abs(area / (math.pi * 1.5e-3 ** 2) - 1))
    assert errs[-1] < 0.02 and errs[-1] < errs[0]


def test_a_fed_mass_conserving_film_conserves_mass():
    """JFO with holes at 2 bar: all the oil the feed delivers leaves through the film ends."""
    s = solve_reynolds(0.3 * C, -0.5 * C, 0.0, 0.0, 5000.0, 1500.0, FILM,
                       cavitation="mass_conserving", mesh=MESH, feed=HOLES,
                       supply_pressure_pa=2.0e5, feed_angle_rad=0.4)
    assert s.supply_flow_m3_s > 0.0 and s.cavitated_fraction > 0.0
    assert abs(s.supply_flow_m3_s - s.side_leakage_m3_s) < 1e-8 * s.side_leakage_m3_s
    assert s.fill.min() >= 0.0 and s.fill.max() <= 1.0
    assert np.all(s.pressure_pa[s.fed] == 2.0e5) and np.all(s.fill[s.fed] == 1.0)


@pytest.mark.parametrize("cav", CAVS)
def test_a_fed_film_is_its_mirror_image_when_the_surfaces_reverse(cav):
    """Reversing both surface speeds and reflecting the state and the holes about the x axis
    gives the reflected film (holes are not symmetric about the line of centres: a solver that
    mirrors the problem must mirror the feed too)."""
    st = (0.3 * C, -0.5 * C, 0.0, 0.0, 5000.0, 1500.0)
    a = solve_reynolds(*st, FILM, cavitation=cav, mesh=MESH, feed=HOLES,
                       supply_pressure_pa=2.0e5, feed_angle_rad=0.4)
    mirrored = Feed("holes", 0.0, None, 4, 1.0e-3, -HOLES.hole_angle_rad)
    b = solve_reynolds(st[0], -st[1], 0.0, 0.0, -5000.0, -1500.0, FILM, cavitation=cav,
                       mesh=MESH, feed=mirrored, supply_pressure_pa=2.0e5, feed_angle_rad=-0.4)
    assert b.fx_n == pytest.approx(a.fx_n, rel=1e-8) and b.fy_n == pytest.approx(-a.fy_n, rel=1e-8)
    assert b.supply_flow_m3_s == pytest.approx(a.supply_flow_m3_s, rel=1e-8)


@pytest.mark.parametrize("cav", CAVS)
def test_supply_pressure_to_zero_recovers_the_ambient_fed_film(cav):
    st = (0.2 * C, -0.6 * C, 0.0, 0.0, 4000.0, 1000.0)
    base = solve_reynolds(*st, FILM, cavitation=cav, mesh=MESH, feed=HOLES)
    for ps in (1.0, 1e-3):  # Pa, against a peak of ~1e6 Pa
        s = solve_reynolds(*st, FILM, cavitation=cav, mesh=MESH, feed=HOLES,
                           supply_pressure_pa=ps)
        assert abs(complex(s.fx_n - base.fx_n, s.fy_n - base.fy_n)) < 1e-4 * abs(
            complex(base.fx_n, base.fy_n))
    assert np.all(base.pressure_pa[base.fed] == 0.0)


def test_power_loss_is_the_torques_times_the_speeds():
    s = solve_reynolds(0.2 * C, -0.5 * C, 0.0, 0.0, 4000.0, 1000.0, FILM,
                       cavitation="half_sommerfeld", mesh=MESH, feed=GROOVE,
                       supply_pressure_pa=3e5)
    # Petroff: the full-film Couette dissipation mu (R dw)^2 / h over the film, order check
    assert s.power_loss_w == pytest.approx(-(s.torque_inner_n_m * 4000.0
                                             + s.torque_outer_n_m * 1000.0), rel=1e-12)
    petroff = MU * (R * 3000.0) ** 2 / C * 2 * math.pi * R * L
    assert 0.9 * petroff < s.power_loss_w < 1.5 * petroff


# --- table of a fed half-Sommerfeld film ---------------------------------------------------

def _fed_entry(feed, ps):
    m = load_model("seed", overrides=fed_overrides(["bearings.FRB1.inner"],
                                                   feed.kind) + [
        f"oil.supply_pressure_bar={ps / 1e5}"])
    t = film_table(m)
    f = t.film("FRB1", "inner")
    return t, f, int(t.ints[t.films.index(f), 9])


def _direct_averaged(feed, st, ps, ph):
    """The direct solver averaged over the hole positions the table averages over."""
    if feed.kind == "groove":
        s = solve_reynolds(*st, FILM, cavitation="half_sommerfeld", mesh=MESH, feed=feed,
                           supply_pressure_pa=ps)
        return complex(s.fx_n, s.fy_n)
    F = 0.0
    for a in hole_positions(feed, rt.N_HOLE_AVG, MESH[0]):
        s = solve_reynolds(*st, FILM, cavitation="half_sommerfeld", mesh=MESH, feed=feed,
                           supply_pressure_pa=ps, feed_angle_rad=a + ph - feed.hole_angle_rad)
        F += complex(s.fx_n, s.fy_n) / rt.N_HOLE_AVG
    return F


@pytest.mark.parametrize("feed", [Feed("groove", 0.0, 1.0e-3),
                                  Feed("holes", 0.0, None, 4, 1.0e-3, 0.0)],
                         ids=["groove", "holes"])
def test_fed_table_against_the_direct_solver(feed):
    """Random states (both surfaces turning, squeeze, eps <= 0.8) and supply ratios from
    drive-dominated to supply-dominated: force within 1 % of |F|."""
    t, f, o = _fed_entry(feed, 3.0e5)
    k = compiled("turbodyn.bearings._film_kernels")
    rng = np.random.default_rng(7)
    for n in range(8):
        eps, ph = rng.uniform(0.05, 0.8), rng.uniform(0, 2 * math.pi)
        wi = 10 ** rng.uniform(1.5, 3.7)
        wo = rng.uniform(0.0, 0.5) * wi
        v = rng.normal(size=2) * 0.1 * C * wi
        st = (eps * C * math.cos(ph), eps * C * math.sin(ph), v[0], v[1], wi, wo)
        fx, fy, _, _ = k.film_model_forces(int(FilmModel.REYNOLDS), t.params, o, *st, 0, 0)
        F = _direct_averaged(feed, st, 3.0e5, ph)
        assert abs(complex(fx, fy) - F) < 0.01 * abs(F), (n, eps, wi)


def test_fed_kernel_is_its_twin_and_its_jacobian_is_the_interpolants_derivative():
    t, f, o = _fed_entry(HOLES, 3.0e5)
    k = compiled("turbodyn.bearings._film_kernels")
    rng = np.random.default_rng(11)
    for _ in range(4):
        eps, ph = rng.uniform(0.05, 0.85), rng.uniform(0, 2 * math.pi)
        st = np.array([eps * C * math.cos(ph), eps * C * math.sin(ph),
                       *(rng.normal(size=2) * C * 300), rng.uniform(100, 5000),
                       rng.uniform(0, 1500)])
        v = np.array(k.film_model_forces(1, t.params, o, *st, 1, 0))
        ref = np.array([float(a) for a in film_model_forces_reference(f, *st, 1, 0)])
        assert np.max(np.abs(v - ref)) < 1e-10 * np.max(np.abs(ref))
        for h in (1e-4, 5e-5):
            assert jacobian_error(k, t.params, o, st, 1, h) < 1e-5


# --- analyses -------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def seed_fed():
    return load_model("seed", overrides=fed_overrides(FRB2[:1], "holes")
                      + fed_overrides(FRB2[1:], "groove"))


def test_every_analysis_accepts_fed_films(seed_fed):
    speeds = td.rpm(np.array([60e3, 120e3]))
    eq = td.static_equilibrium(seed_fed, speeds[1])
    assert 0.0 < eq.bearings["FRB2"].ring_speed_ratio < 1.0
    assert_linear_and_runup_analyses_run(seed_fed, speeds)


def test_the_supply_pressure_moves_the_equilibrium_and_vanishes_with_it(seed_fed):
    """p_s -> 0 recovers the film fed at ambient pressure through the same feed; 3 bar pushes
    the films towards the centre at high speed (seed: the outer film with the groove)."""
    w = td.rpm(150e3)
    e = {}
    for ps in (0.0, 1e-4, 3.0):
        m = load_model("seed", overrides=fed_overrides(FRB2[:1], "holes")
                       + fed_overrides(FRB2[1:], "groove") + [f"oil.supply_pressure_bar={ps}"])
        e[ps] = td.static_equilibrium(m, w).bearings["FRB2"].outer.eccentricity_ratio
    assert e[1e-4] == pytest.approx(e[0.0], rel=1e-4)
    assert e[3.0] != pytest.approx(e[0.0], rel=1e-3)


# (fed Swift-Stieber and mass-conserving films in the analyses: tests/test_reynolds_fed_cavitation.py)


# --- pressure-field output --------------------------------------------------------------------

def test_pressure_fields_integrate_to_their_force_and_match_the_equilibrium(seed_fed, tmp_path):
    w = td.rpm(120e3)
    fields = td.film_pressure_fields(seed_fed, w)
    assert set(fields) == {"FRB2.inner", "FRB2.outer"}
    for name, ds in fields.items():
        assert ds["pressure_pa"].attrs["units"] == "Pa"
        assert ds["supply_flow_l_min"].attrs["units"] == "l/min"
        assert np.all(np.diff(ds.angle_deg.values) > 0)
        th = np.radians(ds.angle_deg.values)[:, None]
        a = ds.attrs["cell_area_m2"]
        fx = -float((ds.pressure_pa * np.cos(th)).sum()) * a
        fy = -float((ds.pressure_pa * np.sin(th)).sum()) * a
        load = math.hypot(ds.force_x_n.item(), ds.force_y_n.item())
        assert math.hypot(fx - ds.force_x_n.item(), fy - ds.force_y_n.item()) < 1e-9 * load
        eq = complex(ds.equilibrium_force_x_n.item(), ds.equilibrium_force_y_n.item())
        tol = 0.01 if name == "FRB2.outer" else 0.05  # groove: the table; holes: + ripple
        assert abs(complex(fx, fy) - eq) < tol * abs(eq)
        assert ds.power_loss_w.item() > 0.0 and ds.supply_flow_l_min.item() > 0.0
    assert main(["equilibrium", "seed", "--speed-rpm", "120000", "--pressure-fields",
                 str(tmp_path / "pf")] + sum((["--set", s] for s in
                                              fed_overrides(FRB2[1:], "groove")), [])) == 0
    back = td.load_dataset(tmp_path / "pf" / "FRB2_outer.nc")
    assert back["pressure_pa"].attrs["units"] == "Pa"
