"""Option objects of `run_up` (frozen, validated at construction; messages name the field, the
value and the rule):

* `SolverOptions`   which method and how tightly: method, rtol, atol, max_steps, h_max_s,
                    jac_reuse (`JacobianReuse`), chunking (chunk_s, chunk_wall_s);
* `OutputOptions`   what to save: sample_rate_hz, store_state, out_path, keep_in_memory,
                    spool_dir;
* `StopConditions`  when to stop before the end: eccentricity_limit.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import AnalysisInputError


def _bad(cls, name, value, rule):
    raise AnalysisInputError(f"{cls}.{name}: {rule} (got {value!r})")


def _positive(cls, name, value, *, allow_none=False):
    if value is None and allow_none:
        return
    try:
        v = float(value)
    except (TypeError, ValueError):
        _bad(cls, name, value, "must be a number")
    if not (math.isfinite(v) and v > 0):
        _bad(cls, name, value, "must be finite and > 0" + (" or None" if allow_none else ""))


@dataclass(frozen=True)
class JacobianReuse:
    """Jacobian and LU reuse of a W-method (`ros34pw2`): the Jacobian (with df/dt) is kept for up
    to `max_age` accepted steps (re-evaluated at once after a rejection with an older one, and
    at knots); after an accepted step whose proposed step factor lies in [keep_lo, keep_hi]
    the step size is frozen, and with it the LU of W. The default (1, 2, 1) reuses nothing
    (with film bearings reuse costs more steps than it saves; docs/runup.md)."""

    max_age: int = 1
    keep_lo: float = 2.0
    keep_hi: float = 1.0

    def __post_init__(self):
        c = "JacobianReuse"
        if isinstance(self.max_age, bool) or not float(self.max_age).is_integer() \
                or self.max_age < 1:
            _bad(c, "max_age", self.max_age, "must be an integer >= 1")
        _positive(c, "keep_lo", self.keep_lo)
        _positive(c, "keep_hi", self.keep_hi)

    @property
    def reuses(self) -> bool:
        return self.max_age > 1 or self.keep_lo <= self.keep_hi

    def as_array(self) -> np.ndarray:
        return np.array([self.max_age, self.keep_lo, self.keep_hi], dtype=np.float64)

    @classmethod
    def of(cls, value) -> "JacobianReuse":
        """From None (the default), a JacobianReuse, or a (max_age, keep_lo, keep_hi) tuple."""
        if value is None:
            return cls()
        if isinstance(value, cls):
            return value
        try:
            age, lo, hi = value
        except (TypeError, ValueError):
            _bad("SolverOptions", "jac_reuse", value,
                 "must be a JacobianReuse or (max_age, keep_lo, keep_hi)")
        return cls(int(age) if float(age).is_integer() else age, float(lo), float(hi))


@dataclass(frozen=True)
class SolverOptions:
    """How `run_up` integrates.

    method : 'rodas4p' (default; order 4) | 'ros34pw2' (W-method, order 3, ~20 % faster on the
        seed at rtol 2e-3) | a `RosenbrockMethod` (docs/runup.md, "Integrator").
    rtol : relative tolerance, in (0, 1).
    atol : absolute tolerance as a displacement [m] (scaled for velocities, angles, modal
        coordinates and ring speeds: `runup.absolute_tolerances`).
    max_steps : accepted steps before the run ends with status 'failed'.
    h_max_s : largest step [s] (None: the chunk length).
    jac_reuse : `JacobianReuse` or (max_age, keep_lo, keep_hi); W-methods only.
    chunk_s : simulated time per compiled call at the start [s]; chunk_wall_s: chunks grow
        while one takes less than half of this wall time (None: fixed). The results do not
        depend on either.
    """

    method: object = "rodas4p"
    rtol: float = 1e-5
    atol: float = 1e-10
    max_steps: int = 50_000_000
    h_max_s: float | None = None
    jac_reuse: JacobianReuse = field(default_factory=JacobianReuse)
    chunk_s: float = 2e-3
    chunk_wall_s: float | None = 0.2

    def __post_init__(self):
        from .methods import get_method
        c = "SolverOptions"
        try:
            m = get_method(self.method)
        except ValueError as exc:
            raise AnalysisInputError(f"{c}.{exc}") from None
        try:
            r = float(self.rtol)
        except (TypeError, ValueError):
            r = float("nan")
        if not (0 < r < 1):
            _bad(c, "rtol", self.rtol, "must lie in (0, 1)")
        _positive(c, "atol", self.atol)
        if isinstance(self.max_steps, bool) or not float(self.max_steps).is_integer() \
                or self.max_steps < 1:
            _bad(c, "max_steps", self.max_steps, "must be an integer >= 1")
        _positive(c, "h_max_s", self.h_max_s, allow_none=True)
        _positive(c, "chunk_s", self.chunk_s)
        _positive(c, "chunk_wall_s", self.chunk_wall_s, allow_none=True)
        reuse = JacobianReuse.of(self.jac_reuse)
        if reuse.reuses and not m.w_method:
            _bad(c, "jac_reuse", self.jac_reuse,
                 f"Jacobian reuse needs a W-method ({m.name} is not one)")
        object.__setattr__(self, "jac_reuse", reuse)

    @property
    def rosenbrock_method(self):
        from .methods import get_method
        return get_method(self.method)

    @property
    def method_name(self) -> str:
        return self.rosenbrock_method.name

    @classmethod
    def of(cls, value) -> "SolverOptions":
        """From None (defaults), a SolverOptions, a method name or a `RosenbrockMethod`."""
        if value is None:
            return cls()
        if isinstance(value, cls):
            return value
        return cls(method=value)


@dataclass(frozen=True)
class OutputOptions:
    """What `run_up` saves.

    sample_rate_hz : output samples per second (dense output; independent of the steps).
    store_state : also store the raw state vector ('state', dims time x state).
    out_path : stream the samples into this NetCDF file while integrating.
    keep_in_memory : also keep the samples in memory (default); False needs out_path.
    spool_dir : raw float64 spool files (instead of memory) for the samples.
    """

    sample_rate_hz: float = 20_000.0
    store_state: bool = False
    out_path: str | Path | None = None
    keep_in_memory: bool = True
    spool_dir: str | Path | None = None

    def __post_init__(self):
        c = "OutputOptions"
        _positive(c, "sample_rate_hz", self.sample_rate_hz)
        if not self.keep_in_memory and self.out_path is None:
            _bad(c, "keep_in_memory", self.keep_in_memory,
                 "False needs out_path (the samples go there)")


@dataclass(frozen=True)
class StopConditions:
    """When `run_up` stops before `duration_s`.

    eccentricity_limit : stop (status 'event') when a film eccentricity ratio first exceeds
        it, in (0, 1); None: no event.
    """

    eccentricity_limit: float | None = 0.95

    def __post_init__(self):
        e = self.eccentricity_limit
        if e is not None and not (isinstance(e, (int, float)) and 0 < e < 1):
            _bad("StopConditions", "eccentricity_limit", e, "must lie in (0, 1) or be None")


SOLVER_FIELDS = ("method", "rtol", "atol", "max_steps", "h_max_s", "jac_reuse", "chunk_s",
                 "chunk_wall_s")
OUTPUT_FIELDS = ("sample_rate_hz", "store_state", "out_path", "keep_in_memory", "spool_dir")
STOP_FIELDS = ("eccentricity_limit",)
