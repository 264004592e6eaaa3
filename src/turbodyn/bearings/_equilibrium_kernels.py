"""Compiled damped Newton of the condensed static equilibrium (rotor + rings + ring speeds).

Every film loop (residual and Jacobian, film states, coefficients, eccentricity guard) runs
over the rows of the film table (`film_table.FilmTable.ints`, parameter blocks in
`FilmTable.params`) and evaluates a film through the one film-model dispatch of
`_film_kernels` (`film_model_forces`, `film_model_jacobian`, `film_model_squeeze_coefficients`);
the starting guess uses the Ocvirk law per bearing. Bearing kind codes: `film_table.BearingKind`. The Python side (unknown layout, condensation, results) is
`turbodyn.bearings.equilibrium`; docs/film_model.md section 3 has the method.

This module is kept whole on purpose: one compiled solver (residual and Jacobian over the film table, the
condensation onto the ring and rotor unknowns, the damped Newton step and the sweep loop that
continues it from speed to speed) whose parts share the packed layout and only make sense
together.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..numerics.lu import solve_dense

from ._film_kernels import (RADIUS_SURFACE, TWO_PI, film_model_clearance, film_model_forces,
                            film_model_jacobian, film_model_squeeze_coefficients,
                            ocvirk_eccentricity)
from .film_table import (FI_BEARING, FI_INNER, FI_MODEL, FI_OUTER, FI_PAR, FI_SLOT,
                         FI_SPEED_INNER, FI_SPEED_OUTER, BearingKind, Body, Speed)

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
# ring] + [ring speed ratio Omega_r / Omega of every full-floating ring]. Per bearing b, the row
# bx[b] (columns BX_*): its kind, the index in u of its journal x, of its ring x (-1: none),
# of its ring speed ratio (-1: none). The films are the rows of the film table
# (film_table.FilmTable.ints, `ftab`, columns FI_*) with their parameter blocks in `fpar`;
# the film loops below read which bodies a film couples and which speeds it sees from there.
# films[b, f, :] = (R, L, C, mu) of film f (0 inner, 1 outer) serves the bearing-level
# starting guess and scales (Ocvirk placement, Petroff torque).
# Residual rows: master rows  Kc u_m - fc - (bearing forces on the journal)           [N]
#                ring rows    -(F_outer(ring) - F_inner(journal - ring) + m_r g)       [N]
#                torque rows  net film torque on the ring                            [N m]
# Rotor DOFs other than the bearing journals are condensed out beforehand (equilibrium.py).

BX_KIND, BX_JOURNAL, BX_RING, BX_SPIN = range(4)
BX_N = 4
_BODY_JOURNAL = int(Body.JOURNAL)
_BODY_RING = int(Body.RING)
_SPEED_ROTOR = int(Speed.ROTOR)
_SPEED_RING = int(Speed.RING)
_SPEED_ZERO = int(Speed.ZERO)


@njit(cache=True)
def _body_row(kind, b, bx):
    """Index in u of the x of a film's body (-1: the housing, fixed at 0)."""
    if kind == _BODY_JOURNAL:
        return bx[b, BX_JOURNAL]
    if kind == _BODY_RING:
        return bx[b, BX_RING]
    return -1


@njit(cache=True)
def _speed(src, b, u, bx, omega):
    """Surface speed of a film surface: the rotor's, its ring's (ratio x omega), or zero."""
    if src == _SPEED_ROTOR:
        return omega
    if src == _SPEED_RING:
        return u[bx[b, BX_SPIN]] * omega
    return 0.0


