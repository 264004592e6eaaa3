"""Benchmarks of the floating-ring linear analyses: the seed rotor on its two
full-floating ring bearings, every speed with its own static equilibrium and linearisation.

    .venv/bin/python benchmarks/bench_frb.py                       # 5 rounds, table + JSON
    .venv/bin/python benchmarks/bench_frb.py --rounds 3 --json out.json
    .venv/bin/python benchmarks/bench_frb.py --before /tmp/before/src   # also time another tree

Cases (and their speed goals):
  campbell   `campbell(seed, speeds, n_modes=12)` over 1,000..200,000 rpm at 401 speeds
             (defaults: harmonics (1,), refine=True: critical speeds refined by Brent's method,
             instability onset located): goal <= 0.5 s.
  unbalance  `unbalance_response(seed, speeds)` at 1000 speeds over 1,000..200,000 rpm, film
             coefficients per speed: goal <= 0.3 s.

Method: each round starts one fresh worker process per configuration, so that the
configurations are interleaved and see the same background load on a shared machine. A worker
imports turbodyn, loads the model, times the first call of each analysis in the process
("first call": imports done, numba kernels loaded from the on-disk cache, the model's
condensation not yet cached), then one warm call of each (wall time and process CPU time, all
threads). Reported: medians (and minima) over the rounds. Configurations: BLAS on one thread
(OPENBLAS_NUM_THREADS = OMP_NUM_THREADS = MKL_NUM_THREADS = 1, what the `turbodyn` command
sets) and the BLAS default (as numpy starts when nothing is set), both with turbodyn's own
split of the per-speed eigen solves and solves over threads at its default
(TURBODYN_NUM_THREADS unset: the available CPUs); and BLAS on one thread without that split
(TURBODYN_NUM_THREADS=1; a source tree without the split ignores the variable). A warm-up
process first fills the numba cache of each source tree.
`--before DIR` times a second source tree (e.g. `git archive <commit> src | tar -x -C /tmp/before`
then `--before /tmp/before/src`) in the same rounds, and the results of both trees are compared
(instability onset, critical speeds, response maximum).
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SRC = os.path.join(ROOT, "src")

ONE = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
CONFIGS = {
    "BLAS 1 thread": ONE,
    "BLAS default": {},
    "BLAS 1 thread, no split": ONE | {"TURBODYN_NUM_THREADS": "1"},
}
BLAS_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


# ----------------------------------------------------------------------------- worker side
def _worker() -> None:
    t0 = time.perf_counter()
    import numpy as np

    from turbodyn.analysis.campbell import campbell
    from turbodyn.analysis.unbalance import unbalance_response
    from turbodyn.model.io import load_model
    t_import = time.perf_counter() - t0
    rpm = np.pi / 30.0
    camp_speeds = np.linspace(1e3, 200e3, 401) * rpm
    unb_speeds = np.linspace(1e3, 200e3, 1000) * rpm
    model = load_model("seed")

    def timed(fn):
        c0, w0 = time.process_time(), time.perf_counter()
        out = fn()
        return time.perf_counter() - w0, time.process_time() - c0, out

    res = {"import_s": t_import}
    res["campbell_first_s"], _, _ = timed(lambda: campbell(model, camp_speeds))
    res["unbalance_first_s"], _, _ = timed(lambda: unbalance_response(model, unb_speeds))
    res["campbell_s"], res["campbell_cpu_s"], ds = timed(lambda: campbell(model, camp_speeds))
    res["unbalance_s"], res["unbalance_cpu_s"], ub = timed(
        lambda: unbalance_response(model, unb_speeds))
    res["check"] = {
        "instability_onset_rpm": float(ds.attrs["instability_onset_rpm"]),
        "critical_speeds_rpm": [float(x) for x in ds["critical_speeds_rpm"].values],
        "n_branches": int(ds.sizes["mode"]),
        "max_semi_major_m": float(np.nanmax(ub["semi_major_m"].values)),
    }
    print("BENCH_JSON " + json.dumps(res))


# ----------------------------------------------------------------------------- driver side
def _run(src: str, env_extra: dict) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in BLAS_VARS}
    env.update(env_extra)
    env["PYTHONPATH"] = src + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    out = subprocess.run([sys.executable, os.path.abspath(__file__), "--worker"], env=env,
                         capture_output=True, text=True, check=True, cwd=ROOT)
    line = [ln for ln in out.stdout.splitlines() if ln.startswith("BENCH_JSON ")][-1]
    return json.loads(line[len("BENCH_JSON "):])


def machine() -> dict:
    cpu = platform.processor() or ""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    import numpy
    import scipy
    try:
        avail = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover
        avail = os.cpu_count()
    return {"cpu": cpu, "nproc": avail, "python": platform.python_version(),
            "numpy": numpy.__version__, "scipy": scipy.__version__,
            "platform": platform.platform()}


def _load() -> list[float]:
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:  # pragma: no cover
        return []


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--rounds", type=int, default=5, help="rounds (medians over them), default 5")
    p.add_argument("--before", metavar="SRC", help="another source tree to time alongside")
    p.add_argument("--json", metavar="PATH", help="write the results as JSON")
    args = p.parse_args(argv)
    if args.worker:
        _worker()
        return 0
    trees = {"this tree": SRC}
    if args.before:
        trees["before"] = os.path.abspath(args.before)
    load_start = _load()
    for src in trees.values():  # warm-up: fills the numba cache of each tree
        _run(src, CONFIGS["BLAS 1 thread"])
    runs: dict[tuple[str, str], list[dict]] = {(t, c): [] for t in trees for c in CONFIGS}
    for _ in range(args.rounds):
        for t, src in trees.items():
            for c, env in CONFIGS.items():
                runs[(t, c)].append(_run(src, env))
    load_end = _load()
    keys = ("campbell_s", "campbell_cpu_s", "unbalance_s", "unbalance_cpu_s",
            "campbell_first_s", "unbalance_first_s", "import_s")
    summary = {}
    for (t, c), rs in runs.items():
        summary[f"{t} | {c}"] = {k: {"median": statistics.median(r[k] for r in rs),
                                     "min": min(r[k] for r in rs)} for k in keys}
        summary[f"{t} | {c}"]["check"] = rs[-1]["check"]
    info = {"machine": machine(), "loadavg_start": load_start, "loadavg_end": load_end,
            "rounds": args.rounds, "trees": trees, "results": summary}
    print(f"machine: {info['machine']['cpu']}, {info['machine']['nproc']} CPUs available, "
          f"Python {info['machine']['python']}, numpy {info['machine']['numpy']}; "
          f"load average {load_start} -> {load_end}; {args.rounds} rounds")
    print()
    print("| tree | BLAS | Campbell 401 speeds: wall (min) / CPU [s] | unbalance 1000 speeds: "
          "wall (min) / CPU [s] | first call in a process: Campbell / unbalance [s] |")
    print("|---|---|---|---|---|")
    for name, s in summary.items():
        t, c = name.split(" | ")
        print(f"| {t} | {c} | {s['campbell_s']['median']:.3f} ({s['campbell_s']['min']:.3f}) / "
              f"{s['campbell_cpu_s']['median']:.3f} | {s['unbalance_s']['median']:.3f} "
              f"({s['unbalance_s']['min']:.3f}) / {s['unbalance_cpu_s']['median']:.3f} | "
              f"{s['campbell_first_s']['median']:.3f} / {s['unbalance_first_s']['median']:.3f} |")
    if "before" in trees:
        a = summary["this tree | BLAS 1 thread"]["check"]
        b = summary["before | BLAS 1 thread"]["check"]
        print()
        print(f"check: onset {a['instability_onset_rpm']:.6f} vs {b['instability_onset_rpm']:.6f} "
              f"rpm; criticals {a['critical_speeds_rpm']} vs {b['critical_speeds_rpm']}; "
              f"max response {a['max_semi_major_m']:.9e} vs {b['max_semi_major_m']:.9e} m")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(info, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
