"""The transient mass-conserving film (the fill as a state; bearings/reynolds_transient.py,
docs/film_model.md section 7.12): checked against pure Couette transport of the fill (a closed
form), the steady film of a circular whirl orbit (the quasi-static film is exact there), and
the oil balance (the volume in the film changes by supply less side leakage, to first order in
the time step)."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from turbodyn.bearings import reynolds_transient as rtr
from turbodyn.bearings.film import FilmGeometry
from turbodyn.bearings.reynolds import solve_reynolds
from turbodyn.bearings.reynolds_transient import film_transient
from turbodyn.errors import AnalysisInputError
from turbodyn.model.components import Feed

FILM = FilmGeometry(radius_m=0.0055, length_m=0.0065, clearance_m=34e-6, viscosity_pa_s=6.4e-3)
MESH = (48, 8)
W = 5000.0   # journal speed [rad/s]


def _concentric_with_a_fill_deficit():
    s0 = solve_reynolds(0.0, 0.0, 0.0, 0.0, W, 0.0, FILM, mesh=MESH)
    t = 2 * math.pi * np.arange(MESH[0]) / MESH[0]
    unwrapped = np.where(t < math.pi, t + 2 * math.pi, t)   # from the feed at pi on
    f0 = np.ones(MESH)
    f0[(unwrapped > 1.2 * math.pi) & (unwrapped < 1.5 * math.pi), :] = 0.6
    return dataclasses.replace(s0, fill=f0, pressure_pa=np.zeros(MESH)), unwrapped


@pytest.mark.parametrize("n_steps", [20, 80])
def test_a_fill_deficit_is_carried_round_at_the_mean_surface_speed(n_steps):
    """A concentric film (h = C, no squeeze: no pressure anywhere) with a band of fill 0.6
    between 1.2 pi and 1.5 pi from the feed line: the striated oil is carried by the surfaces'
    mean speed U = R omega / 2 and nothing else acts, so the deficit 1 - f keeps its amount and
    its centroid turns at U / R (first-order upwinding and implicit Euler spread the band, but
    move its first moment exactly: a closed form of the scheme, for any time step). A quarter
    turn, before the band reaches the feed."""
    init, angle = _concentric_with_a_fill_deficit()
    T = 0.25 * math.pi / (W / 2.0)
    t = np.linspace(0.0, T, n_steps + 1)
    z = np.zeros_like(t)
    ds = film_transient(FILM, t, z, z, z, z, z + W, z, mesh=MESH, initial=init)
    assert ds.attrs["status"] == "completed"
    g0, g1 = 1.0 - init.fill[:, 3], 1.0 - ds.fill.values[:, 3]
    assert g1.min() >= -1e-12 and g1.max() < 0.4 - 0.05          # spread out, nowhere over-full
    assert abs(g1.sum() / g0.sum() - 1.0) < 1e-9
    moved = (g1 * angle).sum() / g1.sum() - (g0 * angle).sum() / g0.sum()
    assert abs(moved / (W / 2.0 * T) - 1.0) < 1e-9
    assert np.abs(ds.pressure_pa.values).max() == 0.0
    assert np.allclose(ds.oil_volume_m3.values, ds.oil_volume_m3.values[0], rtol=1e-9)


@pytest.mark.parametrize("whirl_ratio", [0.3, 0.7])
def test_the_fill_of_a_circular_whirl_orbit_settles_to_the_quasi_static_film(whirl_ratio):
    """eps 0.5, whirl at 0.3 and 0.7 of the journal speed (v_r = 0: the film is steady in the
    frame of the line of centres, where the quasi-static film is exact; at 0.7 the frame turns
    faster than the surfaces' mean speed, U' < 0, and the film is solved as its mirror image),
    started with the whole film full: the cavitated zone drains, and after about 2.4 passes of
    the fill round the film (relative speed |omega / 2 - whirl| R) the fill is the
    quasi-static film's. The pressurised zone does not wait for it (fed at h_max, it never
    sees the cavitated zone's oil): the force is the quasi-static one throughout."""
    whirl, e = whirl_ratio * W, 0.5 * FILM.clearance_m
    t = np.linspace(0.0, 0.015 * 0.2 / abs(0.5 - whirl_ratio), 51)
    x, y = e * np.cos(whirl * t), e * np.sin(whirl * t)
    vx, vy = -e * whirl * np.sin(whirl * t), e * whirl * np.cos(whirl * t)
    q0 = solve_reynolds(x[0], y[0], vx[0], vy[0], W, 0.0, FILM, mesh=MESH)
    assert q0.fill.min() < 0.5                       # a cavitated zone to drain
    full = dataclasses.replace(q0, fill=np.ones(MESH), pressure_pa=np.zeros(MESH))
    ds = film_transient(FILM, t, x, y, vx, vy, np.full_like(t, W), np.zeros_like(t), mesh=MESH,
                        initial=full, quasi_static=True)
    q1 = solve_reynolds(x[-1], y[-1], vx[-1], vy[-1], W, 0.0, FILM, mesh=MESH)
    assert ds.oil_volume_m3.values[1] < ds.oil_volume_m3.values[0] * (1 - 1e-3)   # draining
    assert np.abs(ds.fill.values - q1.fill).max() < 1e-8
    F = ds.force_x_n.values + 1j * ds.force_y_n.values
    Q = ds.quasi_static_force_x_n.values + 1j * ds.quasi_static_force_y_n.values
    assert np.max(np.abs(F - Q) / np.abs(Q)) < 1e-9


