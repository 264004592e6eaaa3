"""ROS34PW2 (Rang & Angermann 2005): a 4-stage, order-3 (embedded order 2) stiffly accurate,
L-stable Rosenbrock *W*-method: its order holds for any matrix in place of the Jacobian, so the
Jacobian and the LU of W may be kept over several steps (`JacobianReuse`). Dense output: the
cubic Hermite interpolant from y and f at both step ends (f at the end is the next step's
f(t0, y0), so it costs nothing extra).

Coefficients in the standard form (alpha_ij, gamma_ij, b, b_hat) of the paper, transformed by
`RosenbrockMethod.from_standard_form`.
"""
from __future__ import annotations

import numpy as np

from .rosenbrock import RosenbrockMethod

_G = 0.435866521508459
_ALPHA = np.zeros((4, 4))
_ALPHA[1, 0] = 0.87173304301691801
_ALPHA[2, :2] = 0.84457060015369423, -0.11299064236484185
_ALPHA[3, 2] = 1.0
_GAMMA = np.zeros((4, 4))
_GAMMA[1, 0] = -0.87173304301691801
_GAMMA[2, :2] = -0.90338057013044082, 0.054180672388095326
_GAMMA[3, :3] = 0.24212380706095346, -1.2232505839045147, 0.54526025533510214
_B = np.array([0.24212380706095346, -1.2232505839045147, 1.5452602553351020, _G])
_BHAT = np.array([0.37810903145819369, -0.096042292212423178, 0.5, 0.2179332607542295])

ROS34PW2 = (RosenbrockMethod.from_standard_form(
    "ros34pw2", _G, _ALPHA, _GAMMA, _B, _BHAT, error_order=3, order=3, dense="hermite",
    w_method=True, reference="Rang & Angermann, BIT 45 (2005) 761-787"))
