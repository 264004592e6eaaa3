"""Interpolation tables of the finite-length Reynolds film (bearings/reynolds_table.py) and their
compiled evaluation (bearings/_reynolds_kernels.py), against the direct solver
(bearings/reynolds.py, itself validated in tests/test_reynolds.py).

- the reduction: at a table node the direct solve at any state with that eccentricity and drive
  direction (both surfaces turning, squeeze) is the node value times the drive, to solver
  round-off; so is the solve at another state with the same two variables;
- the interpolation error against direct solves at random states (a bound per eccentricity
  band, docs/film_model.md section 7.8);
- the compiled patches against the numpy twin (1-D splines), the analytic Jacobian against
  central differences (step halving), the disk cache.
"""
from __future__ import annotations

import logging
import math

import numpy as np
import pytest

from turbodyn.bearings import reynolds_table as rt
from turbodyn.bearings._film_kernels import COUETTE_FULL, RADIUS_FILM
from turbodyn.bearings._reynolds_kernels import (COUETTE_FULL as RK_COUETTE_FULL,
                                                 RADIUS_FILM as RK_RADIUS_FILM,
                                                 reynolds_table_forces, reynolds_table_jacobian)
from turbodyn.bearings.film import FilmGeometry
from turbodyn.bearings.film_table import RP_N
from turbodyn.bearings.reynolds import solve_reynolds
from turbodyn.errors import AnalysisInputError

R, C, MU = 0.01, 3e-5, 0.01
CAVS = ("half_sommerfeld", "reynolds_swift_stieber")
ALL_CAVS = CAVS + ("mass_conserving",)   # the JFO table: half nodes, stretched direction


def geometry(ld):
    return FilmGeometry(R, 2.0 * R * ld, C, MU)


def block(ld, cav, mesh):
    head = [R, 2 * R * ld, C, MU, 0.0, *mesh, 1.0, 0.0, 0.0]   # RP_*: no supply, no head
    assert len(head) == RP_N
    return np.concatenate([head, rt.reynolds_block(ld, cav, mesh)])


def state(eps, theta, drive, w_inner, w_outer, phi):
    """A state with eccentricity `eps` at angle `phi`, drive of size `drive` [1/s] at angle
    phi - theta, surface speeds w_inner, w_outer: the squeeze velocity makes up the rest."""
    ec = eps * np.exp(1j * phi)
    d = drive * np.exp(1j * (phi - theta))
    sinc = math.sin(math.pi / MESH[0]) / (math.pi / MESH[0])
    v = (d - (w_inner + w_outer) * sinc * ec) * C / 2j
    return (C * ec.real, C * ec.imag, v.real, v.imag, w_inner, w_outer)


MESH = (48, 12)


def psi_direct(st, ld, cav, mesh):
    s = solve_reynolds(*st, geometry(ld), cavitation=cav, mesh=mesh)
    sinc = math.sin(math.pi / mesh[0]) / (math.pi / mesh[0])
    d = (st[4] + st[5]) * sinc * complex(st[0], st[1]) / C + 2j * complex(st[2], st[3]) / C
    kf = MU * R * (2 * R * ld) ** 3 / (2 * C ** 2)
    return complex(s.fx_n, s.fy_n) / (kf * d)


def test_option_codes_agree():
    assert (RK_COUETTE_FULL, RK_RADIUS_FILM) == (COUETTE_FULL, RADIUS_FILM)


@pytest.mark.parametrize("cav", CAVS)
def test_the_film_reduces_to_eccentricity_and_drive_direction(cav):
    ld = 0.5
    t = rt.reynolds_table(ld, cav, MESH)
    rng = np.random.default_rng(3)
    for _ in range(6):
        i = int(rng.integers(0, t.u.size - 1))  # not eps = 0 (averaged over directions)
        j = int(rng.integers(0, t.theta.size))
        eps, k = math.cos(math.exp(t.u[i])), math.sin(math.exp(t.u[i]))
        node = t.g[i, j] / k ** t.m
        # two states with the same (eps, theta): other drive size, speeds, squeeze, angle
        a = state(eps, t.theta[j], 800.0, 900.0, 300.0, rng.uniform(0, 2 * math.pi))
        b = state(eps, t.theta[j], 50.0, -100.0, 20.0, rng.uniform(0, 2 * math.pi))
        for st in (a, b):
            assert abs(psi_direct(st, ld, cav, MESH) - node) < 1e-9 * abs(node)


