"""Ring speed from the torque balance: Petroff limit, eccentric films against quadrature."""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from turbodyn.bearings import _kernels as K
from turbodyn.bearings.film import CouetteArc, FilmOptions, TorqueRadius
from turbodyn.bearings.ring import petroff_ring_speed_ratio, ring_speed, ring_torque
from turbodyn.errors import AnalysisInputError
from turbodyn.model.components import Film, FloatingRingBearing


def _frb(kind="full_floating"):
    b = FloatingRingBearing("FRB1", 2, 5.5e-3, 8e-3, Film(34e-6, 6.5e-3, 6.4e-3),
                            Film(74e-6, 9e-3, 6.4e-3), 7.2e-3, 0.0, kind=kind)
    return replace(b, ring_polar_inertia_kg_m2=b.geometric_ring_polar_inertia_kg_m2)


def _petroff(ri):
    return 1 / (1 + (6.4e-3 / 6.4e-3) * (8e-3 / ri) ** 3 * (9 / 6.5) * (34 / 74))


def test_petroff_limit_of_the_seed():
    b = _frb()
    assert petroff_ring_speed_ratio(b) == pytest.approx(_petroff(5.5e-3), rel=1e-12)
    assert round(petroff_ring_speed_ratio(b), 3) == 0.338  # docs/film_model.md section 2
    wj = 2 * np.pi * 100000 / 60
    # concentric films through the film kernels' torques: same limit, for both Couette arcs
    for arc in CouetteArc:
        assert ring_speed(b, wj, options=FilmOptions(couette_arc=arc)) / wj == pytest.approx(
            _petroff(5.5e-3), rel=1e-12)
    # torques on the ring bore radius R_j + C_i instead: 0.3422
    opt = FilmOptions(torque_radius=TorqueRadius.SURFACE)
    assert petroff_ring_speed_ratio(b, opt) == pytest.approx(_petroff(5.534e-3), rel=1e-12)
    assert ring_speed(b, wj, options=opt) / wj == pytest.approx(_petroff(5.534e-3), rel=1e-12)
    assert round(_petroff(5.534e-3), 4) == 0.3422


def test_semi_floating_ring_does_not_spin():
    b = _frb("semi_floating")
    assert ring_speed(b, 1e4, (1e-5, 0.0), (2e-5, 1e-5)) == 0.0
    assert petroff_ring_speed_ratio(b) == 0.0


@pytest.mark.parametrize("eps", [0.1, 0.3, 0.5, 0.7, 0.9])
def test_couette_torque_gains_inverse_sqrt_factor(eps):
    """Full-arc Couette torque = Petroff / sqrt(1 - eps^2), checked against quadrature of
    int dt / h; the Couette part is half the difference of the two surface torques."""
    R, L, C, mu, wi, wo = 5.5e-3, 6.5e-3, 34e-6, 6.4e-3, 9000.0, 3000.0
    x, y = eps * C * math.cos(0.7), eps * C * math.sin(0.7)
    _, _, ti, to = K.film_forces(x, y, 0.0, 0.0, wi, wo, R, L, C, mu, K.COUETTE_FULL, K.RADIUS_FILM)
    couette = 0.5 * (ti - to)
    petroff = 2 * np.pi * mu * R**3 * L * (wo - wi) / C
    assert couette == pytest.approx(petroff / math.sqrt(1 - eps**2), rel=1e-12)
    j = quad(lambda t: 1 / (C - x * math.cos(t) - y * math.sin(t)), 0, 2 * np.pi,
             epsabs=0, epsrel=1e-13)[0]
    assert couette == pytest.approx(mu * R**3 * L * (wo - wi) * j, rel=1e-11)


def _quad_torque_on_ring(b, wj, wr, pos_i, pos_o):
    """Torque on the ring by quadrature: Couette mu R^3 L dw int dt/h (full circle) plus the
    Poiseuille shear -(R/2) int h dP/dt over the pressurised arc, for both films."""
    total = 0.0
    for (x, y), R, film, wi, wo, on_outer_body in (
            (pos_i, b.journal_radius_m, b.inner, wj, wr, True),
            (pos_o, b.ring_outer_radius_m, b.outer, wr, 0.0, False)):
        C, L, mu = film.clearance_m, film.length_m, film.viscosity_pa_s
        w = wi + wo
        A, B = w * x, w * y

        def h(t):
            return C - x * math.cos(t) - y * math.sin(t)

        def dPdt(t):
            g = A * math.sin(t) - B * math.cos(t)
            dg = A * math.cos(t) + B * math.sin(t)
            dh = x * math.sin(t) - y * math.cos(t)
            return -mu * L**3 / 2 * (dg / h(t) ** 3 - 3 * g * dh / h(t) ** 4)

        a1 = math.atan2(B, A) + (math.pi if w > 0 else 0.0)
        kw = dict(epsabs=0, epsrel=1e-12, limit=200)
        j = quad(lambda t: 1 / h(t), 0, 2 * math.pi, **kw)[0]
        couette = mu * R**3 * L * (wo - wi) * j  # on the inner body
        tp = -0.5 * R * quad(lambda t: h(t) * dPdt(t), a1, a1 + math.pi, **kw)[0]
        total += (-couette + tp) if on_outer_body else (couette + tp)
    return total


@pytest.mark.parametrize("ei,eo", [(0.2, 0.3), (0.5, 0.6), (0.8, 0.9)])
def test_ring_speed_with_eccentric_films_matches_quadrature(ei, eo):
    b = _frb()
    wj = 2 * np.pi * 60000 / 60
    pos_i = (ei * 34e-6 * math.cos(-0.3), ei * 34e-6 * math.sin(-0.3))
    pos_o = (eo * 74e-6 * math.cos(-1.2), eo * 74e-6 * math.sin(-1.2))
    wr = ring_speed(b, wj, pos_i, pos_o)
    ref = brentq(lambda s: _quad_torque_on_ring(b, wj, s, pos_i, pos_o), 0.01 * wj, wj,
                 xtol=1e-12 * wj, rtol=1e-14)
    assert wr == pytest.approx(ref, rel=1e-9)
    assert ring_torque(b, wj, wr, pos_i, pos_o) == pytest.approx(0.0, abs=1e-12 * 2e-3)
    # eccentricity raises the outer (braking) film's Couette torque more: the ring slows down
    assert wr / wj < petroff_ring_speed_ratio(b)


def test_ring_speed_rejects_positions_outside_the_clearance():
    with pytest.raises(AnalysisInputError, match="'FRB1', outer film: eccentricity ratio 1.1"):
        ring_speed(_frb(), 1e4, (0.0, 0.0), (1.1 * 74e-6, 0.0))