@njit(cache=True)
def _film_at(u, m, bx, ftab, omega):
    """Film m of the table at u: (bearing, row of the inner body, row of the outer body (-1:
    housing), x, y of the inner body relative to the outer one, omega_inner, omega_outer)."""
    b = ftab[m, FI_BEARING]
    pin = _body_row(ftab[m, FI_INNER], b, bx)
    pout = _body_row(ftab[m, FI_OUTER], b, bx)
    x = u[pin] if pin >= 0 else 0.0
    y = u[pin + 1] if pin >= 0 else 0.0
    if pout >= 0:
        x = x - u[pout]
        y = y - u[pout + 1]
    wi = _speed(ftab[m, FI_SPEED_INNER], b, u, bx, omega)
    wo = _speed(ftab[m, FI_SPEED_OUTER], b, u, bx, omega)
    return b, pin, pout, x, y, wi, wo


@njit(cache=True)
def max_eccentricity(u, bx, ftab, fpar):
    """Largest film eccentricity ratio at u, and the (bearing, film) where it occurs."""
    worst = 0.0
    wb = -1
    wf = -1
    for m in range(ftab.shape[0]):
        b, pin, pout, x, y, wi, wo = _film_at(u, m, bx, ftab, 1.0)
        e = math.sqrt(x * x + y * y) / film_model_clearance(ftab[m, FI_MODEL], fpar,
                                                           ftab[m, FI_PAR])
        if not e <= worst:
            worst, wb, wf = e, b, ftab[m, FI_SLOT]
    return worst, wb, wf


@njit(cache=True)
def equilibrium_residual(u, Kc, fc, bx, ftab, fpar, ring_mass, klin, g, omega, arc, rmode,
                         ring_fix, r, J, work):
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
    for b in range(bx.shape[0]):
        bt = bx[b, BX_KIND]
        jx = bx[b, BX_JOURNAL]
        if bt == B_LINEAR:
            for i in range(2):
                r[jx + i] += klin[b, i, 0] * u[jx] + klin[b, i, 1] * u[jx + 1]
                J[jx + i, jx] += klin[b, i, 0]
                J[jx + i, jx + 1] += klin[b, i, 1]
            continue
        rx = bx[b, BX_RING]
        if rx >= 0:
            r[rx] -= ring_mass[b] * g[0]
            r[rx + 1] -= ring_mass[b] * g[1]
    # every film of the film table, through the one film-model dispatch
    for m in range(ftab.shape[0]):
        b, pin, pout, x, y, wi, wo = _film_at(u, m, bx, ftab, omega)
        ok = film_model_jacobian(ftab[m, FI_MODEL], fpar, ftab[m, FI_PAR], x, y, 0.0, 0.0, wi,
                                 wo, arc, rmode, work)
        if not ok:
            return False
        sx = bx[b, BX_SPIN]
        # the ring-speed unknown moves the surface(s) that are the ring: d(omega_s)/d(ratio)
        # = omega, column 5 (inner surface) or 6 (outer surface) of the film Jacobian
        ring_in = ftab[m, FI_SPEED_INNER] == _SPEED_RING
        ring_out = ftab[m, FI_SPEED_OUTER] == _SPEED_RING
        for i in range(2):
            if pin >= 0:
                r[pin + i] -= work[i, 0]
            if pout >= 0:
                r[pout + i] += work[i, 0]
            for j in range(2):
                kij = work[i, 1 + j]
                if pin >= 0:
                    J[pin + i, pin + j] -= kij
                if pin >= 0 and pout >= 0:
                    J[pin + i, pout + j] += kij
                    J[pout + i, pin + j] += kij
                if pout >= 0:
                    J[pout + i, pout + j] -= kij
            if sx >= 0:
                dws = 0.0
                if ring_in:
                    dws += work[i, 5] * omega
                if ring_out:
                    dws += work[i, 6] * omega
                if pin >= 0:
                    J[pin + i, sx] -= dws
                if pout >= 0:
                    J[pout + i, sx] += dws
        if sx >= 0:  # torque on the ring: row 2 if it is the film's inner body, 3 if the outer
            for side in range(2):
                kind = ftab[m, FI_INNER] if side == 0 else ftab[m, FI_OUTER]
                if kind != _BODY_RING:
                    continue
                trow = 2 + side
                r[sx] += work[trow, 0]
                for j in range(2):
                    if pin >= 0:
                        J[sx, pin + j] += work[trow, 1 + j]
                    if pout >= 0:
                        J[sx, pout + j] -= work[trow, 1 + j]
                dwt = 0.0
                if ring_in:
                    dwt += work[trow, 5] * omega
                if ring_out:
                    dwt += work[trow, 6] * omega
                J[sx, sx] += dwt
    for b in range(bx.shape[0]):
        if bx[b, BX_KIND] != B_FRB_SEMI:
            continue
        rx = bx[b, BX_RING]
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
def newton_equilibrium(u0, Kc, fc, bx, ftab, fpar, ring_mass, klin, g, omega, arc, rmode,
                       ring_fix, row_scale, col_scale, tol, maxit, eps_cap):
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
    piv = np.empty(n, dtype=np.int64)  # pivots of the shared dense LU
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
        worst, wb, wf = max_eccentricity(ut, bx, ftab, fpar)
        ok = worst < eps_cap
        if ok:
            ok = equilibrium_residual(ut, Kc, fc, bx, ftab, fpar, ring_mass, klin, g, omega, arc,
                                      rmode, ring_fix, rt, Jt, work)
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
        if not solve_dense(A, d, piv, 1e-15):  # the shared LU (turbodyn.numerics.lu)
            return u, ST_SINGULAR, it, res
        for i in range(n):
            d[i] *= col_scale[i]
        step = 1.0
        halvings = 0