def _balance_error(n_steps, feed=None, supply_pa=0.0):
    """Largest |dV/dt - (supply - side leakage)| over the steps, relative to the largest
    supply, for a radial oscillation with rotation (squeeze, rupture and reformation)."""
    om, e0, amp = 2000.0, 0.3 * FILM.clearance_m, 0.25 * FILM.clearance_m
    t = np.linspace(0.0, 2 * math.pi / om, n_steps + 1)
    x, vx = e0 + amp * np.sin(om * t), amp * om * np.cos(om * t)
    z = np.zeros_like(t)
    ds = film_transient(FILM, t, x, z, vx, z, np.full_like(t, W), z, mesh=MESH, feed=feed,
                        supply_pressure_pa=supply_pa)
    assert ds.attrs["status"] == "completed"
    v = ds.oil_volume_m3.values
    rate = np.diff(v) / np.diff(t)
    net = (ds.supply_flow_m3_s.values - ds.side_leakage_m3_s.values)[1:]
    return np.max(np.abs(rate - net)) / np.max(np.abs(ds.supply_flow_m3_s.values)), ds


@pytest.mark.parametrize("fed", [False, True])
def test_the_oil_in_the_film_changes_by_supply_less_side_leakage(fed):
    """Over one period of a radial oscillation (eps 0.05 .. 0.55, journal turning) the oil
    volume's rate equals the supply less the side leakage to first order in the time step
    (implicit Euler: the error halves with the step), and the fill stays in [0, 1]; fed at
    h_max at ambient pressure, and by a central 1 mm groove at 0.5 bar."""
    kw = dict(feed=Feed("groove", 0.0, 1e-3), supply_pa=0.5e5) if fed else {}
    e1, ds = _balance_error(50, **kw)
    e2, _ = _balance_error(100, **kw)
    assert 1.6 < e1 / e2 < 2.5, (e1, e2)
    assert e2 < 0.01                  # unfed: measured 0.0031 (50 steps: 0.0063, 200: 0.0016)
    f = ds.fill.values
    assert f.min() >= 0.0 and f.max() <= 1.0


def test_bad_transient_input_names_the_argument():
    t = np.linspace(0.0, 1e-3, 3)
    z = np.zeros(3)
    w = np.full(3, W)
    with pytest.raises(AnalysisInputError, match="time_s: must increase strictly"):
        film_transient(FILM, [0.0, 1e-3, 1e-3], z, z, z, z, w, z, mesh=MESH)
    with pytest.raises(AnalysisInputError, match="vx_m_s: got a value that is not finite"):
        film_transient(FILM, t, z, z, [0.0, math.nan, 0.0], z, w, z, mesh=MESH)
    with pytest.raises(AnalysisInputError, match="y_m: got shape"):
        film_transient(FILM, t, z, z[:2], z, z, w, z, mesh=MESH)
    with pytest.raises(AnalysisInputError, match="supply_pressure_pa: got"):
        film_transient(FILM, t, z, z, z, z, w, z, mesh=MESH, supply_pressure_pa="3 bar")
    with pytest.raises(AnalysisInputError, match="supply_pressure_pa: got -1.0, must be >= 0"):
        film_transient(FILM, t, z, z, z, z, w, z, mesh=MESH, supply_pressure_pa=[0, -1.0, 0])
    with pytest.raises(AnalysisInputError, match="feed_angle_rad: got shape"):
        film_transient(FILM, t, z, z, z, z, w, z, mesh=MESH, feed_angle_rad=[0.0, 1.0])
    with pytest.raises(AnalysisInputError, match="initial: got"):
        film_transient(FILM, t, z, z, z, z, w, z, mesh=MESH, initial="full")
    s0 = solve_reynolds(0.0, 0.0, 0.0, 0.0, W, 0.0, FILM, mesh=MESH)
    with pytest.raises(AnalysisInputError, match="mesh: got 'fine'"):
        film_transient(FILM, t, z, z, z, z, w, z, mesh="fine", initial=s0)
    with pytest.raises(AnalysisInputError, match=r"initial: its mesh \(48, 8\) is not mesh"):
        film_transient(FILM, t, z, z, z, z, w, z, mesh=(24, 8), initial=s0)
    s = solve_reynolds(0.0, 0.0, 0.0, 0.0, W, 0.0, FILM, mesh=MESH)
    with pytest.raises(AnalysisInputError, match="fill_step: only a mass_conserving"):
        solve_reynolds(0.0, 0.0, 0.0, 0.0, W, 0.0, FILM, mesh=MESH,
                       cavitation="half_sommerfeld", fill_step=(s, 1e-5))
    with pytest.raises(AnalysisInputError, match="fill_step: got a time step of -1"):
        solve_reynolds(0.0, 0.0, 0.0, 0.0, W, 0.0, FILM, mesh=MESH, fill_step=(s, -1.0))
    with pytest.raises(AnalysisInputError, match="mesh"):
        solve_reynolds(0.0, 0.0, 0.0, 0.0, W, 0.0, FILM, mesh=(24, 8), fill_step=(s, 1e-5))
    with pytest.raises(AnalysisInputError, match="fill_step: got list"):
        solve_reynolds(0.0, 0.0, 0.0, 0.0, W, 0.0, FILM, mesh=MESH, fill_step=[s, 1e-5])


