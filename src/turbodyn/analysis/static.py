"""Static deflection of the rotor under gravity.

Linear bearings: K(Omega) q = f_g with f_g the consistent gravity load (`fe.assemble.gravity_load`)
and K = rotor + bearing stiffness at the given speed (tabulated coefficients are interpolated;
cross-coupled terms are kept). The bearing reaction on the rotor is -K_b q_node.

Film bearings carry load only when the journal turns; their equilibrium (films, rings, ring
speeds) is solved by `turbodyn.bearings.equilibrium.static_equilibrium` and reported here in
the same dataset layout plus the film states.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from ..errors import AnalysisInputError
from ..fe.assemble import DOFS_PER_NODE, assemble_rotor, gravity_load, rotor_mass_properties
from ..model.components import FloatingRingBearing, LinearBearing, Model
from ..units import RPM_PER_RAD_S
from .linear_system import linear_system, needs_film_coefficients
from .modal import DIRECTIONS, ROTATIONS, _base_attrs, check_speed

FILMS = ("inner", "outer")


def static_deflection(model: Model, speed_rad_s: float = 0.0) -> xr.Dataset:
    """Deflection of the rotor under its weight and the bearing reactions.

    Parameters
    ----------
    model : Model
    speed_rad_s : float
        Rotor speed [rad/s]; selects speed-dependent linear coefficients, and must be > 0 for
        film bearings (a film carries no load at standstill).

    Returns
    -------
    xarray.Dataset
        displacement_m (node, direction), rotation_rad (node, rotation),
        bearing_force_n (bearing, direction) [+ film variables for film bearings];
        see docs/datasets.md.
    """
    speed = check_speed(speed_rad_s)
    if not model.bearings:
        raise AnalysisInputError(f"model {model.name!r}: has no bearings; a static deflection "
                                 "needs the rotor supported")
    if needs_film_coefficients(model):
        if speed <= 0:
            raise AnalysisInputError(
                f"speed_rad_s: model {model.name!r} has film bearings, which carry no load at "
                f"standstill; give a rotor speed > 0 rad/s (got {speed!r})")
        return _film_static(model, speed)
    rotor = assemble_rotor(model)
    sysm = linear_system(model, speed, rotor=rotor)
    f = gravity_load(model, rotor.M)
    try:
        q = np.linalg.solve(sysm.K, f)
        ok = np.allclose(sysm.K @ q, f, rtol=0, atol=1e-9 * np.abs(f).max() + 1e-300)
    except np.linalg.LinAlgError:
        ok = False
    if not ok or not np.all(np.isfinite(q)):
        raise AnalysisInputError(
            f"model {model.name!r}: the stiffness matrix is singular; the bearings do not "
            "support the rotor statically (at least two supported nodes are needed)")
    reactions = []
    for b in model.bearings:
        assert isinstance(b, LinearBearing)
        kb, _ = b.coefficients(speed)
        j = DOFS_PER_NODE * (b.node - 1)
        reactions.append(-np.asarray(kb) @ q[j:j + 2])
    return _dataset(model, speed, q, np.array(reactions), "linear bearings: K q = f_gravity")


def _dataset(model: Model, speed: float, q: np.ndarray, reactions: np.ndarray, method: str
             ) -> xr.Dataset:
    n = model.n_nodes
    qn = q[:DOFS_PER_NODE * n].reshape(n, DOFS_PER_NODE)
    props = rotor_mass_properties(model)
    g = model.gravity.vector_m_s2
    return xr.Dataset(
        {
            "displacement_m": (("node", "direction"), qn[:, :2], {"units": "m"}),
            "rotation_rad": (("node", "rotation"), qn[:, 2:], {
                "units": "rad", "long_name": "alpha = rotation about x, beta = about y"}),
            "bearing_force_n": (("bearing", "direction"), reactions, {
                "units": "N", "long_name": "force of the bearing on the rotor"}),
            "bearing_node": ("bearing", [b.node for b in model.bearings], {"units": "1"}),
        },
        coords={
            "node": ("node", np.arange(1, n + 1), {"units": "1"}),
            "direction": ("direction", list(DIRECTIONS)),
            "rotation": ("rotation", list(ROTATIONS)),
            "bearing": ("bearing", [b.name for b in model.bearings]),
            "z_m": ("node", model.node_positions_m, {"units": "m"}),
        },
        attrs=_base_attrs(model, "static") | {
            "speed_rad_s": speed, "speed_rpm": speed * RPM_PER_RAD_S, "method": method,
            "rotor_mass_kg": props["mass_kg"],
            "weight_n": props["mass_kg"] * float(np.linalg.norm(g)),
            "gravity_m_s2": np.asarray(g),
        },
    )


def _film_static(model: Model, speed: float) -> xr.Dataset:
    from ..bearings.equilibrium import static_equilibrium  # film physics, only when needed

    eq = static_equilibrium(model, speed)
    names = [b.name for b in model.bearings]
    states = [eq.bearings[nm] for nm in names]
    reactions = np.array([np.asarray(s.force_n, dtype=float) for s in states])
    ds = _dataset(model, speed, np.asarray(eq.rotor_displacement_m, dtype=float), reactions,
                  "film bearings: turbodyn.bearings.equilibrium.static_equilibrium")
    nb = len(states)
    film_vars = {k: np.full((nb, 2), np.nan) for k in (
        "eccentricity_ratio", "attitude_angle_deg", "line_of_centres_angle_deg",
        "min_film_thickness_m", "film_load_n", "power_loss_w")}
    ring_pos = np.full((nb, 2), np.nan)
    pin = np.full((nb, 2), np.nan)
    ratio = np.full(nb, np.nan)
    for b, s in enumerate(states):
        for f, film in enumerate((s.inner, s.outer)):
            if film is None:
                continue
            film_vars["eccentricity_ratio"][b, f] = film.eccentricity_ratio
            film_vars["attitude_angle_deg"][b, f] = film.attitude_angle_deg
            film_vars["line_of_centres_angle_deg"][b, f] = film.line_of_centres_angle_deg
            film_vars["min_film_thickness_m"][b, f] = film.min_film_thickness_m
            film_vars["film_load_n"][b, f] = film.load_n
            film_vars["power_loss_w"][b, f] = film.power_loss_w
        if s.ring_position_m is not None:
            ring_pos[b] = s.ring_position_m
        if s.pin_reaction_n is not None:
            pin[b] = s.pin_reaction_n
        if s.ring_speed_ratio is not None and isinstance(model.bearings[b], FloatingRingBearing):
            ratio[b] = s.ring_speed_ratio
    units = {"eccentricity_ratio": "1", "attitude_angle_deg": "deg",
             "line_of_centres_angle_deg": "deg", "min_film_thickness_m": "m",
             "film_load_n": "N", "power_loss_w": "W"}
    ds = ds.assign_coords(film=("film", list(FILMS)))
    for k, v in film_vars.items():
        ds[k] = (("bearing", "film"), v, {"units": units[k]})
    ds["journal_position_m"] = (("bearing", "direction"),
                                np.array([s.journal_position_m for s in states], dtype=float),
                                {"units": "m", "long_name": "journal centre relative to housing"})
    ds["ring_position_m"] = (("bearing", "direction"), ring_pos,
                             {"units": "m", "long_name": "ring centre relative to housing"})
    ds["ring_speed_ratio"] = ("bearing", ratio, {"units": "1",
                              "long_name": "ring speed / rotor speed"})
    ds["pin_reaction_n"] = (("bearing", "direction"), pin, {
        "units": "N", "long_name": "force of the pin / housing contact on a semi-floating ring "
                                   "(NaN for other bearings)"})
    ds.attrs["equilibrium_iterations"] = int(eq.iterations)
    ds.attrs["equilibrium_residual"] = float(eq.residual)
    return ds
