"""`turbodyn static MODEL [--speed-rpm N] [--json] [--out DIR]`: static deflection under gravity
and bearing reactions (film bearings: the full static equilibrium at the given speed)."""
from __future__ import annotations

import argparse

import numpy as np

from ..units import rpm as rad_s_of_rpm
from .common import (add_model_arguments, add_output_arguments, emit_json, json_ready,
                     load_model_from_args, require_turning_speed, single_speed_rpm,
                     write_outputs)


def register(subparsers) -> None:
    """Add the ``static`` subcommand to `subparsers` (of ``argparse``)."""
    p = subparsers.add_parser(
        "static", help="static deflection under gravity and bearing reactions",
        description="Deflection of the rotor under its weight. Linear bearings: K q = f_gravity; "
                    "film bearings: the static equilibrium of rotor, films and rings at "
                    "--speed-rpm (which must then be > 0).")
    add_model_arguments(p)
    p.add_argument("--speed-rpm", default="0", metavar="N",
                   help="rotor speed [rpm] (default 0; > 0 for film bearings)")
    add_output_arguments(p)
    p.set_defaults(func=run)


def summary(ds) -> dict:
    """The JSON document of ``turbodyn static --json``."""
    d = ds["displacement_m"].values
    r = ds["rotation_rad"].values
    nodes = [{"node": int(n), "z_m": ds["z_m"].values[i], "x_m": d[i, 0], "y_m": d[i, 1],
              "alpha_rad": r[i, 0], "beta_rad": r[i, 1]} for i, n in enumerate(ds["node"].values)]
    bearings = []
    for j, name in enumerate(ds["bearing"].values):
        b = {"name": str(name), "node": int(ds["bearing_node"].values[j]),
             "force_x_n": ds["bearing_force_n"].values[j, 0],
             "force_y_n": ds["bearing_force_n"].values[j, 1]}
        if "eccentricity_ratio" in ds:
            b["eccentricity_ratio"] = {f: ds["eccentricity_ratio"].values[j, k]
                                       for k, f in enumerate(ds["film"].values.astype(str))}
            b["ring_speed_ratio"] = ds["ring_speed_ratio"].values[j]
        bearings.append(b)
    return json_ready({"model": ds.attrs["model_name"], "speed_rpm": ds.attrs["speed_rpm"],
                       "method": ds.attrs["method"], "weight_n": ds.attrs["weight_n"],
                       "max_deflection_m": float(np.max(np.hypot(d[:, 0], d[:, 1]))),
                       "nodes": nodes, "bearings": bearings})


def run(args: argparse.Namespace) -> int:
    from ..analysis.static import static_deflection

    rpm = single_speed_rpm(args.speed_rpm, "--speed-rpm")
    model = load_model_from_args(args)
    require_turning_speed(model, rpm, "--speed-rpm", args.speed_rpm)
    ds = static_deflection(model, rad_s_of_rpm(rpm))
    if args.out:
        write_outputs(args.out, "static", ds, model, {"analysis": "static", "speed_rpm": rpm},
                      primary=("node", "direction"))
    doc = summary(ds)
    if args.json:
        emit_json(doc)
    else:
        print(f"model {model.name}: static deflection at {rpm:g} rpm ({doc['method']})")
        print(f"{'node':>4} {'z [mm]':>8} {'x [um]':>12} {'y [um]':>12}")
        for n in doc["nodes"]:
            print(f"{n['node']:>4} {n['z_m'] * 1e3:>8.1f} {n['x_m'] * 1e6:>12.4f} "
                  f"{n['y_m'] * 1e6:>12.4f}")
        for b in doc["bearings"]:
            print(f"bearing {b['name']} (node {b['node']}): force on rotor "
                  f"({b['force_x_n']:.4f}, {b['force_y_n']:.4f}) N")
    return 0
