"""Shared test helper: central differences of a compiled run-up right-hand side (the rows of
its Jacobian, `rotor_jac*`: d f / d y, and the last row d f / d t)."""
from __future__ import annotations

import numpy as np


def rhs_differences(rhs, s, t, y, dt, extra_step=None):
    """(n + 1, n): central differences of rhs(t, y, s.pf, s.pi, 0, out) in each state, steps
    1e-9 m (positions), 1e-4 m/s (velocities), 1.0 rad/s (ring speeds; or `extra_step` from
    `s.temperature_slice` on: the temperature states), and in t (step dt, the last row)."""
    n = s.n_state
    fp, fm = np.empty(n), np.empty(n)
    fd = np.empty((n + 1, n))
    t0 = s.temperature_slice.start if extra_step is not None else n
    for j in range(n):
        d = (1e-9 if j < s.n_positions else 1e-4 if j < 2 * s.n_positions
             else 1.0 if j < t0 else extra_step)
        yp, ym = y.copy(), y.copy()
        yp[j] += d
        ym[j] -= d
        rhs(t, yp, s.pf, s.pi, 0, fp)
        rhs(t, ym, s.pf, s.pi, 0, fm)
        fd[:n, j] = (fp - fm) / (2 * d)
    rhs(t + dt, y, s.pf, s.pi, 0, fp)
    rhs(t - dt, y, s.pf, s.pi, 0, fm)
    fd[n] = (fp - fm) / (2 * dt)
    return fd
