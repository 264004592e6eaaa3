"""Peak memory of `turbodyn runup` against the simulated time.

Runs the command as a child process for each duration (seed model, 1000 -> 1500 Hz ramp over
the duration, below the eccentricity stop (1869 Hz on an 8 s ramp to 2000 Hz); 20 kHz samples,
--rtol 2e-3, figures on) and reads the child's peak resident set size from os.wait4
(ru_maxrss, kB on Linux). The bar: the 8 s run within 10 % of the 1 s run.

    .venv/bin/python benchmarks/bench_runup_memory.py [--durations 1 8] [--out DIR]

Writes benchmarks/bench_runup_memory_results.json (and prints a table).
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def measure(duration_s: float, out: Path, extra=()) -> dict:
    cmd = [sys.executable, "-m", "turbodyn.cli.main", "runup", "seed", "--from-hz", "1000",
           "--to-hz", "1500", "--duration-s", str(duration_s), "--rtol", "2e-3",
           "--out", str(out), *extra]
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                         env=dict(os.environ, MPLBACKEND="Agg"))
    _, status, usage = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    summary = json.loads((out / "summary.json").read_text())
    return {"duration_s": duration_s, "exit_status": os.waitstatus_to_exitcode(status),
            "peak_rss_mb": usage.ru_maxrss / 1024.0, "wall_s": wall,
            "file_mb": (out / "runup.nc").stat().st_size / 1e6,
            "status": summary["status"], "figures": len(summary["figures"])}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--durations", type=float, nargs="+", default=[1.0, 8.0])
    ap.add_argument("--out", default=None, help="folder for the runs (default: a temp dir)")
    ap.add_argument("--results", default=str(Path(__file__).with_name(
        "bench_runup_memory_results.json")))
    args = ap.parse_args()
    base = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="turbodyn-mem-"))
    rows = []
    for d in args.durations:
        r = measure(d, base / f"runup_{d:g}s")
        rows.append(r)
        print(f"{d:6g} s simulated: peak RSS {r['peak_rss_mb']:7.1f} MB, file "
              f"{r['file_mb']:7.1f} MB, wall {r['wall_s']:6.1f} s, {r['status']}", flush=True)
    ref = rows[0]["peak_rss_mb"]
    for r in rows:
        r["relative_to_first"] = r["peak_rss_mb"] / ref
    doc = {"machine": platform.platform(), "python": sys.version.split()[0],
           "command": "turbodyn runup seed --from-hz 1000 --to-hz 1500 --duration-s D "
                      "--rtol 2e-3 --out DIR", "runs": rows}
    Path(args.results).write_text(json.dumps(doc, indent=2) + "\n")
    print(f"last / first: {rows[-1]['relative_to_first']:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
