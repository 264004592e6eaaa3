"""Linearised film coefficients: finite-difference convergence, sweep path, and the eigenvalues
of the assembled linear system against the Jacobian of the nonlinear equations of motion."""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from turbodyn.analysis.linear_system import linear_system
from turbodyn.bearings.equilibrium import static_equilibrium
from turbodyn.bearings.film import bearing_films, film_forces_reference
from turbodyn.bearings.linearize import bearing_coefficients, bearing_coefficients_sweep
from turbodyn.errors import AnalysisInputError
from turbodyn.fe.assemble import assemble_rotor, gravity_load
from turbodyn.model.components import (Disk, Film, Material, Model,
                                       PlainJournalBearing, ShaftSection)

RPM = np.pi / 30.0


def _seed() -> Model:
    """The built-in seed turbocharger (checked against the dissertation tables in
    tests/test_seed_model.py)."""
    from turbodyn.model.io import load_model
    return load_model("seed")


# ------------------------------------------------------------------------------------------
# the full nonlinear equations of motion (rotor + rings, ring speed frozen), numpy twin forces
# ------------------------------------------------------------------------------------------

def _nonlinear_forces(model, eq, q, qd):
    """Film forces on all DOFs (rotor nodes, then ring x, y per floating ring bearing) and the
    ring weights, with the ring speeds frozen at their equilibrium values."""
    n_rotor = 4 * model.n_nodes
    rings = [b.name for b in model.floating_ring_bearings]
    f = np.zeros(n_rotor + 2 * len(rings))
    g = model.gravity.vector_m_s2
    for b in model.bearings:
        j = 4 * (b.node - 1)
        films = bearing_films(b)
        w = eq.speed_rad_s
        if isinstance(b, PlainJournalBearing):
            fi = film_forces_reference(q[j], q[j + 1], qd[j], qd[j + 1], w, 0.0,
                                       *films["inner"].as_tuple())
            f[j:j + 2] += fi[:2]
            continue
        r = n_rotor + 2 * rings.index(b.name)
        wr = eq[b.name].ring_speed_rad_s
        fi = film_forces_reference(q[j] - q[r], q[j + 1] - q[r + 1], qd[j] - qd[r],
                                   qd[j + 1] - qd[r + 1], w, wr, *films["inner"].as_tuple())
        fo = film_forces_reference(q[r], q[r + 1], qd[r], qd[r + 1], wr, 0.0,
                                   *films["outer"].as_tuple())
        f[j:j + 2] += fi[:2]
        f[r:r + 2] += -np.asarray(fi[:2]) + np.asarray(fo[:2]) + b.ring_mass_kg * g
    return f


def _state_vector(model, eq):
    rings = [eq[b.name].ring_position_m for b in model.floating_ring_bearings]
    return np.concatenate([eq.rotor_displacement_m, *rings])


def test_equilibrium_is_a_fixed_point_of_the_nonlinear_equations():
    m = _seed()
    w = 70e3 * RPM
    eq = static_equilibrium(m, w)
    rot = assemble_rotor(m)
    q0 = _state_vector(m, eq)
    n_rotor = rot.K.shape[0]
    f = _nonlinear_forces(m, eq, q0, np.zeros_like(q0))
    f[:n_rotor] += gravity_load(m, rot.M)
    f[:n_rotor] -= rot.K @ q0[:n_rotor]
    assert np.max(np.abs(f)) < 1e-9 * 5.1  # rotor weight ~5.1 N


def _semi(model: Model) -> Model:
    return replace(model, bearings=tuple(replace(b, kind="semi_floating")
                                         for b in model.bearings))


