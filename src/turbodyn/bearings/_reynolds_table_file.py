"""The disk cache file of a Reynolds film table (`reynolds_table`): one .npz per key, written
to a temporary name and renamed (a concurrent reader sees the old file or the new one), read
back only when its stored key is the wanted one. numpy only."""
from __future__ import annotations

import logging
import os
from pathlib import Path

import numpy as np

log = logging.getLogger("turbodyn.bearings.reynolds_table")


def read_table_file(path: Path, key: str):
    """The positional fields of the `ReynoldsTable` in `path` (build time 0), or None when the
    file is missing, unreadable or holds another key."""
    try:
        with np.load(path, allow_pickle=False) as z:
            if str(z["key"]) != key:
                return None
            s_nodes = z["s"] if z["s"].size else None
            cav = str(z["cavitation"])
            jfo = cav == "mass_conserving"
            half = jfo or (cav == "reynolds_swift_stieber" and s_nodes is not None)
            return (float(z["l_over_d"]), cav, tuple(int(v) for v in z["mesh"]), z["u"],
                    z["theta"], z["g"], z["kj"], float(z["sinc"]), float(z["m"]), 0.0, s_nodes,
                    str(z["feed"]), z["q"] if z["q"].size else None,
                    z["kjf"] if jfo else None, float(z["kappa"]) if jfo else 0.0, half)
    except (OSError, KeyError, ValueError, EOFError):
        return None


def write_table_file(path: Path, key: str, t) -> None:
    """Write table `t` under `key` to `path`; a folder that cannot be written only logs a
    warning (the table stays in memory)."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp.npz")
        extra = {} if t.kjf is None else {"kjf": t.kjf, "kappa": t.kappa}
        np.savez(tmp, key=key, l_over_d=t.l_over_d, cavitation=t.cavitation,
                 mesh=np.array(t.mesh), u=t.u, theta=t.theta, g=t.g, kj=t.kj, sinc=t.sinc,
                 m=t.m, s=np.zeros(0) if t.s is None else t.s, feed=t.feed,
                 q=np.zeros(0) if t.q is None else t.q, **extra)
        os.replace(tmp, path)
    except OSError as exc:
        log.warning("could not write the Reynolds film table cache %s (%s): kept in memory only",
                    path, exc)
