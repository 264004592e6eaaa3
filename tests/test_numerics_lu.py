"""The one dense LU (`turbodyn.numerics.lu`) against numpy and its readable twin."""
from __future__ import annotations

import numpy as np
import pytest

from turbodyn.numerics.lu import lu_factor, lu_factor_reference, lu_solve, solve_dense


@pytest.mark.parametrize("n", [1, 2, 7, 22, 60])
def test_factor_and_solve_equal_numpy(n):
    rng = np.random.default_rng(n)
    a = rng.standard_normal((n, n)) + np.diag(rng.uniform(-2, 2, n))
    b = rng.standard_normal(n)
    lu = a.copy()
    piv = np.zeros(n, dtype=np.int64)
    assert lu_factor(lu, piv)
    ref, ref_piv = lu_factor_reference(a)
    np.testing.assert_array_equal(piv, ref_piv)  # same pivot choice
    np.testing.assert_allclose(lu, ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    # P A = L U
    L = np.tril(lu, -1) + np.eye(n)
    U = np.triu(lu)
    pa = a.copy()
    for k in range(n):
        pa[[k, piv[k]]] = pa[[piv[k], k]]
    np.testing.assert_allclose(L @ U, pa, rtol=0, atol=1e-12 * np.abs(a).max())
    x = b.copy()
    lu_solve(lu, piv, x)
    np.testing.assert_allclose(x, np.linalg.solve(a, b), rtol=1e-10,
                               atol=1e-12 * np.abs(np.linalg.solve(a, b)).max())
    a2, x2 = a.copy(), b.copy()
    assert solve_dense(a2, x2, np.zeros(n, dtype=np.int64), 1e-15)
    np.testing.assert_allclose(x2, x, rtol=1e-12, atol=0)


def test_singular_and_non_finite_are_reported():
    piv = np.zeros(3, dtype=np.int64)
    assert not lu_factor(np.array([[1.0, 2, 3], [2, 4, 6], [0, 0, 0]]), piv)
    assert not lu_factor(np.array([[np.nan, 0, 0], [0, 1, 0], [0, 0, 1]]), piv)
    # numerically singular by the relative pivot rule, not exactly
    a = np.array([[1.0, 1.0], [1.0, 1.0 + 1e-17 * 0 + 2e-16]])
    assert not solve_dense(a.copy(), np.ones(2), np.zeros(2, dtype=np.int64), 1e-15)
    assert solve_dense(a.copy(), np.ones(2), np.zeros(2, dtype=np.int64), 0.0)
    assert not solve_dense(np.zeros((2, 2)), np.ones(2), np.zeros(2, dtype=np.int64), 1e-15)
