"""The banded LU of the mass-conserving film's Newton (`bearings/_reynolds_band_lu.py`): a
factor restarted from a checkpoint after a change of the switch pattern is the factorisation
from scratch, bit for bit, and it solves the dense system."""
from __future__ import annotations

import numpy as np
import pytest

from turbodyn.bearings._reynolds_band_lu import (BandLUWork, band_lu_factor,
                                                 band_lu_substitute, checkpoint_interval,
                                                 restart_step)


def _band(A: np.ndarray, bw: int) -> np.ndarray:
    n = A.shape[0]
    B = np.zeros((n, 2 * bw + 1))
    for k in range(-bw, bw + 1):
        d = np.diagonal(A, k)
        if k >= 0:
            B[:n - k, k + bw] = d
        else:
            B[-k:, k + bw] = d
    return B


def _factor(D, E, u, w, k0, K):
    assert band_lu_factor(D, E, u, w.W, w.piv, w.ext, k0, w.ck, w.ck_ext, K)


@pytest.mark.parametrize("n, bw, seed", [(400, 8, 0), (333, 11, 1), (150, 3, 2)])
def test_restarted_band_lu_is_the_factorisation_from_scratch(n, bw, seed):
    """Random band matrices (pivoting swaps most rows) and switch patterns; per trial a few
    cells switch at random places, the factor restarts where `restart_step` says, and W, piv,
    ext equal a factorisation of the new J from scratch exactly; the solution solves the dense
    J to 1e-10 relative (its condition number is modest)."""
    rng = np.random.default_rng(seed)
    mask = np.abs(np.subtract.outer(np.arange(n), np.arange(n))) <= bw
    Dd = np.where(mask, rng.normal(size=(n, n)), 0.0)
    Ed = np.where(mask, rng.normal(size=(n, n)), 0.0)
    D, E = _band(Dd, bw), _band(Ed, bw)
    K = checkpoint_interval(bw)
    w, ref = BandLUWork(n, bw), BandLUWork(n, bw)
    u = rng.normal(size=n)
    assert restart_step(u, w.pat, 0, bw, K) == 0        # no factor yet: from scratch
    _factor(D, E, u, w, 0, K)
    starts = []
    for trial in range(12):
        if trial == 5:
            k0 = restart_step(u, w.pat, 1, bw, K)       # nothing switched: keep the factor
            assert k0 == n
        else:
            first = int(rng.integers(0, n))
            cells = np.unique(rng.integers(first, n, size=4).tolist() + [first])
            u[cells] *= -1.0
            k0 = restart_step(u, w.pat, 1, bw, K)
            assert k0 % K == 0 and (k0 == 0 or k0 <= first - 2 * bw)
            assert k0 == 0 or k0 > first - 2 * bw - K
            _factor(D, E, u, w, k0, K)
        starts.append(k0)
        _factor(D, E, u, ref, 0, K)
        assert np.array_equal(w.W, ref.W)
        assert np.array_equal(w.piv, ref.piv) and np.array_equal(w.ext, ref.ext)
        rhs = rng.normal(size=n)
        x = np.empty(n)
        band_lu_substitute(w.W, w.piv, w.ext, rhs, x)
        J = np.where(u[None, :] > 0.0, Dd, Ed)
        assert np.abs(J @ x - rhs).max() < 1e-10 * np.abs(J).max() * np.abs(x).max()
    assert np.sum(ref.piv != np.arange(n)) > n // 4       # pivoting did move rows
    assert any(0 < k < n for k in starts)                  # restarts did happen
