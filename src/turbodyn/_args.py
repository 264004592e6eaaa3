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
