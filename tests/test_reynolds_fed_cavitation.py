"""Tables of fed Swift-Stieber and mass-conserving (JFO) films (a groove or holes at the supply
pressure; docs/film_model.md sections 7.8 and 7.11): against the direct solver with the same
feed, their limits (full supply: the full film; no supply: the film fed at ambient pressure
through the same feed), the compiled kernel against its twin and its derivatives, and every
analysis with such films. Coarse meshes, so that the tables build in seconds."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import turbodyn as td
from _analyses import assert_linear_and_runup_analyses_run
from _feeds import feed_overrides, jacobian_error
from turbodyn.bearings import reynolds_table as rt
from turbodyn.bearings import _reynolds_fed as rf
from turbodyn.bearings._reynolds_fed import hole_positions
from turbodyn.bearings.film import (CouetteArc, FilmGeometry, FilmOptions,
                                   film_model_forces_reference)
from turbodyn.bearings.film_table import FilmModel, film_table, require_compiled_film_models
from turbodyn.bearings.reynolds import solve_reynolds
from turbodyn.errors import AnalysisInputError
from turbodyn.model.components import Feed
from turbodyn.model.io import load_model
from turbodyn.numerics.jit import compiled

R, L, C, MU = 0.0055, 0.0065, 34e-6, 6.4e-3     # the seed's FRB1 inner film
FILM = FilmGeometry(R, L, C, MU)
LD = L / (2 * R)
MESH = (32, 8)
GROOVE = Feed("groove", 0.0, 1.0e-3)
HOLES = Feed("holes", 0.0, None, 4, 1.0e-3, 0.3)
FRB2 = ["bearings.FRB2.inner", "bearings.FRB2.outer"]


def table(cav, feed, mesh=MESH):
    return rt.reynolds_table(LD, cav, mesh, feed=rt.nondimensional_feed(feed, R))


def direct(st, cav, feed, ps, mesh=MESH, film=FILM):
    """The direct solver, for holes averaged over the hole positions the table averages over
    (the line of centres at angle ph: the positions relative to it)."""
    ph = math.atan2(st[1], st[0])
    angles = ([0.0] if feed.kind == "groove" else
              [a + ph - feed.hole_angle_rad
               for a in hole_positions(feed, rt.N_HOLE_AVG_CAV, mesh[0])])
    F = 0.0
    for a in angles:
        s = solve_reynolds(*st, film, cavitation=cav, mesh=mesh, feed=feed,
                           supply_pressure_pa=ps, feed_angle_rad=a)
        F += complex(s.fx_n, s.fy_n) / len(angles)
    return F


def drive(st):
    """(a, b) of the drive in the frame of the line of centres, and |d| (docs 7.8, 7.11)."""
    x, y, vx, vy, wi, wo = st
    e = math.hypot(x, y)
    vr, vt = (x * vx + y * vy) / e, (x * vy - y * vx) / e
    sd = math.sin(math.pi / MESH[0]) / (math.pi / MESH[0])
    a = sd * e / C * (wi + wo) - 2 * vt / C
    b = 2 * vr / C
    return a, b, math.hypot(a, b)


def fed_overrides(films, feed, cavitation, mesh=MESH):
    return feed_overrides(films, feed, cavitation, mesh)


@pytest.mark.parametrize("eps", [0.9, 0.95])
def test_fed_table_near_full_supply_at_large_eccentricity_keeps_the_sign_of_the_force(eps):
    """A groove-fed mass-conserving film at large eps, a supply ratio s = 0.93 just below the
    kink s* (where the supply first keeps the film full: close to 1 at large eps), receding
    squeeze in the layer (z = a / (eps |b|) = 0.3, 1, 3): the drive part H of the force grows
    like 1 / (1 - s) below the kink up to the full film's H(1), and a cubic in s
    through H overshot between the last nodes, giving forces of the wrong sign (218-500 % off
    on 64 x 16, at states a fed run-up visited; on this 32 x 8 table up to 105 % at s 0.93 and
    482 % at s 0.96). Interpolated as G = (1 - s) H (bounded), the table is within 4 % of the
    direct solver at s 0.93 (measured 1.6-3.2 %) and within 30 % at s 0.96 (measured
    12-24 %: the kink lies in the last interval of s nodes, 0.92 .. 0.98; an s coordinate
    that follows the kink would be needed for 1 %, docs/film_model.md 7.8)."""
    t = table("mass_conserving", GROOVE)
    sd = math.sin(math.pi / MESH[0]) / (math.pi / MESH[0])
    sig = 3e5 * C ** 2 / (MU * R ** 2)
    for s, tol in ((0.93, 0.04), (0.96, 0.30)):
        d0 = sig * (1 - s) / s
        for z in (0.3, 1.0, 3.0):
            th = math.atan(1.0 / (z * eps))
            a, b = d0 * math.cos(th), -d0 * math.sin(th)
            st = (eps * C, 0.0, b * C / 2, 0.0, a / (sd * eps), 0.0)
            fx, fy, _, _ = rt.table_forces_reference(t, *st, R, L, C, MU,
                                                     supply_pressure_pa=3e5)
            F = direct(st, "mass_conserving", GROOVE, 3e5)
            assert abs(complex(float(fx), float(fy)) - F) < tol * abs(F), (eps, s, z)


@pytest.mark.parametrize("cav, feed", [("mass_conserving", GROOVE), ("mass_conserving", HOLES),
                                       ("reynolds_swift_stieber", GROOVE)],
                         ids=["jfo-groove", "jfo-holes", "ss-groove"])
def test_fed_table_against_the_direct_solver(cav, feed):
    """Random states (eps 0.1 .. 0.8, both surfaces turning, squeeze and whirl) at supply
    ratios s = sigma / (|d| + sigma) from 0.05 to 0.95: the table's force within 1 % of the
    direct solver's (2.5 % above eps 0.6 on this coarse mesh), outside the layer about pure squeeze (|a| < 5 eps |b|) of the
    mass-conserving film (docs 7.11: the fold)."""
    t = table(cav, feed)
    rng = np.random.default_rng(23)
    n = 0
    while n < 10:
        eps, ph = rng.uniform(0.1, 0.8), rng.uniform(0, 2 * math.pi)
        wi = 10 ** rng.uniform(2.0, 3.5)
        wo = rng.uniform(-0.3, 0.6) * wi
        v = rng.normal(size=2) * 0.15 * C * wi
        st = (eps * C * math.cos(ph), eps * C * math.sin(ph), v[0], v[1], wi, wo)
        a, b, d = drive(st)
        if cav == "mass_conserving" and abs(a) < 5 * eps * abs(b):
            continue
        s = rng.uniform(0.05, 0.95)
        ps = s / (1 - s) * d * MU * R ** 2 / C ** 2
        fx, fy, _, _ = rt.table_forces_reference(t, *st, R, L, C, MU, supply_pressure_pa=ps)
        F = direct(st, cav, feed, ps)
        # 1 % up to eps 0.6; above, the direct solver's own ripple on this coarse mesh (the
        # cavitation boundary crosses whole cells) and the kink in s (docs 7.8): 4 % (2.5 %
        # before the force outputs were interpolated in s as (1 - s) H, which took the errors
        # in the receding layer at large eps from up to 700 % to up to 38 %: the next test;
        # the kink's interval then gives 3.7 % at eps 0.80, s 0.945 here)
        tol = 0.01 if eps <= 0.6 else 0.04
        assert abs(complex(float(fx), float(fy)) - F) < tol * abs(F), (n, eps, s)
        n += 1


def test_with_a_supply_that_keeps_the_film_full_the_cavitation_models_agree():
    """At s = 1 (the supply alone) every cell is pressurised: the drive part of the fed
    Swift-Stieber and mass-conserving tables is the full film's, that of the fed
    half-Sommerfeld table (an independent route: sparse LU of the full grid there, banded
    LU of the folded, reordered film here)."""
    hs = table("half_sommerfeld", GROOVE)
    ss = table("reynolds_swift_stieber", GROOVE)
    jfo = table("mass_conserving", GROOVE)
    assert hs.s[-1] == ss.s[-1] == jfo.s[-1] == 1.0
    # the fed Swift-Stieber table's directions (half range, step 2 pi / 96 from -pi/2) are
    # half-Sommerfeld nodes
    k = np.rint(np.mod(ss.theta, 2 * np.pi) / (2 * np.pi / hs.theta.size)).astype(int)
    assert np.max(np.abs(np.angle(np.exp(1j * (hs.theta[k] - ss.theta))))) < 1e-12
    scale = np.max(np.abs(hs.g[:-1, :, -1]))
    assert np.max(np.abs(ss.g[:-1, :, -1] - hs.g[:-1, k, -1])) < 1e-9 * scale
    # the JFO table's directions are not the half-Sommerfeld nodes: through its interpolant
    # (periodic cubic in theta, 96 nodes: about 1e-4), at eps 0.2 .. 0.8
    rows = (jfo.eps > 0.2) & (jfo.eps < 0.8)
    for i in np.flatnonzero(rows):
        th = np.clip(rt.jfo_theta_of_sigma(jfo.eps[i], jfo.theta), -1.57, 1.57)
        psi_j = rt.table_values(jfo, jfo.eps[i], th, 1.0)[0]
        psi_h = rt.table_values(hs, jfo.eps[i], th, 1.0)[0]
        assert np.max(np.abs(psi_j - psi_h)) < 2e-3 * np.max(np.abs(psi_h))


def test_without_supply_pressure_the_groove_starves_the_mass_conserving_film():
    """s -> 0 is the film fed at ambient pressure through the same groove (the direct solver
    at p_s = 0), not the unfed film of the table without feed (which is fed with a full film
    along the line of maximum film thickness, the classic tables' convention): under pure
    rotation an ambient groove supplies nothing the lands could carry, the film drains and
    carries no load, while the unfed film carries its full load. The table's limit is the
    starved film."""
    t = table("mass_conserving", GROOVE)
    unfed = rt.reynolds_table(LD, "mass_conserving", MESH)
    for eps in (0.3, 0.6):
        st = (eps * C * 0.6, eps * C * 0.8, 0.0, 0.0, 2000.0, 500.0)
        f0 = rt.table_forces_reference(unfed, *st, R, L, C, MU)
        F0 = abs(complex(float(f0[0]), float(f0[1])))
        s = solve_reynolds(*st, FILM, cavitation="mass_conserving", mesh=MESH, feed=GROOVE,
                           supply_pressure_pa=0.0)
        assert abs(complex(s.fx_n, s.fy_n)) < 1e-6 * F0
        ft = rt.table_forces_reference(t, *st, R, L, C, MU, supply_pressure_pa=0.0)
        assert abs(complex(float(ft[0]), float(ft[1]))) < 1e-6 * F0
        # nothing is pressurised: the cavitated share is the whole film and the Couette torque
        # over the pressurised cells vanishes (table and direct solver), although the Newton
        # leaves round-off pressures (1e-15 .. 1e-10 Pa here) that would decide both
        arc = FilmOptions(couette_arc=CouetteArc.PRESSURISED)
        sp = solve_reynolds(*st, FILM, cavitation="mass_conserving", mesh=MESH, feed=GROOVE,
                            supply_pressure_pa=0.0, options=arc)
        t_full = MU * R ** 3 * L * 1500.0 * 2.0 * math.pi / C  # full-arc Couette torque (eps 0)
        assert sp.cavitated_fraction == 1.0 and np.all(sp.pressure_pa == 0.0)
        assert abs(sp.torque_inner_n_m) < 1e-6 * t_full
        fp = rt.table_forces_reference(t, *st, R, L, C, MU, couette_arc=1, supply_pressure_pa=0.0)
        assert abs(float(fp[2])) < 1e-6 * t_full and abs(float(fp[3])) < 1e-6 * t_full
        # a small supply (s = 0.2): the film carries again, as the direct solver's
        ps = 0.25 * drive(st)[2] * MU * R ** 2 / C ** 2
        ft = rt.table_forces_reference(t, *st, R, L, C, MU, supply_pressure_pa=ps)
        F = direct(st, "mass_conserving", GROOVE, ps)
        assert abs(complex(float(ft[0]), float(ft[1])) - F) < 0.01 * abs(F)
        assert 0.05 * F0 < abs(F) < F0


def test_fed_nodes_near_pure_receding_squeeze_are_the_direct_solvers_branch():
    """Near pure receding squeeze a fed mass-conserving film has more than one quasi-static
    solution (docs 7.8, 7.11; at small s the band reaches z = a / (eps |b|) = -0.5 and beyond);
    the direct solver takes the one reached from the Swift-Stieber film, and so must the
    table's nodes: at its node states (eps, theta, s exactly on nodes, where the patches give
    the node values) the table's force is the direct solver's, the same discrete equations
    (to 1e-6 of the force; an extrapolated start from the previous direction, the rule up to
    |z| = 0.5, reached a drained film, Phi = 0, at eps 0.117, z -0.51, s 0 on this mesh)."""
    t = table("mass_conserving", GROOVE)
    sd = math.sin(math.pi / MESH[0]) / (math.pi / MESH[0])
    checked = 0
    for i in (t.u.size - 4, t.u.size - 3, t.u.size - 2):
        eps = math.cos(math.exp(t.u[i]))
        cap = 0.5 * math.pi - rt.JFO_Z_MIN * eps
        th = np.clip(rt.jfo_theta_of_sigma(eps, t.theta), -cap, cap)
        for theta in th:
            z = math.cos(theta) / (eps * math.sin(theta)) if theta > 0 else math.inf
            if not 0.25 < z < 1.0:        # receding (theta > 0: b < 0), |z| in (0.25, 1)
                continue
            for s in t.s[:3]:
                dmag, wsum = 1000.0, 1000.0
                d = dmag * complex(math.cos(theta), -math.sin(theta))
                v = (d - wsum * sd * eps) * C / 2j
                st = (eps * C, 0.0, v.real, v.imag, 0.8 * wsum, 0.2 * wsum)
                ps = s / (1.0 - s) * dmag * MU * R ** 2 / C ** 2
                fx, fy, _, _ = rt.table_forces_reference(t, *st, R, L, C, MU,
                                                         supply_pressure_pa=ps)
                F = direct(st, "mass_conserving", GROOVE, ps)
                scale = MU * R * L ** 3 / (2 * C ** 2) * dmag
                assert abs(complex(float(fx), float(fy)) - F) < 1e-6 * scale, (eps, z, s)
                checked += 1
    assert checked >= 6


def _entry(cav, feed):
    m = load_model("seed", overrides=fed_overrides(["bearings.FRB1.inner"], feed.kind, cav))
    t = film_table(m)
    f = t.film("FRB1", "inner")
    return t, f, int(t.ints[t.films.index(f), 9])


@pytest.mark.parametrize("cav, feed", [("mass_conserving", GROOVE), ("mass_conserving", HOLES),
                                       ("reynolds_swift_stieber", GROOVE)],
                         ids=["jfo-groove", "jfo-holes", "ss-groove"])
def test_fed_kernel_is_its_twin_and_its_jacobian_is_the_interpolants_derivative(cav, feed):
    """Both fed tables with mirror images (half the directions): the mass-conserving one
    (stretched direction coordinate) and the Swift-Stieber one (not stretched)."""
    t, f, o = _entry(cav, feed)
    assert f.tabulated and f.supply_pressure_pa > 0.0
    assert f.centrifugal_head_kg_m > 0.0   # fed through the ring: d/d(omega_outer) has its term
    k = compiled("turbodyn.bearings._film_kernels")
    rng = np.random.default_rng(5)
    for n in range(6):   # backward Couette parts (mirrored drives) included
        eps, ph = rng.uniform(0.05, 0.85), rng.uniform(0, 2 * math.pi)
        st = np.array([eps * C * math.cos(ph), eps * C * math.sin(ph),
                       *(rng.normal(size=2) * C * 300), rng.uniform(-2000, 5000),
                       rng.uniform(-500, 1500)])
        for arc in (0, 1):
            v = np.array(k.film_model_forces(int(FilmModel.REYNOLDS), t.params, o, *st, arc, 0))
            ref = np.array([float(a) for a in film_model_forces_reference(f, *st, arc, 0)])
            assert np.max(np.abs(v - ref)) < 1e-10 * np.max(np.abs(ref))
        assert jacobian_error(k, t.params, o, st, 0, 1e-5) < 1e-5, n


# --- analyses -------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def seed_fed_jfo():
    """The seed with FRB2's films mass-conserving: the inner film fed by 4 holes through the
    ring, the outer by a groove in the housing, at the oil's 3 bar."""
    return load_model("seed", overrides=fed_overrides(FRB2[:1], "holes", "mass_conserving")
                      + fed_overrides(FRB2[1:], "groove", "mass_conserving"))


