"""Compiled evaluation of the Reynolds film tables' bicubic Hermite patches (docs/film_model.md
section 7.8): the table's direction coordinate (`_fold`, `_sigma`, `_direction`), the patch
that holds a state (`_cell`) and its outputs with their derivatives (`_cell_output`,
`_table_outputs`) or values only (`_table_values3`: the 16 Hermite weights
formed once for the three outputs a film needs), the supply-ratio variable of a fed film
(`_table_patch_s`) and its supply force (`_supply_force`). The table layout (`TB_*`) is
`_reynolds_layout`'s; the film forces and Jacobians that read these are `_reynolds_kernels`'.
The numpy twin of the whole evaluation is `reynolds_table.table_forces_reference` (through
1-D splines; `test_compiled_patches_match_the_numpy_twin` compares the patches themselves).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ._reynolds_layout import (S_COMPLEMENT_MIN, TB_DATA, TB_DU, TB_EMIN, TB_HALF, TB_KAPPA,
                               TB_NOUT, TB_NS, TB_NTH, TB_NU, TB_NVAL, TB_U0)

TWO_PI = 2.0 * math.pi


@njit(cache=True)
def _patch_output(par, c00, c01, c10, c11, du, dth, h, dh):
    """One output of a bicubic Hermite patch: value, d/ds, d/dt, d2/(ds dt) in cell units.
    c_ab: data offset of corner (i + a, j + b); h, dh: the 8 basis values and slopes
    (hs0, hs1, gs0, gs1, ht0, ht1, gt0, gt1) and their derivatives."""
    v = 0.0
    vs = 0.0
    vt = 0.0
    vst = 0.0
    for a in range(2):
        ha, ga, dha, dga = h[a], h[2 + a], dh[a], dh[2 + a]
        for b in range(2):
            hb, gb, dhb, dgb = h[4 + b], h[6 + b], dh[4 + b], dh[6 + b]
            if a == 0:
                c = c00 if b == 0 else c01
            else:
                c = c10 if b == 0 else c11
            f = par[c]
            fu = par[c + 1] * du
            ft = par[c + 2] * dth
            fut = par[c + 3] * du * dth
            v += f * ha * hb + fu * ga * hb + ft * ha * gb + fut * ga * gb
            vs += f * dha * hb + fu * dga * hb + ft * dha * gb + fut * dga * gb
            vt += f * ha * dhb + fu * ga * dhb + ft * ha * dgb + fut * ga * dgb
            vst += f * dha * dhb + fu * dga * dhb + ft * dha * dgb + fut * dga * dgb
    return v, vs, vt, vst


@njit(cache=True)
def _fold(par, tb, th, c, s):
    """theta (from atan2, in [-pi, pi]) as the table's nodes cover it: in [0, 2 pi) for a
    periodic table; for a half table (TB_HALF) in [-pi/2, pi/2], a drive with a backward
    Couette part (cos theta < 0) by its mirror image theta' = -pi - theta, where
    Psi(theta) = -conj(Psi(theta')) and J(theta) = J(theta'). (c, s): cos and sin of theta
    (the parts of the unit vector it is the argument of; no trigonometric call). Returns
    (theta, mirrored, cos, sin) of the direction the table is read at."""
    if par[tb + TB_HALF] != 1.0:
        if th < 0.0:
            th += TWO_PI
        return th, False, c, s
    if c >= 0.0:
        return th, False, c, s
    th = -math.pi - th
    if th < -math.pi:
        th += TWO_PI
    return th, True, -c, s


@njit(cache=True)
def _sigma(par, tb, e, th, c, s):
    """The table's direction coordinate sigma at (eps, theta) and d sigma / d theta,
    d sigma / d eps (numpy twin: reynolds.jfo_sigma): theta itself where the table has
    no stretch (TB_KAPPA = 0), else sigma = theta + atan2((lam - 1) s c, c^2 + lam s^2) / 2,
    (theta + psi) / 2 with tan psi = lam tan theta, lam = kappa max(eps, emin);
    (c, s) = (cos theta, sin theta), which the caller has from the unit vectors."""
    kappa = par[tb + TB_KAPPA]
    if kappa == 0.0:
        return th, 1.0, 0.0
    emin = par[tb + TB_EMIN]
    lam = kappa * max(e, emin)
    dlam = kappa if e > emin else 0.0
    den = c * c + lam * lam * s * s
    sig = th + 0.5 * math.atan2((lam - 1.0) * s * c, c * c + lam * s * s)
    return sig, 0.5 * (1.0 + lam / den), 0.5 * s * c / den * dlam


@njit(cache=True)
def _direction(par, tb, e, cz, sz):
    """The table's direction coordinate of the drive direction theta = arg(cz + i sz)
    ((cz, sz): the unit vector ue conj(ud)), with d sigma / d theta, d sigma / d eps and
    whether the drive is read as its mirror image: theta folded by `_fold` and stretched by
    `_sigma`. A half table reads sigma = (theta + psi) / 2 = arg((c + i s)(c + i lam s)) / 2
    directly (one atan2; (c, s) the folded direction)."""
    if par[tb + TB_HALF] != 1.0:
        th, mirrored, c, s = _fold(par, tb, math.atan2(sz, cz), cz, sz)
        sg, sg_t, sg_e = _sigma(par, tb, e, th, c, s)
        return sg, sg_t, sg_e, mirrored
    mirrored = not (cz >= 0.0)
    c = -cz if mirrored else cz
    s = sz
    kappa = par[tb + TB_KAPPA]
    if kappa == 0.0:
        return math.atan2(s, c), 1.0, 0.0, mirrored
    emin = par[tb + TB_EMIN]
    lam = kappa * max(e, emin)
    dlam = kappa if e > emin else 0.0
    den = c * c + lam * lam * s * s
    sg = 0.5 * math.atan2((1.0 + lam) * s * c, c * c - lam * s * s)
    return sg, 0.5 * (1.0 + lam / den), 0.5 * s * c / den * dlam, mirrored


@njit(cache=True)
def _table_patch(par, tb, u, th, q):
    """Output q (0: Re g, 1: Im g, 2: k J, 3: k J_fill) of the table at (u, theta): (g, g_u, g_theta,
    g_u_theta). Below the first node (eps > EPS_MAX) the patch continues linearly in u."""
    return _table_patch_at(par, tb, tb + TB_DATA, u, th, q)


@njit(cache=True)
def _fed_offsets(par, tb):
    """A fed film's table: offsets of its s nodes, its Phi_q rows and its first slab."""
    nu = int(par[tb + TB_NU])
    ns = int(par[tb + TB_NS])
    s_off = tb + TB_DATA
    q_off = s_off + ns
    return s_off, q_off, q_off + 4 * nu


@njit(cache=True)
def _table_patch_s(par, tb, u, th, sr, q):
    """Output q of a table at (u, theta, s): (g, g_u, g_theta, g_u_theta, g_s); a table
    without a supply variable (TB_NS = 1) ignores s. In s: cubic Hermite between the two
    neighbouring s nodes with the stored d/ds slabs (local three-point slopes,
    `reynolds_table._s_slopes`)."""
    ns = int(par[tb + TB_NS])
    if ns <= 1:
        v, vu, vt, vut = _table_patch(par, tb, u, th, q)
        return v, vu, vt, vut, 0.0
    nu = int(par[tb + TB_NU])
    nth = int(par[tb + TB_NTH])
    slab = nu * nth * TB_NOUT * TB_NVAL
    s_off, q_off, d0 = _fed_offsets(par, tb)
    k = 0
    while k < ns - 2 and sr > par[s_off + k + 1]:
        k += 1
    h = par[s_off + k + 1] - par[s_off + k]
    t = (sr - par[s_off + k]) / h
    if t < 0.0:
        t = 0.0
    elif t > 1.0:
        t = 1.0
    h0 = (2.0 * t - 3.0) * t * t + 1.0
    h1 = (3.0 - 2.0 * t) * t * t
    g0 = ((t - 2.0) * t + 1.0) * t * h
    g1 = (t - 1.0) * t * t * h
    dh0 = 6.0 * t * (t - 1.0) / h
    dh1 = -dh0
    dg0 = (3.0 * t - 4.0) * t + 1.0
    dg1 = (3.0 * t - 2.0) * t
    a = _table_patch_at(par, tb, d0 + k * slab, u, th, q)
    b = _table_patch_at(par, tb, d0 + (k + 1) * slab, u, th, q)
    da = _table_patch_at(par, tb, d0 + (ns + k) * slab, u, th, q)
    db = _table_patch_at(par, tb, d0 + (ns + k + 1) * slab, u, th, q)
    out = np.empty(4)
    for i in range(4):
        out[i] = h0 * a[i] + h1 * b[i] + g0 * da[i] + g1 * db[i]
    vs = dh0 * a[0] + dh1 * b[0] + dg0 * da[0] + dg1 * db[0]
    return out[0], out[1], out[2], out[3], vs


@njit(cache=True)
def _u_cell(par, tb, u):
    """The interval of the table's u nodes that holds u: (its index i, the local coordinate in
    it, the extrapolation below the first node (u - u0 there, else 0), the node spacing)."""
    nu = int(par[tb + TB_NU])
    u0 = par[tb + TB_U0]
    du = par[tb + TB_DU]
    extra = 0.0
    if u < u0:
        extra = u - u0
        u = u0
    su = (u - u0) / du
    i = int(su)
    if i > nu - 2:
        i = nu - 2
    return i, su - i, extra, du


@njit(cache=True)
def _supply_force(par, tb, u):
    """Phi_q (re, im) of a fed film's table at u and d/du (cubic Hermite on the u nodes,
    linear below the first)."""
    s_off, q_off, d0 = _fed_offsets(par, tb)
    i, t, extra, du = _u_cell(par, tb, u)
    h0 = (2.0 * t - 3.0) * t * t + 1.0
    h1 = (3.0 - 2.0 * t) * t * t
    g0 = ((t - 2.0) * t + 1.0) * t * du
    g1 = (t - 1.0) * t * t * du
    dh0 = 6.0 * t * (t - 1.0) / du
    dg0 = (3.0 * t - 4.0) * t + 1.0
    dg1 = (3.0 * t - 2.0) * t
    a = q_off + 4 * i
    b = a + 4
    qr = h0 * par[a] + h1 * par[b] + g0 * par[a + 2] + g1 * par[b + 2]
    qi = h0 * par[a + 1] + h1 * par[b + 1] + g0 * par[a + 3] + g1 * par[b + 3]
    qru = dh0 * (par[a] - par[b]) + dg0 * par[a + 2] + dg1 * par[b + 2]
    qiu = dh0 * (par[a + 1] - par[b + 1]) + dg0 * par[a + 3] + dg1 * par[b + 3]
    return qr + qru * extra, qi + qiu * extra, qru, qiu


@njit(cache=True)
def _cell(par, tb, u, th):
    """The patch of the (u, theta) table that holds (u, theta): its corner indices (i, j, j1),
    the cubic Hermite basis (value: h, slope: g) and its derivatives in s and t, the
    extrapolation below the first node (`extra`, in u) and the node spacings."""
    nth = int(par[tb + TB_NTH])
    half = par[tb + TB_HALF] == 1.0
    dth = math.pi / (nth - 1) if half else TWO_PI / nth
    i, s, extra, du = _u_cell(par, tb, u)
    if half:  # nodes -pi/2 .. pi/2, not periodic
        tt = (th + 0.5 * math.pi) / dth
        fj = min(max(math.floor(tt), 0.0), nth - 2.0)
        t = tt - fj
        j = int(fj)
        j1 = j + 1
    else:
        tt = th / dth
        fj = math.floor(tt)
        t = tt - fj
        j = int(fj) % nth
        if j < 0:
            j += nth
        j1 = (j + 1) % nth
    # cubic Hermite basis (value: h, slope: g) and its derivatives, in s and in t
    h = ((2.0 * s - 3.0) * s * s + 1.0, (3.0 - 2.0 * s) * s * s, ((s - 2.0) * s + 1.0) * s,
         (s - 1.0) * s * s, (2.0 * t - 3.0) * t * t + 1.0, (3.0 - 2.0 * t) * t * t,
         ((t - 2.0) * t + 1.0) * t, (t - 1.0) * t * t)
    dh = (6.0 * s * (s - 1.0), -6.0 * s * (s - 1.0), (3.0 * s - 4.0) * s + 1.0,
          (3.0 * s - 2.0) * s, 6.0 * t * (t - 1.0), -6.0 * t * (t - 1.0),
          (3.0 * t - 4.0) * t + 1.0, (3.0 * t - 2.0) * t)
    return i, j, j1, nth, h, dh, extra, du, dth


@njit(cache=True)
def _cell_output(par, data, i, j, j1, nth, h, dh, extra, du, dth, q):
    """Output q of the data block at `data` on the patch located by `_cell`: (g, g_u,
    g_theta, g_u_theta)."""
    c00 = data + ((i * nth + j) * TB_NOUT + q) * TB_NVAL
    c01 = data + ((i * nth + j1) * TB_NOUT + q) * TB_NVAL
    c10 = data + (((i + 1) * nth + j) * TB_NOUT + q) * TB_NVAL
    c11 = data + (((i + 1) * nth + j1) * TB_NOUT + q) * TB_NVAL
    v, vs, vt, vst = _patch_output(par, c00, c01, c10, c11, du, dth, h, dh)
    vs /= du
    vt /= dth
    vst /= du * dth
    return v + vs * extra, vs, vt + vst * extra, vst


@njit(cache=True)
def _table_patch_at(par, tb, data, u, th, q):
    """`_table_patch` of the (u, theta) data block at `data`."""
    i, j, j1, nth, h, dh, extra, du, dth = _cell(par, tb, u, th)
    return _cell_output(par, data, i, j, j1, nth, h, dh, extra, du, dth, q)


@njit(cache=True)
def _table_values3(par, tb, u, th, sr, qj):
    """The values of outputs 0, 1 and qj (qj < 0: 0) of a table at (u, theta, s), as
    `_table_outputs` gives them, without derivatives."""
    if int(par[tb + TB_NS]) > 1:
        a, b, c = _table_outputs(par, tb, u, th, sr, qj)
        return a[0], b[0], c[0]
    i, j, j1, nth, h, dh, extra, du, dth = _cell(par, tb, u, th)
    data = tb + TB_DATA
    if extra != 0.0:   # below the first node: the value continued linearly in u
        v0 = _cell_output(par, data, i, j, j1, nth, h, dh, extra, du, dth, 0)[0]
        v1 = _cell_output(par, data, i, j, j1, nth, h, dh, extra, du, dth, 1)[0]
        v2 = (_cell_output(par, data, i, j, j1, nth, h, dh, extra, du, dth, qj)[0]
              if qj >= 0 else 0.0)
        return v0, v1, v2
    # inside the table: the 16 Hermite weights once, for the three outputs
    v0 = v1 = v2 = 0.0
    q2 = qj if qj >= 0 else 0
    for a in range(2):
        ha, ga = h[a], h[2 + a] * du
        row = i + a
        for b in range(2):
            hb, gb = h[4 + b], h[6 + b] * dth
            col = j if b == 0 else j1
            w0, w1, w2, w3 = ha * hb, ga * hb, ha * gb, ga * gb
            c = data + (row * nth + col) * TB_NOUT * TB_NVAL
            v0 += w0 * par[c] + w1 * par[c + 1] + w2 * par[c + 2] + w3 * par[c + 3]
            c1 = c + TB_NVAL
            v1 += w0 * par[c1] + w1 * par[c1 + 1] + w2 * par[c1 + 2] + w3 * par[c1 + 3]
            c2 = c + q2 * TB_NVAL
            v2 += w0 * par[c2] + w1 * par[c2 + 1] + w2 * par[c2 + 2] + w3 * par[c2 + 3]
    return v0, v1, (v2 if qj >= 0 else 0.0)


@njit(cache=True)
def _drive_part(v, sr):
    """The drive part H (value, d/du, d/dtheta, d2/(du dtheta), d/ds) of a fed table's
    output 0 or 1 from the interpolated G = (1 - s) H (`reynolds_table._node_data`: H grows
    like 1 / (1 - s) below the kink s* where the supply first keeps the film full, G stays
    bounded): H = G / (1 - s), dH/ds = (dG/ds + H) / (1 - s)."""
    w = 1.0 - sr
    if w < S_COMPLEMENT_MIN:   # at s = 1 (no drive): the limit, H = -dG/ds
        return -v[4], 0.0, 0.0, 0.0, 0.0
    g = v[0] / w
    return g, v[1] / w, v[2] / w, v[3] / w, (v[4] + g) / w


@njit(cache=True)
def _table_outputs(par, tb, u, th, sr, qj):
    """Outputs 0, 1 and qj (qj < 0: none, zeros) of a table at (u, theta, s), each as
    `_table_patch_s` returns it; a table without a supply variable locates its patch once
    for the three (the same arithmetic as three `_table_patch_s` calls)."""
    if int(par[tb + TB_NS]) > 1:   # the force outputs stored as (1 - s) H: `_drive_part`
        a = _drive_part(_table_patch_s(par, tb, u, th, sr, 0), sr)
        b = _drive_part(_table_patch_s(par, tb, u, th, sr, 1), sr)
        c = _table_patch_s(par, tb, u, th, sr, qj) if qj >= 0 else (0.0, 0.0, 0.0, 0.0, 0.0)
        return a, b, c
    i, j, j1, nth, h, dh, extra, du, dth = _cell(par, tb, u, th)
    data = tb + TB_DATA
    # the patch's Hermite weights (value, d/ds, d/dt, d2/ds dt) once, for the three outputs
    q2 = qj if qj >= 0 else 0
    a0 = a1 = a2 = a3 = b0 = b1 = b2 = b3 = e0 = e1 = e2 = e3 = 0.0
    for a in range(2):
        ha, ga, dha, dga = h[a], h[2 + a] * du, dh[a], dh[2 + a] * du
        row = i + a
        for b in range(2):
            hb, gb, dhb, dgb = h[4 + b], h[6 + b] * dth, dh[4 + b], dh[6 + b] * dth
            col = j if b == 0 else j1
            c = data + (row * nth + col) * TB_NOUT * TB_NVAL
            w00, w01, w02, w03 = ha * hb, ga * hb, ha * gb, ga * gb
            w10, w11, w12, w13 = dha * hb, dga * hb, dha * gb, dga * gb
            w20, w21, w22, w23 = ha * dhb, ga * dhb, ha * dgb, ga * dgb
            w30, w31, w32, w33 = dha * dhb, dga * dhb, dha * dgb, dga * dgb
            f, fu, ft, fut = par[c], par[c + 1], par[c + 2], par[c + 3]
            a0 += w00 * f + w01 * fu + w02 * ft + w03 * fut
            a1 += w10 * f + w11 * fu + w12 * ft + w13 * fut
            a2 += w20 * f + w21 * fu + w22 * ft + w23 * fut
            a3 += w30 * f + w31 * fu + w32 * ft + w33 * fut
            c += TB_NVAL
            f, fu, ft, fut = par[c], par[c + 1], par[c + 2], par[c + 3]
            b0 += w00 * f + w01 * fu + w02 * ft + w03 * fut
            b1 += w10 * f + w11 * fu + w12 * ft + w13 * fut
            b2 += w20 * f + w21 * fu + w22 * ft + w23 * fut
            b3 += w30 * f + w31 * fu + w32 * ft + w33 * fut
            c += (q2 - 1) * TB_NVAL
            f, fu, ft, fut = par[c], par[c + 1], par[c + 2], par[c + 3]
            e0 += w00 * f + w01 * fu + w02 * ft + w03 * fut
            e1 += w10 * f + w11 * fu + w12 * ft + w13 * fut
            e2 += w20 * f + w21 * fu + w22 * ft + w23 * fut
            e3 += w30 * f + w31 * fu + w32 * ft + w33 * fut
    duth = du * dth
    r0 = (a0 + a1 / du * extra, a1 / du, a2 / dth + a3 / duth * extra, a3 / duth, 0.0)
    r1 = (b0 + b1 / du * extra, b1 / du, b2 / dth + b3 / duth * extra, b3 / duth, 0.0)
    if qj < 0:
        return r0, r1, (0.0, 0.0, 0.0, 0.0, 0.0)
    return r0, r1, (e0 + e1 / du * extra, e1 / du, e2 / dth + e3 / duth * extra, e3 / duth, 0.0)