@pytest.mark.parametrize("kind, rpm", [("full", 30e3), ("full", 120e3), ("semi", 30e3)])
def test_linear_eigenvalues_match_jacobian_of_nonlinear_equations(kind, rpm):
    """State matrix of linear_system (which calls bearing_coefficients) against the Jacobian
    of the nonlinear first-order equations by central differences of the film forces. With
    semi-floating rings (centred: there the squeeze film force is linear in the velocity) the
    4 zero eigenvalues of the rigid rotor-and-rings motion are left out of the comparison."""
    m = _seed() if kind == "full" else _semi(_seed())
    w = rpm * RPM
    ls = linear_system(m, w)
    n = ls.M.shape[0]
    Minv = np.linalg.inv(ls.M)
    A_lin = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ ls.K, -Minv @ ls.C]])

    eq = static_equilibrium(m, w)
    rot = assemble_rotor(m)
    n_rotor = rot.K.shape[0]
    q0 = _state_vector(m, eq)
    z = np.zeros(n)
    dF_dq = np.zeros((n, n))
    dF_dv = np.zeros((n, n))
    # the force curves on the scale of each film's eccentricity (F_r ~ eps^2 near the centre):
    # step well below the smallest one (FRB1's inner film is nearly concentric at speed)
    e_min = min(e for e in (np.hypot(*getattr(eq[b.name], f).position_m) for b in m.bearings
                            for f in ("inner", "outer")) if e > 0)
    hq = 1e-3 * e_min
    hv = hq * w
    for j in range(n):
        e = np.zeros(n)
        e[j] = 1.0
        dF_dq[:, j] = (_nonlinear_forces(m, eq, q0 + hq * e, z)
                       - _nonlinear_forces(m, eq, q0 - hq * e, z)) / (2 * hq)
        dF_dv[:, j] = (_nonlinear_forces(m, eq, q0, hv * e)
                       - _nonlinear_forces(m, eq, q0, -hv * e)) / (2 * hv)
    K_nl = -dF_dq
    K_nl[:n_rotor, :n_rotor] += rot.K
    C_nl = -dF_dv
    C_nl[:n_rotor, :n_rotor] += w * rot.G
    A_nl = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K_nl, -Minv @ C_nl]])

    # the assembled matrices themselves
    scale_k = np.abs(ls.K).max()
    assert np.max(np.abs(ls.K - K_nl)) < 1e-7 * scale_k
    assert np.max(np.abs(ls.C - C_nl)) < 1e-7 * np.abs(ls.C).max()

    lam_lin = np.linalg.eigvals(A_lin)
    lam_nl = np.linalg.eigvals(A_nl)
    zero = np.abs(lam_lin) < 1e-10 * np.abs(lam_lin).max()
    assert np.count_nonzero(zero) == (4 if kind == "semi" else 0)
    lam_lin = lam_lin[~zero]
    lowest = lam_lin[np.argsort(np.abs(lam_lin))][:8]
    for lam in lowest:
        nearest = lam_nl[np.argmin(np.abs(lam_nl - lam))]
        assert abs(nearest - lam) <= 1e-6 * abs(lam), (lam, nearest)
    # the linearised FRB rotor is unstable over most of its speed range (oil whirl of the films)
    assert np.max(lam_lin.real) > 0


def test_coefficients_converge_to_central_differences():
    """Analytic K, C against central differences of the numpy film twin, at steps chosen well
    above round-off so that the check does not depend on the CPU or BLAS.

    A central difference at step h has error c h^2 + O(h^4) + round-off ~ eps |F| / h. With
    h = 4e-3 and 2e-3 of the film eccentricity the truncation error (1e-9..1e-5 relative, see
    the numbers below) is at least 1e4 times the round-off (eps / 2e-3 ~ 1e-13 relative), so:
    (1) halving h divides the error by 4 (second order: 3.5..4.5 asserted), and (2) the
    Richardson extrapolant (4 D(h/2) - D(h)) / 3, whose remainder is O(h^4), agrees with the
    analytic matrices to within 5 % of the error of D(h/2) (the O(h^4) part is ~(h/e)^2 ~ 1e-5
    of it; the 5 % allow for the round-off part at the smallest eccentricity, FRB1's inner film
    with e = 0.002 C).
    """
    m = _seed()
    w = 90e3 * RPM
    eq = static_equilibrium(m, w)
    co = bearing_coefficients(m, w, eq)
    for b in m.bearings:
        st = eq[b.name]
        films = bearing_films(b)
        for key in ("inner", "outer"):
            fs = getattr(st, key)
            geo = films[key].as_tuple()
            x, y = fs.position_m
            wi, wo = fs.omega_inner_rad_s, fs.omega_outer_rad_s
            k_an = getattr(co[b.name], key).stiffness_n_m
            c_an = getattr(co[b.name], key).damping_n_s_m
            est = []
            for rel in (4e-3, 2e-3):
                h = rel * np.hypot(x, y)  # curvature scale: the eccentricity itself
                hv = h * w
                kfd = np.empty((2, 2))
                cfd = np.empty((2, 2))
                for j in range(2):
                    d = np.zeros(2)
                    d[j] = 1.0
                    fp = film_forces_reference(x + h * d[0], y + h * d[1], 0, 0, wi, wo, *geo)
                    fm = film_forces_reference(x - h * d[0], y - h * d[1], 0, 0, wi, wo, *geo)
                    kfd[:, j] = -(np.array(fp[:2]) - np.array(fm[:2])) / (2 * h)
                    fp = film_forces_reference(x, y, hv * d[0], hv * d[1], wi, wo, *geo)
                    fm = film_forces_reference(x, y, -hv * d[0], -hv * d[1], wi, wo, *geo)
                    cfd[:, j] = -(np.array(fp[:2]) - np.array(fm[:2])) / (2 * hv)
                est.append((kfd, cfd))
            for fd2, fd1, an in ((est[1][0], est[0][0], k_an), (est[1][1], est[0][1], c_an)):
                scale = np.abs(an).max()
                e1 = np.abs(fd1 - an).max() / scale
                e2 = np.abs(fd2 - an).max() / scale
                assert e2 < 1e-4, (b.name, key, e2)
                assert 3.5 < e1 / e2 < 4.5, (b.name, key, e1, e2)
                rich = (4.0 * fd2 - fd1) / 3.0
                assert np.abs(rich - an).max() / scale < 0.05 * e2, (b.name, key, e2)


