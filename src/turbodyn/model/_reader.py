"""A validating reader of nested TOML tables: typed getters that record every problem (path,
rule, value) instead of stopping at the first, and the range rules they check.

`Table(problems, path, data, known)` reads one table: unknown keys are reported (with a "did
you mean" suggestion), and `number`, `integer`, `string`, `boolean`, `table`, `named` return the
value or None after recording the problem. The rule factories (`gt`, `ge`, `between`,
`positive_at_most`, `half_open`, `open_interval`) return a check that gives the broken rule or
None. `turbodyn.model.schema` reads the model's tables with it.
"""
from __future__ import annotations

import difflib
import math
from typing import Any, Callable, Mapping, Sequence

from ._messages import Problems, format_value, join_path, limit
from .limits import MAX_TABLE

MISSING_FIELD = "required field is missing"
MISSING_TABLE = "required table is missing"

def unknown(key: str, known: Sequence[str]) -> str:
    close = difflib.get_close_matches(key, known, n=1, cutoff=0.6)
    if close:
        return f'unknown field (did you mean "{close[0]}"?)'
    return "unknown field (known fields: " + ", ".join(known) + ")"


def is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


# ---- range checks: each returns the rule it broke, or None -----------------------------------
def gt(bound: float) -> Callable[[float], str | None]:
    return lambda x: None if x > bound else f"must be > {format_value(bound)}"


def ge(bound: float) -> Callable[[float], str | None]:
    return lambda x: None if x >= bound else f"must be >= {format_value(bound)}"


def half_open(lo: float, hi: float) -> Callable[[float], str | None]:
    return lambda x: (None if lo <= x < hi
                      else f"must be >= {format_value(lo)} and < {format_value(hi)}")


def between(lo: float, hi: float, unit: str = "", note: str = ""
             ) -> Callable[[float], str | None]:
    """lo <= x <= hi, the rule stated with the unit and a note: 'must be >= 0.001 mm (1 um) ...'."""
    u = f" {unit}" if unit else ""
    lo_note, hi_note = (note.split("|") + [""])[:2] if note else ("", "")
    rule = f"must be >= {limit(lo)}{u}{lo_note} and <= {limit(hi)}{u}{hi_note}"
    return lambda x: None if lo <= x <= hi else rule


def open_interval(lo: float, hi: float) -> Callable[[float], str | None]:
    return lambda x: (None if lo < x < hi
                      else f"must be in the open interval ({format_value(lo)}, {format_value(hi)})")


MISSING = object()


