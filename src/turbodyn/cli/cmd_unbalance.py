"""`turbodyn unbalance MODEL --speeds-rpm START:STOP:COUNT [--json] [--out DIR]`: synchronous
unbalance response of every node (amplitude, phase, orbit) against rotor speed."""
from __future__ import annotations

import argparse

import numpy as np

from ..units import rpm as rad_s_of_rpm
from .common import (add_model_arguments, add_output_arguments, emit_json, json_ready,
                     load_model_from_args, parse_speeds_rpm, require_turning_speed,
                     write_outputs)


def register(subparsers) -> None:
    """Add the ``unbalance`` subcommand to `subparsers` (of ``argparse``)."""
    p = subparsers.add_parser(
        "unbalance", help="steady-state unbalance response against speed",
        description="Synchronous response of the linear(ised) system to the model's unbalances: "
                    "complex amplitudes, phases (x = |X| cos(Omega t + phase)) and orbits.")
    add_model_arguments(p)
    p.add_argument("--speeds-rpm", required=True, metavar="START:STOP:COUNT",
                   help="rotor speeds [rpm]: START:STOP:COUNT (inclusive) or a list A,B,C")
    add_output_arguments(p)
    p.set_defaults(func=run)


def summary(ds) -> dict:
    """The JSON document of ``turbodyn unbalance --json``."""
    rpm = ds["speed_rpm"].values
    nodes = []
    for i, node in enumerate(ds["node"].values):
        smaj = ds["semi_major_m"].values[:, i]
        j = int(np.nanargmax(smaj)) if np.any(np.isfinite(smaj)) else 0
        nodes.append({
            "node": int(node), "z_m": ds["z_m"].values[i],
            "amplitude_x_m": ds["amplitude_m"].values[:, i, 0],
            "amplitude_y_m": ds["amplitude_m"].values[:, i, 1],
            "phase_x_deg": ds["phase_deg"].values[:, i, 0],
            "phase_y_deg": ds["phase_deg"].values[:, i, 1],
            "semi_major_m": smaj, "whirl": ds["whirl"].values[:, i].astype(str).tolist(),
            "peak_semi_major_m": smaj[j], "peak_speed_rpm": rpm[j]})
    return json_ready({"model": ds.attrs["model_name"], "speeds_rpm": rpm,
                       "unbalances": ds.attrs["unbalances"], "nodes": nodes})


def run(args: argparse.Namespace) -> int:
    from ..analysis.unbalance import unbalance_response

    rpm = parse_speeds_rpm(args.speeds_rpm)
    model = load_model_from_args(args)
    require_turning_speed(model, rpm, "--speeds-rpm", args.speeds_rpm)
    ds = unbalance_response(model, rad_s_of_rpm(rpm))
    doc = summary(ds)
    if args.out:
        peak = max(doc["nodes"], key=lambda n: n["peak_semi_major_m"] or 0.0)["peak_speed_rpm"]
        write_outputs(args.out, "unbalance", ds, model,
                      {"analysis": "unbalance", "speeds_rpm": args.speeds_rpm},
                      [("unbalance_bode", "plot_bode", {}),
                       ("unbalance_orbits", "plot_response_orbits",
                        {"speeds_rpm": [peak]})], primary=("speed", "node", "direction"))
    if args.json:
        emit_json(doc)
    else:
        print(f"model {model.name}: unbalance response, {rpm.size} speeds "
              f"{rpm[0]:g}..{rpm[-1]:g} rpm ({ds.attrs['unbalances']})")
        print(f"{'node':>4} {'z [mm]':>8} {'peak semi-major [um]':>21} {'at [rpm]':>10}")
        for n in doc["nodes"]:
            print(f"{n['node']:>4} {n['z_m'] * 1e3:>8.1f} {n['peak_semi_major_m'] * 1e6:>21.4f} "
                  f"{n['peak_speed_rpm']:>10.1f}")
    return 0
