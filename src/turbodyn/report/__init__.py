"""Study reports: the seed viscosity study and its Markdown summary.

`run_seed_study(out_dir)` (module `seed_study`) runs the dissertation's four viscosity cases and
writes per-case figures, CSV and NetCDF plus ``summary.md`` (module `summary`); `compare` matches
computed natural frequencies to a published table of unknown rotor speed; `dissertation_tables`
holds Tables 4-1..4-4 of the seed dissertation.
"""
from __future__ import annotations

__all__ = ["run_seed_study", "CASES"]


def __getattr__(name):  # lazy: importing turbodyn.report does not import matplotlib
    if name in __all__:
        from . import seed_study
        return getattr(seed_study, name)
    raise AttributeError(name)
