"""ROS34PW2 (Rang & Angermann 2005): the Rosenbrock W-method of turbodyn's integrator.

Shares the linear algebra (LU of W, stage solves), the error norm, the segment search and the
chunk protocol with Rodas4P in `rosenbrock.py`; `rosenbrock.Integration(method="ros34pw2")`
calls `integrate_chunk_w` from here.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, types

from .rosenbrock import (
    CONTINUE, EVENT, EVENT_T, FINISHED, JAC_T, MAX_STEPS, N_ACCEPTED, N_JAC, N_LU, N_REJECTED,
    N_RHS, RHS_T, STEP_TOO_SMALL, _all_finite, _error_norm, _find_seg, w_factor, w_solve)

# ==============================================================================================
# ROS34PW2 (Rang & Angermann 2005): a 4-stage, order-3 (embedded order 2) stiffly accurate,
# L-stable Rosenbrock *W*-method: its order holds for any matrix in place of the Jacobian, so the
# Jacobian and the LU of W may be kept over several steps (step-size freezing below).
# Coefficients in the standard form (alpha_ij, gamma_ij, b, b_hat), transformed below to the
# u-variables of Hairer & Wanner IV.7 (a = A Gamma^-1, C = diag(1/gamma) - Gamma^-1,
# m = b Gamma^-1, e = (b - b_hat) Gamma^-1).
# ==============================================================================================
def _ros34pw2_tableau():
    g = 0.435866521508459
    A = np.zeros((4, 4))
    A[1, 0] = 0.87173304301691801
    A[2, 0] = 0.84457060015369423
    A[2, 1] = -0.11299064236484185
    A[3, 2] = 1.0
    G = np.diag([g] * 4)
    G[1, 0] = -0.87173304301691801
    G[2, 0] = -0.90338057013044082
    G[2, 1] = 0.054180672388095326
    G[3, 0] = 0.24212380706095346
    G[3, 1] = -1.2232505839045147
    G[3, 2] = 0.54526025533510214
    b = np.array([0.24212380706095346, -1.2232505839045147, 1.5452602553351020, g])
    bh = np.array([0.37810903145819369, -0.096042292212423178, 0.5, 0.2179332607542295])
    Gi = np.linalg.inv(G)
    a = np.tril(A @ Gi, -1)
    c = np.tril(np.diag(1.0 / np.diag(G)) - Gi, -1)
    return (g, a, c, b @ Gi, (b - bh) @ Gi, A.sum(axis=1), G.sum(axis=1), A, G, b, bh)


(W_GAMMA, W_A, W_C, W_M, W_E, W_ALPHA, W_GI, _WA, _WG, _WB, _WBH) = _ros34pw2_tableau()
W_ORDER = 3  # local error of the embedded estimate ~ h^3


@njit(cache=True)
def _dense_hermite(theta, h, y0, y1, f0, f1, out):
    """Cubic Hermite interpolant on [t, t + h] from the values and slopes at both ends."""
    t2 = theta * theta
    t3 = t2 * theta
    h00 = 2.0 * t3 - 3.0 * t2 + 1.0
    h10 = t3 - 2.0 * t2 + theta
    h01 = -2.0 * t3 + 3.0 * t2
    h11 = t3 - t2
    for i in range(np.uint64(y0.shape[0])):
        out[i] = h00 * y0[i] + h01 * y1[i] + h * (h10 * f0[i] + h11 * f1[i])


# scalars of the transformed tableau (numba treats module floats as compile-time constants)
WA21, WA31, WA32, WA41, WA42, WA43 = W_A[1, 0], W_A[2, 0], W_A[2, 1], W_A[3, 0], W_A[3, 1], W_A[3, 2]
WC21, WC31, WC32, WC41, WC42, WC43 = W_C[1, 0], W_C[2, 0], W_C[2, 1], W_C[3, 0], W_C[3, 1], W_C[3, 2]
WM1, WM2, WM3, WM4 = W_M
WE1, WE2, WE3, WE4 = W_E
WAL2, WAL3, WAL4 = W_ALPHA[1], W_ALPHA[2], W_ALPHA[3]
WG1, WG2, WG3, WG4 = W_GI


@njit(cache=True)
def _w_step(rhs, J, pf, pi, seg, t, y0, h, W, piv, f0, ft, tmp, ys, u1, u2, u3, u4, y1, err,
            stats, n2, scratch, refactor):
    """One ROS34PW2 step; refactor=False reuses the LU of W (same h, same J)."""
    n = np.uint64(y0.shape[0])  # unsigned: vectorised stage loops (see lu_factor)
    fac = 1.0 / (W_GAMMA * h)
    if refactor:
        stats[N_LU] += 1
        if not w_factor(J, fac, n2, W, piv):
            return False
    ih = 1.0 / h
    for i in range(n):
        u1[i] = f0[i] + h * WG1 * ft[i]
    w_solve(J, fac, n2, W, piv, u1, scratch)
    for i in range(n):
        ys[i] = y0[i] + WA21 * u1[i]
    rhs(t + WAL2 * h, ys, pf, pi, seg, tmp)
    for i in range(n):
        u2[i] = tmp[i] + h * WG2 * ft[i] + ih * (WC21 * u1[i])
    w_solve(J, fac, n2, W, piv, u2, scratch)
    for i in range(n):
        ys[i] = y0[i] + WA31 * u1[i] + WA32 * u2[i]
    rhs(t + WAL3 * h, ys, pf, pi, seg, tmp)
    for i in range(n):
        u3[i] = tmp[i] + h * WG3 * ft[i] + ih * (WC31 * u1[i] + WC32 * u2[i])
    w_solve(J, fac, n2, W, piv, u3, scratch)
    for i in range(n):
        ys[i] = y0[i] + WA41 * u1[i] + WA42 * u2[i] + WA43 * u3[i]
    rhs(t + WAL4 * h, ys, pf, pi, seg, tmp)
    for i in range(n):
        u4[i] = tmp[i] + h * WG4 * ft[i] + ih * (WC41 * u1[i] + WC42 * u2[i] + WC43 * u3[i])
    w_solve(J, fac, n2, W, piv, u4, scratch)
    stats[N_RHS] += 3
    for i in range(n):
        y1[i] = y0[i] + WM1 * u1[i] + WM2 * u2[i] + WM3 * u3[i] + WM4 * u4[i]
        err[i] = WE1 * u1[i] + WE2 * u2[i] + WE3 * u3[i] + WE4 * u4[i]
    return True


@njit(cache=True)
def _w_controller(err, err_prev, rejected_before):
    safety, facmin, facmax = 0.9, 0.2, 6.0
    if err <= 1.0:
        e = max(err, 1e-10)
        ep = max(err_prev, 1e-4)
        fac = safety * e ** (-0.7 / W_ORDER) * ep ** (0.4 / W_ORDER)
        fac = min(facmax, max(facmin, fac))
        if rejected_before:
            fac = min(fac, 1.0)
        return fac
    if not math.isfinite(err):
        return facmin
    return max(facmin, safety * err ** (-1.0 / W_ORDER))


CHUNK_W_SIG = types.Tuple((types.int64, types.float64, types.float64, types.float64, types.int64,
                           types.int64))(
    RHS_T, JAC_T, EVENT_T, types.float64[::1], types.int64[::1],
    types.float64[::1], types.float64, types.float64, types.float64,
    types.float64, types.float64, types.float64[::1],
    types.float64, types.float64[::1], types.float64, types.float64, types.int64,
    types.float64, types.float64, types.int64,
    types.float64[:, ::1], types.float64[::1], types.int64[::1],
    types.boolean, types.boolean, types.float64[::1],
    types.int64, types.boolean,
    types.float64[:, ::1], types.float64[::1], types.float64[:, ::1], types.int64[::1],
    types.float64[::1], types.float64[::1])


@njit(CHUNK_W_SIG, cache=True)
def integrate_chunk_w(rhs, jac, event, pf, pi, y, t, h, err_prev, t_chunk_end, t_final, tstops,
                      rtol, atol, h_min, h_max, max_steps, sample_t0, sample_dt, next_k,
                      out_y, out_t, stats, use_event, autonomous, event_t, n2, jac_dt,
                      J, f0, W, piv, wstate, reuse):
    """`integrate_chunk` with ROS34PW2 and Jacobian/LU reuse (step-size freezing).

    Carried across chunks: J (the Jacobian, with df/dt in row n when jac_dt), f0 = f(t, y), the
    LU W/piv, and wstate = [h_lu, jac_age, have_f0, have_lu, have_jac]. reuse = [max_age,
    keep_lo, keep_hi]: J (with df/dt) is kept for max_age accepted steps (re-evaluated at once
    after a rejection with an older J, and at knots); after an accepted step whose proposed
    step factor lies in [keep_lo, keep_hi] the step size stays, and with it the LU of W;
    otherwise the step changes and W is refactorised with the kept J.
    """
    n = y.shape[0]
    scratch = np.empty(n - n2)
    ft = np.empty(n)
    tmp = np.empty(n)
    ys = np.empty(n)
    u1 = np.empty(n)
    u2 = np.empty(n)
    u3 = np.empty(n)
    u4 = np.empty(n)
    y1 = np.empty(n)
    ev = np.empty(n)
    f1 = np.empty(n)
    yd = np.empty(n)
    cap = out_y.shape[0]
    n_out = 0
    steps = 0
    max_age = reuse[0]
    keep_lo = reuse[1]
    keep_hi = reuse[2]
    h_lu = wstate[0]
    age = wstate[1]
    have_f0 = wstate[2] > 0.0
    have_lu = wstate[3] > 0.0
    have_j = wstate[4] > 0.0
    g0 = 0.0
    if use_event:
        g0 = event(t, y, pf, pi, _find_seg(tstops, t))
        if g0 > 0.0:
            event_t[0] = t
            return EVENT, t, h, err_prev, n_out, next_k
    while True:
        code = -1
        if t >= t_final:
            code = FINISHED
        elif t >= t_chunk_end:
            code = CONTINUE
        elif steps >= max_steps:
            code = MAX_STEPS
        elif n_out + int(h / sample_dt) + 2 > cap and n_out > 0:
            code = CONTINUE
        if code >= 0:
            wstate[0] = h_lu
            wstate[1] = age
            wstate[2] = 1.0 if have_f0 else 0.0
            wstate[3] = 1.0 if have_lu else 0.0
            wstate[4] = 1.0 if have_j else 0.0
            return code, t, h, err_prev, n_out, next_k
        seg = _find_seg(tstops, t)
        t_stop = min(tstops[seg + 1], t_final)
        if t_stop <= t:
            t_stop = t_final
        if not have_f0:
            rhs(t, y, pf, pi, seg, f0)
            stats[N_RHS] += 1
            have_f0 = True
        h = min(h, h_max)
        hit = False
        if t + h >= t_stop:
            h = t_stop - t
            hit = True
        elif t + 1.5 * h > t_stop:
            h = 0.5 * (t_stop - t)
        fresh = False
        if not have_j or age >= max_age:
            jac(t, y, pf, pi, seg, J)
            stats[N_JAC] += 1
            age = 0
            fresh = True
            have_j = True
        rejected = False
        h_proposed = h
        while True:
            if h < h_min:
                return STEP_TOO_SMALL, t, h, err_prev, n_out, next_k
            if autonomous:
                for i in range(n):
                    ft[i] = 0.0
            elif jac_dt:
                for i in range(n):
                    ft[i] = J[n, i]
            else:
                dt = max(1e-3 * h, 1e-12 * max(abs(t), 1.0))
                rhs(t + dt, y, pf, pi, seg, ft)
                rhs(t - dt, y, pf, pi, seg, tmp)
                stats[N_RHS] += 2
                for i in range(n):
                    ft[i] = (ft[i] - tmp[i]) / (2.0 * dt)
            refactor = not (have_lu and h == h_lu and not fresh)
            ok = _w_step(rhs, J, pf, pi, seg, t, y, h, W, piv, f0, ft, tmp, ys, u1, u2, u3, u4,
                         y1, ev, stats, n2, scratch, refactor)
            have_lu = ok
            h_lu = h
            fresh = False
            if ok and _all_finite(y1):
                err = _error_norm(ev, y, y1, rtol, atol)
            else:
                err = np.inf
            fac = _w_controller(err, err_prev, rejected)
            if err <= 1.0:
                break
            stats[N_REJECTED] += 1
            rejected = True
            h = h * fac
            hit = False
            if t + h >= t_stop:
                h = t_stop - t
                hit = True
            if age > 0:  # a stale Jacobian: re-evaluate at the current state
                jac(t, y, pf, pi, seg, J)
                stats[N_JAC] += 1
                age = 0
            fresh = True
        steps += 1
        stats[N_ACCEPTED] += 1
        age += 1
        t1 = t_stop if hit else t + h
        rhs(t1, y1, pf, pi, seg, f1)  # the piece of the step (one-sided at a knot)
        stats[N_RHS] += 1
        hs = t1 - t
        t_end_step = t1
        status = CONTINUE
        if use_event:
            g1 = event(t1, y1, pf, pi, seg)
            if g1 > 0.0 and g0 <= 0.0:
                lo, hi = 0.0, 1.0
                for _ in range(60):
                    mid = 0.5 * (lo + hi)
                    _dense_hermite(mid, hs, y, y1, f0, f1, yd)
                    if event(t + mid * hs, yd, pf, pi, seg) > 0.0:
                        hi = mid
                    else:
                        lo = mid
                    if (hi - lo) * hs < 1e-14 * max(1.0, abs(t)):
                        break
                t_end_step = t + hi * hs
                status = EVENT
                event_t[0] = t_end_step
            g0 = g1
        while n_out < cap:
            ts = sample_t0 + next_k * sample_dt
            if ts > t_end_step * (1.0 + 1e-15) + 1e-300 or ts > t_final * (1.0 + 1e-15):
                break
            theta = (ts - t) / hs
            if theta < 0.0:
                theta = 0.0
            _dense_hermite(theta, hs, y, y1, f0, f1, yd)
            for i in range(n):
                out_y[n_out, i] = yd[i]
            out_t[n_out] = ts
            n_out += 1
            next_k += 1
        if status == EVENT:
            _dense_hermite((t_end_step - t) / hs, hs, y, y1, f0, f1, yd)
            for i in range(n):
                y[i] = yd[i]
            have_f0 = False
            have_lu = False
            have_j = False
            wstate[2] = 0.0
            wstate[3] = 0.0
            wstate[4] = 0.0
            return EVENT, t_end_step, h, err_prev, n_out, next_k
        for i in range(n):
            y[i] = y1[i]
            f0[i] = f1[i]
        # a knot: the next piece has another Omega' (f is one-sided there)
        if hit:
            have_f0 = False
            have_lu = False
            have_j = False
        t = t1
        err_prev = max(err, 1e-4)
        if not (not rejected and not hit and keep_lo <= fac <= keep_hi):
            h = h * fac  # otherwise keep h, and with it the LU
            if hit and not rejected:
                h = max(h, h_proposed)
