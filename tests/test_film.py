"""Short-bearing film: kernel vs quadrature, numpy twin, Ocvirk closed forms, Friswell 5.5.1."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from turbodyn.bearings import _kernels as K
from turbodyn.bearings.equilibrium import static_equilibrium
from turbodyn.bearings.film import (CouetteArc, FilmGeometry, FilmOptions, TorqueRadius,
                                    film_forces, film_forces_reference, film_jacobian,
                                    ocvirk_attitude_angle, ocvirk_eccentricity, ocvirk_load,
                                    squeeze_film_coefficients)
from turbodyn.bearings.linearize import bearing_coefficients
from turbodyn.errors import AnalysisInputError
from turbodyn.model.components import (Film, Material, Model, PlainJournalBearing, PointMass,
                                       ShaftSection)

R, L, C, MU = 5.5e-3, 6.5e-3, 34e-6, 6.4e-3  # the seed's inner film


# ------------------------------------------------------------------------------------------
# brute-force reference: quadrature of the analytic pressure with max(p, 0)
# ------------------------------------------------------------------------------------------

def quad_film(x, y, vx, vy, wi, wo, arc=0, rmode=0, R=R, L=L, C=C, mu=MU):
    """Forces and torques by adaptive quadrature over the circumference.

    Pressure integrated over z: P(t) = max(-(mu L^3 / 2) G(t) / h(t)^3, 0); the integration
    interval is split where G changes sign (found here as the zeros of the sinusoid G), so
    quad never meets the kink. Torques: Couette shear mu R (wo - wi) R / h over the chosen
    arc (found numerically), Poiseuille shear -(h/2)(1/R) dp/dt integrated directly.
    """
    w = wi + wo
    A = w * x - 2 * vy
    B = w * y + 2 * vx

    def G(t):
        return A * np.sin(t) - B * np.cos(t)

    def h(t):
        return C - x * np.cos(t) - y * np.sin(t)

    def P(t):
        return max(-mu * L**3 / 2 * G(t) / h(t) ** 3, 0.0)

    def dPdt(t):  # on the pressurised arc
        g = G(t)
        dg = A * np.cos(t) + B * np.sin(t)
        dh = x * np.sin(t) - y * np.cos(t)
        return -mu * L**3 / 2 * (dg / h(t) ** 3 - 3 * g * dh / h(t) ** 4)

    z1 = math.atan2(B, A)  # zeros of G at z1 and z1 + pi
    pts = [z1 + np.pi * k for k in range(3)]  # [z1, z1+pi, z1+2pi]
    pmax = mu * L**3 / 2 * math.hypot(A, B) / (C - math.hypot(x, y)) ** 3
    kw = dict(epsabs=1e-16 * R * pmax, epsrel=1e-12, limit=400)
    fx = fy = 0.0
    for a, b in zip(pts[:-1], pts[1:]):
        fx += -R * quad(lambda t: P(t) * np.cos(t), a, b, **kw)[0]
        fy += -R * quad(lambda t: P(t) * np.sin(t), a, b, **kw)[0]
    # pressurised half: where G < 0
    mid = 0.5 * (pts[0] + pts[1])
    a_p, b_p = (pts[0], pts[1]) if G(mid) < 0 else (pts[1], pts[2])
    j_full = quad(lambda t: 1 / h(t), 0, 2 * np.pi, **kw)[0]
    j_arc = quad(lambda t: 1 / h(t), a_p, b_p, **kw)[0]
    j = j_full if arc == 0 else j_arc
    # Couette shear mu R_s (wo - wi) / h on a surface of radius R_s (lever R_s, area R_s dt dz)
    couette = mu * L * (wo - wi) * j
    # Poiseuille shear on either surface: -(h/2)(1/R) dp/dt, lever R, area R dt dz
    tp = -0.5 * R * quad(lambda t: h(t) * dPdt(t), a_p, b_p, **kw)[0]
    r_out = R if rmode == 0 else R + C
    return np.array([fx, fy, R**3 * couette + tp, -(r_out**3) * couette + tp])


def _random_states(n, seed=3):
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        eps = rng.uniform(0.05, 0.95)
        th = rng.uniform(0, 2 * np.pi)
        wi, wo = rng.uniform(-2000.0, 2000.0, 2)
        kind = i % 6
        if kind == 1:
            wo = 0.0  # plain journal
        elif kind == 2:
            wo = -wi * rng.uniform(0.2, 1.0)  # counter-rotating surfaces
        elif kind == 3:
            wi = wo = 0.0  # pure squeeze
        elif kind == 4:
            wo = -wi  # counter-rotating, zero sum: squeeze only
        moving = i % 4 != 0
        v = rng.normal(0.0, 1.0, 2) * C * 500.0 * moving
        if kind in (3, 4):
            v = rng.normal(0.0, 1.0, 2) * C * 500.0
        out.append((eps * C * np.cos(th), eps * C * np.sin(th), v[0], v[1], wi, wo,
                    i % 2, (i // 2) % 2))
    return out


STATES = _random_states(120)


def test_forces_and_torques_match_quadrature():
    worst_f = worst_t = 0.0
    for x, y, vx, vy, wi, wo, arc, rm in STATES:
        got = np.array(K.film_forces(x, y, vx, vy, wi, wo, R, L, C, MU, arc, rm))
        ref = quad_film(x, y, vx, vy, wi, wo, arc, rm)
        fmag = np.hypot(*ref[:2])
        if fmag > 0:
            worst_f = max(worst_f, np.max(np.abs(got[:2] - ref[:2])) / fmag)
        for j in (2, 3):
            if ref[j] != 0:
                worst_t = max(worst_t, abs(got[j] - ref[j]) / abs(ref[j]))
    assert worst_f <= 1e-8
    assert worst_t <= 1e-8


def test_kernel_matches_numpy_twin():
    arr = np.array(STATES, dtype=float)
    for arc in (0, 1):
        for rm in (0, 1):
            ref = film_forces_reference(arr[:, 0], arr[:, 1], arr[:, 2], arr[:, 3], arr[:, 4],
                                        arr[:, 5], R, L, C, MU, arc, rm)
            got = np.array([K.film_forces(*s[:6], R, L, C, MU, arc, rm) for s in STATES]).T
            scale = np.maximum(np.abs(np.asarray(ref)), 1e-30)
            assert np.max(np.abs(got - np.asarray(ref)) / scale) < 1e-10


def test_zero_eccentricity_and_outside_clearance():
    # concentric, static: no force; Petroff torque on both surfaces
    fx, fy, ti, to = K.film_forces(0.0, 0.0, 0.0, 0.0, 1000.0, 0.0, R, L, C, MU, 0, 0)
    assert fx == 0.0 and fy == 0.0
    petroff = 2 * np.pi * MU * R**3 * L * 1000.0 / C
    assert ti == pytest.approx(-petroff, rel=1e-12) and to == pytest.approx(petroff, rel=1e-12)
    assert all(np.isnan(K.film_forces(C, 0.0, 0.0, 0.0, 1.0, 0.0, R, L, C, MU, 0, 0)))
    film = FilmGeometry(R, L, C, MU)
    with pytest.raises(AnalysisInputError, match="eccentricity ratio 1.2"):
        film_forces(1.2 * C, 0.0, 0.0, 0.0, 1.0, 0.0, film)


def test_analytic_jacobian_matches_converging_central_differences():
    """Central differences of the numpy twin converge (h^2) onto the kernel's Jacobian.

    Steps of 2e-3 and 1e-3 of each variable's scale (positions: the gap C - e to the wall,
    velocities 500 x that, speeds 1000 rad/s) keep the truncation error (1e-7..5e-5 of the row
    maximum) four orders above the round-off (eps / 1e-3 ~ 2e-13), so the check is the same on
    every CPU: halving the step divides the error by 4 (3.5..4.5 asserted) and the Richardson
    extrapolant, whose remainder is O(h^4), is within 1 % of the error of the smaller step
    (seen: < 1e-4 of it).
    """
    film = FilmGeometry(R, L, C, MU)
    for x, y, vx, vy, wi, wo, arc, rm in STATES[:40]:
        p = np.array([x, y, vx, vy, wi, wo])
        gap = C - math.hypot(x, y)
        scales = np.array([gap, gap, 500 * gap, 500 * gap, 1000.0, 1000.0])
        vals, jac = film_jacobian(*p, film, FilmOptions(CouetteArc(arc), TorqueRadius(rm)))
        # the Jacobian kernel computes the values along its own algebraic path: they agree with
        # film_forces to rounding (2e-14 seen with a freshly compiled cache), not bit for bit
        np.testing.assert_allclose(vals, K.film_forces(*p, R, L, C, MU, arc, rm), rtol=1e-12)
        fds = []
        for rel in (2e-3, 1e-3):
            fd = np.empty((4, 6))
            for j in range(6):
                dp = np.zeros(6)
                dp[j] = rel * scales[j]
                fp = np.array(film_forces_reference(*(p + dp), R, L, C, MU, arc, rm))
                fm = np.array(film_forces_reference(*(p - dp), R, L, C, MU, arc, rm))
                fd[:, j] = (fp - fm) / (2 * dp[j])
            fds.append(fd)
        row_max = np.maximum(np.abs(jac).max(axis=1, keepdims=True), 1e-300)
        e1, e2 = (np.max(np.abs(fd - jac) / row_max) for fd in fds)
        assert e2 < 1e-4
        assert 3.5 < e1 / e2 < 4.5, (e1, e2)  # second-order convergence
        rich = (4.0 * fds[1] - fds[0]) / 3.0
        assert np.max(np.abs(rich - jac) / row_max) < 0.01 * e2


# ------------------------------------------------------------------------------------------
# squeeze-film damper: the outer film of a semi-floating ring (no rotation)
# ------------------------------------------------------------------------------------------

RO, LO, CO = 8e-3, 9e-3, 74e-6  # the seed's outer film
C_SFD = np.pi * MU * RO * LO**3 / (2 * CO**3)  # centred pi-film damper, closed form


@pytest.mark.filterwarnings("ignore::scipy.integrate.IntegrationWarning")  # exact zero torques
def test_centred_squeeze_film_is_a_linear_damper_matching_the_closed_form():
    """At the centre the pressurised half-turn faces the velocity for every direction and the
    force is exactly -c v, c = pi mu R L^3 / (2 C^3) (half the uncavitated 2 pi film's)."""
    for ang in 0.3 + np.linspace(0.0, 2 * np.pi, 6, endpoint=False):
        v = 3e-3 * np.array([np.cos(ang), np.sin(ang)])
        ref = quad_film(0.0, 0.0, v[0], v[1], 0.0, 0.0, R=RO, L=LO, C=CO)
        np.testing.assert_allclose(ref[:2], -C_SFD * v, rtol=1e-9, atol=1e-12 * C_SFD)
        got = K.film_forces(0.0, 0.0, v[0], v[1], 0.0, 0.0, RO, LO, CO, MU, 0, 0)
        np.testing.assert_allclose(got[:2], -C_SFD * v, rtol=1e-12)
    # what the film kernel linearises to at rest: no stiffness, the centred damping
    _, jac = film_jacobian(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, FilmGeometry(RO, LO, CO, MU))
    assert not jac[:2, :2].any()
    np.testing.assert_allclose(-jac[:2, 2:4], C_SFD * np.eye(2), rtol=1e-12)
    k, c = squeeze_film_coefficients(0.0, 0.0, FilmGeometry(RO, LO, CO, MU))
    assert not k.any()
    np.testing.assert_allclose(c, C_SFD * np.eye(2), rtol=1e-12)


@pytest.mark.parametrize("eps, ang", [(0.2, -90.0), (0.5, 30.0), (0.8, 200.0)])
def test_eccentric_squeeze_film_damping_is_the_direction_average(eps, ang):
    """Off centre the pi-film damping depends on the direction of the velocity (the arc turns
    with it); the linear coefficient is its mean over all directions, quadrature of the kernel's
    film Jacobian at a small velocity in each direction. It equals half the 2 pi film's:
    C_rr = c (1 + 2 eps^2) / k^5, C_tt = c / k^3 along / across the line of centres."""
    film = FilmGeometry(RO, LO, CO, MU)
    a = np.radians(ang)
    x, y = eps * CO * np.cos(a), eps * CO * np.sin(a)
    thetas = np.linspace(0.0, 2 * np.pi, 720, endpoint=False)
    mean = np.zeros((2, 2))
    for th in thetas:
        _, jac = film_jacobian(x, y, 1e-6 * np.cos(th), 1e-6 * np.sin(th), 0.0, 0.0, film)
        mean -= jac[:2, 2:4] / thetas.size
    k, c = squeeze_film_coefficients(x, y, film)
    assert not k.any()
    np.testing.assert_allclose(c, mean, rtol=1e-10, atol=1e-12 * np.abs(mean).max())
    kk = np.sqrt(1 - eps**2)
    q = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    closed = q @ np.diag([C_SFD * (1 + 2 * eps**2) / kk**5, C_SFD / kk**3]) @ q.T
    np.testing.assert_allclose(c, closed, rtol=1e-12, atol=1e-12 * np.abs(closed).max())
    with pytest.raises(AnalysisInputError, match="eccentricity ratio"):
        squeeze_film_coefficients(CO, 0.0, film)


# ------------------------------------------------------------------------------------------
# plain-bearing limit vs Ocvirk (Friswell et al. 2010, sec. 5.5)
# ------------------------------------------------------------------------------------------

def _ocvirk_w(eps, w, R=R, L=L, C=C, mu=MU):
    return mu * w * R * L**3 / (4 * C**2) * eps / (1 - eps**2) ** 2 * np.sqrt(
        np.pi**2 * (1 - eps**2) + 16 * eps**2)


@pytest.mark.parametrize("eps", [0.05, 0.2, 0.4, 0.6, 0.8, 0.95])
def test_plain_static_film_load_and_attitude_match_ocvirk(eps):
    w = 1500.0
    rng = np.random.default_rng(int(eps * 100))
    phi0 = rng.uniform(0, 2 * np.pi)  # line of centres, any direction
    x, y = eps * C * np.cos(phi0), eps * C * np.sin(phi0)
    fx, fy, *_ = K.film_forces(x, y, 0.0, 0.0, w, 0.0, R, L, C, MU, 0, 0)
    assert np.hypot(fx, fy) == pytest.approx(_ocvirk_w(eps, w), rel=1e-12)
    # attitude: angle from the load (-F) to the line of centres, in the rotation direction
    load_dir = math.atan2(-fy, -fx)
    phi = (phi0 - load_dir) % (2 * np.pi)
    assert math.tan(phi) == pytest.approx(np.pi * np.sqrt(1 - eps**2) / (4 * eps), rel=1e-11)
    # clockwise rotation mirrors the attitude; the sum of surface speeds is what counts
    fx2, fy2, *_ = K.film_forces(x, y, 0.0, 0.0, -w / 2, -w / 2, R, L, C, MU, 0, 0)
    phi2 = (phi0 - math.atan2(-fy2, -fx2)) % (2 * np.pi)
    assert phi2 == pytest.approx(2 * np.pi - phi, rel=1e-12)


def test_ocvirk_helpers_round_trip():
    film = FilmGeometry(R, L, C, MU)
    for eps in (0.01, 0.3, 0.7, 0.99):
        load = float(ocvirk_load(eps, 800.0, film))
        assert load == pytest.approx(_ocvirk_w(eps, 800.0), rel=1e-12)
        assert ocvirk_eccentricity(load, 800.0, film) == pytest.approx(eps, rel=1e-12)
    assert float(ocvirk_attitude_angle(0.266298)) == pytest.approx(1.2326, abs=1e-4)
    with pytest.raises(AnalysisInputError, match="zero surface-speed sum"):
        ocvirk_eccentricity(1.0, 0.0, film)


# ------------------------------------------------------------------------------------------
# linearised coefficients vs the closed-form short-bearing a_ij, b_ij
# ------------------------------------------------------------------------------------------

def _closed_form_ab(eps):
    k2 = 1 - eps**2
    h0 = 1 / (np.pi**2 * k2 + 16 * eps**2) ** 1.5
    s = eps * np.sqrt(k2)
    a = np.array([
        [4 * h0 * (np.pi**2 * (2 - eps**2) + 16 * eps**2),
         h0 * np.pi * (np.pi**2 * k2**2 - 16 * eps**4) / s],
        [-h0 * np.pi * (np.pi**2 * k2 * (1 + 2 * eps**2) + 32 * eps**2 * (1 + eps**2)) / s,
         4 * h0 * (np.pi**2 * (1 + 2 * eps**2) + 32 * eps**2 * (1 + eps**2) / k2)]])
    b = np.array([
        [2 * np.pi * h0 * np.sqrt(k2) * (np.pi**2 * (1 + 2 * eps**2) - 16 * eps**2) / eps,
         -8 * h0 * (np.pi**2 * (1 + 2 * eps**2) - 16 * eps**2)],
        [-8 * h0 * (np.pi**2 * (1 + 2 * eps**2) - 16 * eps**2),
         2 * np.pi * h0 * (np.pi**2 * k2**2 + 48 * eps**2) / s]])
    return a, b


@pytest.mark.parametrize("eps", [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8])
def test_coefficients_match_closed_form_short_bearing(eps):
    """Frame: load W along -y (gravity), rotation counter-clockwise about +z. The closed-form
    matrices [[a_uu, a_uv], [a_vu, a_vv]] are then [[K_xx, K_xy], [K_yx, K_yy]] of this frame:
    u = x (horizontal, across the load), v = y (vertical, against the load); this is also the
    frame of Friswell's Example 5.5.1 numbers (see test_friswell_example_5_5_1)."""
    w = 1000.0
    phi = math.atan2(np.pi * np.sqrt(1 - eps**2), 4 * eps)
    phi0 = -np.pi / 2 + phi  # film force up (+y): line of centres = beta - pi + phi, beta = pi/2
    x, y = eps * C * np.cos(phi0), eps * C * np.sin(phi0)
    vals, jac = film_jacobian(x, y, 0.0, 0.0, w, 0.0, FilmGeometry(R, L, C, MU))
    W = _ocvirk_w(eps, w)
    assert vals[0] == pytest.approx(0.0, abs=1e-12 * W)
    assert vals[1] == pytest.approx(W, rel=1e-12)
    a, b = _closed_form_ab(eps)
    np.testing.assert_allclose(-jac[:2, :2], W / C * a, rtol=1e-10, atol=1e-10 * W / C)
    np.testing.assert_allclose(-jac[:2, 2:4], W / (C * w) * b, rtol=1e-10,
                               atol=1e-10 * W / (C * w))


def _friswell_model():
    """Two identical plain bearings (R 50 mm, L 30 mm, C 0.1 mm, mu 0.1 Pa s) symmetric about
    a massless shaft with a point mass of 1050 N: each bearing carries W = 525 N downwards."""
    massless = Material("massless", 0.0, 211e9, 81.2e9)
    film = Film(clearance_m=1e-4, length_m=0.03, viscosity_pa_s=0.1)
    return Model("friswell_5_5_1", (ShaftSection(1.0, 0.05, 0.0, massless, 2),),
                 point_masses=(PointMass("load", 2, 1050.0 / 9.80665),),
                 bearings=(PlainJournalBearing("B1", 1, 0.05, film),
                           PlainJournalBearing("B2", 3, 0.05, film)))


def _within_printed(value, printed: str):
    decimals = len(printed.split(".")[1]) if "." in printed else 0
    return abs(value - float(printed)) <= 0.5 * 10.0 ** (-decimals) * (1 + 1e-9)


def _sommerfeld_eps(ss):
    roots = np.roots([1, -4, 6 - ss**2 * (16 - np.pi**2), -(4 + np.pi**2 * ss**2), 1])
    r = [z.real for z in roots if abs(z.imag) < 1e-12 and 0 < z.real < 1]
    assert len(r) == 1
    return math.sqrt(r[0])


def test_friswell_example_5_5_1():
    """Friswell et al. (2010) Example 5.5.1 through the whole-rotor equilibrium and the
    linearisation. Frame mapping: the book's printed K, C are in (x horizontal, y vertical up)
    with the load along -y and counter-clockwise rotation, i.e. identical to turbodyn's frame
    (no mapping needed); the closed-form a_uu row is the horizontal one."""
    model = _friswell_model()
    W, D, Cr, mu, Ln = 525.0, 0.1, 1e-4, 0.1, 0.03
    for rpm, ss_book, eps_book in ((1500, "1.009798", "0.266298"), (2000, "1.346397", "0.212571")):
        w = rpm * np.pi / 30
        ss = D * w * mu * Ln**3 / (8 * Cr**2 * W)
        assert _within_printed(ss, ss_book)
        assert _within_printed(_sommerfeld_eps(ss), eps_book)
        eq = static_equilibrium(model, w)
        for name in ("B1", "B2"):
            st = eq[name]
            assert st.load_n == pytest.approx(W, rel=1e-12)
            assert _within_printed(st.inner.eccentricity_ratio, eps_book)
            assert math.radians(st.inner.attitude_angle_deg) == pytest.approx(
                math.atan(np.pi * math.sqrt(1 - st.inner.eccentricity_ratio**2)
                          / (4 * st.inner.eccentricity_ratio)), rel=1e-10)
        if rpm == 1500:
            assert math.radians(eq["B1"].inner.attitude_angle_deg) == pytest.approx(1.2326,
                                                                                  abs=1e-4)
            co = bearing_coefficients(model, w, eq)
            k_book = [["12.80796", "16.393593"], ["-25.060393", "8.815303"]]  # MN/m
            c_book = [["232.89693", "-81.924371"], ["-81.924371", "294.911619"]]  # kN s/m
            for name in ("B1", "B2"):
                assert co[name].outer is None
                k = co[name].inner.stiffness_n_m / 1e6
                c = co[name].inner.damping_n_s_m / 1e3
                for i in range(2):
                    for j in range(2):
                        assert _within_printed(k[i, j], k_book[i][j]), (name, i, j, k[i, j])
                        assert _within_printed(c[i, j], c_book[i][j]), (name, i, j, c[i, j])