def test_every_analysis_runs_with_fed_mass_conserving_films(seed_fed_jfo):
    m = seed_fed_jfo
    speeds = td.rpm(np.array([60e3, 120e3]))
    eq = td.static_equilibrium(m, speeds[1])
    bs = eq.bearings["FRB2"]
    assert 0.0 < bs.ring_speed_ratio < 1.0
    # the equilibrium's film forces are the direct solver's (holes: averaged over their
    # positions) at the equilibrium state, to the table's error
    br = m.bearing("FRB2")
    films = {"inner": (FilmGeometry(br.journal_radius_m, br.inner.length_m,
                                    br.inner.clearance_m, br.inner.viscosity_pa_s),
                       br.inner.feed),
             "outer": (FilmGeometry(br.ring_outer_radius_m, br.outer.length_m,
                                    br.outer.clearance_m, br.outer.viscosity_pa_s),
                       br.outer.feed)}
    for key, (film, feed) in films.items():
        fs = getattr(bs, key)
        st = (*fs.position_m, 0.0, 0.0, fs.omega_inner_rad_s, fs.omega_outer_rad_s)
        # the feed pressure: the oil's, less the ring's centrifugal drop for the inner film
        p_feed = float(film_table(m).film("FRB2", key).supply_pressure_at(fs.omega_outer_rad_s))
        assert p_feed < m.oil.supply_pressure_pa if key == "inner" else p_feed == 3.0e5
        F = direct(st, "mass_conserving", feed, p_feed, film=film)
        assert abs(F - complex(*fs.force_n)) < 0.02 * fs.load_n, key
        # the pressure-field output solves the film at the same feed pressure
        ds = td.film_pressure_fields(m, speeds[1], equilibrium=eq)[f"FRB2.{key}"]
        assert ds.attrs["feed_pressure_pa"] == pytest.approx(p_feed, rel=1e-12)
        assert ds.attrs["supply_pressure_pa"] == m.oil.supply_pressure_pa
    assert_linear_and_runup_analyses_run(m, speeds)