def test_a_run_that_fails_keeps_what_it_has(monkeypatch):
    """A step that does not converge even when halved MAX_HALVINGS times ends the run: the
    times before keep their values, the rest are NaN, the status names the time and reason."""
    init, _ = _concentric_with_a_fill_deficit()
    t = np.linspace(0.0, 1e-4, 6)
    z = np.zeros_like(t)
    real = rtr.solve_reynolds
    calls = {"n": 0}

    def failing(*a, **k):
        if k.get("fill_step") is not None and a[0] > 0.5e-6:
            raise AnalysisInputError("mass_conserving: the transient step did not converge")
        calls["n"] += 1
        return real(*a, **k)

    x = np.where(t > 0.5e-4, 1e-6, 0.0)        # the state changes after the third time
    monkeypatch.setattr(rtr, "solve_reynolds", failing)
    ds = film_transient(FILM, t, x, z, z, z, z + W, z, mesh=MESH, initial=init)
    assert ds.attrs["status"].startswith("failed at t = 6e-05 s: mass_conserving")
    assert ds.attrs["solved_until_s"] == pytest.approx(4e-5)
    fx = ds.oil_volume_m3.values
    assert np.isfinite(fx[:3]).all() and np.isnan(fx[3:]).all()


def test_through_the_fold_the_transient_film_follows_the_continued_branch():
    """The journal moves straight towards the centre (eps 0.35 -> 0.10 in 1 ms) while its
    speed falls so that z = a / (eps |b|) goes from 1 to 0.02 (docs/film_model.md 7.12, the
    figure). Below the fold of the quasi-static film (z about 0.24) the transient film is the
    quasi-static film's other, continued branch, solved by another code (the compiled folded
    node solver continued in z, `_reynolds_jfo.receding_branches`): within 1 % at z 0.2 and
    0.1 (measured 0.00 % and 0.75 %), while the quasi-static direct solver is the branch
    reached from the Swift-Stieber film (to 1e-6) and 30 % or more away from it."""
    from turbodyn.bearings._reynolds_jfo import receding_branches
    C, nt = FILM.clearance_m, MESH[0]
    sd = math.sin(math.pi / nt) / (math.pi / nt)
    t = np.linspace(0.0, 1e-3, 201)
    eps, z = 0.35 - 0.25 * t / 1e-3, 1.0 - 0.98 * t / 1e-3
    rate = -0.25 / 1e-3                                   # d eps / dt [1/s]
    w = 2 * z * abs(rate) / sd                            # a = sd eps w = z eps |b|
    x, vx, zero = eps * C, np.full_like(t, rate * C), np.zeros_like(t)
    ds = film_transient(FILM, t, x, zero, vx, zero, w, zero, mesh=MESH, quasi_static=True)
    assert ds.attrs["status"] == "completed"
    kf = FILM.viscosity_pa_s * FILM.radius_m * FILM.length_m ** 3 / (2 * C ** 2)
    for zz in (0.2, 0.1):
        k = int(np.argmin(np.abs(z - zz)))
        d = math.hypot(sd * eps[k] * w[k], 2 * vx[k] / C)
        tr = complex(ds.force_x_n.values[k], ds.force_y_n.values[k]) / (kf * d)
        qs = complex(ds.quasi_static_force_x_n.values[k],
                     ds.quasi_static_force_y_n.values[k]) / (kf * d)
        zs = np.concatenate([np.linspace(2.0, 0.5, 16), np.linspace(0.49, z[k], 40)])
        model, cont = receding_branches(FILM.length_m / (2 * FILM.radius_m), eps[k], *MESH, zs)
        assert abs(tr - cont[-1]) < 0.01 * abs(cont[-1]), (zz, tr, cont[-1])
        assert abs(qs - model[-1]) < 1e-6 * abs(model[-1]), (zz, qs, model[-1])
        assert abs(qs - tr) > 0.3 * abs(tr), (zz, qs, tr)
