"""W = c I - J of a Rosenbrock step (c = 1 / (gamma h)), condensed for second-order systems,
factorised and solved with the package's one dense LU (`turbodyn.numerics.lu`)."""
from __future__ import annotations

import numpy as np
from numba import njit

from ..numerics.lu import FM, lu_factor, lu_solve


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