def test_a_fed_swift_stieber_film_runs_in_the_equilibrium():
    m = load_model("seed", overrides=fed_overrides(["bearings.FRB1.outer"], "groove",
                                                   "reynolds_swift_stieber"))
    eq = td.static_equilibrium(m, td.rpm(100e3))
    assert 0.0 < eq.bearings["FRB1"].outer.eccentricity_ratio < 1.0


def test_a_reynolds_film_without_a_table_is_refused_by_the_analyses():
    """What stays unsupported: a cavitation model without a table (the direct solver's
    "none", not a model-file choice) is refused by name, with or without a feed."""
    m = load_model("seed", overrides=fed_overrides(["bearings.FRB1.outer"], "groove",
                                                   "mass_conserving"))
    t = film_table(m)
    films = tuple(dataclasses.replace(f, cavitation="none") if f.path == "bearings.FRB1.outer"
                  else f for f in t.films)
    with pytest.raises(AnalysisInputError) as exc:
        require_compiled_film_models(dataclasses.replace(t, films=films), "run-up")
    assert "bearings.FRB1.outer" in str(exc.value) and "'mass_conserving'" in str(exc.value)


def test_a_starved_fed_film_fails_with_the_supply_pressure_named(seed_fed_jfo):
    """At 0 bar the outer film's ambient groove starves it (the test above: no load), so the
    seed has no equilibrium; the error says why and which field to change, not only that the
    solver failed."""
    m = dataclasses.replace(seed_fed_jfo, oil=dataclasses.replace(seed_fed_jfo.oil,
                                                                   supply_pressure_pa=0.0))
    with pytest.raises(td.EquilibriumError) as info:
        td.static_equilibrium(m, td.rpm(100e3))
    msg = str(info.value)
    assert "starves" in msg and "oil.supply_pressure_bar" in msg and "FRB2" in msg
    # at the oil's 3 bar the same films carry (the previous test's equilibrium)
    assert 0.0 < td.static_equilibrium(seed_fed_jfo, td.rpm(100e3)).bearings[
        "FRB2"].ring_speed_ratio < 1.0


