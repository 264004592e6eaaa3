"""Conversions of the public API's numeric arguments that fail with an AnalysisInputError
naming the argument, its unit and the value (a string, None or a nested list where a number
goes), instead of the ValueError or TypeError of float() or numpy; the range rules stay with
each caller."""
from __future__ import annotations

import numpy as np

from .errors import AnalysisInputError


def as_float(value, name: str, unit: str) -> float:
    """value as a float (bools are refused: True is no speed or length)."""
    if isinstance(value, (bool, np.bool_)):
        raise AnalysisInputError(f"{name}: must be a number in {unit} (got {value!r})")
    try:
        return float(value)
    except (TypeError, ValueError):
        raise AnalysisInputError(f"{name}: must be a number in {unit} (got {value!r})") from None


def as_float_array(value, name: str, unit: str) -> np.ndarray:
    """value as a float array of any shape (the caller checks the shape)."""
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise AnalysisInputError(f"{name}: must be numbers in {unit} (got {value!r})") from None


def as_int(value, name: str, minimum: int = 1) -> int:
    """value as an integer >= minimum (a float with an integral value passes; bools do not)."""
    if not isinstance(value, (bool, np.bool_)):
        try:
            v = float(value)
        except (TypeError, ValueError):
            v = None
        if v is not None and v.is_integer() and v >= minimum:
            return int(v)
    raise AnalysisInputError(f"{name}: must be an integer >= {minimum} (got {value!r})")


def check_solver_settings(tol, max_iterations, max_eccentricity=None) -> None:
    """The static equilibrium's solver settings: tol finite > 0, max_iterations an integer
    >= 1, max_eccentricity in (0, 1)."""
    t = as_float(tol, "tol", "(scaled residual)")
    if not (np.isfinite(t) and t > 0.0):
        raise AnalysisInputError(f"tol: must be finite and > 0 (got {tol!r})")
    if max_iterations is not None:
        as_int(max_iterations, "max_iterations")
    if max_eccentricity is not None:
        e = as_float(max_eccentricity, "max_eccentricity", "(eccentricity ratio)")
        if not 0.0 < e < 1.0:
            raise AnalysisInputError(f"max_eccentricity: must lie in (0, 1), an eccentricity "
                                     f"ratio (got {max_eccentricity!r})")
