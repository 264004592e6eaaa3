"""The banded LU with partial pivoting of the mass-conserving film's semismooth Newton, and its
restart after a change of the switch pattern (compiled; `_reynolds_jfo.jfo_newton_banded`).

The generalised Jacobian J has the column D[:, j] where the switch variable u_j > 0 and E[:, j]
elsewhere (row band storage, half bandwidth bw). Between two Newton steps of one node only the
columns whose cells switched change, and they lie about the cavitation boundaries. Gaussian
elimination step k reads and writes columns k .. k + 2 bw only (with partial pivoting the upper
bandwidth grows to 2 bw at most) and rows k .. k + bw only, so where the first changed column
is j0, the steps k < j0 - 2 bw do exactly what they did before. `band_lu_factor` therefore
keeps checkpoints: at every K-th step k the rows of the active window (k .. k + bw - 1, before
step k) and their extents. A restart at a checkpoint k0 <= j0 - 2 bw restores that window
(none of its rows has an entry at a changed column, in either matrix: the original band of
row i ends at i + bw < k0 + 2 bw, a row that pivoting moved there ends before it too), reads
every row below it from the new J (no earlier step touched them) and eliminates from k0 on:
the same operations in the same order as a factorisation from scratch, so the factor and the
solution are the same bit for bit (`test_restarted_band_lu_is_the_factorisation_from_scratch`).

Its check is the dense solve of the same J and a factorisation from scratch
(numpy; tests/test_reynolds_band_lu.py).
"""
from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def checkpoint_interval(bw):
    """Steps between checkpoints of a factor of half bandwidth bw (2 bw: the copies cost a
    few per cent of a factorisation, and a restart begins at most 2 bw steps early)."""
    return max(2 * bw, 16)


class BandLUWork:
    """The work arrays of `band_lu_factor` and its restarts for n unknowns and half bandwidth
    bw: the factor (W, piv, ext), the checkpoints and the pattern of the current factor
    (`restart_step`)."""

    def __init__(self, n: int, bw: int):
        nck = n // int(checkpoint_interval(bw)) + 1
        self.W = np.empty((n, 3 * bw + 1))
        self.piv = np.empty(n, dtype=np.int64)
        self.ext = np.empty(n, dtype=np.int64)
        self.pat = np.zeros(n, dtype=np.int8)
        self.ck = np.empty((nck, bw, 3 * bw + 1))
        self.ck_ext = np.empty((nck, bw), dtype=np.int64)


@njit(cache=True, nogil=True)
def band_lu_factor(D, E, u, W, piv, ext, k0, ck, ck_ext, K):
    """Factor J (column j: D[:, j] where u_j > 0, else E[:, j]) in place: W[i, k] =
    J[i, i + k - bw], k = 0 .. 3 bw, the multipliers below the diagonal, piv the row swaps,
    ext[i] the last column row i reaches. From scratch with k0 = 0; else from checkpoint k0 (a
    multiple of K, the factor in W, piv, ext, ck of a J that differs from this one in columns
    >= k0 + 2 bw only). Saves a checkpoint at every K-th step (ck[q]: rows qK .. qK + bw - 1
    of W before step qK; ck_ext: their ext). Returns False if singular."""
    n = u.size
    bw = (D.shape[1] - 1) // 2
    w3 = 3 * bw
    start = 0
    if k0 > 0:
        q = k0 // K
        m = min(bw, n - k0)
        for r in range(m):
            i = k0 + r
            for k in range(w3 + 1):
                W[i, k] = ck[q, r, k]
            ext[i] = ck_ext[q, r]
        start = k0 + m
    for i in range(start, n):
        ext[i] = min(i + bw, n - 1)
        for k in range(w3 + 1):
            W[i, k] = 0.0
        for k in range(2 * bw + 1):
            j = i + k - bw
            if 0 <= j < n:
                W[i, k] = D[i, k] if u[j] > 0.0 else E[i, k]
    for k in range(k0, n):
        if k > 0 and k % K == 0:
            q = k // K
            for r in range(min(bw, n - k)):
                i = k + r
                for kk in range(w3 + 1):
                    ck[q, r, kk] = W[i, kk]
                ck_ext[q, r] = ext[i]
        p = k
        big = abs(W[k, bw])
        for i in range(k + 1, min(k + bw, n - 1) + 1):
            v = abs(W[i, k - i + bw])
            if v > big:
                big = v
                p = i
        piv[k] = p
        if big == 0.0:
            return False
        if p != k:
            jmax = max(ext[k], ext[p])
            for j in range(k, jmax + 1):
                t = W[k, j - k + bw]
                W[k, j - k + bw] = W[p, j - p + bw]
                W[p, j - p + bw] = t
            t = ext[k]
            ext[k] = ext[p]
            ext[p] = t
        jmax = ext[k]
        d = W[k, bw]
        m = jmax - k
        prow = W[k, bw + 1:bw + 1 + m]     # the pivot row right of the diagonal (a view)
        for i in range(k + 1, min(k + bw, n - 1) + 1):
            l = W[i, k - i + bw] / d
            W[i, k - i + bw] = l
            if l != 0.0:
                # row i, columns k + 1 .. jmax, as a view: a loop over non-negative offsets,
                # which the compiler vectorises
                wi = W[i, k - i + bw + 1:k - i + bw + 1 + m]
                for j in range(m):
                    wi[j] -= l * prow[j]
                if jmax > ext[i]:
                    ext[i] = jmax
    return True


@njit(cache=True, nogil=True)
def band_lu_substitute(W, piv, ext, rhs, x):
    """x = J^-1 rhs from the factor of `band_lu_factor`."""
    n = rhs.size
    bw = (W.shape[1] - 1) // 3
    for i in range(n):
        x[i] = rhs[i]
    for k in range(n):  # the row swaps and Gauss transforms in their order
        p = piv[k]
        if p != k:
            t = x[k]
            x[k] = x[p]
            x[p] = t
        for i in range(k + 1, min(k + bw, n - 1) + 1):
            x[i] -= W[i, k - i + bw] * x[k]
    for i in range(n - 1, -1, -1):
        s = x[i]
        for j in range(i + 1, ext[i] + 1):
            s -= W[i, j - i + bw] * x[j]
        x[i] = s / W[i, bw]


@njit(cache=True, nogil=True)
def restart_step(u, pat, n_fact, bw, K):
    """The checkpoint to refactor from for the pattern of u, given the pattern `pat` of the
    current factor (n_fact = 0: none yet): 0 from scratch, n when nothing changed (the factor
    is J's), else the last checkpoint at or before j0 - 2 bw (j0: the first changed column).
    Updates pat to u's pattern."""
    n = u.size
    j0 = n
    for j in range(n):
        pj = 1 if u[j] > 0.0 else 0
        if pj != pat[j] and j0 == n:
            j0 = j
        pat[j] = pj
    if n_fact == 0:
        return 0
    if j0 == n:
        return n
    k0 = j0 - 2 * bw
    if k0 < K:
        return 0
    return (k0 // K) * K
