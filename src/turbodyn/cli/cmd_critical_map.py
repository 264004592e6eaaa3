"""`turbodyn critical-map MODEL [--stiffness-n-m START:STOP:COUNT] [--modes K] [--json]
[--out DIR]`: undamped synchronous critical speeds against an isotropic support stiffness."""
from __future__ import annotations

import argparse

import numpy as np

from ..errors import AnalysisInputError
from .common import (MAX_SPEEDS, add_model_arguments, add_output_arguments, emit_json,
                     json_ready, load_model_from_args, positive_int, write_outputs)


def register(subparsers) -> None:
    """Add the ``critical-map`` subcommand to `subparsers` (of ``argparse``)."""
    p = subparsers.add_parser(
        "critical-map", help="undamped critical speeds against support stiffness",
        description="Synchronous (1X) forward and backward critical speeds, gyroscopic effects "
                    "included, damping ignored, with an isotropic stiffness at every bearing "
                    "node.")
    add_model_arguments(p)
    p.add_argument("--stiffness-n-m", default="1e5:1e9:41", metavar="START:STOP:COUNT",
                   help="support stiffnesses [N/m], logarithmically spaced (default 1e5:1e9:41), "
                        "or a list A,B,C")
    p.add_argument("--modes", default="4", metavar="K", help="critical speeds per stiffness "
                                                             "(default 4)")
    add_output_arguments(p)
    p.set_defaults(func=run)


def parse_stiffness(text: str, field: str = "--stiffness-n-m") -> np.ndarray:
    """'START:STOP:COUNT' (log-spaced, inclusive) or 'A,B,C' -> stiffnesses [N/m] (> 0)."""
    try:
        if ":" in text:
            start, stop, count = text.split(":")
            start, stop, count = float(start), float(stop), int(count)
            if count < 1 or start <= 0 or stop <= 0:
                raise ValueError
            if count > MAX_SPEEDS:
                raise AnalysisInputError(f"{field}: COUNT must be <= {MAX_SPEEDS} (each "
                                         f"stiffness is one analysis) (got {count})")
            k = np.geomspace(start, stop, count)
        else:
            items = [s for s in text.split(",") if s.strip()]
            if len(items) > MAX_SPEEDS:
                raise AnalysisInputError(f"{field}: at most {MAX_SPEEDS} stiffnesses (each is one "
                                         f"analysis) (got {len(items)})")
            k = np.array([float(s) for s in items])
    except AnalysisInputError:  # (a ValueError too) keep the message
        raise
    except ValueError:
        raise AnalysisInputError(f"{field}: expected START:STOP:COUNT (> 0, log-spaced) or a "
                                 f"comma-separated list of stiffnesses in N/m (got {text!r})"
                                 ) from None
    if k.size == 0 or np.any(~np.isfinite(k)) or np.any(k <= 0):
        raise AnalysisInputError(f"{field}: stiffnesses must be finite and > 0 N/m "
                                 f"(got {text!r})")
    return k


def summary(ds) -> dict:
    """The JSON document of ``turbodyn critical-map --json``."""
    return json_ready({
        "model": ds.attrs["model_name"], "stiffness_n_m": ds["stiffness"].values,
        "critical_speeds_rpm": ds["critical_speed_rpm"].values,
        "whirl": ds["whirl"].values.astype(str).tolist(),
        "forward_critical_speeds_rpm": ds["forward_critical_speed_rpm"].values,
        "backward_critical_speeds_rpm": ds["backward_critical_speed_rpm"].values})


def run(args: argparse.Namespace) -> int:
    from ..analysis.critical_map import critical_speed_map

    k = parse_stiffness(args.stiffness_n_m)
    n_modes = positive_int(args.modes, "--modes")
    model = load_model_from_args(args)
    ds = critical_speed_map(model, k, n_modes)
    if args.out:
        write_outputs(args.out, "critical_map", ds, model,
                      {"analysis": "critical_map", "stiffness_n_m": args.stiffness_n_m,
                       "n_modes": n_modes},
                      [("critical_map", "plot_critical_map", {})],
                      primary=("stiffness", "mode"))
    if args.json:
        emit_json(summary(ds))
    else:
        print(f"model {model.name}: undamped critical speeds [rpm] (F forward, B backward)")
        for i, kk in enumerate(ds["stiffness"].values):
            cells = [f"{v:10.0f} {w[:1].upper()}" for v, w in zip(
                ds["critical_speed_rpm"].values[i], ds["whirl"].values[i].astype(str))
                if np.isfinite(v)]
            print(f"k = {kk:10.4g} N/m: " + "  ".join(cells))
    return 0