def test_sweep_matches_single_speed_coefficients():
    m = _seed()
    speeds = np.linspace(5e3, 200e3, 9) * RPM
    sw = bearing_coefficients_sweep(m, speeds)
    assert sw.stiffness_n_m.shape == (9, 2, 2, 2, 2)
    for i in (0, 4, 8):
        single = bearing_coefficients(m, speeds[i])
        for name in ("FRB1", "FRB2"):
            for key in ("inner", "outer"):
                a = getattr(sw.at(i)[name], key)
                b = getattr(single[name], key)
                np.testing.assert_allclose(a.stiffness_n_m, b.stiffness_n_m, rtol=1e-7,
                                           atol=1e-9 * np.abs(b.stiffness_n_m).max())
                np.testing.assert_allclose(a.damping_n_s_m, b.damping_n_s_m, rtol=1e-7,
                                           atol=1e-9 * np.abs(b.damping_n_s_m).max())
    # damping matrices of the short film are symmetric
    assert np.allclose(sw.damping_n_s_m, np.swapaxes(sw.damping_n_s_m, -1, -2), rtol=1e-12)


def test_linear_system_uses_these_coefficients():
    m = _seed()
    w = 50e3 * RPM
    co = bearing_coefficients(m, w)
    a = linear_system(m, w)
    b = linear_system(m, w, coefficients=co)
    np.testing.assert_allclose(a.K, b.K, rtol=1e-12, atol=0)
    np.testing.assert_allclose(a.C, b.C, rtol=1e-12, atol=0)


def test_semi_floating_coefficients_plain_inner_film_and_squeeze_film_damper():
    """Centred pinned rings: the inner film is exactly the plain bearing of the same geometry
    (the built-in plain_bearing_rotor is the seed on those plain bearings), the outer film a
    squeeze-film damper: K = 0, C = pi mu R L^3 / (2 C^3) I (docs/film_model.md 4.1)."""
    from turbodyn.model.io import load_model
    w = 80e3 * RPM
    semi = _semi(_seed())
    co = bearing_coefficients(semi, w)
    plain = bearing_coefficients(load_model("plain_bearing_rotor"), w)
    for (name, c), p in zip(co.items(), plain.values()):
        b = semi.bearing(name)
        np.testing.assert_allclose(c.inner.stiffness_n_m, p.inner.stiffness_n_m, rtol=1e-9,
                                   atol=1e-9 * np.abs(p.inner.stiffness_n_m).max())
        np.testing.assert_allclose(c.inner.damping_n_s_m, p.inner.damping_n_s_m, rtol=1e-9,
                                   atol=1e-9 * np.abs(p.inner.damping_n_s_m).max())
        assert not c.outer.stiffness_n_m.any()
        c_sfd = np.pi * b.outer.viscosity_pa_s * b.ring_outer_radius_m * b.outer.length_m**3 / (
            2 * b.outer.clearance_m**3)
        np.testing.assert_allclose(c.outer.damping_n_s_m, c_sfd * np.eye(2), rtol=1e-12)
    # the sweep path gives the same
    sw = bearing_coefficients_sweep(semi, [w])
    np.testing.assert_allclose(sw.damping_n_s_m[0, :, 1], [c.outer.damping_n_s_m
                                                          for c in co.values()], rtol=1e-12)


def test_plain_bearing_has_no_outer_film_and_speed_mismatch_is_rejected():
    massless = Material("massless", 0.0, 211e9, 81.2e9)
    film = Film(clearance_m=1e-4, length_m=0.03, viscosity_pa_s=0.1)
    m = Model("plain", (ShaftSection(1.0, 0.05, 0.0, massless, 2),),
              disks=(Disk("d", 2, 50.0, 1.0, 0.6),),
              bearings=(PlainJournalBearing("B1", 1, 0.05, film),
                        PlainJournalBearing("B2", 3, 0.05, film)))
    co = bearing_coefficients(m, 3000 * RPM)
    assert set(co) == {"B1", "B2"} and co["B1"].outer is None
    sw = bearing_coefficients_sweep(m, [3000 * RPM])
    assert np.isnan(sw.stiffness_n_m[0, :, 1]).all()
    eq = static_equilibrium(m, 3000 * RPM)
    with pytest.raises(AnalysisInputError, match="equilibrium was solved at 314.159 rad/s"):
        bearing_coefficients(m, 2000 * RPM, eq)
