"""Collecting the output samples of a run-up block by block.

`SampleSink` receives one block of derived output arrays per integration chunk. By default
blocks stay in memory; with `spool_dir` every block is also appended to raw float64 files on
disk at once (one file per variable, `<name>.f64` plus `layout.json`), so that a killed process
still leaves its samples behind and `read_spool` can rebuild them.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np


class SampleSink:
    def __init__(self, spool_dir: str | Path | None = None):
        self.blocks: dict[str, list[np.ndarray]] = {}
        self.n = 0
        self.spool = Path(spool_dir) if spool_dir is not None else None
        self._files = {}
        self._layout = {}
        if self.spool is not None:
            self.spool.mkdir(parents=True, exist_ok=True)

    def append(self, block: dict[str, np.ndarray]) -> None:
        m = None
        for name, arr in block.items():
            arr = np.ascontiguousarray(arr, dtype=np.float64)
            m = arr.shape[0] if m is None else m
            self.blocks.setdefault(name, []).append(arr)
            if self.spool is not None:
                if name not in self._files:
                    self._files[name] = open(self.spool / f"{name}.f64", "ab")
                    self._layout[name] = list(arr.shape[1:])
                    (self.spool / "layout.json").write_text(json.dumps(self._layout))
                arr.tofile(self._files[name])
                self._files[name].flush()
        self.n += m or 0

    def arrays(self) -> dict[str, np.ndarray]:
        return {k: np.concatenate(v, axis=0) for k, v in self.blocks.items()}

    def close(self) -> None:
        for f in self._files.values():
            f.close()
        self._files = {}


def read_spool(spool_dir: str | Path) -> dict[str, np.ndarray]:
    """The arrays a `SampleSink` spooled to `spool_dir` (complete rows only)."""
    spool = Path(spool_dir)
    layout = json.loads((spool / "layout.json").read_text())
    out = {}
    for name, tail in layout.items():
        raw = np.fromfile(spool / f"{name}.f64", dtype=np.float64)
        width = int(np.prod(tail)) if tail else 1
        rows = raw.size // width
        out[name] = raw[:rows * width].reshape((rows, *tail))
    rows = min(a.shape[0] for a in out.values()) if out else 0
    return {k: v[:rows] for k, v in out.items()}
