"""Rodas4P: a stiffly accurate Rosenbrock method of order 4(3) with dense output of order 3.

Coefficients of Steinebach (1995), in the transformed form of Hairer's RODAS (METH=2).
Rodas4P instead of the original Rodas4: on stiff forced problems (Prothero-Robinson type,
like our fast ring-film modes driven at the rotor speed) Rodas4 shows order reduction (local
error ~ h, measured in tests/test_transient_integrator.py), Rodas4P does not. Not a W-method:
it needs the exact Jacobian (with a wrong one it drops to order 1, tested).

Stiffly accurate: stage 6 is at y0 + sum a_5j u_j + u_5, and y1 = that + u_6 (error
estimate u_6), so m = a_6 + e_6.
"""
from __future__ import annotations

import numpy as np

from .rosenbrock import RosenbrockMethod

_A = np.zeros((6, 6))
_A[1, 0] = 3.0
_A[2, :2] = 1.831036793486759, 0.4955183967433795
_A[3, :3] = 2.304376582692669, -0.05249275245743001, -1.176798761832782
_A[4, :4] = -7.170454962423024, -4.741636671481785, -16.31002631330971, -1.062004044111401
_A[5, :4] = _A[4, :4]
_A[5, 4] = 1.0
_C = np.zeros((6, 6))
_C[1, 0] = -12.0
_C[2, :2] = -8.791795173947035, -2.207865586973518
_C[3, :3] = 10.81793056857153, 6.780270611428266, 19.53485944642410
_C[4, :4] = 34.19095006749676, 15.49671153725963, 54.74760875964130, 14.16005392148534
_C[5, :5] = (34.62605830930532, 15.30084976114473, 56.99955578662667, 18.40807009793095,
             -5.714285714285717)
_E = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 1.0])

RODAS4P = (RosenbrockMethod(
    name="rodas4p", gamma=0.25, a=_A, c=_C,
    alpha=np.array([0.0, 0.75, 0.21, 0.63, 1.0, 1.0]),
    d=np.array([0.25, -0.5, -0.023504, -0.0362, 0.0, 0.0]),
    m=_A[5] + _E, e=_E, error_order=4, order=4, dense="stages",
    h_dense=np.array([[25.09876703708589, 11.62013104361867, 28.49148307714626,
                       -5.664021568594133, 0.0, 0.0],
                      [1.638054557396973, -0.7373619806678748, 8.477918219238990,
                       15.99253148779520, -1.882352941176471, 0.0]]),
    reference="Steinebach 1995; Hairer & Wanner, Solving ODEs II, IV.7 (RODAS)"))