@pytest.mark.parametrize("pool", ["process", "thread"])
def test_a_fed_table_does_not_depend_on_the_number_of_workers(monkeypatch, pool):
    """The rows (eccentricities) of a fed Swift-Stieber / mass-conserving table are built in
    parallel (a process pool, or a thread pool where fork is not available): each row is the
    same sequence of operations, so the table with 2 workers equals the one with 1 exactly."""
    if pool == "thread":
        monkeypatch.setattr(rf.mp, "get_all_start_methods", lambda: ["spawn"])
    else:   # threads another test left idle would send the build to the thread pool
        if "fork" not in rf.mp.get_all_start_methods():
            pytest.skip("no fork start method on this platform (the thread pool is used)")
        monkeypatch.setattr(rf.threading, "active_count", lambda: 1)
    used = []
    real = rf.ProcessPoolExecutor if pool == "process" else rf.ThreadPoolExecutor

    def spy(*a, **k):
        used.append(k.get("max_workers"))
        return real(*a, **k)

    monkeypatch.setattr(rf, "ProcessPoolExecutor" if pool == "process" else "ThreadPoolExecutor",
                        spy)
    feed = rt.nondimensional_feed(Feed("holes", 0.0, None, 4, 1.0e-3, 0.0), 0.0055)
    tables = {}
    for cav in ("mass_conserving", "reynolds_swift_stieber"):
        for workers in ("1", "2"):
            monkeypatch.setenv("TURBODYN_NUM_THREADS", workers)
            tables[cav, workers] = rt.build_table(0.59, cav, (16, 6), n_u=4, n_theta=8,
                                                  feed=feed, n_s=5)
    assert used == [2, 2]           # the 2-worker builds ran on the pool, the others did not
    for cav in ("mass_conserving", "reynolds_swift_stieber"):
        a, b = tables[cav, "1"], tables[cav, "2"]
        assert np.all(np.isfinite(a.g)) and np.any(a.g != 0.0)
        for f in ("g", "kj", "q") + (("kjf",) if cav == "mass_conserving" else ()):
            assert np.array_equal(getattr(a, f), getattr(b, f)), (cav, f)


