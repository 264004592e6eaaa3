"""The package's one dense LU: factorisation with partial pivoting and the triangular solves.

Used by the Rosenbrock integrator (`transient.wmatrix`: the condensed W = I/(gamma h) - J) and
meant for every other small dense solve in compiled code (the equilibrium Newton of
`bearings`). Keeps the compiled code free of LAPACK (compile time, no BLAS threads inside
kernels). `tests/test_numerics_lu.py` compares it with numpy (`numpy.linalg.solve`, and the
factors with P A = L U).

Fast-math: `lu_solve` is compiled with `fastmath={"reassoc", "contract"}` (`FM`) only: LLVM may
reorder and fuse the dot-product reductions of the triangular solves (vectorised instead of
latency-bound chains). `nnan`/`ninf` are NOT set, so NaN and inf propagate and the finiteness
checks of the callers still work (docs/runup.md, "A deliberate exception"). `lu_factor` is
plain IEEE.

The kernels index with unsigned integers: with signed (int64) indices numba emits the
negative-index wrap-around on every a[i, j], which keeps LLVM from vectorising the short inner
loops (22 x 22: 6.1 -> 3.0 us for the factorisation, measured in compiled loops).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

#: fast-math flags of the solves: reassociation and contraction only (no nnan/ninf)
FM = {"reassoc", "contract"}

_U1 = np.uint64(1)


@njit(cache=True)
def lu_factor(a, piv):
    """In-place LU of the square matrix `a` with partial pivoting (Doolittle, row swaps).

    On return the strict lower triangle of `a` holds L (unit diagonal), the upper triangle U,
    and piv[k] the row swapped with row k at step k (LAPACK getrf convention, 0-based).
    Returns False if a pivot is exactly zero or not finite (the factors are then incomplete).
    """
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


@njit(cache=True, fastmath=FM)
def lu_solve(a, piv, b):
    """Solve A x = b in place (b becomes x) with the factors of `lu_factor`."""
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
def solve_dense(a, b, piv, rel_pivot_tol):
    """Solve A x = b in place (a is overwritten by its factors, b by x).

    Returns False for a numerically singular matrix: a zero or non-finite entry scale, or a
    pivot not above 1e-300 + rel_pivot_tol * max|A| (1e-15 is the equilibrium Newton's rule).
    """
    n = a.shape[0]
    amax = 0.0
    for i in range(n):
        for j in range(n):
            amax = max(amax, abs(a[i, j]))
    if not (amax > 0.0 and math.isfinite(amax)):
        return False
    if not lu_factor(a, piv):
        return False
    tol = 1e-300 + rel_pivot_tol * amax
    for k in range(n):
        if not abs(a[k, k]) > tol:
            return False
    lu_solve(a, piv, b)
    return True


def lu_factor_reference(a):
    """Readable numpy twin of `lu_factor`: returns (LU, piv) for a copy of `a`."""
    a = np.array(a, dtype=float)
    n = a.shape[0]
    piv = np.zeros(n, dtype=np.int64)
    for k in range(n):
        p = k + int(np.argmax(np.abs(a[k:, k])))
        piv[k] = p
        a[[k, p]] = a[[p, k]]
        a[k + 1:, k] /= a[k, k]
        a[k + 1:, k + 1:] -= np.outer(a[k + 1:, k], a[k, k + 1:])
    return a, piv
