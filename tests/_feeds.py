"""Shared test helpers of tests/test_reynolds_feed.py and tests/test_reynolds_fed_cavitation.py:
model-file overrides that make films finite-length Reynolds films fed by a central 1 mm groove
or 4 ring holes of 1 mm, and the analytic film Jacobian against central differences."""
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


def jacobian_error(kernels, params, o, st, arc, h) -> float:
    """The analytic film Jacobian (`film_model_jacobian`, Couette arc `arc`) of the Reynolds
    film at params[o:] and state `st` against central differences of its forces with relative
    steps h (of C for positions, C * 1000 for velocities, 100 for speeds): the largest scaled
    difference over the largest scaled entry."""
    import numpy as np

    from turbodyn.bearings.film_table import SP_CLEARANCE
    C = params[o + SP_CLEARANCE]
    out = np.empty((4, 7))
    kernels.film_model_jacobian(1, params, o, *st, arc, 0, out)
    scale = np.array([C, C, C * 1000, C * 1000, 100, 100])
    fd = np.empty((4, 6))
    for j in range(6):
        d = np.zeros(6)
        d[j] = h * scale[j]
        fd[:, j] = (np.array(kernels.film_model_forces(1, params, o, *(st + d), arc, 0))
                    - np.array(kernels.film_model_forces(1, params, o, *(st - d), arc, 0))
                    ) / (2 * d[j])
    return float(np.max(np.abs(out[:, 1:] - fd) * scale) / np.max(np.abs(out[:, 1:] * scale)))
