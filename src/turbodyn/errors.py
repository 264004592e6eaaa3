"""Exception types of turbodyn.

Every error a user can provoke with bad input is one of these, with a message that names the
field (or bearing, film, speed), the value and the rule that was broken.
"""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Problem:
    """One validation problem (or warning): where, what was given, and which rule it broke.

    `message` is the whole text after the path (``"must be > 0 (got -1)"``); `rule` and `value`
    are its parts where the check knows them (``"must be > 0"``, ``-1``), else None.
    """

    path: str
    message: str
    rule: str | None = field(default=None, compare=False)
    value: object = field(default=None, compare=False)

    def as_dict(self) -> dict:
        """JSON-ready: path, message, rule, value (a value that is not a JSON scalar as text)."""
        v = self.value
        if not (v is None or isinstance(v, (bool, int, float, str))):
            v = str(v)
        return {"path": self.path, "message": self.message, "rule": self.rule, "value": v}

    def __str__(self) -> str:  # e.g. "shaft.sections[2].inner_diameter_mm: must be ... (got 6)"
        return f"{self.path}: {self.message}"


MODEL_WARNING = "turbodyn_model_warning"
"""Attribute set on the log records of model warnings (`turbodyn.model.io` logs them; the CLI
prints them itself and drops those records)."""

MAX_LISTED_PROBLEMS = 50
"""How many problems the text of a `ModelError` lists (all are kept in ``.problems``)."""


class TurbodynError(Exception):
    """Base class of every turbodyn error."""


class ModelError(TurbodynError, ValueError):
    """A model (TOML file, dict or override) is invalid. Holds *all* problems found at once."""

    def __init__(self, problems: list[Problem] | Problem, source: str | None = None):
        if isinstance(problems, Problem):
            problems = [problems]
        self.problems: list[Problem] = list(problems)
        self.source = source
        head = f"invalid model{f' {source}' if source else ''}: {len(self.problems)} problem(s)"
        lines = [f"  - {p}" for p in self.problems[:MAX_LISTED_PROBLEMS]]
        if len(self.problems) > MAX_LISTED_PROBLEMS:
            lines.append(f"  ... and {len(self.problems) - MAX_LISTED_PROBLEMS} more")
        super().__init__(head + "\n" + "\n".join(lines))


class AnalysisInputError(TurbodynError, ValueError):
    """An analysis was asked for something impossible (a bad speed range, an unknown node...)."""


class EquilibriumError(TurbodynError, RuntimeError):
    """No hydrodynamic static equilibrium was found; the message names bearing, film and speed."""

    def __init__(self, message: str, *, bearing: str | None = None, film: str | None = None,
                 speed_rad_s: float | None = None, diagnostics: dict | None = None):
        self.bearing = bearing
        self.film = film
        self.speed_rad_s = speed_rad_s
        self.diagnostics = diagnostics or {}
        super().__init__(message)


class IntegrationError(TurbodynError, RuntimeError):
    """A time integration stopped before its end; the partial solution is kept on `.partial`."""

    def __init__(self, message: str, partial=None):
        self.partial = partial
        super().__init__(message)
