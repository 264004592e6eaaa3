"""`turbodyn modes MODEL --speed-rpm N [--modes K] [--json] [--out DIR]`: complex modes at one
speed.

Also holds the output helpers shared by the linear-analysis commands (`write_outputs`,
`json_ready`, `single_speed_rpm`).
"""
from __future__ import annotations

import argparse
import importlib
import logging
import math
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from ..errors import AnalysisInputError
from .common import (add_model_arguments, add_output_arguments, emit_json, load_model_from_args,
                     make_output_folder, parse_speeds_rpm, require_turning_speed)

log = logging.getLogger(__name__)

RAD_S_PER_RPM = math.pi / 30.0


# --------------------------------------------------------------------------- shared helpers
def single_speed_rpm(text: str, field: str) -> float:
    """One rotor speed [rpm] from the command line (finite, >= 0)."""
    speeds = parse_speeds_rpm(text, field)
    if speeds.size != 1:
        raise AnalysisInputError(f"{field}: expected one speed in rpm (got {text!r})")
    return float(speeds[0])


def positive_int(text: str, field: str) -> int:
    try:
        value = int(text)
    except (TypeError, ValueError):
        raise AnalysisInputError(f"{field}: expected an integer >= 1 (got {text!r})") from None
    if value < 1:
        raise AnalysisInputError(f"{field}: expected an integer >= 1 (got {text!r})")
    return value


def json_ready(obj):
    """Nested lists/dicts with NaN -> None and numpy scalars -> Python (valid JSON)."""
    if isinstance(obj, dict):
        return {k: json_ready(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_ready(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return json_ready(obj.tolist())
    if isinstance(obj, (np.bool_, bool)):
        return bool(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return None if not math.isfinite(float(obj)) else float(obj)
    if isinstance(obj, np.str_):
        return str(obj)
    return obj


def _plot_function(module: str, name: str) -> Callable | None:
    try:
        mod = importlib.import_module(f"turbodyn.plot.{module}")
    except ImportError as exc:
        log.warning("figures skipped: turbodyn.plot.%s is not available (%s)", module, exc)
        return None
    func = getattr(mod, name, None)
    if func is None:
        log.warning("figures skipped: turbodyn.plot.%s has no %s()", module, name)
    return func


def _save_figure_function() -> Callable | None:
    try:
        from ..plot import save_figure
        return save_figure
    except ImportError:
        try:
            from ..plot._style import save_figure
            return save_figure
        except ImportError as exc:
            log.warning("figures skipped: no turbodyn.plot.save_figure (%s)", exc)
            return None


def write_outputs(out_dir: str | Path, stem: str, ds, model, settings: dict,
                  figures: Sequence[tuple[str, str, str, dict]] = (),
                  primary: tuple[str, ...] | None = None) -> list[Path]:
    """Write CSV tables, the NetCDF dataset and figures for one analysis into `out_dir`.

    figures: (file stem, plot module, function name, keyword arguments); each function takes
    the dataset and returns a Figure. primary: the dimensions of the main CSV table
    (``<stem>.csv``). Returns the paths written.
    """
    from ..results_io import dataset_to_csv, save_dataset

    out = make_output_folder(out_dir)
    written = list(dataset_to_csv(ds, out / f"{stem}.csv", primary))
    written.append(save_dataset(ds, out / f"{stem}.nc", model=model, settings=settings))
    if figures:
        save = _save_figure_function()
        for fig_stem, module, name, kwargs in figures:
            func = _plot_function(module, name)
            if save is None or func is None:
                continue
            fig = func(ds, **kwargs)
            written += list(save(fig, out / fig_stem))
            try:
                import matplotlib.pyplot as plt
                plt.close(fig)
            except Exception:  # a Figure not managed by pyplot needs no closing
                pass
    for p in written:
        log.info("wrote %s", p)
    return written


# --------------------------------------------------------------------------- command
def register(subparsers) -> None:
    """Add the ``modes`` subcommand to `subparsers` (of ``argparse``)."""
    p = subparsers.add_parser(
        "modes", help="complex modes (damped frequencies, log decrements, whirl) at one speed",
        description="Complex eigenanalysis of the linear(ised) rotor-bearing system at one rotor "
                    "speed; modes sorted by damped frequency.")
    add_model_arguments(p)
    p.add_argument("--speed-rpm", default="0", metavar="N",
                   help="rotor speed [rpm] (default 0; > 0 for film bearings)")
    p.add_argument("--modes", default=None, metavar="K", help="number of modes (default: all)")
    add_output_arguments(p)
    p.set_defaults(func=run)


def summary(ds) -> dict:
    """The JSON document of ``turbodyn modes --json``."""
    keys = ("frequency_hz", "natural_frequency_hz", "log_decrement", "damping_ratio", "whirl",
            "stable")
    modes = [{"mode": int(ds["mode"].values[i])} | {k: ds[k].values[i] for k in keys}
             for i in range(ds.sizes["mode"])]
    return json_ready({"model": ds.attrs["model_name"], "speed_rpm": ds.attrs["speed_rpm"],
                       "modes": modes,
                       "overdamped_eigenvalues_1_s": ds["overdamped_eigenvalue_1_s"].values})


def run(args: argparse.Namespace) -> int:
    from ..analysis.modal import modes

    rpm = single_speed_rpm(args.speed_rpm, "--speed-rpm")
    n_modes = positive_int(args.modes, "--modes") if args.modes is not None else None
    model = load_model_from_args(args)
    require_turning_speed(model, rpm, "--speed-rpm", args.speed_rpm)
    ds = modes(model, rpm * RAD_S_PER_RPM, n_modes)
    if args.out:
        write_outputs(args.out, "modes", ds, model,
                      {"analysis": "modes", "speed_rpm": rpm, "n_modes": n_modes},
                      [("modes_shapes", "modes", "plot_mode_shapes", {}),
                       ("modes_orbits", "orbits", "plot_mode_orbits", {})], primary=("mode",))
    if args.json:
        emit_json(summary(ds))
    else:
        print(f"model {model.name}: modes at {rpm:g} rpm")
        print(f"{'mode':>4} {'f_d [Hz]':>12} {'f_n [Hz]':>12} {'log dec':>10} {'zeta':>9} "
              f"{'whirl':>9} stable")
        for m in summary(ds)["modes"]:
            print(f"{m['mode']:>4} {m['frequency_hz']:>12.4f} {m['natural_frequency_hz']:>12.4f} "
                  f"{m['log_decrement']:>10.4f} {m['damping_ratio']:>9.4f} {m['whirl']:>9} "
                  f"{'yes' if m['stable'] else 'NO'}")
    return 0
