"""Types of linearised bearing coefficients (K = -dF/dq, C = -dF/dqdot of each film).

Produced by `turbodyn.bearings.linearize`, consumed by `turbodyn.analysis.linear_system`
(which re-exports both names for backward compatibility).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["FilmCoefficients", "BearingCoefficients"]


@dataclass(frozen=True)
class FilmCoefficients:
    """Linearised coefficients of one film: K [N/m], C [N s/m], 2x2 in (x, y)."""

    stiffness_n_m: np.ndarray
    damping_n_s_m: np.ndarray


@dataclass(frozen=True)
class BearingCoefficients:
    """Coefficients of one bearing at one speed. `outer` is None for a single-film bearing."""

    name: str
    inner: FilmCoefficients
    outer: FilmCoefficients | None = None
