"""Benchmarks of turbodyn's linear analyses against ROSS, side by side in one process.

Rotor: the seed rotor on linear bearings k = 1 MN/m, c = 100 N s/m (benchmarks/seed_linear.toml
= `peer_models.turbodyn_seed()`; `peer_models.ross_seed()` in ROSS).

    .venv-ross/bin/python benchmarks/bench_linear.py            # all benchmarks
    .venv-ross/bin/python benchmarks/bench_linear.py --quick    # fewer repeats
    .venv-ross/bin/python benchmarks/bench_linear.py --markdown # table for docs/benchmarks.md

Timed in this process, interleaved (each round: ROSS once, then turbodyn 3 times with its
default threads and 3 times with TURBODYN_NUM_THREADS=1, so all see the same background load on
a shared machine), after one untimed warm-up run of each; medians of wall time and of process
CPU time:
  campbell   401 speeds 0..200,000 rpm, 6 modes: ROSS `Rotor.run_campbell(speeds)` (default
             frequencies=6; its lru_cache'd `run_modal` cleared before each run) vs turbodyn
             `campbell(model, speeds, n_modes=6)` (defaults: harmonics (1,), refine=True:
             critical speeds refined by Brent's method, instability onset search).
  unbalance  1000 speeds 0..200,000 rpm, 5 um offset on both disks: ROSS
             `run_unbalance_response([0, 3], [m_c e, m_t e], [0, 0], speeds)` vs turbodyn
             `unbalance_response(model, speeds)`. ROSS caches `_run_freq_response` (lru_cache on
             the rotor and speed tuple): the cache is cleared before each ROSS run, so no run is
             served from the cache.
  import     fresh interpreter (subprocess), `import X` timed inside it with perf_counter;
             median of 3 (after one warm-up process that fills the OS file cache and the
             __pycache__ / numba caches).
  first analysis  fresh interpreter: import + load the model + one modes() call (turbodyn:
             load_model('benchmarks/seed_linear.toml'); ROSS: build the rotor in Python and
             run_modal(0)); numba cache warm (one warm-up process first).
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import time
import warnings

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
import peer_models
from ross_peer import quiet_import_ross, versions

RPM = np.pi / 30.0
CAMPBELL_SPEEDS = np.linspace(0.0, 200_000.0, 401) * RPM
UNBALANCE_SPEEDS = np.linspace(0.0, 200_000.0, 1000) * RPM
N_MODES = 6
SEED_TOML = os.path.join(HERE, "seed_linear.toml")


def _timed(fn) -> tuple[float, float]:
    c0, t0 = time.process_time(), time.perf_counter()
    fn()
    return time.perf_counter() - t0, time.process_time() - c0


def _one_thread(fn):
    """fn run with TURBODYN_NUM_THREADS=1 (read by turbodyn at each call)."""
    def run():
        old = os.environ.get("TURBODYN_NUM_THREADS")
        os.environ["TURBODYN_NUM_THREADS"] = "1"
        try:
            return fn()
        finally:
            if old is None:
                del os.environ["TURBODYN_NUM_THREADS"]
            else:
                os.environ["TURBODYN_NUM_THREADS"] = old
    return run


def timeit_pair(fn_td, fn_ross, repeats_ross: int, td_per_ross: int = 3) -> dict:
    """Interleaved timings of turbodyn (default threads and 1 thread) and ROSS.

    After one warm-up call of each, each round runs ROSS once and each turbodyn variant
    `td_per_ross` times, so that all see the same background load (the machine may be shared).
    Wall time (perf_counter) and process CPU time (all threads of this process) are both kept.
    Returns medians, all samples and the speedups (ratios of medians).
    """
    variants = {"turbodyn": fn_td, "turbodyn_1thread": _one_thread(fn_td)}
    for f in (*variants.values(), fn_ross):
        f()
    wall = {k: [] for k in (*variants, "ross")}
    cpu = {k: [] for k in wall}
    for _ in range(repeats_ross):
        w, c = _timed(fn_ross)
        wall["ross"].append(w)
        cpu["ross"].append(c)
        for _ in range(td_per_ross):
            for k, f in variants.items():
                w, c = _timed(f)
                wall[k].append(w)
                cpu[k].append(c)
    med = statistics.median
    out = {}
    for k, ws in wall.items():
        out[f"{k}_s"], out[f"{k}_cpu_s"] = med(ws), med(cpu[k])
        out[f"{k}_all_s"], out[f"{k}_cpu_all_s"] = ws, cpu[k]
    for k in variants:
        sfx = k[len("turbodyn"):]
        out[f"speedup{sfx}"] = out["ross_s"] / out[f"{k}_s"]
        out[f"speedup{sfx}_cpu"] = out["ross_cpu_s"] / out[f"{k}_cpu_s"]
    out["blas_threads_env"] = os.environ.get("OPENBLAS_NUM_THREADS", "default")
    return out


# --------------------------------------------------------------------------- in-process
def bench_campbell(repeats_ross: int) -> dict:
    from turbodyn.analysis.campbell import campbell

    model = peer_models.turbodyn_seed()
    rotor = peer_models.ross_seed()
    hits = []

    def ross_run():
        # run_modal is lru_cache'd per rotor (maxsize 128): a sweep of 401 speeds in order
        # never hits it, but clear it anyway and record the hits to show it
        rotor.run_modal.cache_clear()
        out = rotor.run_campbell(CAMPBELL_SPEEDS, frequencies=N_MODES)
        hits.append(rotor.run_modal.cache_info().hits)
        return out

    t = timeit_pair(lambda: campbell(model, CAMPBELL_SPEEDS, n_modes=N_MODES), ross_run,
                    repeats_ross)
    t["ross_run_modal_cache_hits"] = hits
    # sanity: both track the same lowest frequencies at 0 rpm
    ds = campbell(model, CAMPBELL_SPEEDS, n_modes=N_MODES)
    cr = rotor.run_campbell(CAMPBELL_SPEEDS[:2], frequencies=N_MODES)
    f_td = np.sort(ds["eigenvalue_imag_rad_s"].values[0])
    f_rs = np.sort(np.asarray(cr.wd)[0])
    return t | {"n_speeds": CAMPBELL_SPEEDS.size,
                    "lowest_wd_0rpm_turbodyn": f_td.tolist(), "lowest_wd_0rpm_ross": f_rs.tolist()}


def bench_unbalance(repeats_ross: int) -> dict:
    try:
        from turbodyn.analysis.unbalance import unbalance_response
    except ImportError as e:
        return {"error": f"turbodyn.analysis.unbalance not available: {e}"}

    model = peer_models.turbodyn_seed()
    nodes = [node - 1 for _, node, _, _, _ in peer_models.SEED_DISKS]
    mags = [m * peer_models.SEED_UNBALANCE_OFFSET_M for _, _, m, _, _ in peer_models.SEED_DISKS]

    rotor = peer_models.ross_seed()

    def ross_run():
        rotor._run_freq_response.cache_clear()  # lru_cache (class level): never serve a hit
        with warnings.catch_warnings():  # singular at 0 rad/s (free axial and torsion DOFs)
            warnings.simplefilter("ignore")
            return rotor.run_unbalance_response(nodes, mags, [0.0, 0.0], UNBALANCE_SPEEDS)

    t = timeit_pair(lambda: unbalance_response(model, UNBALANCE_SPEEDS), ross_run, repeats_ross)
    return t | {"n_speeds": UNBALANCE_SPEEDS.size}


# --------------------------------------------------------------------------- subprocesses
_IMPORT_SNIPPET = """
import time, sys, os, warnings
t0 = time.perf_counter()
{stmt}
t1 = time.perf_counter()
os.write({fd}, repr(t1 - t0).encode())
"""

_QUIET_ROSS = """
import os, warnings
_fd = os.dup(1), os.dup(2)
_n = os.open(os.devnull, os.O_WRONLY); os.dup2(_n, 1); os.dup2(_n, 2)
warnings.simplefilter("ignore")
import ross
os.dup2(_fd[0], 1); os.dup2(_fd[1], 2)
"""

_FIRST_TURBODYN = f"""
from turbodyn.model.io import load_model
from turbodyn.analysis.modal import modes
ds = modes(load_model({SEED_TOML!r}), 0.0)
"""

_FIRST_ROSS = _QUIET_ROSS + f"""
import sys; sys.path.insert(0, {HERE!r})
import peer_models
m = peer_models.ross_seed().run_modal(0.0)
"""


def _run_timed(stmt: str, python: str = sys.executable) -> tuple[float, float, float]:
    """(time measured inside the child, wall time, CPU time of the whole child process) [s]."""
    r, w = os.pipe()
    code = _IMPORT_SNIPPET.format(stmt=stmt, fd=w)
    ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.Popen([python, "-c", code], pass_fds=(w,), stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, cwd=ROOT)
    os.close(w)
    out = os.read(r, 100)
    os.close(r)
    _, err = p.communicate()
    wall = time.perf_counter() - t0
    ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (ru1.ru_utime - ru0.ru_utime) + (ru1.ru_stime - ru0.ru_stime)
    if p.returncode != 0 or not out:
        raise RuntimeError(f"child failed ({p.returncode}): {err.decode()[-2000:]}")
    return float(out.decode()), wall, cpu


def bench_subprocess(stmt: str, repeats: int = 3, python: str = sys.executable) -> dict:
    _run_timed(stmt, python)  # warm-up: OS file cache, __pycache__, numba cache
    inner, wall, cpu = zip(*(_run_timed(stmt, python) for _ in range(repeats)))
    return {"inner_s": statistics.median(inner), "wall_s": statistics.median(wall),
            "cpu_s": statistics.median(cpu), "inner_all_s": list(inner), "wall_all_s": list(wall),
            "cpu_all_s": list(cpu)}


def bench_startup(repeats: int = 3) -> dict:
    out = {
        "import turbodyn": bench_subprocess("import turbodyn", repeats),
        "import turbodyn + analyses + io": bench_subprocess(
            "import turbodyn, turbodyn.model.io, turbodyn.analysis.modal, "
            "turbodyn.analysis.campbell" + _maybe(", turbodyn.analysis.unbalance"), repeats),
        "import ross": bench_subprocess(_QUIET_ROSS, repeats),
        "first analysis turbodyn": bench_subprocess(_FIRST_TURBODYN, repeats),
        "first analysis ross": bench_subprocess(_FIRST_ROSS, repeats),
    }
    main_py = os.path.join(ROOT, ".venv", "bin", "python")
    # venv interpreters are symlinks to one binary: compare the venvs, not the binaries
    if os.path.exists(main_py) and os.path.abspath(sys.prefix) != os.path.join(ROOT, ".venv"):
        out["import turbodyn (.venv)"] = bench_subprocess("import turbodyn", repeats, main_py)
        out["first analysis turbodyn (.venv)"] = bench_subprocess(_FIRST_TURBODYN, repeats,
                                                                  main_py)
    return out


def _maybe(mod: str) -> str:
    import importlib.util

    return mod if importlib.util.find_spec(mod.strip(", ")) is not None else ""


# --------------------------------------------------------------------------- report
def machine() -> dict:
    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"nproc": os.cpu_count(), "affinity": len(os.sched_getaffinity(0)), "cpu": cpu,
            "platform": platform.platform(), "loadavg_start": os.getloadavg()}


def markdown(res: dict) -> str:
    L = ["| benchmark | ROSS [s] | turbodyn [s] | speedup | goal |", "|---|---|---|---|---|"]
    titles = {
        "campbell": f"Campbell, {CAMPBELL_SPEEDS.size} speeds 0..200k rpm, {N_MODES} modes",
        "unbalance": f"unbalance response, {UNBALANCE_SPEEDS.size} speeds 0..200k rpm",
    }
    for key, what in titles.items():
        c = res.get(key)
        if not c:
            continue
        if "error" in c:
            L.append(f"| {what} | - | - | - | {c['error']} |")
            continue
        L.append(f"| {what}: wall | {c['ross_s']:.2f} | {c['turbodyn_s']:.3f} | "
                 f"{c['speedup']:.0f}x | >= 50x |")
        L.append(f"| {key}: wall, turbodyn on 1 thread | {c['ross_s']:.2f} | "
                 f"{c['turbodyn_1thread_s']:.3f} | {c['speedup_1thread']:.0f}x | |")
        L.append(f"| {key}: process CPU time | {c['ross_cpu_s']:.2f} | "
                 f"{c['turbodyn_cpu_s']:.3f} | {c['speedup_cpu']:.0f}x | |")
    s = res.get("startup", {})

    def t3(d):
        return f"{d['inner_s']:.3f} / {d['wall_s']:.3f} / {d['cpu_s']:.3f}"

    if s:
        it, ir = s["import turbodyn"], s["import ross"]
        L.append("| `import` in a fresh process (inside / process wall / process CPU) | "
                 f"{t3(ir)} | "
                 f"{t3(it)} | {ir['wall_s'] / it['wall_s']:.0f}x | < 0.5 s |")
        ia = s["import turbodyn + analyses + io"]
        L.append(f"| `import` turbodyn + io + modal + campbell + unbalance (same) | - | {t3(ia)} "
                 f"| - | |")
        ft, fr = s["first analysis turbodyn"], s["first analysis ross"]
        L.append(f"| first analysis: import + model + modes() (same) | {t3(fr)} | {t3(ft)} | "
                 f"{fr['wall_s'] / ft['wall_s']:.0f}x | < 1.5 s |")
    for key, label in (("import turbodyn (.venv)", "`import turbodyn`, main .venv"),
                       ("first analysis turbodyn (.venv)", "first analysis, main .venv")):
        if key in s:
            L.append(f"| {label} (same) | - | {t3(s[key])} | - | |")
    return "\n".join(L)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="fewer repeats")
    p.add_argument("--markdown", action="store_true")
    p.add_argument("--json", help="write all timings to this JSON file")
    p.add_argument("--only", choices=("campbell", "unbalance", "startup"), action="append")
    a = p.parse_args(argv)
    quiet_import_ross()
    rep_rs = 1 if a.quick else 3  # ROSS runs; turbodyn runs 3x as often, interleaved
    only = set(a.only or ("campbell", "unbalance", "startup"))
    res = {"machine": machine(), "versions": versions()}
    if "campbell" in only:
        res["campbell"] = bench_campbell(rep_rs)
    if "unbalance" in only:
        res["unbalance"] = bench_unbalance(rep_rs)
    if "startup" in only:
        res["startup"] = bench_startup(3)
    res["machine"]["loadavg_end"] = os.getloadavg()
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=1, default=float)
    print(json.dumps({k: v for k, v in res.items()}, indent=1, default=float)
          if not a.markdown else markdown(res))
    if a.markdown:
        print("\nmachine:", res["machine"])
        print("versions:", res["versions"])
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
