"""Small Markdown helpers for the study summaries: tables, figures, number formatting."""
from __future__ import annotations

import math
import os
from collections.abc import Iterable, Sequence
from pathlib import Path


def fmt(x, digits: int = 4, *, nan: str = "–") -> str:
    """A number with `digits` significant digits; NaN/None as `nan`; thin separators avoided."""
    if x is None:
        return nan
    try:
        v = float(x)
    except (TypeError, ValueError):
        return str(x)
    if not math.isfinite(v):
        return nan
    if v == 0:
        return "0"
    mag = math.floor(math.log10(abs(v)))
    if -3 <= mag < 6:
        dec = max(0, digits - 1 - mag)
        return f"{v:.{dec}f}"
    return f"{v:.{digits - 1}e}"


def fmt_pct(x, digits: int = 1, *, signed: bool = True, nan: str = "–") -> str:
    """A fraction as a percentage: 0.123 -> '+12.3 %'."""
    if x is None or not math.isfinite(float(x)):
        return nan
    return f"{100 * float(x):{'+' if signed else ''}.{digits}f} %"


def fmt_rpm(rpm, *, nan: str = "–") -> str:
    """A rotor speed: '98 000 rpm' (thin-space thousands), or `nan`."""
    if rpm is None or not math.isfinite(float(rpm)):
        return nan
    return f"{float(rpm):,.0f} rpm".replace(",", "\u2009")


def table(header: Sequence[str], rows: Iterable[Sequence], align: str | None = None) -> str:
    """A GitHub-flavoured Markdown table. `align`: one of 'l', 'r', 'c' per column."""
    header = [str(h) for h in header]
    align = align or "l" + "r" * (len(header) - 1)
    marks = {"l": ":---", "r": "---:", "c": ":---:"}
    lines = ["| " + " | ".join(header) + " |",
             "|" + "|".join(marks[a] for a in align) + "|"]
    for row in rows:
        cells = [str(c).replace("|", "\\|").replace("\n", " ") for c in row]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def figure(path: str | os.PathLike, relative_to: str | os.PathLike, alt: str,
           width: int | None = None) -> str:
    """An embedded image by relative path (POSIX separators); optional width [px] via HTML."""
    rel = Path(os.path.relpath(Path(path), Path(relative_to))).as_posix()
    if width:
        return f'<img src="{rel}" alt="{alt}" width="{width}">'
    return f"![{alt}]({rel})"


def link(path: str | os.PathLike, relative_to: str | os.PathLike, text: str | None = None) -> str:
    rel = Path(os.path.relpath(Path(path), Path(relative_to))).as_posix()
    return f"[{text or rel}]({rel})"