class Table:
    """One TOML table being read: typed getters that record problems and return None."""

    def __init__(self, problems: Problems, path: str, data: Mapping[str, Any],
                 known: Sequence[str]):
        self.problems = problems
        self.path = path
        self.data = data
        for key in data:
            if key not in known:
                problems.add(join_path(path, key), unknown(key, known))

    def at(self, key: str | int) -> str:
        return join_path(self.path, key)

    def has(self, key: str) -> bool:
        return key in self.data

    def one_of(self, a: str, b: str) -> str | None:
        """The one of keys `a`, `b` that the table gives; None (a problem recorded) if it gives
        both or neither."""
        has_a, has_b = self.has(a), self.has(b)
        if has_a != has_b:
            return a if has_a else b
        self.problems.add(self.path, f"must give exactly one of {a} or {b} "
                                     f"(got {'both' if has_a else 'neither'})")
        return None

    def raw(self, key: str) -> Any:
        return self.data.get(key)

    def _get(self, key: str, default: Any) -> Any:
        v = self.data.get(key, MISSING)
        if v is MISSING and default is MISSING:
            self.problems.add(self.at(key), MISSING_FIELD)
        return v

    def number(self, key: str, *, default: Any = MISSING,
               check: Callable[[float], str | None] | None = None) -> float | None:
        """A float (ints accepted, booleans not), finite and passing `check`."""
        v = self._get(key, default)
        if v is MISSING:
            return None if default is MISSING else default
        return check_number(self.problems, self.at(key), v, check)

    def integer(self, key: str, *, default: Any = MISSING,
                check: Callable[[int], str | None] | None = None) -> int | None:
        v = self._get(key, default)
        if v is MISSING:
            return None if default is MISSING else default
        if not isinstance(v, int) or isinstance(v, bool):
            self.problems.add(self.at(key), f"must be an integer (got {format_value(v)})")
            return None
        msg = check(v) if check else None
        if msg:
            self.problems.rule(self.at(key), msg, v)
            return None
        return v

    def string(self, key: str, *, default: Any = MISSING,
               choices: Sequence[str] | None = None) -> str | None:
        v = self._get(key, default)
        if v is MISSING:
            return None if default is MISSING else default
        if not isinstance(v, str):
            self.problems.add(self.at(key), f"must be a string (got {format_value(v)})")
            return None
        if choices is not None and v not in choices:
            opts = ", ".join(f'"{c}"' for c in choices)
            self.problems.add(self.at(key), f"must be one of {opts} (got {format_value(v)})")
            return None
        return v

    def boolean(self, key: str, *, default: Any = MISSING) -> bool | None:
        v = self._get(key, default)
        if v is MISSING:
            return None if default is MISSING else default
        if not isinstance(v, bool):
            self.problems.add(self.at(key), f"must be true or false (got {format_value(v)})")
            return None
        return v

    def table(self, key: str, known: Sequence[str], *, required: bool = True) -> Table | None:
        v = self.data.get(key, MISSING)
        if v is MISSING:
            if required:
                self.problems.add(self.at(key), MISSING_TABLE)
                return None
            v = {}
        if not isinstance(v, dict):
            self.problems.add(self.at(key), f"must be a table (got {format_value(v)})")
            return None
        return Table(self.problems, self.at(key), v, known)

    def named(self, key: str) -> list[tuple[str, Mapping[str, Any]]]:
        """Entries of a table of named tables (``[disks.NAME]``), in file order."""
        v = self.data.get(key, MISSING)
        if v is MISSING:
            return []
        if not isinstance(v, dict):
            self.problems.add(self.at(key),
                              f"must be a table of named tables (got {format_value(v)})")
            return []
        out = []
        for name, entry in v.items():
            if not isinstance(entry, dict):
                self.problems.add(join_path(self.at(key), name),
                                  f"must be a table (got {format_value(entry)})")
                continue
            out.append((name, entry))
        return out


def check_number(problems: Problems, path: str, v: Any,
                  check: Callable[[float], str | None] | None) -> float | None:
    if not is_number(v):
        problems.rule(path, "must be a number", v)
        return None
    try:
        x = float(v)
    except OverflowError:  # an integer beyond the float range
        x = math.inf
    if not math.isfinite(x):
        problems.rule(path, "must be a finite number", v)
        return None
    msg = check(x) if check else None
    if msg:
        problems.rule(path, msg, v)
        return None
    return x


def number_list(problems: Problems, path: str, v: Any,
                 check: Callable[[float], str | None] | None = None) -> list[float] | None:
    """A non-empty array of finite numbers (every bad entry reported)."""
    if not isinstance(v, list):
        problems.add(path, f"must be an array of numbers (got {format_value(v)})")
        return None
    if not v:
        problems.add(path, "must have at least one value (got [])")
        return None
    if len(v) > MAX_TABLE:
        problems.add(path, f"must have at most {MAX_TABLE} values (got {len(v)} values)",
                     f"must have at most {MAX_TABLE} values", len(v))
        return None
    out = [check_number(problems, join_path(path, i), x, check) for i, x in enumerate(v)]
    return None if any(x is None for x in out) else out




def positive_at_most(hi: float, unit: str) -> Callable[[float], str | None]:
    return lambda x: None if 0 < x <= hi else f"must be > 0 and <= {limit(hi)} {unit}"
