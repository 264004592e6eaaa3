"""Numba kernels of the finite-length Reynolds film, evaluated from its interpolation table.

The table (`bearings/reynolds_table.py`, docs/film_model.md section 7.8) reduces a film of the
half-Sommerfeld or Swift-Stieber kind to two variables:
F = (mu R L^3 / (2 C^2)) d Psi(eps, theta), d = w s_d eps_c + 2 i v / C the drive (complex,
eps_c = (x + i y) / C, v = vx + i vy, w = omega_inner + omega_outer), theta = arg(eps_c) - arg(d);
Psi = g / k^M, the pressurised-arc Couette integral J = g_J / k and (mass-conserving tables,
header TB_FILL = 1) the fill-weighted full-arc one J_fill = g_F / k (k = sqrt(1 - eps^2)), g a
bicubic Hermite patch in (u = log(acos eps), theta) whose node values and derivatives are
packed after the film's REYNOLDS header (`film_table.RP_*`, table offsets `TB_*`). Torques as
the short film (`_film_kernels`): Couette mu R_s^3 L (omega_o - omega_i) J' / C, J' = 2 pi / k
over the full circumference (J_fill for a mass-conserving film) or J over the pressurised cells, plus the Poiseuille part
-(x fy - y fx) / 2. The numpy twin is `reynolds_table.table_forces_reference` (through 1-D
splines, not these patches; the patches themselves are `_reynolds_patches`'); the film-model
dispatch of `_film_kernels` calls these.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .film_table import (RP_CENTRIFUGAL, RP_N, RP_SUPPLY, RP_TABLE, SP_CLEARANCE, SP_LENGTH,
                         SP_RADIUS, SP_VISCOSITY)
from ._reynolds_layout import TB_FILL, TB_HALF, TB_M, TB_NS, TB_SINC
from ._reynolds_patches import _direction, _supply_force, _table_outputs, _table_values3

# the option codes of _film_kernels (which imports this module; tests check they agree)
COUETTE_FULL = 0
RADIUS_FILM = 0
TWO_PI = 2.0 * math.pi


@njit(cache=True)
def reynolds_table_jacobian(par, o, x, y, vx, vy, omega_inner, omega_outer, couette_arc,
                            torque_radius, out, with_derivatives):
    """Force and torques of a tabulated finite-length film, and (with_derivatives) their
    analytic derivatives: the layout of `film_jacobian` (out (4, 7): values in column 0, then
    d/d(x, y, vx, vy, omega_inner, omega_outer)). Returns False (NaN) when eps >= 1 or the film
    has no table."""
    R = par[o + SP_RADIUS]
    L = par[o + SP_LENGTH]
    C = par[o + SP_CLEARANCE]
    mu = par[o + SP_VISCOSITY]
    ex = x / C
    ey = y / C
    e = math.sqrt(ex * ex + ey * ey)
    if not (e < 1.0 and par[o + RP_TABLE] == 1.0):
        for i in range(4):
            for j in range(7):
                out[i, j] = np.nan
        return False
    tb = o + RP_N
    sinc = par[tb + TB_SINC]
    m = par[tb + TB_M]
    w = omega_inner + omega_outer
    dr = w * sinc * ex - 2.0 * vy / C      # drive d = dr + i di
    di = w * sinc * ey + 2.0 * vx / C
    rd = math.sqrt(dr * dr + di * di)
    if e > 0.0:
        uer = ex / e
        uei = ey / e
    else:
        uer = 1.0
        uei = 0.0
    if rd > 0.0:
        udr = dr / rd
        udi = di / rd
    else:
        udr = 1.0
        udi = 0.0
    cz = uer * udr + uei * udi              # ue conj(ud) = cz + i sz: theta = arg of it
    sz = uei * udr - uer * udi
    sg, sg_t, sg_e, mirrored = _direction(par, tb, e, cz, sz)
    chi = math.acos(e)
    k = math.sqrt((1.0 - e) * (1.0 + e))
    lu = math.log(chi)
    # a fed film: supply ratio s = sigma / (|d| + sigma), sigma = p C^2 / (mu R^2) with the
    # feed pressure p = p_s - k omega_outer^2 >= 0 (k: the turning ring's centrifugal drop)
    fed = par[tb + TB_NS] > 1.0
    sig = 0.0
    dsig_w = 0.0                            # d sigma / d omega_outer
    if fed:
        kc = par[o + RP_CENTRIFUGAL]
        p_feed = par[o + RP_SUPPLY] - kc * omega_outer * omega_outer
        if p_feed > 0.0:
            sig = p_feed * C * C / (mu * R * R)
            dsig_w = -2.0 * kc * omega_outer * C * C / (mu * R * R)
    sr = sig / (rd + sig) if rd + sig > 0.0 else 0.0
    # the Couette integral's output: 2 (pressurised cells), 3 (fill-weighted, mass-conserving
    # tables), none (the full arc of a full film: 2 pi / k in closed form)
    qj = 2 if couette_arc != COUETTE_FULL else (3 if par[tb + TB_FILL] == 1.0 else -1)
    o0, o1, o2 = _table_outputs(par, tb, lu, sg, sr, qj)
    g0, g0u, g0t, g0ut, g0s = o0
    g1, g1u, g1t, g1ut, g1s = o1
    km = k * k * k if (m == 3.0 and par[tb + TB_HALF] == 1.0) else k ** m
    pr = g0 / km
    pim = g1 / km
    # a mirrored drive: Psi = -conj(Psi') (value and d/deps), d/dtheta = +conj(d Psi'/dtheta')
    # (theta' = -pi - theta), J = J', dJ/dtheta = -dJ'/dtheta'
    ms = -1.0 if mirrored else 1.0
    pr *= ms
    jp = 0.0
    g2, g2u, g2t, g2ut, g2s = o2
    if qj >= 0:
        jp = g2 / k
    kf = mu * R * L ** 3 / (2.0 * C * C)
    fx = kf * (dr * pr - di * pim)
    fy = kf * (dr * pim + di * pr)
    qr = qi = qru = qiu = 0.0
    if fed:  # the supply field's force kf sigma (eps_c / eps) Phi_q(eps)
        qr, qi, qru, qiu = _supply_force(par, tb, lu)
        fx += kf * sig * (uer * qr - uei * qi)
        fy += kf * sig * (uer * qi + uei * qr)
    if qj < 0:
        jarc = TWO_PI / k
    else:
        jarc = jp
    r_out = R if torque_radius == RADIUS_FILM else R + C
    dw = omega_outer - omega_inner
    cmu = mu * L / C
    tc = cmu * dw * jarc
    tp = -0.5 * (x * fy - y * fx)
    out[0, 0] = fx
    out[1, 0] = fy
    out[2, 0] = R ** 3 * tc + tp
    out[3, 0] = -(r_out ** 3) * tc + tp
    if not with_derivatives:
        return True
    # d/deps of G k^-p = -k^(-p-1) (G_u / chi - p eps G / k); (1/eps) d/dtheta near eps = 0
    # by the mixed derivative (the table is constant along theta at eps = 0 for the
    # half-Sommerfeld film; with a feed the film itself is discontinuous at the centre)
    # (the table's g_theta is d/dsigma: d/dtheta = sg_t d/dsigma, and d/deps at fixed theta
    # gains sg_e d/dsigma; both are 1 and 0 for a table without stretch)
    pe_r = ms * (-(g0u / chi - m * e * g0 / k) / (km * k) + g0t * sg_e / km)
    pe_i = -(g1u / chi - m * e * g1 / k) / (km * k) + g1t * sg_e / km
    pt_r = g0t * sg_t / km
    pt_i = ms * g1t * sg_t / km
    if e > 1e-8:
        pq_r = pt_r / e
        pq_i = pt_i / e
    else:
        pq_r = -(g0ut / chi - m * e * g0t / k) * sg_t / (km * k)
        pq_i = -ms * (g1ut / chi - m * e * g1t / k) * sg_t / (km * k)
    je = jt = jq = 0.0
    if qj >= 0:
        je = -(g2u / chi - e * g2 / k) / (k * k) + g2t * sg_e / k
        jt = ms * g2t * sg_t / k
        jq = jt / e if e > 1e-8 else -ms * (g2ut / chi - e * g2t / k) * sg_t / (k * k)
    ps_r = ps_i = js = 0.0
    qdr = qdi = qer = qei = 0.0
    if fed:
        ps_r = ms * g0s / km      # (a mirrored drive: Re flips, as the value)
        ps_i = g1s / km
        if qj >= 0:
            js = g2s / k
        qdr = -qru / (chi * k)        # dPhi_q / deps (du/deps = -1 / (chi k))
        qdi = -qiu / (chi * k)
        if e > 1e-8:
            qer = qr / e
            qei = qi / e
        else:                         # Phi_q(0) = 0: Phi_q / eps -> Phi_q'(0)
            qer = qdr
            qei = qdi
    ws = w * sinc / C
    for q in range(6):
        # d eps_c and d d of the state variable q (complex: r + i i)
        if q == 0:
            der, dei, ddr, ddi = 1.0 / C, 0.0, ws, 0.0
        elif q == 1:
            der, dei, ddr, ddi = 0.0, 1.0 / C, 0.0, ws
        elif q == 2:
            der, dei, ddr, ddi = 0.0, 0.0, 0.0, 2.0 / C
        elif q == 3:
            der, dei, ddr, ddi = 0.0, 0.0, -2.0 / C, 0.0
        else:
            der, dei, ddr, ddi = 0.0, 0.0, sinc * ex, sinc * ey
        de = uer * der + uei * dei             # Re(conj(ue) d eps_c)
        dperp = uer * dei - uei * der          # Im(conj(ue) d eps_c) = eps d arg(eps_c)
        dargd = (udr * ddi - udi * ddr) / rd if rd > 0.0 else 0.0
        dsr = 0.0
        dsg = dsig_w if q == 5 else 0.0      # the feed pressure's own omega_outer term
        if fed and rd + sig > 0.0:
            dsr = (rd * dsg - sig * (udr * ddr + udi * ddi)) / ((rd + sig) * (rd + sig))
        dps_r = pe_r * de + pq_r * dperp - pt_r * dargd + ps_r * dsr
        dps_i = pe_i * de + pq_i * dperp - pt_i * dargd + ps_i * dsr
        dfx = kf * (ddr * pr - ddi * pim + dr * dps_r - di * dps_i)
        dfy = kf * (ddr * pim + ddi * pr + dr * dps_i + di * dps_r)
        if fed:  # d(ue Phi_q) = ue (Phi_q' de + i (Phi_q / eps) dperp)
            ar = qdr * de - qei * dperp
            ai = qdi * de + qer * dperp
            dfx += kf * sig * (uer * ar - uei * ai) + kf * dsg * (uer * qr - uei * qi)
            dfy += kf * sig * (uer * ai + uei * ar) + kf * dsg * (uer * qi + uei * qr)
        if qj < 0:
            djarc = TWO_PI * e / (k * k * k) * de
        else:
            djarc = je * de + jq * dperp - jt * dargd + js * dsr
        dtc = cmu * dw * djarc
        if q == 4:
            dtc -= cmu * jarc
        elif q == 5:
            dtc += cmu * jarc
        dxq = 1.0 if q == 0 else 0.0
        dyq = 1.0 if q == 1 else 0.0
        dtp = -0.5 * (dxq * fy + x * dfy - dyq * fx - y * dfx)
        out[0, q + 1] = dfx
        out[1, q + 1] = dfy
        out[2, q + 1] = R ** 3 * dtc + dtp
        out[3, q + 1] = -(r_out ** 3) * dtc + dtp
    return True


@njit(cache=True)
def reynolds_table_forces(par, o, x, y, vx, vy, omega_inner, omega_outer, couette_arc,
                          torque_radius):
    """(fx, fy, torque_inner, torque_outer) of a tabulated finite-length film (NaN when
    eps >= 1 or the film has no table); the values of `reynolds_table_jacobian`, without
    the derivatives and without a work array."""
    R = par[o + SP_RADIUS]
    L = par[o + SP_LENGTH]
    C = par[o + SP_CLEARANCE]
    mu = par[o + SP_VISCOSITY]
    ex = x / C
    ey = y / C
    e = math.sqrt(ex * ex + ey * ey)
    if not (e < 1.0 and par[o + RP_TABLE] == 1.0):
        return np.nan, np.nan, np.nan, np.nan
    tb = o + RP_N
    sinc = par[tb + TB_SINC]
    w = omega_inner + omega_outer
    dr = w * sinc * ex - 2.0 * vy / C
    di = w * sinc * ey + 2.0 * vx / C
    rd = math.sqrt(dr * dr + di * di)
    uer, uei = (ex / e, ey / e) if e > 0.0 else (1.0, 0.0)
    udr, udi = (dr / rd, di / rd) if rd > 0.0 else (1.0, 0.0)
    cz = uer * udr + uei * udi
    sz = uei * udr - uer * udi
    th, _, _, mirrored = _direction(par, tb, e, cz, sz)
    chi = math.acos(e)
    k = math.sqrt((1.0 - e) * (1.0 + e))
    lu = math.log(chi)
    m = par[tb + TB_M]
    km = k * k * k if (m == 3.0 and par[tb + TB_HALF] == 1.0) else k ** m
    fed = par[tb + TB_NS] > 1.0
    sig = 0.0
    if fed:   # the feed pressure p_s - k omega_outer^2, at least 0
        p_feed = par[o + RP_SUPPLY] - par[o + RP_CENTRIFUGAL] * omega_outer * omega_outer
        sig = p_feed * C * C / (mu * R * R) if p_feed > 0.0 else 0.0
    sr = sig / (rd + sig) if rd + sig > 0.0 else 0.0
    qj = 2 if couette_arc != COUETTE_FULL else (3 if par[tb + TB_FILL] == 1.0 else -1)
    v0, v1, v2 = _table_values3(par, tb, lu, th, sr, qj)
    pr = v0 / km
    if mirrored:
        pr = -pr
    pim = v1 / km
    kf = mu * R * L ** 3 / (2.0 * C * C)
    fx = kf * (dr * pr - di * pim)
    fy = kf * (dr * pim + di * pr)
    if fed:
        qr, qi, _, _ = _supply_force(par, tb, lu)
        fx += kf * sig * (uer * qr - uei * qi)
        fy += kf * sig * (uer * qi + uei * qr)
    jarc = TWO_PI / k if qj < 0 else v2 / k
    r_out = R if torque_radius == RADIUS_FILM else R + C
    tc = mu * L * (omega_outer - omega_inner) * jarc / C
    tp = -0.5 * (x * fy - y * fx)
    return fx, fy, R ** 3 * tc + tp, -(r_out ** 3) * tc + tp


@njit(cache=True)
def reynolds_squeeze_coefficients(par, o, x, y, K, Cd):
    """Linearised coefficients of a non-rotating tabulated film at rest (both surfaces still):
    K = 0, and the damping -dF/dv averaged over the directions of v (64 directions; the
    force is homogeneous of degree one in v, its derivative depends on the direction only),
    as `squeeze_film_coefficients` does for the short film in closed form."""
    out = np.empty((4, 7))
    n = 64
    C = par[o + SP_CLEARANCE]
    for i in range(2):
        for j in range(2):
            K[i, j] = 0.0
            Cd[i, j] = 0.0
    for a in range(n):
        ang = TWO_PI * (a + 0.5) / n
        ok = reynolds_table_jacobian(par, o, x, y, C * math.cos(ang), C * math.sin(ang), 0.0,
                                     0.0, COUETTE_FULL, RADIUS_FILM, out, True)
        if not ok:
            for i in range(2):
                for j in range(2):
                    K[i, j] = np.nan
                    Cd[i, j] = np.nan
            return False
        for i in range(2):
            for j in range(2):
                Cd[i, j] -= out[i, 3 + j] / n
    return True
