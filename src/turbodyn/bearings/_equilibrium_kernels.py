"""Compiled damped Newton of the condensed static equilibrium (rotor + rings + ring speeds).

Film physics comes from `_film_kernels` (`film_jacobian`, `film_forces`,
`squeeze_film_coefficients`, the Ocvirk law); the bearing kind codes are those of
`film_table.BearingKind`. The Python side (unknown layout, condensation, results) is
`turbodyn.bearings.equilibrium`; docs/film_model.md section 3 has the method.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ._film_kernels import (RADIUS_SURFACE, TWO_PI, film_forces, film_jacobian,
                            ocvirk_eccentricity, squeeze_film_coefficients)
from .film_table import BearingKind

# bearing type codes (ints for compiled code; the one enum is film_table.BearingKind)
B_LINEAR = int(BearingKind.LINEAR)
B_PLAIN = int(BearingKind.PLAIN)
B_FRB_FULL = int(BearingKind.FRB_FULL)
B_FRB_SEMI = int(BearingKind.FRB_SEMI)

# solver status codes
ST_OK = 0
ST_MAXIT = 1
ST_LINESEARCH = 2
ST_SINGULAR = 3
ST_NO_CAPACITY = 4
ST_NONFINITE = 5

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
