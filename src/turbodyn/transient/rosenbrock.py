"""Rodas4P: a stiffly accurate Rosenbrock method of order 4(3) with error control and dense output.

One step with the linearly implicit stages (Hairer & Wanner, Solving ODEs II, sec. IV.7, in the
transformed variables u_i of their RODAS code; coefficients of Steinebach's Rodas4P, see below)

    W = I / (gamma h) - J,       J = df/dy at (t0, y0)
    W u_i = f(t0 + c_i h, y0 + sum_j a_ij u_j) + sum_j (C_ij / h) u_j + h d_i f_t
    y1 = y0 + sum a_6j u_j + u_6   (stiffly accurate),   local error estimate: u_6

and a third-order dense output y(t0 + theta h) = (1-theta) y0 + theta (y1 + (1-theta)(k1 + theta k2)).

The pieces follow STYLE.md section 3 (diffrax): the *term* is a triple of compiled functions
(`rhs`, `jac`, `event`) with fixed first-class signatures, working on a flat float array `pf`
and an int array `pi` of parameters; the *solver* is `_rodas4_step` (one step + error + dense
information); the *controller* is `_pi_controller`; *saveat* is a uniform sample grid written
from the dense output; the *event* is a real function whose up-crossing of zero stops the run,
located on the dense output. `integrate_chunk` is the only place where they meet. A rejected
step never touches the accepted state; a NaN/inf error (or a NaN anywhere in a stage) rejects
and shrinks the step.

Breakpoints (`tstops`, e.g. the knots of a piecewise-linear speed profile) are hit exactly and
no step straddles one; the index of the interval that contains the step is passed to the
right-hand side as `seg`, so that the right-hand side evaluates the smooth piece of the step
(one-sided at the knots, also in the finite-difference time derivative).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, types

RHS_SIG = types.void(types.float64, types.float64[::1], types.float64[::1], types.int64[::1],
                     types.int64, types.float64[::1])
JAC_SIG = types.void(types.float64, types.float64[::1], types.float64[::1], types.int64[::1],
                     types.int64, types.float64[:, ::1])
EVENT_SIG = types.float64(types.float64, types.float64[::1], types.float64[::1], types.int64[::1],
                          types.int64)
RHS_T = types.FunctionType(RHS_SIG)
JAC_T = types.FunctionType(JAC_SIG)
EVENT_T = types.FunctionType(EVENT_SIG)

# status codes of integrate_chunk
CONTINUE, FINISHED, EVENT, MAX_STEPS, STEP_TOO_SMALL = 0, 1, 2, 3, 4
STATUS_TEXT = {
    CONTINUE: "chunk done",
    FINISHED: "completed",
    EVENT: "event",
    MAX_STEPS: "the maximum number of steps was reached; increase max_steps",
    STEP_TOO_SMALL: "the step size fell below its minimum (repeated rejections or non-finite values)",
}
# indices of the statistics array
N_ACCEPTED, N_REJECTED, N_RHS, N_JAC, N_LU = 0, 1, 2, 3, 4
STAT_NAMES = ("n_accepted", "n_rejected", "n_rhs", "n_jacobian", "n_lu")

ORDER = 4  # local error of the embedded estimate is O(h^4)

# --- Rodas4P coefficients (Steinebach 1995; Hairer's RODAS with METH=2, transformed form) ---
# Rodas4P instead of the original Rodas4: on stiff forced problems (Prothero-Robinson type,
# like our fast ring-film modes driven at the rotor speed) Rodas4 shows order reduction
# (local error ~ h, measured in tests/test_transient_integrator.py), Rodas4P does not.
GAMMA = 0.25
A21 = 3.0
A31, A32 = 1.831036793486759, 0.4955183967433795
A41, A42, A43 = 2.304376582692669, -0.05249275245743001, -1.176798761832782
A51, A52, A53, A54 = -7.170454962423024, -4.741636671481785, -16.31002631330971, -1.062004044111401
C21 = -12.0
C31, C32 = -8.791795173947035, -2.207865586973518
C41, C42, C43 = 10.81793056857153, 6.780270611428266, 19.53485944642410
C51, C52, C53, C54 = 34.19095006749676, 15.49671153725963, 54.74760875964130, 14.16005392148534
C61, C62, C63, C64, C65 = (34.62605830930532, 15.30084976114473, 56.99955578662667,
                           18.40807009793095, -5.714285714285717)
CC2, CC3, CC4 = 0.75, 0.21, 0.63
D1, D2, D3, D4 = 0.25, -0.5, -0.023504, -0.0362
H21, H22, H23, H24, H25 = (25.09876703708589, 11.62013104361867, 28.49148307714626,
                           -5.664021568594133, 0.0)
H31, H32, H33, H34, H35 = (1.638054557396973, -0.7373619806678748, 8.477918219238990,
                           15.99253148779520, -1.882352941176471)


# --- linear algebra ---------------------------------------------------------------------------
# The LU kernels index with unsigned integers: with signed (int64) indices numba emits the
# negative-index wrap-around on every a[i, j], which keeps LLVM from vectorising the short inner
# loops (22 x 22: 6.1 -> 3.0 us for the factorisation, measured in compiled loops).
_U0 = np.uint64(0)
_U1 = np.uint64(1)


@njit(cache=True)
def lu_factor(a, piv):
    """In-place LU with partial pivoting (Doolittle). Returns False if singular."""
    n = np.uint64(a.shape[0])
    for k in range(n):
        p = k
        m = abs(a[k, k])
        for i in range(k + _U1, n):
            v = abs(a[i, k])
            if v > m:
                m = v
                p = i
        piv[k] = p
        if m == 0.0 or not math.isfinite(m):
            return False
        if p != k:
            for j in range(n):
                tmp = a[k, j]
                a[k, j] = a[p, j]
                a[p, j] = tmp
        inv = 1.0 / a[k, k]
        for i in range(k + _U1, n):
            lik = a[i, k] * inv
            a[i, k] = lik
            if lik != 0.0:
                for j in range(k + _U1, n):
                    a[i, j] -= lik * a[k, j]
    return True


# reassociation only (no nnan/ninf: the isfinite checks must stay): lets LLVM vectorise the
# dot-product reductions of the triangular solves, which are otherwise latency-bound chains
FM = {"reassoc", "contract"}


@njit(cache=True, fastmath=FM)
def lu_solve(a, piv, b):
    """Solve in place with the factors of lu_factor."""
    n = np.uint64(a.shape[0])
    for k in range(n):
        p = np.uint64(piv[k])
        if p != k:
            tmp = b[k]
            b[k] = b[p]
            b[p] = tmp
    for i in range(n):
        s = b[i]
        for j in range(i):
            s -= a[i, j] * b[j]
        b[i] = s
    for ii in range(n):
        i = n - _U1 - ii
        s = b[i]
        for j in range(i + _U1, n):
            s -= a[i, j] * b[j]
        b[i] = s / a[i, i]


@njit(cache=True)
def w_factor(J, c, n2, Wr, piv):
    """Factorise W = c I - J. With n2 > 0 the state is [P (n2) | V (n2) | rest] with
    P' = V exactly (rows of P in J are [0 I 0]); then W is condensed onto [V | rest]:

        Wr = c I - J[r, r] - J[r, P(cols of V)] / c      (r = the rows/cols of V and rest)

    which is (n - n2)^3 instead of n^3 work. Returns False if singular."""
    n = np.uint64(J.shape[1])
    q = np.uint64(n2)
    m = n - q
    ic = 1.0 / c
    for a in range(m):
        i = q + a
        for b in range(m):
            Wr[a, b] = -J[i, q + b]
        for b in range(q):
            Wr[a, b] -= J[i, b] * ic
        Wr[a, a] += c
    return lu_factor(Wr, piv)


@njit(cache=True, fastmath=FM)
def w_solve(J, c, n2, Wr, piv, r, scratch):
    """Solve W x = r in place (r becomes x) with the factors of w_factor."""
    n = np.uint64(J.shape[1])
    q = np.uint64(n2)
    m = n - q
    ic = 1.0 / c
    for a in range(m):
        i = q + a
        s = 0.0
        for p in range(q):
            s += J[i, p] * r[p]
        scratch[a] = r[i] + s * ic
    lu_solve(Wr, piv, scratch)
    for a in range(m):
        r[q + a] = scratch[a]
    for p in range(q):
        r[p] = (r[p] + r[q + p]) * ic


# --- pieces of the loop -----------------------------------------------------------------------
@njit(cache=True)
def _error_norm(err, y0, y1, rtol, atol):
    n = np.uint64(err.shape[0])
    s = 0.0
    for i in range(n):
        sc = atol[i] + rtol * max(abs(y0[i]), abs(y1[i]))
        r = err[i] / sc
        s += r * r
    e = math.sqrt(s / err.shape[0])
    if not math.isfinite(e):
        return np.inf
    return e


@njit(cache=True)
def _pi_controller(err, err_prev, rejected_before):
    """Step-size factor from the error (PI control, Gustafsson/Hairer-Wanner IV.2)."""
    safety, facmin, facmax = 0.9, 0.2, 6.0
    if err <= 1.0:
        e = max(err, 1e-10)
        ep = max(err_prev, 1e-4)
        fac = safety * e ** (-0.7 / ORDER) * ep ** (0.4 / ORDER)
        fac = min(facmax, max(facmin, fac))
        if rejected_before:
            fac = min(fac, 1.0)
        return fac
    if not math.isfinite(err):
        return facmin
    return max(facmin, safety * err ** (-1.0 / ORDER))


@njit(cache=True)
def _dense(theta, y0, y1, k1, k2, out):
    t1 = 1.0 - theta
    for i in range(np.uint64(y0.shape[0])):
        out[i] = t1 * y0[i] + theta * (y1[i] + t1 * (k1[i] + theta * k2[i]))


@njit(cache=True)
def _find_seg(tstops, t):
    """Index s with tstops[s] <= t < tstops[s+1] (right-continuous), clipped to the table."""
    n = tstops.shape[0]
    s = np.searchsorted(tstops, t, side="right") - 1
    if s < 0:
        s = 0
    if s > n - 2:
        s = n - 2
    return s


@njit(cache=True)
def _all_finite(v):
    for i in range(v.shape[0]):
        if not math.isfinite(v[i]):
            return False
    return True


@njit(cache=True)
def _rodas4_step(rhs, jac_mat, pf, pi, seg, t, y0, h, autonomous, W, piv, f0, ft, tmp, ys,
                 u1, u2, u3, u4, u5, u6, y1, stats, n2, scratch):
    """One Rodas4P step from (t, y0) with a given Jacobian. Returns False on breakdown."""
    n = np.uint64(y0.shape[0])  # unsigned: vectorised stage loops (see lu_factor)
    fac = 1.0 / (GAMMA * h)
    stats[N_LU] += 1
    if not w_factor(jac_mat, fac, n2, W, piv):
        return False
    if autonomous:
        for i in range(n):
            ft[i] = 0.0
    elif jac_mat.shape[0] > y0.shape[0]:  # the Jacobian function also gave df/dt (row n)
        for i in range(n):
            ft[i] = jac_mat[n, i]
    else:
        dt = max(1e-3 * h, 1e-12 * max(abs(t), 1.0))
        rhs(t + dt, y0, pf, pi, seg, ft)
        rhs(t - dt, y0, pf, pi, seg, tmp)
        stats[N_RHS] += 2
        for i in range(n):
            ft[i] = (ft[i] - tmp[i]) / (2.0 * dt)
    ih = 1.0 / h
    # stage 1 (f0 = f(t, y0) was evaluated by the caller)
    for i in range(n):
        u1[i] = f0[i] + h * D1 * ft[i]
    w_solve(jac_mat, fac, n2, W, piv, u1, scratch)
    # stage 2
    for i in range(n):
        ys[i] = y0[i] + A21 * u1[i]
    rhs(t + CC2 * h, ys, pf, pi, seg, tmp)
    for i in range(n):
        u2[i] = tmp[i] + h * D2 * ft[i] + ih * (C21 * u1[i])
    w_solve(jac_mat, fac, n2, W, piv, u2, scratch)
    # stage 3
    for i in range(n):
        ys[i] = y0[i] + A31 * u1[i] + A32 * u2[i]
    rhs(t + CC3 * h, ys, pf, pi, seg, tmp)
    for i in range(n):
        u3[i] = tmp[i] + h * D3 * ft[i] + ih * (C31 * u1[i] + C32 * u2[i])
    w_solve(jac_mat, fac, n2, W, piv, u3, scratch)
    # stage 4
    for i in range(n):
        ys[i] = y0[i] + A41 * u1[i] + A42 * u2[i] + A43 * u3[i]
    rhs(t + CC4 * h, ys, pf, pi, seg, tmp)
    for i in range(n):
        u4[i] = tmp[i] + h * D4 * ft[i] + ih * (C41 * u1[i] + C42 * u2[i] + C43 * u3[i])
    w_solve(jac_mat, fac, n2, W, piv, u4, scratch)
    # stage 5
    for i in range(n):
        ys[i] = y0[i] + A51 * u1[i] + A52 * u2[i] + A53 * u3[i] + A54 * u4[i]
    rhs(t + h, ys, pf, pi, seg, tmp)
    for i in range(n):
        u5[i] = tmp[i] + ih * (C51 * u1[i] + C52 * u2[i] + C53 * u3[i] + C54 * u4[i])
    w_solve(jac_mat, fac, n2, W, piv, u5, scratch)
    # stage 6
    for i in range(n):
        ys[i] = ys[i] + u5[i]
    rhs(t + h, ys, pf, pi, seg, tmp)
    for i in range(n):
        u6[i] = tmp[i] + ih * (C61 * u1[i] + C62 * u2[i] + C63 * u3[i] + C64 * u4[i]
                               + C65 * u5[i])
    w_solve(jac_mat, fac, n2, W, piv, u6, scratch)
    for i in range(n):
        y1[i] = ys[i] + u6[i]
    stats[N_RHS] += 5
    return True


CHUNK_SIG = types.Tuple((types.int64, types.float64, types.float64, types.float64, types.int64,
                         types.int64))(
    RHS_T, JAC_T, EVENT_T, types.float64[::1], types.int64[::1],  # rhs, jac, event, pf, pi
    types.float64[::1], types.float64, types.float64, types.float64,  # y, t, h, err_prev
    types.float64, types.float64, types.float64[::1],  # t_chunk_end, t_final, tstops
    types.float64, types.float64[::1], types.float64, types.float64, types.int64,  # rtol, atol, h_min, h_max, max_steps
    types.float64, types.float64, types.int64,  # sample_t0, sample_dt, next_k
    types.float64[:, ::1], types.float64[::1], types.int64[::1],  # out_y, out_t, stats
    types.boolean, types.boolean, types.float64[::1],  # use_event, autonomous, event_t (out)
    types.int64,  # n2: number of position states (P' = V), 0 for a general first-order system
    types.boolean)  # jac_dt: jac also writes df/dt into row n of an (n + 1, n) matrix


@njit(CHUNK_SIG, cache=True)
def integrate_chunk(rhs, jac, event, pf, pi, y, t, h, err_prev, t_chunk_end, t_final, tstops,
                    rtol, atol, h_min, h_max, max_steps, sample_t0, sample_dt, next_k,
                    out_y, out_t, stats, use_event, autonomous, event_t, n2, jac_dt):
    """Integrate from t until t >= t_chunk_end (or t_final, or an event).

    `y` is updated in place to the state at the returned time. Samples at
    sample_t0 + k * sample_dt (k = next_k, next_k + 1, ...) up to the reached time are written
    into out_y/out_t (capacity out_y.shape[0]; the chunk stops early, at a step boundary, when
    full). Returns (status, t, h, err_prev, n_written, next_k). On EVENT, y holds the state at
    the event time event_t[0] (located on the dense output), which is also the returned t.
    """
    n = y.shape[0]
    J = np.empty((n + 1 if jac_dt and not autonomous else n, n))
    W = np.empty((n - n2, n - n2))
    piv = np.empty(n - n2, dtype=np.int64)
    scratch = np.empty(n - n2)
    f0 = np.empty(n)
    ft = np.empty(n)
    tmp = np.empty(n)
    ys = np.empty(n)
    u1 = np.empty(n)
    u2 = np.empty(n)
    u3 = np.empty(n)
    u4 = np.empty(n)
    u5 = np.empty(n)
    u6 = np.empty(n)
    y1 = np.empty(n)
    k1 = np.empty(n)
    k2 = np.empty(n)
    yd = np.empty(n)
    cap = out_y.shape[0]
    n_out = 0
    steps = 0
    g0 = 0.0
    if use_event:
        g0 = event(t, y, pf, pi, _find_seg(tstops, t))
        if g0 > 0.0:  # already beyond the limit (e.g. at the initial state)
            event_t[0] = t
            return EVENT, t, h, err_prev, n_out, next_k
    while True:
        if t >= t_final:
            return FINISHED, t, h, err_prev, n_out, next_k
        if t >= t_chunk_end:
            return CONTINUE, t, h, err_prev, n_out, next_k
        if steps >= max_steps:
            return MAX_STEPS, t, h, err_prev, n_out, next_k
        # capacity: the samples one more step can produce
        if n_out + int(h / sample_dt) + 2 > cap and n_out > 0:
            return CONTINUE, t, h, err_prev, n_out, next_k
        seg = _find_seg(tstops, t)
        t_stop = min(tstops[seg + 1], t_final)
        if t_stop <= t:
            t_stop = t_final
        # the Jacobian and f(t, y) are evaluated once per step; rejections only refactorise
        rhs(t, y, pf, pi, seg, f0)
        jac(t, y, pf, pi, seg, J)
        stats[N_RHS] += 1
        stats[N_JAC] += 1
        rejected = False
        h = min(h, h_max)
        h_proposed = h
        while True:
            hit = False
            if t + h >= t_stop:
                h = t_stop - t
                hit = True
            elif t + 1.5 * h > t_stop:
                h = 0.5 * (t_stop - t)
            if h < h_min:
                return STEP_TOO_SMALL, t, h, err_prev, n_out, next_k
            ok = _rodas4_step(rhs, J, pf, pi, seg, t, y, h, autonomous, W, piv, f0, ft, tmp,
                              ys, u1, u2, u3, u4, u5, u6, y1, stats, n2, scratch)
            if ok and _all_finite(y1):
                err = _error_norm(u6, y, y1, rtol, atol)
            else:
                err = np.inf
            fac = _pi_controller(err, err_prev, rejected)
            if err <= 1.0:
                break
            stats[N_REJECTED] += 1
            rejected = True
            h = h * fac
        steps += 1
        stats[N_ACCEPTED] += 1
        t1 = t_stop if hit else t + h
        # dense-output coefficients
        for i in range(n):
            k1[i] = H21 * u1[i] + H22 * u2[i] + H23 * u3[i] + H24 * u4[i] + H25 * u5[i]
            k2[i] = H31 * u1[i] + H32 * u2[i] + H33 * u3[i] + H34 * u4[i] + H35 * u5[i]
        t_end_step = t1
        status = CONTINUE
        if use_event:
            g1 = event(t1, y1, pf, pi, seg)
            if g1 > 0.0 and g0 <= 0.0:
                # bisection on the dense output for the first up-crossing
                lo, hi = 0.0, 1.0
                for _ in range(60):
                    mid = 0.5 * (lo + hi)
                    _dense(mid, y, y1, k1, k2, yd)
                    if event(t + mid * (t1 - t), yd, pf, pi, seg) > 0.0:
                        hi = mid
                    else:
                        lo = mid
                    if (hi - lo) * (t1 - t) < 1e-14 * max(1.0, abs(t)):
                        break
                t_end_step = t + hi * (t1 - t)
                status = EVENT
                event_t[0] = t_end_step
            g0 = g1
        # samples on (t, t_end_step]
        while n_out < cap:
            ts = sample_t0 + next_k * sample_dt
            if ts > t_end_step * (1.0 + 1e-15) + 1e-300 or ts > t_final * (1.0 + 1e-15):
                break
            theta = (ts - t) / (t1 - t)
            if theta < 0.0:
                theta = 0.0
            _dense(theta, y, y1, k1, k2, yd)
            for i in range(n):
                out_y[n_out, i] = yd[i]
            out_t[n_out] = ts
            n_out += 1
            next_k += 1
        if status == EVENT:
            theta = (t_end_step - t) / (t1 - t)
            _dense(theta, y, y1, k1, k2, yd)
            for i in range(n):
                y[i] = yd[i]
            return EVENT, t_end_step, h, err_prev, n_out, next_k
        for i in range(n):
            y[i] = y1[i]
        t = t1
        err_prev = max(err, 1e-4)
        h = h * fac
        if hit and not rejected:
            h = max(h, h_proposed)  # a step shortened to land on a breakpoint


@njit(EVENT_SIG, cache=True)
def no_event(t, y, pf, pi, seg):
    """An event function that never fires."""
    return -1.0


# --- Python driver ----------------------------------------------------------------------------
class CompiledFunction(types.WrapperAddressProtocol):
    """A compiled function passed to `integrate_chunk` with its machine address resolved once.

    Passing a numba dispatcher as a first-class function costs about 1 ms per call of
    `integrate_chunk` (numba looks up the compile result and its address every time); this
    wrapper implements numba's wrapper-address protocol with the address cached.
    """

    def __init__(self, dispatcher, sig):
        from numba.experimental.function_type import _get_wrapper_address
        self.dispatcher = dispatcher  # keeps the compiled code alive
        self._sig = sig
        self._addr = _get_wrapper_address(dispatcher, sig)

    def __wrapper_address__(self):
        return self._addr

    def signature(self):
        return self._sig


_WRAPPED = {}


def compiled(fn, sig):
    """`fn` as a `CompiledFunction` (cached per function); wrappers pass through."""
    if isinstance(fn, types.WrapperAddressProtocol):
        return fn
    key = (id(fn), str(sig))
    w = _WRAPPED.get(key)
    if w is None or w.dispatcher is not fn:
        w = _WRAPPED[key] = CompiledFunction(fn, sig)
    return w


class Integration:
    """A chunked Rodas4 integration of y' = rhs(t, y) from t0 to t_final.

    Iterate over `blocks()` to receive (t_samples, y_samples) as they are computed (one block
    per chunk of `chunk_s` simulated seconds); afterwards `status`, `message`, `t`, `y`,
    `stats` and `event_time` describe how it ended. Breaking out of the loop (or an exception
    such as KeyboardInterrupt in the consumer) leaves a consistent state: every yielded sample
    belongs to an accepted step.
    """

    def __init__(self, rhs, jac, y0, t0, t_final, *, pf, pi, event=None, tstops=None,
                 rtol=1e-6, atol=1e-9, sample_dt, h0=None, h_min=1e-14, h_max=None,
                 max_steps=10_000_000, chunk_s=None, autonomous=False, n_second_order=0,
                 jac_dt=False, chunk_wall_s=None, method="rodas4p", jac_reuse=(1, 2.0, 1.0)):
        if method not in ("rodas4p", "ros34pw2"):
            raise ValueError(f"method must be 'rodas4p' or 'ros34pw2' (got {method!r})")
        self.method = method
        self.rhs, self.jac = compiled(rhs, RHS_SIG), compiled(jac, JAC_SIG)
        self.event = compiled(event if event is not None else no_event, EVENT_SIG)
        self.use_event = event is not None
        self.pf = np.ascontiguousarray(pf, dtype=np.float64)
        self.pi = np.ascontiguousarray(pi, dtype=np.int64)
        self.y = np.array(y0, dtype=np.float64)
        n = self.y.size
        self.t0 = float(t0)
        self.t = float(t0)
        self.t_final = float(t_final)
        knots = [self.t0] if tstops is None else sorted(float(x) for x in tstops)
        knots = [k for k in knots if k > self.t0 and k < self.t_final]
        self.tstops = np.array([self.t0] + knots + [self.t_final, np.inf])
        self.rtol = float(rtol)
        self.atol = np.broadcast_to(np.asarray(atol, dtype=np.float64), (n,)).copy()
        self.sample_dt = float(sample_dt)
        span = self.t_final - self.t0
        self.chunk_s = float(chunk_s) if chunk_s else max(span / 100.0, 50 * self.sample_dt)
        self.chunk_s = min(self.chunk_s, span) if span > 0 else 1.0
        self.chunk_s_min = self.chunk_s
        self.h_max = float(h_max) if h_max else self.chunk_s
        self.h_max = min(self.h_max, self.chunk_s)
        # chunks grow (doubling) while one takes less than half of chunk_wall_s of wall time,
        # up to chunk_s_max: fewer Python round trips; the step sequence does not depend on it
        self.chunk_wall_s = float(chunk_wall_s) if chunk_wall_s else 0.0
        self.chunk_s_max = max(self.chunk_s, min(0.05, span / 20.0)) if span > 0 else self.chunk_s
        self.h = float(h0) if h0 else min(1e-6 * max(span, 1e-12), self.h_max)
        self.h_min = float(h_min)
        self.max_steps = int(max_steps)
        self.autonomous = bool(autonomous)
        self.n2 = int(n_second_order)
        self.jac_dt = bool(jac_dt)
        if self.n2 < 0 or 2 * self.n2 > n:
            raise ValueError(f"n_second_order must lie in 0..{n // 2} (got {self.n2})")
        self.err_prev = 1.0
        self.next_k = 0
        self.stats = np.zeros(5, dtype=np.int64)
        self.status = "running"
        self.code = CONTINUE
        self.message = ""
        self.event_time = None
        self._event_t = np.zeros(1)
        self._alloc_output()
        if method == "ros34pw2":  # state carried across chunks: J, f0, LU, reuse bookkeeping
            m = n - self.n2
            self._J = np.zeros((n + 1 if self.jac_dt and not self.autonomous else n, n))
            self._f0 = np.zeros(n)
            self._W = np.zeros((m, m))
            self._piv = np.zeros(m, dtype=np.int64)
            self._wstate = np.zeros(5)
            self._reuse = np.array(jac_reuse, dtype=np.float64)

    def _alloc_output(self):
        cap = int(math.ceil(self.chunk_s / self.sample_dt)) * 2 + 8
        n = self.y.size
        self._out_y = np.empty((cap, n))
        self._out_t = np.empty(cap)

    def stats_dict(self) -> dict:
        return {k: int(v) for k, v in zip(STAT_NAMES, self.stats)}

    def blocks(self):
        import time
        while True:
            t_chunk_end = min(self.t + self.chunk_s, self.t_final)
            left = self.max_steps - int(self.stats[N_ACCEPTED])
            w0 = time.perf_counter()
            args = (self.rhs, self.jac, self.event, self.pf, self.pi, self.y, self.t, self.h,
                    self.err_prev, t_chunk_end, self.t_final, self.tstops, self.rtol, self.atol,
                    self.h_min, self.h_max, left, self.t0, self.sample_dt, self.next_k,
                    self._out_y, self._out_t, self.stats, self.use_event, self.autonomous,
                    self._event_t, self.n2, self.jac_dt)
            if self.method == "rodas4p":
                code, t, h, ep, n_out, k = integrate_chunk(*args)
            else:
                from .ros34pw2 import integrate_chunk_w  # the W-method lives beside
                code, t, h, ep, n_out, k = integrate_chunk_w(
                    *args, self._J, self._f0, self._W, self._piv, self._wstate, self._reuse)
            self.t, self.h, self.err_prev, self.next_k, self.code = t, h, ep, k, code
            if code == FINISHED:
                self.status, self.message = "completed", "completed"
            elif code == EVENT:
                self.status, self.message = "event", "event"
                self.event_time = float(self._event_t[0])
            elif code in (MAX_STEPS, STEP_TOO_SMALL):
                self.status = "failed"
                self.message = f"{STATUS_TEXT[code]} (t = {t:.9g} s, h = {h:.3g} s)"
            wall = time.perf_counter() - w0
            if n_out:
                yield self._out_t[:n_out].copy(), self._out_y[:n_out].copy()
            if code != CONTINUE:
                return
            if (self.chunk_wall_s and wall < 0.5 * self.chunk_wall_s
                    and self.chunk_s < self.chunk_s_max):
                self.chunk_s = min(2.0 * self.chunk_s, self.chunk_s_max)
                self._alloc_output()
            elif (self.chunk_wall_s and wall > self.chunk_wall_s
                  and self.chunk_s > self.chunk_s_min):
                # the steps got smaller: shorter chunks again, so that the consumer (signals,
                # progress) is reached about every chunk_wall_s (the output buffer can stay)
                self.chunk_s = max(0.5 * self.chunk_s, self.chunk_s_min)


def solve(rhs, jac, y0, t0, t_final, **kw):
    """Run an `Integration` to its end; returns (t [m], y [m, n], integration)."""
    it = Integration(rhs, jac, y0, t0, t_final, **kw)
    ts, ys = [], []
    for tb, yb in it.blocks():
        ts.append(tb)
        ys.append(yb)
    n = it.y.size
    t = np.concatenate(ts) if ts else np.empty(0)
    y = np.concatenate(ys) if ys else np.empty((0, n))
    return t, y, it