def test_the_table_workers_follow_the_thread_variable_as_the_analyses_do(monkeypatch, caplog):
    """TURBODYN_NUM_THREADS sets the workers of a fed table build by the rule of the analyses'
    thread count (analysis.threads.worker_threads): an integer (at least 1), or a warning that
    names the variable and its value and 1 worker."""
    from turbodyn.analysis.threads import worker_threads
    monkeypatch.setattr(rf.mp, "parent_process", lambda: None)
    for value, n in (("3", 3), ("0", 1), ("-2", 1)):
        monkeypatch.setenv("TURBODYN_NUM_THREADS", value)
        assert rf._threads() == n == worker_threads()
    monkeypatch.setenv("TURBODYN_NUM_THREADS", "many")
    with caplog.at_level("WARNING"):
        assert rf._threads() == 1 == worker_threads()
    assert caplog.text.count("TURBODYN_NUM_THREADS='many' is not an integer") == 2


def test_hole_positions_are_mirror_pairs_spread_over_the_pitch_and_the_cell():
    """The rule of `hole_positions`: mirror pairs (a, pitch - a), pair k near
    pitch (k + 1/2) / n, its first angle at offset (k + 1/2) / n cells from a cell centre."""
    for holes, n, nt in ((4, 2, 96), (4, 8, 96), (3, 2, 64), (5, 4, 96), (4, 3, 96)):
        feed = Feed("holes", 0.0, None, holes, 1.0e-3, 0.0)
        pitch, cell = 2 * math.pi / holes, 2 * math.pi / nt
        a = np.array(hole_positions(feed, n, nt))
        assert a.size == n and np.all((a > 0) & (a < pitch))
        assert np.allclose(np.sort(a), np.sort(pitch - a), atol=1e-12)   # its own mirror
        for k in range(n // 2):
            assert abs(a[k] - pitch * (k + 0.5) / n) <= 0.5 * cell + 1e-12
            off = a[k] / cell - round(a[k] / cell)
            assert off == pytest.approx((k + 0.5) / n, abs=1e-9)


@pytest.mark.slow
def test_hole_positions_average_the_cell_quantisation():
    """On the default 96 x 32 mesh a 1 mm hole is a patch of cells whose shape changes with
    the hole's offset from the cell centres. Against the passage average over 192 positions
    per pitch (8 offsets per cell; numerical quadrature of the same direct solver) the table's
    2 positions (`hole_positions`, offsets +-1/4 cell) are closer than 2 positions on cell
    centres (the rule before), at each of two states (measured 2-5x closer)."""
    feed = Feed("holes", 0.0, None, 4, 1.0e-3, 0.0)
    mesh = (96, 32)
    pitch = 2 * math.pi / 4
    for st in ((0.3 * C, 0.0, 0.0, 0.0, 9000.0, 3000.0),
               (0.6 * C, 0.0, -0.3 * C * 9000.0, 0.1 * C * 9000.0, 9000.0, 3000.0)):
        def force(a):
            s = solve_reynolds(*st, FILM, cavitation="mass_conserving", mesh=mesh, feed=feed,
                               supply_pressure_pa=2.0e5, feed_angle_rad=a)
            return complex(s.fx_n, s.fy_n)
        ref = np.mean([force(pitch * (k + 0.5) / 192) for k in range(192)])
        centred = np.mean([force(pitch * (k + 0.5) / 2) for k in range(2)])
        table = np.mean([force(a) for a in hole_positions(feed, 2, mesh[0])])
        assert abs(table - ref) < 0.6 * abs(centred - ref), st
        assert abs(table - ref) < 0.015 * abs(ref), st


def test_the_ring_feeds_its_inner_film_at_the_supply_pressure_less_the_centrifugal_drop():
    """Oil reaches a full-floating ring's inner film through passages in the turning ring: in
    rigid rotation dp/dr = rho omega^2 r, so the feed pressure at the bore r_b is
    p_s - rho omega^2 (r_o^2 - r_b^2) / 2 (at least 0). The kernel's fed film at ring speed
    omega is the same film without that term fed at the closed-form pressure; above
    omega* = sqrt(p_s / k) it is the film fed at ambient pressure. Outer films (fed from the
    still housing) and the films of a semi-floating ring have no such term."""
    import dataclasses
    m = load_model("seed", overrides=fed_overrides(["bearings.FRB1.inner", "bearings.FRB1.outer"],
                                                   "holes", "mass_conserving"))
    br = m.bearing("FRB1")
    t = film_table(m)
    f = t.film("FRB1", "inner")
    r_b = br.journal_radius_m + br.inner.clearance_m
    k_closed = 0.5 * m.oil.density_kg_m3 * (br.ring_outer_radius_m ** 2 - r_b ** 2)
    assert f.centrifugal_head_kg_m == pytest.approx(k_closed, rel=1e-12)
    assert t.film("FRB1", "outer").centrifugal_head_kg_m == 0.0
    k = compiled("turbodyn.bearings._film_kernels")
    ps = f.supply_pressure_pa
    w_star = math.sqrt(ps / k_closed)
    for w_ring, p_feed in ((0.3 * w_star, ps - k_closed * (0.3 * w_star) ** 2),
                           (0.8 * w_star, ps - k_closed * (0.8 * w_star) ** 2),
                           (1.2 * w_star, 0.0)):
        assert float(f.supply_pressure_at(w_ring)) == pytest.approx(p_feed, rel=1e-12,
                                                                    abs=1e-9)
        plain = dataclasses.replace(f, supply_pressure_pa=p_feed, centrifugal_head_kg_m=0.0)
        for eps, ph in ((0.3, 0.4), (0.7, 2.5)):
            st = (eps * C * math.cos(ph), eps * C * math.sin(ph), 0.01, -0.02, 9000.0, w_ring)
            got = np.array(k.film_model_forces(1, f.block(), 0, *st, 0, 0))
            want = np.array(k.film_model_forces(1, plain.block(), 0, *st, 0, 0))
            assert np.allclose(got, want, rtol=1e-12, atol=1e-12 * np.max(np.abs(want)))
    # a semi-floating ring does not turn: its inner film is fed at the supply pressure
    semi = load_model("seed", overrides=fed_overrides(["bearings.FRB1.inner"], "holes",
                                                      "mass_conserving")
                      + ['bearings.FRB1.kind="semi_floating"'])
    assert film_table(semi).film("FRB1", "inner").centrifugal_head_kg_m == 0.0
