"""Numba kernels of the short-bearing (Ocvirk) film with half-Sommerfeld cavitation.

Every function here is ``@njit(cache=True)`` (no fastmath) and may be called from other
compiled code (the transient integrator). The readable numpy twin of `film_forces` is
`turbodyn.bearings.film.film_forces_reference`; tests compare the two. The derivation of every
formula is in ``docs/film_model.md``; the short version:

* Film of one pair of surfaces: inner body centre at (x, y) relative to the outer body,
  velocity (vx, vy), surface angular speeds omega_inner, omega_outer, film radius R, axial
  length L, radial clearance C, viscosity mu. Film thickness h = C - x cos(t) - y sin(t).
* Short-bearing Reynolds equation, p(z = +-L/2) = 0:
  p = (3 mu / h^3)(z^2 - L^2/4) G(t),  G = (w x - 2 vy) sin(t) - (w y + 2 vx) cos(t),
  w = omega_inner + omega_outer. Half-Sommerfeld: p = max(p, 0); since G is a pure sinusoid
  the pressurised region is exactly one half-turn, located from position AND velocity.
* In the frame of the line of centres (angle a from it, eps = e/C, k = sqrt(1 - eps^2)) the arc
  integrals are done in closed form with Sommerfeld's substitution
  1 - eps cos(a) = k^2 / (1 + eps cos(g)), which turns every integrand into a trigonometric
  polynomial in g.
* Torques about +z from the viscous shear: Couette part mu R_s^3 L (omega_o - omega_i)/C x
  int(da / (1 - eps cos a)) over the full circle (2 pi / k) or over the pressurised arc only,
  R_s the radius of the surface (option), plus the Poiseuille part -(x fy - y fx)/2 on each
  surface (the two Poiseuille parts together balance the moment of the pressure force).

Options (integers so they pass into compiled code): `COUETTE_FULL` / `COUETTE_PRESSURISED`
(arc of the Couette shear) and `RADIUS_FILM` / `RADIUS_SURFACE` (radius of each surface in the
torque: the film radius R for both, or R for the inner and R + C for the outer surface).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

COUETTE_FULL = 0
COUETTE_PRESSURISED = 1
RADIUS_FILM = 0
RADIUS_SURFACE = 1

TWO_PI = 2.0 * math.pi

# bearing type codes of the compiled equilibrium solver
B_LINEAR = 0
B_PLAIN = 1
B_FRB_FULL = 2
B_FRB_SEMI = 3

# solver status codes
ST_OK = 0
ST_MAXIT = 1
ST_LINESEARCH = 2
ST_SINGULAR = 3
ST_NO_CAPACITY = 4
ST_NONFINITE = 5


@njit(cache=True)
def _frame(x, y, clearance):
    """Line-of-centres frame: e, cos(phi0), sin(phi0), eps, k (phi0 = 0 when e = 0)."""
    e = math.sqrt(x * x + y * y)
    if e > 0.0:
        c0 = x / e
        s0 = y / e
    else:
        c0 = 1.0
        s0 = 0.0
    eps = e / clearance
    k = math.sqrt(max((1.0 - eps) * (1.0 + eps), 0.0))
    return e, c0, s0, eps, k


@njit(cache=True)
def _arc_start(a, b):
    """cos, sin of the start a1 of the pressurised half-turn; G/C = a sin(t) - b cos(t)."""
    rg = math.sqrt(a * a + b * b)
    if rg > 0.0:
        return -a / rg, -b / rg, rg
    return -1.0, 0.0, 0.0


@njit(cache=True)
def _arc_quadratic(eps, k, u1, s1):
    """Integrals over [a1, a1 + pi] of sin cos, sin^2, cos^2 divided by (1 - eps cos a)^3.

    Returns (dgam, I_sc, I_ss, I_cc); dgam is the Sommerfeld-angle length of the arc, so that
    int da / (1 - eps cos a) over the arc = dgam / k.
    """
    e2u2 = eps * eps * u1 * u1
    d = 1.0 - e2u2
    dgam = 2.0 * math.atan2(k, eps * s1)
    p = 1.0 - 2.0 * u1 * u1 + e2u2
    k2 = k * k
    k3 = k2 * k
    isc = 2.0 * eps * u1 * u1 * u1 / (d * d)
    iss = (dgam - 2.0 * eps * k * s1 * p / (d * d)) / (2.0 * k3)
    icc = ((0.5 + eps * eps) * dgam + eps * k * s1 * p / (d * d)
           - 4.0 * eps * k * s1 / d) / (k3 * k2)
    return dgam, isc, iss, icc


@njit(cache=True)
def _arc_cubic(eps, k, u1, s1, dgam):
    """Integrals over [a1, a1 + pi] of cos^3, sin cos^2, sin^2 cos, sin^3 over (1-eps cos a)^4."""
    q1 = 1.0 - eps * u1
    q2 = 1.0 + eps * u1
    cg1 = (u1 - eps) / q1
    sg1 = k * s1 / q1
    cg2 = -(u1 + eps) / q2
    sg2 = -k * s1 / q2
    d_s = sg2 - sg1
    d_c = cg2 - cg1
    d_sc = sg2 * cg2 - sg1 * cg1
    d_s2 = sg2 * sg2 - sg1 * sg1
    d_s3 = sg2 * sg2 * sg2 - sg1 * sg1 * sg1
    d_c3 = cg2 * cg2 * cg2 - cg1 * cg1 * cg1
    i_c = d_s
    i_c2 = 0.5 * dgam + 0.5 * d_sc
    i_c3 = d_s - d_s3 / 3.0
    i_s = -d_c
    i_sc = 0.5 * d_s2
    i_sc2 = -d_c3 / 3.0
    i_s2c = d_s3 / 3.0
    i_s2 = 0.5 * dgam - 0.5 * d_sc
    i_s3 = -d_c + d_c3 / 3.0
    k2 = k * k
    k4 = k2 * k2
    jccc = (i_c3 + 3.0 * eps * i_c2 + 3.0 * eps * eps * i_c + eps ** 3 * dgam) / (k4 * k2 * k)
    jscc = (i_sc2 + 2.0 * eps * i_sc + eps * eps * i_s) / (k4 * k2)
    jssc = (i_s2c + eps * i_s2) / (k4 * k)
    jsss = i_s3 / k4
    return jccc, jscc, jssc, jsss


@njit(cache=True)
def film_forces(x, y, vx, vy, omega_inner, omega_outer, radius, length, clearance, viscosity,
                couette_arc, torque_radius):
    """Pressure force on the inner body and shear torques of one short film.

    Parameters
    ----------
    x, y : float
        Centre of the inner body relative to the outer body [m]; requires x^2 + y^2 < C^2.
    vx, vy : float
        Velocity of the inner body centre relative to the outer body [m/s].
    omega_inner, omega_outer : float
        Angular speeds of the inner and outer surface about +z [rad/s].
    radius, length, clearance, viscosity : float
        Film radius R [m], axial length L [m], radial clearance C [m], viscosity mu [Pa s].
    couette_arc : int
        `COUETTE_FULL` (shear over 2 pi) or `COUETTE_PRESSURISED` (over the pi arc only).
    torque_radius : int
        `RADIUS_FILM` (R for both surfaces) or `RADIUS_SURFACE` (R inner, R + C outer).

    Returns
    -------
    fx, fy : float
        Pressure force on the inner body [N] (the outer body gets the opposite).
    torque_inner, torque_outer : float
        Viscous torque about +z on the inner and on the outer body [N m].
        All four are NaN when the eccentricity ratio is >= 1.
    """
    e, c0, s0, eps, k = _frame(x, y, clearance)
    if not eps < 1.0:
        return np.nan, np.nan, np.nan, np.nan
    vr = c0 * vx + s0 * vy
    vt = -s0 * vx + c0 * vy
    w = omega_inner + omega_outer
    a = w * eps - 2.0 * vt / clearance
    b = 2.0 * vr / clearance
    u1, s1, rg = _arc_start(a, b)
    dgam, isc, iss, icc = _arc_quadratic(eps, k, u1, s1)
    kf = viscosity * radius * length ** 3 / (2.0 * clearance * clearance)
    fr = kf * (a * isc - b * icc)
    ft = kf * (a * iss - b * isc)
    fx = c0 * fr - s0 * ft
    fy = s0 * fr + c0 * ft
    if couette_arc == COUETTE_FULL:
        jarc = TWO_PI / k
    else:
        jarc = dgam / k
    r_out = radius if torque_radius == RADIUS_FILM else radius + clearance
    tc = viscosity * length * (omega_outer - omega_inner) * jarc / clearance
    tp = -0.5 * e * ft
    return fx, fy, radius ** 3 * tc + tp, -(r_out ** 3) * tc + tp


@njit(cache=True)
def film_jacobian(x, y, vx, vy, omega_inner, omega_outer, radius, length, clearance, viscosity,
                  couette_arc, torque_radius, out):
    """`film_forces` and its analytic derivatives.

    Fills ``out`` (shape (4, 7)): rows (fx, fy, torque_inner, torque_outer); column 0 the
    values, columns 1..6 the derivatives with respect to (x, y, vx, vy, omega_inner,
    omega_outer). Returns False (and fills NaN) when the eccentricity ratio is >= 1.

    The pressure vanishes at both ends of the pressurised arc, so the derivatives of the force
    integrals are the integrals of the differentiated integrand over the same arc (no boundary
    terms); that needs the quadratic and cubic arc integrals of `_arc_quadratic`, `_arc_cubic`.
    """
    e, c0, s0, eps, k = _frame(x, y, clearance)
    if not eps < 1.0:
        for i in range(4):
            for j in range(7):
                out[i, j] = np.nan
        return False
    C = clearance
    vr = c0 * vx + s0 * vy
    vt = -s0 * vx + c0 * vy
    w = omega_inner + omega_outer
    a = w * eps - 2.0 * vt / C
    b = 2.0 * vr / C
    u1, s1, rg = _arc_start(a, b)
    dgam, isc, iss, icc = _arc_quadratic(eps, k, u1, s1)
    jccc, jscc, jssc, jsss = _arc_cubic(eps, k, u1, s1, dgam)
    kf3 = viscosity * radius * length ** 3 / (2.0 * C * C * C)
    fr = kf3 * C * (a * isc - b * icc)
    ft = kf3 * C * (a * iss - b * isc)
    # derivatives in the rotated basis (x' along the line of centres), at (x', y') = (e, 0)
    frx = kf3 * (w * isc + 3.0 * (a * jscc - b * jccc))
    fry = kf3 * (-w * icc + 3.0 * (a * jssc - b * jscc))
    ftx = kf3 * (w * iss + 3.0 * (a * jssc - b * jscc))
    fty = kf3 * (-w * isc + 3.0 * (a * jsss - b * jssc))
    frvx = -2.0 * kf3 * icc
    frvy = -2.0 * kf3 * isc
    ftvx = -2.0 * kf3 * isc
    ftvy = -2.0 * kf3 * iss
    frw = kf3 * e * isc
    ftw = kf3 * e * iss
    # Couette arc integral and its derivatives
    if couette_arc == COUETTE_FULL:
        jarc = TWO_PI / k
        jx = TWO_PI * eps / (k * k * k * C)
        jy = 0.0
        jvx = 0.0
        jvy = 0.0
        jw = 0.0
    else:
        jarc = dgam / k
        A = C * a
        B = C * b
        asn = eps * s1
        dk_x = -eps / (C * k)
        if rg > 0.0:
            Rg = C * rg
            N = -e * B
            asx = (-B / Rg - N * (A * w / Rg) / (Rg * Rg)) / C
            asy = ((A - e * w) / Rg - N * (B * w / Rg) / (Rg * Rg)) / C
            asvx = (-2.0 * e / Rg - N * (2.0 * B / Rg) / (Rg * Rg)) / C
            asvy = (-N * (-2.0 * A / Rg) / (Rg * Rg)) / C
            asw = (-N * (A * e / Rg) / (Rg * Rg)) / C
        else:
            asx = asy = asvx = asvy = asw = 0.0
        den = k * k + asn * asn
        gx = 2.0 * (asn * dk_x - k * asx) / den
        gy = -2.0 * k * asy / den
        gvx = -2.0 * k * asvx / den
        gvy = -2.0 * k * asvy / den
        gw = -2.0 * k * asw / den
        jx = gx / k - dgam * dk_x / (k * k)
        jy = gy / k
        jvx = gvx / k
        jvy = gvy / k
        jw = gw / k
    r_in3 = radius ** 3
    r_out = radius if torque_radius == RADIUS_FILM else radius + C
    r_out3 = r_out ** 3
    dw = omega_outer - omega_inner
    cmu = viscosity * length / C
    tc = cmu * dw * jarc
    tp = -0.5 * e * ft
    # Poiseuille torque -(x' fy' - y' fx')/2 and its derivatives
    tpx = -0.5 * (ft + e * ftx)
    tpy = -0.5 * (e * fty - fr)
    tpvx = -0.5 * e * ftvx
    tpvy = -0.5 * e * ftvy
    tpw = -0.5 * e * ftw
    # rotate back: forces and gradients are vectors, force Jacobians tensors
    out[0, 0] = c0 * fr - s0 * ft
    out[1, 0] = s0 * fr + c0 * ft
    out[2, 0] = r_in3 * tc + tp
    out[3, 0] = -r_out3 * tc + tp
    # force-position and force-velocity blocks: Q D Q^T
    for blk in range(2):
        if blk == 0:
            d00, d01, d10, d11 = frx, fry, ftx, fty
        else:
            d00, d01, d10, d11 = frvx, frvy, ftvx, ftvy
        m00 = c0 * d00 - s0 * d10
        m01 = c0 * d01 - s0 * d11
        m10 = s0 * d00 + c0 * d10
        m11 = s0 * d01 + c0 * d11
        col = 1 + 2 * blk
        out[0, col] = m00 * c0 - m01 * s0
        out[0, col + 1] = m00 * s0 + m01 * c0
        out[1, col] = m10 * c0 - m11 * s0
        out[1, col + 1] = m10 * s0 + m11 * c0
    fxw = c0 * frw - s0 * ftw
    fyw = s0 * frw + c0 * ftw
    out[0, 5] = fxw
    out[0, 6] = fxw
    out[1, 5] = fyw
    out[1, 6] = fyw
    # torque gradients
    for row in range(2):
        sgn_r3 = r_in3 if row == 0 else -r_out3
        tqx = sgn_r3 * cmu * dw * jx + tpx
        tqy = sgn_r3 * cmu * dw * jy + tpy
        tqvx = sgn_r3 * cmu * dw * jvx + tpvx
        tqvy = sgn_r3 * cmu * dw * jvy + tpvy
        tqw = sgn_r3 * cmu * dw * jw + tpw
        out[2 + row, 1] = c0 * tqx - s0 * tqy
        out[2 + row, 2] = s0 * tqx + c0 * tqy
        out[2 + row, 3] = c0 * tqvx - s0 * tqvy
        out[2 + row, 4] = s0 * tqvx + c0 * tqvy
        out[2 + row, 5] = tqw - sgn_r3 * cmu * jarc
        out[2 + row, 6] = tqw + sgn_r3 * cmu * jarc
    return True


@njit(cache=True)
def ocvirk_load_function(eps):
    """f(eps) = eps / (1-eps^2)^2 sqrt(pi^2 (1-eps^2) + 16 eps^2): W = mu|w|R L^3/(4C^2) f."""
    k2 = (1.0 - eps) * (1.0 + eps)
    return eps / (k2 * k2) * math.sqrt(math.pi ** 2 * k2 + 16.0 * eps * eps)


@njit(cache=True)
def ocvirk_eccentricity(load_ratio):
    """Eccentricity ratio with f(eps) = load_ratio (bisection, to machine precision)."""
    if not load_ratio > 0.0:
        return 0.0
    lo = 0.0
    hi = 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid == lo or mid == hi:
            break
        if ocvirk_load_function(mid) < load_ratio:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


# ------------------------------------------------------------------------------------------
# Static equilibrium of the whole rotor (condensed onto the bearing journal DOFs)
# ------------------------------------------------------------------------------------------
#
# Unknown vector u: [journal (x, y) of every master node pair] + [ring (x, y) of every floating
# ring] + [ring speed ratio Omega_r / Omega of every full-floating ring]. Per bearing b:
# jidx[b] index of its journal x in u, ridx[b] of its ring x (-1: none), sidx[b] of its ring
# speed ratio (-1: none). films[b, f, :] = (R, L, C, mu) of film f (0 inner, 1 outer).
# Residual rows: master rows  Kc u_m - fc - (bearing forces on the journal)           [N]
#                ring rows    -(F_outer(ring) - F_inner(journal - ring) + m_r g)       [N]
#                torque rows  net film torque on the ring                            [N m]
# Rotor DOFs other than the bearing journals are condensed out beforehand (equilibrium.py).


@njit(cache=True)
def _film_speeds(btype, omega, ratio, f):
    """(omega_inner, omega_outer) of film f of a bearing at rotor speed omega."""
    if btype == B_PLAIN:
        return omega, 0.0
    wr = ratio * omega
    if f == 0:
        return omega, wr
    return wr, 0.0


@njit(cache=True)
def _unpack(u, b, btype, jidx, ridx, sidx):
    xj = u[jidx[b]]
    yj = u[jidx[b] + 1]
    if ridx[b] >= 0:
        xr = u[ridx[b]]
        yr = u[ridx[b] + 1]
    else:
        xr = 0.0
        yr = 0.0
    ratio = u[sidx[b]] if sidx[b] >= 0 else 0.0
    return xj, yj, xr, yr, ratio


@njit(cache=True)
def max_eccentricity(u, btype, jidx, ridx, sidx, films):
    """Largest film eccentricity ratio at u, and the (bearing, film) where it occurs."""
    worst = 0.0
    wb = -1
    wf = -1
    for b in range(btype.shape[0]):
        if btype[b] == B_LINEAR:
            continue
        xj, yj, xr, yr, ratio = _unpack(u, b, btype, jidx, ridx, sidx)
        if btype[b] == B_PLAIN:
            ei = math.sqrt(xj * xj + yj * yj) / films[b, 0, 2]
            if not ei <= worst:
                worst, wb, wf = ei, b, 0
        else:
            ei = math.sqrt((xj - xr) ** 2 + (yj - yr) ** 2) / films[b, 0, 2]
            eo = math.sqrt(xr * xr + yr * yr) / films[b, 1, 2]
            if not ei <= worst:
                worst, wb, wf = ei, b, 0
            if not eo <= worst:
                worst, wb, wf = eo, b, 1
    return worst, wb, wf


@njit(cache=True)
def _film_geometry(u, b, f, btype, jidx, ridx, sidx, omega):
    """Film f of bearing b at u: (row of the inner body, row of the outer body or -1,
    x, y relative, omega_inner, omega_outer)."""
    xj, yj, xr, yr, ratio = _unpack(u, b, btype[b], jidx, ridx, sidx)
    wi, wo = _film_speeds(btype[b], omega, ratio, f)
    if btype[b] == B_PLAIN:
        return jidx[b], -1, xj, yj, wi, wo
    if f == 0:
        return jidx[b], ridx[b], xj - xr, yj - yr, wi, wo
    return ridx[b], -1, xr, yr, wi, wo


@njit(cache=True)
def equilibrium_residual(u, Kc, fc, btype, jidx, ridx, sidx, films, ring_mass, klin, g, omega,
                         arc, rmode, ring_fix, r, J, work):
    """Residual r(u) and Jacobian J = dr/du of the condensed static problem.

    Rows of a body (journal node pair, ring): -(sum of bearing/film forces and ring weight on
    it), plus Kc u - fc on the journal rows; torque rows: net film torque on the ring. The ring
    rows of a semi-floating ring are the position constraint u_ring - ring_fix[b] [m] instead
    (its outer squeeze film has no static capacity; the pin carries the static load).
    Returns False if some film eccentricity is >= 1 (r, J then undefined).
    """
    nm = Kc.shape[0]
    n = u.shape[0]
    for i in range(n):
        r[i] = 0.0
        for j in range(n):
            J[i, j] = 0.0
    for i in range(nm):
        s = -fc[i]
        for j in range(nm):
            s += Kc[i, j] * u[j]
            J[i, j] = Kc[i, j]
        r[i] = s
    for b in range(btype.shape[0]):
        bt = btype[b]
        jx = jidx[b]
        if bt == B_LINEAR:
            for i in range(2):
                r[jx + i] += klin[b, i, 0] * u[jx] + klin[b, i, 1] * u[jx + 1]
                J[jx + i, jx] += klin[b, i, 0]
                J[jx + i, jx + 1] += klin[b, i, 1]
            continue
        if ridx[b] >= 0:
            r[ridx[b]] -= ring_mass[b] * g[0]
            r[ridx[b] + 1] -= ring_mass[b] * g[1]
    # every film, through a single call site of the film kernel
    nfilm = 2 * btype.shape[0]
    for m in range(nfilm):
        b = m // 2
        f = m % 2
        bt = btype[b]
        if bt == B_LINEAR or (bt == B_PLAIN and f == 1):
            continue
        pin, pout, x, y, wi, wo = _film_geometry(u, b, f, btype, jidx, ridx, sidx, omega)
        ok = film_jacobian(x, y, 0.0, 0.0, wi, wo, films[b, f, 0], films[b, f, 1],
                           films[b, f, 2], films[b, f, 3], arc, rmode, work)
        if not ok:
            return False
        sx = sidx[b]
        wcol = 6 if f == 0 else 5  # the surface that is the ring
        for i in range(2):
            r[pin + i] -= work[i, 0]
            if pout >= 0:
                r[pout + i] += work[i, 0]
            for j in range(2):
                kij = work[i, 1 + j]
                J[pin + i, pin + j] -= kij
                if pout >= 0:
                    J[pin + i, pout + j] += kij
                    J[pout + i, pin + j] += kij
                    J[pout + i, pout + j] -= kij
            if sx >= 0:
                J[pin + i, sx] -= work[i, wcol] * omega
                if pout >= 0:
                    J[pout + i, sx] += work[i, wcol] * omega
        if sx >= 0:
            trow = 3 if f == 0 else 2  # torque on the ring: outer body of the inner film
            r[sx] += work[trow, 0]
            for j in range(2):
                J[sx, pin + j] += work[trow, 1 + j]
                if pout >= 0:
                    J[sx, pout + j] -= work[trow, 1 + j]
            J[sx, sx] += work[trow, wcol] * omega
    for b in range(btype.shape[0]):
        if btype[b] != B_FRB_SEMI:
            continue
        rx = ridx[b]
        for i in range(2):
            r[rx + i] = u[rx + i] - ring_fix[b, i]
            for j in range(n):
                J[rx + i, j] = 0.0
            J[rx + i, rx + i] = 1.0
    for i in range(n):
        if not math.isfinite(r[i]):
            return False
    return True


@njit(cache=True)
def _solve_dense(A, b):
    """Solve A x = b in place (x overwrites b) by Gaussian elimination with partial pivoting.

    A small dense solver keeps the compiled solver free of LAPACK (compile time); returns
    False for a numerically singular matrix.
    """
    n = b.shape[0]
    amax = 0.0
    for i in range(n):
        for j in range(n):
            amax = max(amax, abs(A[i, j]))
    if not amax > 0.0:
        return False
    for c in range(n):
        p = c
        big = abs(A[c, c])
        for i in range(c + 1, n):
            if abs(A[i, c]) > big:
                big = abs(A[i, c])
                p = i
        if not big > 1e-300 + 1e-15 * amax:
            return False
        if p != c:
            for j in range(n):
                tmp = A[c, j]
                A[c, j] = A[p, j]
                A[p, j] = tmp
            tmp = b[c]
            b[c] = b[p]
            b[p] = tmp
        inv = 1.0 / A[c, c]
        for i in range(c + 1, n):
            f = A[i, c] * inv
            if f != 0.0:
                for j in range(c + 1, n):
                    A[i, j] -= f * A[c, j]
                b[i] -= f * b[c]
    for i in range(n - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, n):
            s -= A[i, j] * b[j]
        b[i] = s / A[i, i]
    return True


@njit(cache=True)
def _scaled_norm(r, row_scale):
    m = 0.0
    for i in range(r.shape[0]):
        v = abs(r[i] * row_scale[i])
        if v > m:
            m = v
    return m


@njit(cache=True)
def _merit(r, row_scale):
    s = 0.0
    for i in range(r.shape[0]):
        v = r[i] * row_scale[i]
        s += v * v
    return 0.5 * s


@njit(cache=True)
def newton_equilibrium(u0, Kc, fc, btype, jidx, ridx, sidx, films, ring_mass, klin, g, omega,
                       arc, rmode, ring_fix, row_scale, col_scale, tol, maxit, eps_cap):
    """Damped Newton on the condensed static equilibrium.

    Returns (u, status, iterations, scaled residual inf-norm). The step is solved on the
    row/column scaled system; a backtracking (Armijo) line search on the scaled merit
    0.5 |D r|^2 keeps every film eccentricity below `eps_cap`.
    """
    n = u0.shape[0]
    u = u0.copy()
    r = np.zeros(n)
    J = np.zeros((n, n))
    rt = np.empty(n)
    Jt = np.empty((n, n))
    A = np.empty((n, n))
    d = np.zeros(n)
    ut = np.empty(n)
    work = np.empty((4, 7))
    f0 = np.inf
    res = np.inf
    it = 0
    step = 0.0
    halvings = 0
    first = True
    while True:
        for i in range(n):
            ut[i] = u[i] + step * d[i]
        worst, wb, wf = max_eccentricity(ut, btype, jidx, ridx, sidx, films)
        ok = worst < eps_cap
        if ok:
            ok = equilibrium_residual(ut, Kc, fc, btype, jidx, ridx, sidx, films, ring_mass, klin,
                                      g, omega, arc, rmode, ring_fix, rt, Jt, work)
        if first:
            if not ok:
                return u, ST_NONFINITE, 0, np.inf
            accept = True
        else:
            accept = False
            if ok:
                ft = _merit(rt, row_scale)
                accept = ft <= (1.0 - 1e-4 * step) * f0 or ft == 0.0
        if not accept:
            halvings += 1
            if halvings > 60:
                return u, ST_LINESEARCH, it, res
            step *= 0.5
            continue
        first = False
        for i in range(n):
            u[i] = ut[i]
            r[i] = rt[i]
            for j in range(n):
                J[i, j] = Jt[i, j]
        f0 = _merit(r, row_scale)
        res = _scaled_norm(r, row_scale)
        if res <= tol:
            return u, ST_OK, it, res
        if it >= maxit:
            return u, ST_MAXIT, it, res
        it += 1
        for i in range(n):
            d[i] = -r[i] * row_scale[i]
            for j in range(n):
                A[i, j] = row_scale[i] * J[i, j] * col_scale[j]
                if not math.isfinite(A[i, j]):
                    return u, ST_NONFINITE, it, res
        if not _solve_dense(A, d):
            return u, ST_SINGULAR, it, res
        for i in range(n):
            d[i] *= col_scale[i]
        step = 1.0
        halvings = 0


@njit(cache=True)
def initial_guess(fc, master_share, btype, jidx, ridx, sidx, films, ring_mass, klin, g, omega,
                  ratio_guess, rmode, ring_fix):
    """Starting point from the pinned-support bearing loads and the Ocvirk law per film.

    The load each bearing must carry is -fc at its master node (shared by `master_share`
    bearings at that node): exact for a statically determinate rotor. Each film is then
    placed at the Ocvirk eccentricity of its load, its line of centres turned from the load by
    the short-bearing attitude angle; a semi-floating ring sits at its prescribed position
    `ring_fix[b]`. Returns (u, status, bearing, film); status `ST_NO_CAPACITY` when a film
    must carry load with zero surface-speed sum.
    """
    n = 0
    for b in range(btype.shape[0]):
        n = max(n, jidx[b] + 2)
        if ridx[b] >= 0:
            n = max(n, ridx[b] + 2)
        if sidx[b] >= 0:
            n = max(n, sidx[b] + 1)
    n = max(n, fc.shape[0])
    u = np.zeros(n)
    for b in range(btype.shape[0]):
        bt = btype[b]
        jx = jidx[b]
        wx = -fc[jx] / master_share[b]
        wy = -fc[jx + 1] / master_share[b]
        if bt == B_LINEAR:
            det = klin[b, 0, 0] * klin[b, 1, 1] - klin[b, 0, 1] * klin[b, 1, 0]
            if det != 0.0:
                u[jx] += -(klin[b, 1, 1] * wx - klin[b, 0, 1] * wy) / det
                u[jx + 1] += -(-klin[b, 1, 0] * wx + klin[b, 0, 0] * wy) / det
            continue
        if bt == B_PLAIN:
            ok, px, py = _place_film(wx, wy, omega, films[b, 0])
            if not ok:
                return u, ST_NO_CAPACITY, b, 0
            u[jx] += px
            u[jx + 1] += py
            continue
        if bt == B_FRB_SEMI:  # pinned ring at its prescribed place; inner film: plain bearing
            ok, pix, piy = _place_film(wx, wy, omega, films[b, 0])
            if not ok:
                return u, ST_NO_CAPACITY, b, 0
            u[ridx[b]] = ring_fix[b, 0]
            u[ridx[b] + 1] = ring_fix[b, 1]
            u[jx] += ring_fix[b, 0] + pix
            u[jx + 1] += ring_fix[b, 1] + piy
            continue
        # floating ring: inner film carries (wx, wy), outer film that plus the ring weight
        ox = wx - ring_mass[b] * g[0]
        oy = wy - ring_mass[b] * g[1]
        ratio = 0.0
        if bt == B_FRB_FULL:
            ratio = ratio_guess[b]
            # one correction of the Petroff ratio with the 1/k factors of the films
            for _ in range(2):
                ok, pix, piy = _place_film(wx, wy, omega * (1.0 + ratio), films[b, 0])
                ok2, pox, poy = _place_film(ox, oy, omega * ratio, films[b, 1])
                if not (ok and ok2):
                    break
                ki = math.sqrt(max(1.0 - (pix * pix + piy * piy) / films[b, 0, 2] ** 2, 1e-12))
                ko = math.sqrt(max(1.0 - (pox * pox + poy * poy) / films[b, 1, 2] ** 2, 1e-12))
                ri = films[b, 0, 0]
                ro = films[b, 1, 0]
                if rmode == RADIUS_SURFACE:
                    ri = ri + films[b, 0, 2]
                gi = films[b, 0, 3] * ri ** 3 * films[b, 0, 1] / (films[b, 0, 2] * ki)
                go = films[b, 1, 3] * ro ** 3 * films[b, 1, 1] / (films[b, 1, 2] * ko)
                ratio = gi / (gi + go)
            u[sidx[b]] = ratio
        ok, pix, piy = _place_film(wx, wy, omega * (1.0 + ratio), films[b, 0])
        if not ok:
            return u, ST_NO_CAPACITY, b, 0
        ok, pox, poy = _place_film(ox, oy, omega * ratio, films[b, 1])
        if not ok:
            return u, ST_NO_CAPACITY, b, 1
        u[ridx[b]] = pox
        u[ridx[b] + 1] = poy
        u[jx] += pox + pix
        u[jx + 1] += poy + piy
    return u, ST_OK, -1, -1


@njit(cache=True)
def _place_film(wx, wy, wsum, film):
    """Relative position whose static Ocvirk force on the inner body is (wx, wy)."""
    load = math.sqrt(wx * wx + wy * wy)
    if load == 0.0:
        return True, 0.0, 0.0
    R, L, C, mu = film[0], film[1], film[2], film[3]
    scale = mu * abs(wsum) * R * L ** 3 / (4.0 * C * C)
    if not scale > 0.0:
        return False, 0.0, 0.0
    eps = min(ocvirk_eccentricity(load / scale), 0.995)
    k = math.sqrt(1.0 - eps * eps)
    phi = math.atan2(math.pi * k, 4.0 * eps)
    beta = math.atan2(wy, wx)  # direction of the required film force
    if wsum > 0.0:
        phi0 = beta - math.pi + phi
    else:
        phi0 = beta - math.pi - phi
    e = eps * C
    return True, e * math.cos(phi0), e * math.sin(phi0)


@njit(cache=True)
def film_states(u, btype, jidx, ridx, sidx, films, omega, arc, rmode, out):
    """Per bearing and film: (x, y, fx, fy, torque_inner, torque_outer, omega_i, omega_o).

    ``out`` has shape (nb, 2, 8); the outer film of a single-film bearing is NaN.
    """
    for b in range(out.shape[0]):
        for f in range(out.shape[1]):
            for j in range(out.shape[2]):
                out[b, f, j] = np.nan
    for b in range(btype.shape[0]):
        bt = btype[b]
        if bt == B_LINEAR:
            continue
        xj, yj, xr, yr, ratio = _unpack(u, b, bt, jidx, ridx, sidx)
        nf = 1 if bt == B_PLAIN else 2
        for f in range(nf):
            wi, wo = _film_speeds(bt, omega, ratio, f)
            if bt == B_PLAIN:
                x, y = xj, yj
            elif f == 0:
                x, y = xj - xr, yj - yr
            else:
                x, y = xr, yr
            fx, fy, ti, to = film_forces(x, y, 0.0, 0.0, wi, wo, films[b, f, 0], films[b, f, 1],
                                         films[b, f, 2], films[b, f, 3], arc, rmode)
            out[b, f, 0] = x
            out[b, f, 1] = y
            out[b, f, 2] = fx
            out[b, f, 3] = fy
            out[b, f, 4] = ti
            out[b, f, 5] = to
            out[b, f, 6] = wi
            out[b, f, 7] = wo


@njit(cache=True)
def film_coefficients(u, btype, jidx, ridx, sidx, films, omega, arc, rmode, K, Cd):
    """Linearised K = -dF/dq, C = -dF/dqdot of every film at u (ring speed frozen).

    K, Cd have shape (nb, 2, 2, 2): [bearing, film (0 inner, 1 outer), i, j]; zero where a
    bearing has no such film.
    """
    work = np.empty((4, 7))
    for b in range(K.shape[0]):
        for f in range(2):
            for i in range(2):
                for j in range(2):
                    K[b, f, i, j] = 0.0
                    Cd[b, f, i, j] = 0.0
    ok_all = True
    for b in range(btype.shape[0]):
        bt = btype[b]
        if bt == B_LINEAR:
            continue
        xj, yj, xr, yr, ratio = _unpack(u, b, bt, jidx, ridx, sidx)
        nf = 1 if bt == B_PLAIN else 2
        for f in range(nf):
            wi, wo = _film_speeds(bt, omega, ratio, f)
            if bt == B_PLAIN:
                x, y = xj, yj
            elif f == 0:
                x, y = xj - xr, yj - yr
            else:
                x, y = xr, yr
            if bt == B_FRB_SEMI and f == 1:
                ok = squeeze_film_coefficients(x, y, films[b, f, 0], films[b, f, 1],
                                               films[b, f, 2], films[b, f, 3], K[b, f], Cd[b, f])
                if not ok:
                    ok_all = False
                continue
            ok = film_jacobian(x, y, 0.0, 0.0, wi, wo, films[b, f, 0], films[b, f, 1],
                               films[b, f, 2], films[b, f, 3], arc, rmode, work)
            if not ok:
                ok_all = False
            for i in range(2):
                for j in range(2):
                    K[b, f, i, j] = -work[i, 1 + j]
                    Cd[b, f, i, j] = -work[i, 3 + j]
    return ok_all


@njit(cache=True)
def squeeze_film_coefficients(x, y, radius, length, clearance, viscosity, K, Cd):
    """Linearised coefficients of a non-rotating short film (squeeze-film damper) at rest.

    At rest with both surfaces still (w = 0, v = 0) the film generates no pressure wherever
    it sits, so K = 0. Its force is homogeneous of degree one in the velocity, and the
    half-Sommerfeld arc turns with the direction of the velocity, so at an eccentric position
    dF/dv depends on that direction; the linear coefficient used is its mean over all
    directions, the mean over all arc positions of the pi-film damping, which is half the
    uncavitated (2 pi) film's: in the frame of the line of centres

        C_rr = (mu R L^3 / (2 C^3)) pi (1 + 2 eps^2) / (1 - eps^2)^(5/2),
        C_tt = (mu R L^3 / (2 C^3)) pi / (1 - eps^2)^(3/2),   C_rt = 0.

    For a centred ring (eps = 0) the pi-film force is exactly -c v, c = pi mu R L^3 / (2 C^3),
    for every velocity (docs/film_model.md section 4.1). Fills K, Cd (2x2); returns False
    (NaN) when eps >= 1.
    """
    e, c0, s0, eps, k = _frame(x, y, clearance)
    for i in range(2):
        for j in range(2):
            K[i, j] = 0.0
            Cd[i, j] = 0.0
    if not eps < 1.0:
        for i in range(2):
            for j in range(2):
                K[i, j] = np.nan
                Cd[i, j] = np.nan
        return False
    k3 = viscosity * radius * length ** 3 / (2.0 * clearance ** 3)
    crr = k3 * math.pi * (1.0 + 2.0 * eps * eps) / (k ** 5)
    ctt = k3 * math.pi / (k ** 3)
    Cd[0, 0] = crr * c0 * c0 + ctt * s0 * s0
    Cd[0, 1] = (crr - ctt) * c0 * s0
    Cd[1, 0] = Cd[0, 1]
    Cd[1, 1] = crr * s0 * s0 + ctt * c0 * c0
    return True


@njit(cache=True)
def equilibrium_sweep_kernel(omegas, u_start, Kc, fc, master_share, btype, jidx, ridx, sidx, films,
                             ring_mass, klin_s, g, arc, rmode, ratio_guess, ring_fix, col_len, tol,
                             maxit, eps_cap, U, status, iters, resid, fail_bf, states, K, Cd):
    """Equilibrium and film coefficients at many speeds, continuing from speed to speed.

    ``klin_s`` (ns, nb, 2, 2) holds the linear-bearing stiffness at each speed. Outputs per
    speed i: U[i] unknowns, status[i], iters[i], resid[i], fail_bf[i] = (bearing, film) that
    had no load capacity (status `ST_NO_CAPACITY`), states[i] (see `film_states`), K[i], Cd[i]
    (see `film_coefficients`). Attempt 1 starts from the previous converged speed (or
    `u_start`), attempt 2 from the fresh initial guess; failed speeds do not seed the next one.
    """
    ns = omegas.shape[0]
    n = U.shape[1]
    row_scale = np.empty(n)
    col_scale = np.empty(n)
    have_prev = u_start.shape[0] == n
    prev = np.zeros(n)
    if have_prev:
        for j in range(n):
            prev[j] = u_start[j]
    for i in range(ns):
        om = omegas[i]
        _scales(om, fc, btype, jidx, ridx, sidx, films, ring_mass, g, col_len, row_scale,
                col_scale)
        status[i] = ST_NO_CAPACITY
        iters[i] = 0
        resid[i] = np.inf
        fail_bf[i, 0] = -1
        fail_bf[i, 1] = -1
        for j in range(n):
            U[i, j] = np.nan
        total_it = 0
        for attempt in range(2):
            if attempt == 0:
                if not have_prev:
                    continue
                start = prev
            else:
                start, st0, bb, ff = initial_guess(fc, master_share, btype, jidx, ridx, sidx,
                                                   films, ring_mass, klin_s[i], g, om,
                                                   ratio_guess, rmode, ring_fix)
                if st0 != ST_OK:
                    status[i] = st0
                    fail_bf[i, 0] = bb
                    fail_bf[i, 1] = ff
                    break
            u, st, it, res = newton_equilibrium(start, Kc, fc, btype, jidx, ridx, sidx, films,
                                                ring_mass, klin_s[i], g, om, arc, rmode,
                                                ring_fix, row_scale, col_scale, tol, maxit,
                                                eps_cap)
            total_it += it
            status[i] = st
            iters[i] = total_it
            resid[i] = res
            for j in range(n):
                U[i, j] = u[j]
            if st == ST_OK:
                break
        if status[i] == ST_OK:
            for j in range(n):
                prev[j] = U[i, j]
            have_prev = True
        film_states(U[i], btype, jidx, ridx, sidx, films, om, arc, rmode, states[i])
        film_coefficients(U[i], btype, jidx, ridx, sidx, films, om, arc, rmode, K[i], Cd[i])


@njit(cache=True)
def _scales(omega, fc, btype, jidx, ridx, sidx, films, ring_mass, g, col_len, row_scale,
            col_scale):
    """Row scales (1/N for force rows, 1/(N m) for torque rows) and column scales."""
    fref = 0.0
    for i in range(fc.shape[0]):
        fref = max(fref, abs(fc[i]))
    gm = math.sqrt(g[0] * g[0] + g[1] * g[1])
    for b in range(btype.shape[0]):
        fref = max(fref, ring_mass[b] * gm)
    if fref == 0.0:
        fref = 1.0
    n = row_scale.shape[0]
    for i in range(n):
        row_scale[i] = 1.0 / fref
        col_scale[i] = col_len[i]
    for b in range(btype.shape[0]):
        if btype[b] == B_FRB_SEMI:  # position-constraint rows [m]
            row_scale[ridx[b]] = 1.0 / films[b, 1, 2]
            row_scale[ridx[b] + 1] = 1.0 / films[b, 1, 2]
        if sidx[b] >= 0:
            R, L, C, mu = films[b, 0, 0], films[b, 0, 1], films[b, 0, 2], films[b, 0, 3]
            tref = mu * R ** 3 * L * abs(omega) / C * TWO_PI
            row_scale[sidx[b]] = 1.0 / tref if tref > 0.0 else 1.0