def _random_states(rng, n, eps_max):
    for k in range(n):
        eps = rng.uniform(0.0, eps_max) if k % 2 else rng.uniform(0.6, eps_max)
        ph = rng.uniform(0, 2 * math.pi)
        wi, wo = rng.uniform(-300.0, 1000.0), rng.uniform(-300.0, 1000.0)
        vx, vy = rng.normal(size=2) * C * 1000.0 * rng.uniform(0.0, 0.5)
        yield eps, (eps * C * math.cos(ph), eps * C * math.sin(ph), vx, vy, wi, wo)


@pytest.mark.parametrize("cav, mesh, ld", [("half_sommerfeld", (96, 32), 0.6),
                                           ("reynolds_swift_stieber", (64, 16), 0.3)])
def test_table_error_against_direct_solves_at_random_states(cav, mesh, ld):
    """Both surfaces turning and squeeze. The error is the grid's own cell-switching ripple
    (the cavitation boundary crosses cells as the state moves), which the table smooths."""
    par = block(ld, cav, mesh)
    rng = np.random.default_rng(11)
    worst = {0.8: 0.0, 0.9: 0.0}
    worst_torque = 0.0
    for eps, st in _random_states(rng, 40, 0.9):
        s = solve_reynolds(*st, geometry(ld), cavitation=cav, mesh=mesh)
        fx, fy, ti, to = reynolds_table_forces(par, 0, *st, COUETTE_FULL, RADIUS_FILM)
        err = abs(complex(fx, fy) - complex(s.fx_n, s.fy_n)) / abs(complex(s.fx_n, s.fy_n))
        for band in worst:
            if eps <= band:
                worst[band] = max(worst[band], err)
        worst_torque = max(worst_torque, abs(ti - s.torque_inner_n_m) / abs(s.torque_inner_n_m),
                           abs(to - s.torque_outer_n_m) / abs(s.torque_outer_n_m))
    assert worst[0.8] < 0.005
    assert worst[0.9] < 0.01
    assert worst_torque < 0.005