@njit(cache=True)
def initial_guess(fc, master_share, bx, films, ring_mass, klin, g, omega,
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
    for b in range(bx.shape[0]):
        n = max(n, bx[b, BX_JOURNAL] + 2)
        if bx[b, BX_RING] >= 0:
            n = max(n, bx[b, BX_RING] + 2)
        if bx[b, BX_SPIN] >= 0:
            n = max(n, bx[b, BX_SPIN] + 1)
    n = max(n, fc.shape[0])
    u = np.zeros(n)
    for b in range(bx.shape[0]):
        bt = bx[b, BX_KIND]
        jx = bx[b, BX_JOURNAL]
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
            u[bx[b, BX_RING]] = ring_fix[b, 0]
            u[bx[b, BX_RING] + 1] = ring_fix[b, 1]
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
            u[bx[b, BX_SPIN]] = ratio
        ok, pix, piy = _place_film(wx, wy, omega * (1.0 + ratio), films[b, 0])
        if not ok:
            return u, ST_NO_CAPACITY, b, 0
        ok, pox, poy = _place_film(ox, oy, omega * ratio, films[b, 1])
        if not ok:
            return u, ST_NO_CAPACITY, b, 1
        u[bx[b, BX_RING]] = pox
        u[bx[b, BX_RING] + 1] = poy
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
def film_states(u, bx, ftab, fpar, omega, arc, rmode, out):
    """Per bearing and film: (x, y, fx, fy, torque_inner, torque_outer, omega_i, omega_o).

    ``out`` has shape (nb, 2, 8); the outer film of a single-film bearing is NaN.
    """
    for b in range(out.shape[0]):
        for f in range(out.shape[1]):
            for j in range(out.shape[2]):
                out[b, f, j] = np.nan
    for m in range(ftab.shape[0]):
        b, pin, pout, x, y, wi, wo = _film_at(u, m, bx, ftab, omega)
        f = ftab[m, FI_SLOT]
        fx, fy, ti, to = film_model_forces(ftab[m, FI_MODEL], fpar, ftab[m, FI_PAR], x, y, 0.0,
                                           0.0, wi, wo, arc, rmode)
        out[b, f, 0] = x
        out[b, f, 1] = y
        out[b, f, 2] = fx
        out[b, f, 3] = fy
        out[b, f, 4] = ti
        out[b, f, 5] = to
        out[b, f, 6] = wi
        out[b, f, 7] = wo


@njit(cache=True)
def film_coefficients(u, bx, ftab, fpar, omega, arc, rmode, K, Cd):
    """Linearised K = -dF/dq, C = -dF/dqdot of every film at u (ring speed frozen).

    K, Cd have shape (nb, 2, 2, 2): [bearing, film (0 inner, 1 outer), i, j]; zero where a
    bearing has no such film. A film whose surfaces are both held still (both speed sources
    zero: the outer film of a semi-floating ring) is linearised about rest as the
    direction-averaged squeeze-film damper (`film_model_squeeze_coefficients`).
    """
    work = np.empty((4, 7))
    for b in range(K.shape[0]):
        for f in range(2):
            for i in range(2):
                for j in range(2):
                    K[b, f, i, j] = 0.0
                    Cd[b, f, i, j] = 0.0
    ok_all = True
    for m in range(ftab.shape[0]):
        b, pin, pout, x, y, wi, wo = _film_at(u, m, bx, ftab, omega)
        f = ftab[m, FI_SLOT]
        model = ftab[m, FI_MODEL]
        o = ftab[m, FI_PAR]
        if ftab[m, FI_SPEED_INNER] == _SPEED_ZERO and ftab[m, FI_SPEED_OUTER] == _SPEED_ZERO:
            ok = film_model_squeeze_coefficients(model, fpar, o, x, y, K[b, f], Cd[b, f])
            if not ok:
                ok_all = False
            continue
        ok = film_model_jacobian(model, fpar, o, x, y, 0.0, 0.0, wi, wo, arc, rmode, work)
        if not ok:
            ok_all = False
        for i in range(2):
            for j in range(2):
                K[b, f, i, j] = -work[i, 1 + j]
                Cd[b, f, i, j] = -work[i, 3 + j]
    return ok_all


@njit(cache=True)
def equilibrium_sweep_kernel(omegas, u_start, Kc, fc, master_share, bx, ftab, fpar, films,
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
        _scales(om, fc, bx, films, ring_mass, g, col_len, row_scale,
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
                start, st0, bb, ff = initial_guess(fc, master_share, bx,
                                                   films, ring_mass, klin_s[i], g, om,
                                                   ratio_guess, rmode, ring_fix)
                if st0 != ST_OK:
                    status[i] = st0
                    fail_bf[i, 0] = bb
                    fail_bf[i, 1] = ff
                    break
            u, st, it, res = newton_equilibrium(start, Kc, fc, bx, ftab, fpar,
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
        film_states(U[i], bx, ftab, fpar, om, arc, rmode, states[i])
        film_coefficients(U[i], bx, ftab, fpar, om, arc, rmode, K[i], Cd[i])


@njit(cache=True)
def _scales(omega, fc, bx, films, ring_mass, g, col_len, row_scale,
            col_scale):
    """Row scales (1/N for force rows, 1/(N m) for torque rows) and column scales."""
    fref = 0.0
    for i in range(fc.shape[0]):
        fref = max(fref, abs(fc[i]))
    gm = math.sqrt(g[0] * g[0] + g[1] * g[1])
    for b in range(bx.shape[0]):
        fref = max(fref, ring_mass[b] * gm)
    if fref == 0.0:
        fref = 1.0
    n = row_scale.shape[0]
    for i in range(n):
        row_scale[i] = 1.0 / fref
        col_scale[i] = col_len[i]
    for b in range(bx.shape[0]):
        if bx[b, BX_KIND] == B_FRB_SEMI:  # position-constraint rows [m]
            row_scale[bx[b, BX_RING]] = 1.0 / films[b, 1, 2]
            row_scale[bx[b, BX_RING] + 1] = 1.0 / films[b, 1, 2]
        if bx[b, BX_SPIN] >= 0:
            R, L, C, mu = films[b, 0, 0], films[b, 0, 1], films[b, 0, 2], films[b, 0, 3]
            tref = mu * R ** 3 * L * abs(omega) / C * TWO_PI
            row_scale[bx[b, BX_SPIN]] = 1.0 / tref if tref > 0.0 else 1.0
