"""`turbodyn coefficients MODEL (--speed-rpm N | --speeds-rpm A:B:N) [--json] [--out DIR]`.

Linearised stiffness and damping of every film of every film bearing
(`turbodyn.analysis.coefficients.film_coefficients`): per bearing its name and node, and for the
inner and outer film (a plain bearing: one film, `inner`) kxx..kyy [N/m] and cxx..cyy [N s/m],
with the sign convention in the output's `convention` field. `--out` writes
`coefficients.csv` (one row per speed, bearing and film) and `coefficients.nc`.
"""
from __future__ import annotations

import argparse

import numpy as np

from ..errors import AnalysisInputError
from ..units import rpm as rad_s_of_rpm
from .common import (add_model_arguments, add_output_arguments, emit_json, json_ready,
                     load_model_from_args, parse_speed_rpm, parse_speeds_rpm,
                     write_outputs)


def register(subparsers) -> None:
    """Add the ``coefficients`` subcommand to `subparsers` (of ``argparse``)."""
    p = subparsers.add_parser(
        "coefficients", help="linearised film stiffness and damping of every film bearing",
        description="Solve the static equilibrium at each speed and print, per film bearing and "
                    "film, the stiffness kxx..kyy [N/m] and damping cxx..cyy [N s/m] "
                    "(F = F0 - K dq - C dq' on the inner body, dq relative to the outer body; "
                    "x horizontal, y up).")
    add_model_arguments(p)
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--speed-rpm", metavar="N", help="one rotor speed [rpm], > 0")
    g.add_argument("--speeds-rpm", metavar="START:STOP:COUNT",
                   help="rotor speeds [rpm]: START:STOP:COUNT (inclusive) or a list A,B,C; > 0")
    add_output_arguments(p)
    p.set_defaults(func=run)


def _film_doc(ds, i_speed: int, i_bearing: int, film: str) -> dict | None:
    from ..analysis.coefficients import COEFFICIENT_NAMES

    sel = ds.isel(speed=i_speed, bearing=i_bearing).sel(film=film)
    if not np.isfinite(float(sel["kxx_n_m"])):
        return None
    doc = {name: float(sel[name]) for name, *_ in COEFFICIENT_NAMES}
    doc["eccentricity_ratio"] = float(sel["eccentricity_ratio"])
    doc["load_n"] = float(sel["load_n"])
    return doc


def speed_doc(ds, i_speed: int) -> dict:
    """The coefficients at one speed index: {speed_rpm, bearings: [...]}."""
    bearings = []
    for b in range(ds.sizes["bearing"]):
        ratio = float(ds["ring_speed_ratio"].values[i_speed, b])
        bearings.append({"name": str(ds["bearing"].values[b]),
                         "node": int(ds["bearing_node"].values[b]),
                         "type": str(ds["bearing_type"].values[b]),
                         "ring_speed_ratio": ratio if np.isfinite(ratio) else None,
                         "inner": _film_doc(ds, i_speed, b, "inner"),
                         "outer": _film_doc(ds, i_speed, b, "outer")})
    return {"speed_rpm": float(ds["speed_rpm"].values[i_speed]), "bearings": bearings}


def result_dict(ds, single: bool) -> dict:
    """The JSON document of ``turbodyn coefficients --json``.

    One speed: ``{model, convention, speed_rpm, bearings}``; several: ``{model, convention,
    speeds: [{speed_rpm, bearings}, ...]}``.
    """
    head = {"model": ds.attrs["model_name"], "convention": ds.attrs["convention"]}
    if single:
        return json_ready(head | speed_doc(ds, 0))
    return json_ready(head | {"speeds": [speed_doc(ds, i) for i in range(ds.sizes["speed"])]})


def format_result(ds) -> str:
    lines = [f"film coefficients of model {ds.attrs['model_name']}",
             f"convention: {ds.attrs['convention']}", ""]
    head = (f"{'speed [rpm]':>12} {'bearing':<8}{'film':<6}"
            + "".join(f"{n:>12}" for n in ("kxx [N/m]", "kxy", "kyx", "kyy",
                                             "cxx [Ns/m]", "cxy", "cyx", "cyy")))
    lines += [head, "-" * len(head)]
    from ..analysis.coefficients import COEFFICIENT_NAMES

    for i in range(ds.sizes["speed"]):
        d = speed_doc(ds, i)
        for b in d["bearings"]:
            for film in ("inner", "outer"):
                f = b[film]
                if f is None:
                    continue
                lines.append(f"{d['speed_rpm']:>12.6g} {b['name']:<8}{film:<6}"
                             + "".join(f"{f[n]:>12.4g}" for n, *_ in COEFFICIENT_NAMES))
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    from ..analysis.coefficients import film_coefficients

    single = args.speed_rpm is not None
    if single:
        rpm = np.array([parse_speed_rpm(args.speed_rpm)])
        option = "--speed-rpm"
    else:
        rpm = parse_speeds_rpm(args.speeds_rpm)
        option = "--speeds-rpm"
    if np.any(rpm <= 0):
        raise AnalysisInputError(f"{option}: film coefficients need speeds > 0 rpm (a film "
                                 f"without surface motion carries no static load; got "
                                 f"{args.speed_rpm if single else args.speeds_rpm!r})")
    model = load_model_from_args(args)
    if not any(b.type in ("floating_ring", "plain") for b in model.bearings):
        raise AnalysisInputError(f"model {model.name}: no film bearing (floating_ring or plain) "
                                 f"to linearise; linear bearings have their coefficients in the "
                                 f"model file")
    ds = film_coefficients(model, rad_s_of_rpm(rpm))
    ds = ds.assign_coords(speed_rpm=("speed", rpm, {"units": "rpm"}))  # as typed, not round-tripped
    if args.out:
        write_outputs(args.out, "coefficients", ds, model,
                      {"analysis": "coefficients", "speeds_rpm": rpm.tolist()},
                      primary=("speed", "bearing", "film"))
    if args.json:
        emit_json(result_dict(ds, single))
    else:
        print(format_result(ds))
    return 0
