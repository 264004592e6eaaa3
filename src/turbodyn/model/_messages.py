"""Message text of model problems: TOML paths, values as ``got ...``, limits, the problem list."""
from __future__ import annotations

import math
import re
from typing import Any

from ..errors import Problem

_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+\Z")


def quote_key(key: str) -> str:
    """`key` as a TOML key: bare if it can be, else a quoted basic string."""
    if _BARE_KEY.match(key):
        return key
    out = []
    for ch in key:
        if ch in '"\\':
            out.append("\\" + ch)
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04x}")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def join_path(path: str, key: str | int) -> str:
    """Extend a problem path by a table key (``a.b``) or an array index (``a[0]``)."""
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{quote_key(key)}" if path else quote_key(key)


def format_value(v: Any, _depth: int = 0) -> str:
    """A value as the ``got ...`` part of a message: TOML-like, integral floats without '.0'.

    Safe for any input: huge integers, long strings and deeply nested arrays are abbreviated.
    """
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        if v.bit_length() > 128:
            return f"an integer of about {int(v.bit_length() * math.log10(2)) + 1} digits"
        return str(v)
    if isinstance(v, float):
        if math.isfinite(v) and v.is_integer() and abs(v) < 1e16:  # repr: exponent from 1e16
            return str(int(v))
        return repr(v)
    if isinstance(v, str):
        if len(v) > 80:
            v = v[:77] + "..."
        return quote_key(v) if not _BARE_KEY.match(v) else f'"{v}"'
    if isinstance(v, list):
        if _depth >= 3:
            return "[...]"
        items = [format_value(x, _depth + 1) for x in v[:8]]
        return "[" + ", ".join(items + (["..."] if len(v) > 8 else [])) + "]"
    if isinstance(v, dict):
        return "a table"
    return str(v)


def num(x: float) -> str:
    """A computed number in a message (12 significant digits)."""
    return f"{x:.12g}"


def limit(x: float) -> str:
    """A limit in a rule: 100000 up to 1e7, then 1e9, 1e15."""
    if abs(x) < 1e7:
        return format_value(x)
    return f"{x:.0e}".replace("e+0", "e").replace("e+", "e")


class Problems(list):
    """The problems (or warnings) found so far: `add` one, or `rule` for ``RULE (got VALUE)``."""

    def add(self, path: str, message: str, rule: str | None = None, value: Any = None) -> None:
        self.append(Problem(path, message, rule, value))

    def rule(self, path: str, rule: str, value: Any, detail: str = "") -> None:
        """A broken rule: ``PATH: RULE (got VALUE[, DETAIL])``."""
        got = format_value(value) + (f", {detail}" if detail else "")
        self.add(path, f"{rule} (got {got})", rule, value)
