"""Argument helpers shared by the subcommands."""
from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from ..errors import AnalysisInputError


def add_model_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("model", help="model TOML file, or a built-in name (e.g. 'seed')")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="PATH=VALUE",
                   help="override a model field, e.g. bearings.FRB1.inner.viscosity_pa_s=4.9e-3 "
                        "(repeatable; validated like the file)")


def add_output_arguments(p: argparse.ArgumentParser, out: bool = True) -> None:
    p.add_argument("--json", action="store_true", help="write the result to stdout as JSON")
    if out:
        p.add_argument("--out", metavar="DIR", help="write CSV tables, a NetCDF dataset and figures here")


def load_model_from_args(args: argparse.Namespace):
    from ..model.io import load_model
    return load_model(args.model, overrides=args.overrides)


def parse_speeds_rpm(text: str, field: str = "--speeds-rpm") -> np.ndarray:
    """'START:STOP:COUNT' (inclusive, COUNT >= 2) or a comma list 'A,B,C' -> array [rpm]."""
    try:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise ValueError
            start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
            if count < 1:
                raise AnalysisInputError(f"{field}: COUNT must be >= 1 (got {count})")
            speeds = np.linspace(start, stop, count)
        else:
            speeds = np.array([float(s) for s in text.split(",") if s.strip()])
    except AnalysisInputError:  # (a ValueError too) keep the COUNT message
        raise
    except ValueError:
        raise AnalysisInputError(
            f"{field}: expected START:STOP:COUNT or a comma-separated list of speeds in rpm "
            f"(got {text!r})") from None
    if speeds.size == 0 or np.any(~np.isfinite(speeds)) or np.any(speeds < 0):
        raise AnalysisInputError(f"{field}: speeds must be finite and >= 0 rpm (got {text!r})")
    return speeds


def emit_json(obj) -> None:
    json.dump(obj, sys.stdout, indent=2, default=_jsonable)
    sys.stdout.write("\n")


def _jsonable(o):
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, np.bool_):
        return bool(o)
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")