@pytest.mark.parametrize("cav", ALL_CAVS)
def test_compiled_patches_match_the_numpy_twin(cav):
    ld = 0.4
    t = rt.reynolds_table(ld, cav, MESH)
    par = block(ld, cav, MESH)
    rng = np.random.default_rng(5)
    states = [st for _, st in _random_states(rng, 30, 0.995)]
    states += [(0.0, 0.0, 1e-3, 2e-3, 500.0, 100.0),          # centred, squeeze
               (1e-5, -2e-5, 0.0, 0.0, 0.0, 0.0),             # no drive at all
               (0.0, -0.997 * C, 0.0, 0.0, 800.0, 0.0)]       # beyond the last node
    for k, st in enumerate(states):
        arc, rmode = k % 2, (k // 2) % 2
        got = np.array(reynolds_table_forces(par, 0, *st, arc, rmode))
        ref = np.array([float(v) for v in rt.table_forces_reference(
            t, *st, R, 2 * R * ld, C, MU, arc, rmode)])
        scale = np.abs(ref).max()
        assert np.all(np.abs(got - ref) <= 1e-12 * scale + 1e-300)
        out = np.empty((4, 7))
        assert reynolds_table_jacobian(par, 0, *st, arc, rmode, out, True)
        assert np.all(np.abs(out[:, 0] - got) <= 1e-12 * scale + 1e-300)
    out = np.empty((4, 7))
    assert not reynolds_table_jacobian(par, 0, C, 0.0, 0.0, 0.0, 1.0, 0.0, 0, 0, out, True)
    assert np.isnan(out).all()
    assert np.isnan(reynolds_table_forces(par, 0, 0.0, 1.01 * C, 0.0, 0.0, 1.0, 0.0, 0, 0)).all()


@pytest.mark.parametrize("cav", ALL_CAVS)
def test_analytic_jacobian_is_the_derivative_of_the_interpolant(cav):
    ld = 0.5
    par = block(ld, cav, MESH)
    rng = np.random.default_rng(8)
    scale = np.array([C, C, 300 * C, 300 * C, 300.0, 300.0])
    for k, (_, st) in enumerate(_random_states(rng, 12, 0.9)):
        st = np.array(st)
        if math.hypot(st[0], st[1]) < 0.05 * C:
            continue
        arc, rmode = k % 2, (k // 2) % 2
        out = np.empty((4, 7))
        reynolds_table_jacobian(par, 0, *st, arc, rmode, out, True)
        for j in range(6):
            def fd(h):
                e = np.zeros(6)
                e[j] = h
                return (np.array(reynolds_table_forces(par, 0, *(st + e), arc, rmode))
                        - np.array(reynolds_table_forces(par, 0, *(st - e), arc, rmode))) / (2 * h)
            h = 1e-3 * scale[j]
            e1, e2 = np.abs(fd(h) - out[:, j + 1]), np.abs(fd(h / 2) - out[:, j + 1])
            size = np.abs(out[:, 1 + j]).max() + 1e-300
            # second order: halving the step quarters the error (or it is at round-off)
            assert np.all((e2 <= 0.3 * e1 + 1e-9 * size)), (k, j, e1, e2)
            assert np.all(e2 < 1e-3 * size)


def test_tables_are_cached_on_disk_and_rebuilt_when_unreadable(tmp_path, monkeypatch, caplog):
    monkeypatch.setenv("TURBODYN_CACHE_DIR", str(tmp_path))
    rt.clear_memory_cache()
    t = rt.reynolds_table(0.33, "half_sommerfeld", (16, 4))
    files = list((tmp_path / "reynolds_tables").glob("*.npz"))
    assert len(files) == 1 and t.build_s > 0.0
    rt.clear_memory_cache()

    def no_build(*a, **k):
        raise AssertionError("rebuilt although cached")

    with monkeypatch.context() as m:
        m.setattr(rt, "build_table", no_build)
        back = rt.reynolds_table(0.33, "half_sommerfeld", (16, 4))
    assert back.build_s == 0.0 and np.array_equal(back.g, t.g) and np.array_equal(back.kj, t.kj)
    # an unreadable file is rebuilt; an unwritable folder only costs the rebuild
    rt.clear_memory_cache()
    files[0].write_bytes(b"not a table")
    again = rt.reynolds_table(0.33, "half_sommerfeld", (16, 4))
    assert np.array_equal(again.g, t.g)
    rt.clear_memory_cache()
    blocked = tmp_path / "file"
    blocked.write_text("x")
    monkeypatch.setenv("TURBODYN_CACHE_DIR", str(blocked))
    with caplog.at_level(logging.WARNING, logger="turbodyn.bearings.reynolds_table"):
        kept = rt.reynolds_table(0.33, "half_sommerfeld", (16, 4))
    assert np.array_equal(kept.g, t.g)
    assert "kept in memory only" in caplog.text
    rt.clear_memory_cache()


@pytest.mark.parametrize("args, match", [
    ((0.5, "none", (48, 12)), "has no interpolation table"),
    ((0.0, "half_sommerfeld", (48, 12)), "l_over_d: got 0.0"),
    ((float("nan"), "half_sommerfeld", (48, 12)), "l_over_d"),
    ((0.5, "half_sommerfeld", (7, 12)), "n_circumferential even"),
])
def test_bad_table_requests_are_named(args, match):
    with pytest.raises(AnalysisInputError, match=match):
        rt.reynolds_table(*args)



Z_REG = 3.0   # the band of the regularisation tests (the model's default is none)


def _jfo_force_along_z(t, eps, b, z, z_reg=Z_REG):
    """Tabulated mass-conserving force over |b| along z = a / (eps |b|) at one eccentricity
    (line of centres along x, radial velocity b C / 2, no whirl; the Couette part
    a = eps w s_d from the inner surface, a < 0 from the outer one turning backwards)."""
    w = z * abs(b) / t.sinc
    st = (eps * C, 0.0, 0.5 * b * C, 0.0, np.maximum(w, 0.0), np.minimum(w, 0.0))
    fx, fy, _, _ = rt.table_forces_reference(t, *st, R, 2 * R * 0.4, C, MU, z_reg=z_reg)
    return (fx + 1j * fy) / abs(b)


def test_regularised_jfo_table_is_the_quasi_static_table_outside_its_band():
    """The regularisation of the band |a| < JFO_Z_REG eps |b| about pure squeeze
    (docs/film_model.md section 7.11) keeps the quasi-static table (its node values and
    spline derivatives, z_reg = 0) at every node outside the band, so the film is the
    quasi-static one wherever a patch's corners all lie outside; inside it replaces them."""
    t = rt.reynolds_table(0.4, "mass_conserving", MESH)
    qs, reg = rt.jfo_node_data(t, 0.0), rt.jfo_node_data(t, Z_REG)
    assert np.array_equal(qs, rt.jfo_node_data(t))      # the default: quasi-static
    changed = np.any(qs != reg, axis=(2, 3))
    assert 0 < changed.sum() < changed.size
    for i in range(t.u.size):
        eps = max(math.cos(math.exp(t.u[i])) if i < t.u.size - 1 else 0.0, rt.JFO_EPS_MIN)
        th = rt.jfo_theta_of_sigma(eps, t.theta)
        with np.errstate(divide="ignore"):
            z = np.abs(1.0 / (eps * np.tan(th)))
        assert not changed[i, z >= Z_REG].any()
        assert changed[i, z < 0.5 * Z_REG].all()
    # states far outside the band: the quasi-static table's force
    rng = np.random.default_rng(4)
    for _ in range(20):
        eps, b = rng.uniform(0.15, 0.9), rng.choice([-1.0, 1.0]) * rng.uniform(100.0, 3000.0)
        z = rng.choice([-1.0, 1.0]) * rng.uniform(20.0, 200.0)
        f_reg, f_qs = (_jfo_force_along_z(t, eps, b, z, zr) for zr in (Z_REG, 0.0))
        assert abs(f_reg - f_qs) <= 1e-13 * abs(f_qs)


@pytest.mark.parametrize("eps", [0.05, 0.2, 0.5])
def test_regularised_jfo_force_is_smooth_across_its_band_and_pure_squeeze(eps):
    """Along z = a / (eps |b|) through pure squeeze (z = 0: the mirror line of the half
    table), on the receding (b < 0) and the approaching side, sampled at dz = 2e-3: the
    regularised force is C1 (second differences O(dz^2): no jump, which would give a second
    difference of the jump's size, and no kink, O(dz)), and its one-sided slopes agree at
    z = 0 and at the band's edges z = +-Z_REG; the quasi-static table on the same samples
    has second differences 20 times larger (its fold, and the layer's fast change)."""
    t = rt.reynolds_table(0.4, "mass_conserving", MESH)
    dz = 2e-3
    z = np.arange(-6.0, 6.0 + dz / 2, dz)
    for b in (-1000.0, 1000.0):
        f = _jfo_force_along_z(t, eps, b, z)
        scale = np.abs(f).max()
        d2 = np.abs(np.diff(f, 2)).max() / scale
        assert d2 < 1e-5, (b, d2)
        for z0 in (0.0, Z_REG, -Z_REG):
            k = int(round((z0 + 6.0) / dz))
            left = (f[k] - f[k - 5]) / (5 * dz)
            right = (f[k + 5] - f[k]) / (5 * dz)
            assert abs(left - right) < 5e-3 * scale, (b, z0, left, right)
        f_qs = _jfo_force_along_z(t, eps, b, z, 0.0)
        assert np.abs(np.diff(f_qs, 2)).max() / scale > 20 * d2
