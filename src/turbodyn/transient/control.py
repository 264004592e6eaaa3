"""The *controller* (diffrax's separation of concerns): weighted RMS error norm and the PI step-size factor."""
from __future__ import annotations

import math

import numpy as np
from numba import njit

SAFETY, FAC_MIN, FAC_MAX = 0.9, 0.2, 6.0


@njit(cache=True)
def error_norm(err, y0, y1, rtol, atol):
    """sqrt(mean((err_i / (atol_i + rtol max(|y0_i|, |y1_i|)))^2)); inf if not finite."""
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
def pi_controller(err, err_prev, rejected_before, order):
    """Step-size factor from the error (PI control, Gustafsson/Hairer-Wanner IV.2): exponents
    0.7/order and 0.4/order, safety 0.9, factor 0.2..6, no growth right after a rejection;
    a non-finite error gives the smallest factor. `order`: the local order of the estimate."""
    if err <= 1.0:
        e = max(err, 1e-10)
        ep = max(err_prev, 1e-4)
        fac = SAFETY * e ** (-0.7 / order) * ep ** (0.4 / order)
        fac = min(FAC_MAX, max(FAC_MIN, fac))
        if rejected_before:
            fac = min(fac, 1.0)
        return fac
    if not math.isfinite(err):
        return FAC_MIN
    return max(FAC_MIN, SAFETY * err ** (-1.0 / order))
