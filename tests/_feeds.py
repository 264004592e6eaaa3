"""Shared test helper: model-file overrides that make films finite-length Reynolds films fed by
a central 1 mm groove or 4 ring holes of 1 mm (the feeds of tests/test_reynolds_feed.py and
tests/test_reynolds_fed_cavitation.py)."""
from __future__ import annotations


def feed_overrides(films, feed: str, cavitation: str, mesh) -> list[str]:
    """Overrides of the film tables `films` (e.g. "bearings.FRB2.inner"): film_model reynolds,
    `cavitation`, `mesh`, and `feed` ("groove": 1 mm wide; "holes": 4 of 1 mm)."""
    out = []
    for p in films:
        out += [f'{p}.film_model="reynolds"', f'{p}.cavitation="{cavitation}"',
                f"{p}.mesh=[{mesh[0]}, {mesh[1]}]", f'{p}.feed="{feed}"']
        out += ([f"{p}.feed_groove_width_mm=1.0"] if feed == "groove" else
                [f"{p}.feed_holes=4", f"{p}.feed_hole_diameter_mm=1.0"])
    return out
