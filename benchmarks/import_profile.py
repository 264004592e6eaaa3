"""Where the import time of turbodyn goes: `python -X importtime`, summed by top-level package.

    .venv/bin/python benchmarks/import_profile.py                       # first-analysis imports
    .venv/bin/python benchmarks/import_profile.py "import turbodyn.analysis.campbell"

Prints the self time (microseconds in `-X importtime`, shown here in ms) summed over every
module of each top-level package, and the cumulative time of the turbodyn modules, for one
fresh interpreter (run it twice: the first run may include writing __pycache__ files).
"""
from __future__ import annotations

import collections
import subprocess
import sys

DEFAULT = ("import turbodyn.model.io, turbodyn.analysis.modal, turbodyn.analysis.campbell, "
           "turbodyn.analysis.unbalance")


def profile(stmt: str, python: str = sys.executable) -> tuple[dict[str, float], dict[str, float]]:
    p = subprocess.run([python, "-X", "importtime", "-c", stmt], capture_output=True, text=True,
                       check=True)
    by_pkg: dict[str, float] = collections.defaultdict(float)
    turbodyn_cum: dict[str, float] = {}
    for line in p.stderr.splitlines():
        if not line.startswith("import time:") or "self [us]" in line:
            continue
        self_us, cum_us, name = line[len("import time:"):].split("|", 2)
        mod = name.strip()
        by_pkg[mod.split(".")[0]] += float(self_us) / 1e3
        if mod.startswith("turbodyn"):
            turbodyn_cum[mod] = float(cum_us) / 1e3
    return dict(by_pkg), turbodyn_cum


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    stmt = argv[0] if argv else DEFAULT
    by_pkg, td = profile(stmt)
    total = sum(by_pkg.values())
    print(f"{stmt}\n  total self time {total:.0f} ms (importtime; excludes interpreter start)")
    for k, v in sorted(by_pkg.items(), key=lambda kv: -kv[1])[:15]:
        print(f"  {k:<28s} {v:8.1f} ms  {100 * v / total:5.1f} %")
    print("  turbodyn modules, cumulative (includes what they import first):")
    for k, v in sorted(td.items(), key=lambda kv: -kv[1])[:10]:
        print(f"    {k:<40s} {v:8.1f} ms")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
