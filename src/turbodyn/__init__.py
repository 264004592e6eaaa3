"""turbodyn: rotordynamics of turbocharger rotors on floating ring bearings.

SI units inside; nodes numbered 1..N from the compressor end; DOFs per node (x, y, alpha, beta).
"""
from __future__ import annotations

import logging as _logging

__version__ = "0.1.0"

_logging.getLogger(__name__).addHandler(_logging.NullHandler())
