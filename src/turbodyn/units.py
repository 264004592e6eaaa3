"""Speed units: the one place where rpm and Hz meet rad/s.

turbodyn is SI inside: every rotor speed the Python API takes or returns is an angular speed in
rad/s. rpm and Hz appear only at the boundaries (TOML fields such as ``speeds_rpm``, command-line
options, dataset variables named ``*_rpm`` / ``*_hz`` and figure labels), and they are converted
with the functions below, never with a local factor.

| function     | converts         |
|--------------|------------------|
| `rpm(n)`     | rpm   -> rad/s   |
| `hz(f)`      | Hz    -> rad/s   |
| `to_rpm(w)`  | rad/s -> rpm     |
| `to_hz(w)`   | rad/s -> Hz      |

Each takes a number or an array (anything numpy broadcasts) and returns a float for a scalar
(a Python float for a Python number) or an ndarray otherwise.

    >>> round(rpm(30.0), 12) == round(3.141592653589793, 12)
    True
    >>> float(to_rpm(hz(50.0)))
    3000.0

`RAD_S_PER_RPM` (pi/30) and `RPM_PER_RAD_S` (30/pi) are the factors themselves, for code that
must multiply a unit into a formula; `RPM_PER_HZ` is 60.

Kept free of imports beyond math and numpy so that every layer (model, analyses, plots, CLI)
may use it.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["RAD_S_PER_RPM", "RPM_PER_RAD_S", "RAD_S_PER_HZ", "RPM_PER_HZ", "rpm", "hz",
           "to_rpm", "to_hz"]

RAD_S_PER_RPM = math.pi / 30.0
"""One rpm in rad/s (2 pi / 60)."""
RPM_PER_RAD_S = 30.0 / math.pi
"""One rad/s in rpm."""
RAD_S_PER_HZ = 2.0 * math.pi
"""One revolution per second (Hz) in rad/s."""
RPM_PER_HZ = 60.0
"""One revolution per second in revolutions per minute."""


def _scaled(x, factor: float):
    if isinstance(x, (int, float)) and not isinstance(x, bool):
        return float(x) * factor
    return np.asarray(x, dtype=float) * factor


def rpm(n):
    """Rotor speed `n` in rpm, as rad/s: ``rpm(100_000)`` is 10 471.98 rad/s.

    >>> round(rpm(60.0), 6)
    6.283185
    """
    return _scaled(n, RAD_S_PER_RPM)


def hz(f):
    """Rotor speed `f` in Hz (revolutions per second), as rad/s.

    >>> round(hz(1.0), 6)
    6.283185
    """
    return _scaled(f, RAD_S_PER_HZ)


def to_rpm(w):
    """Angular speed `w` [rad/s] in rpm; the inverse of `rpm`.

    >>> round(to_rpm(rpm(12_345.0)), 9)
    12345.0
    """
    return _scaled(w, RPM_PER_RAD_S)


def to_hz(w):
    """Angular speed `w` [rad/s] in Hz; the inverse of `hz`.

    >>> round(to_hz(hz(50.0)), 12)
    50.0
    """
    if isinstance(w, (int, float)) and not isinstance(w, bool):
        return float(w) / RAD_S_PER_HZ
    return np.asarray(w, dtype=float) / RAD_S_PER_HZ
