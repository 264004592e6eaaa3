"""The static equilibrium's error messages: the `EquilibriumError` of a failed or rejected speed
(`_error_for`), naming the bearing, the film, the speed in rpm and what to change (`_remedy`),
with the starvation hint of a fed mass-conserving film (`_starved`, `_starved_hint`); the film
eccentricities of an unknown vector that name the most eccentric film (`raw_eccentricities`).
"""
from __future__ import annotations

import numpy as np

from ..errors import EquilibriumError
from ..units import RPM_PER_RAD_S
from ._equilibrium_model import _k, _Prepared, _Raw


_FILM_LABEL = ("inner film", "outer film")


def _film_label(prep: _Prepared, b: int, f: int) -> str:
    return "film" if prep.types[b] == "plain" else _FILM_LABEL[f]


def _film_key(prep: _Prepared, b: int, f: int) -> str:
    return ("inner", "outer")[f]


def _remedy(prep: _Prepared, b: int, f: int) -> str:
    """What to change so that film f of bearing b can carry its load (the TOML fields)."""
    key = "film" if prep.types[b] == "plain" else _film_key(prep, b, f)
    path = f"bearings.{prep.names[b]}.{key}"
    return (f"; to carry it, raise the speed, {path}.viscosity_pa_s or {path}.length_mm, or "
            f"lower {path}.clearance_um or the load")


#: below this supply pressure [Pa] a fed mass-conserving film that fails gets the starvation hint
STARVED_SUPPLY_PA = 0.2e5


def _starved(prep: _Prepared, b: int, f: int, omega_outer_rad_s: float | None = None) -> str:
    """A hint when film f of bearing b is a fed mass-conserving film at (nearly) ambient feed
    pressure: its feed cells then take the oil the film needs and it starves (it carries
    almost no load, docs/reynolds_seed.md); '' otherwise. The feed pressure is the supply
    pressure, or, for the inner film of a full-floating ring (fed through the turning ring),
    the supply pressure less the centrifugal drop at the ring speed `omega_outer_rad_s` (the
    film's outer surface speed in the failed state; docs/film_model.md section 7.3)."""
    model = prep.model
    if model is None:
        return ""
    bearing = prep.bearings[b]
    film = getattr(bearing, "film" if prep.types[b] == "plain" else _film_key(prep, b, f), None)
    if (film is None or film.feed is None or film.film_model != "reynolds"
            or (film.cavitation or "mass_conserving") != "mass_conserving"):
        return ""
    ps = float(model.oil.supply_pressure_pa)
    key = "film" if prep.types[b] == "plain" else _film_key(prep, b, f)
    if ps < STARVED_SUPPLY_PA:
        return (f"; this mass-conserving film is fed ({film.feed.kind}) at a supply pressure "
                f"of {ps / 1e5:.3g} bar (oil.supply_pressure_bar): a feed near ambient "
                f"pressure takes the oil the film needs and it starves; raise "
                f"oil.supply_pressure_bar (a few bar) or remove bearings.{prep.names[b]}.{key}"
                f".feed")
    entry = next((e for e in prep.table.films if e.bearing_index == b and e.slot == f), None)
    if (entry is None or entry.centrifugal_head_kg_m <= 0.0 or omega_outer_rad_s is None
            or not np.isfinite(omega_outer_rad_s)):
        return ""
    w = float(omega_outer_rad_s)
    p_feed = float(entry.supply_pressure_at(w))
    if p_feed >= STARVED_SUPPLY_PA:
        return ""
    drop = entry.centrifugal_head_kg_m * w * w
    return (f"; this mass-conserving film is fed ({film.feed.kind}) through the turning ring: "
            f"at its ring speed of {abs(w) * RPM_PER_RAD_S:.6g} rpm the centrifugal drop "
            f"across the ring's wall (k omega_ring^2 = {drop / 1e5:.3g} bar, k = "
            f"{entry.centrifugal_head_kg_m:.4g} kg/m) leaves a feed pressure of "
            f"{p_feed / 1e5:.3g} bar of the {ps / 1e5:.3g} bar supply (oil.supply_pressure_bar; "
            f"docs/film_model.md section 7.3): a feed near ambient pressure takes the oil the "
            f"film needs and it starves; raise oil.supply_pressure_bar above the drop (to more "
            f"than {(drop + STARVED_SUPPLY_PA) / 1e5:.3g} bar at this ring speed) or remove "
            f"bearings.{prep.names[b]}.{key}.feed")


def _starved_hint(prep: _Prepared, raw: _Raw, i: int, b: int, f: int) -> str:
    """The starvation hint (`_starved`) of film f of bearing b in the failed state of speed
    index i, or else that of the first other film that starves in it (named: a starving film
    need not be the most eccentric one); '' if none does."""
    own = _starved(prep, b, f, raw.states[i, b, f, 7])
    if own:
        return own
    for e in prep.table.films:
        bb, ff = e.bearing_index, e.slot
        if (bb, ff) != (b, f):
            hint = _starved(prep, bb, ff, raw.states[i, bb, ff, 7])
            if hint:
                return f"; bearing {prep.names[bb]!r}, {_film_label(prep, bb, ff)}:{hint[1:]}"
    return ""


def _error_for(prep: _Prepared, raw: _Raw, i: int,
               max_eccentricity: float) -> EquilibriumError | None:
    """The EquilibriumError of speed index i, or None if the solution is acceptable."""
    w = float(raw.speeds[i])
    rpm = w * RPM_PER_RAD_S
    st = int(raw.status[i])
    if raw.errors is not None and raw.errors[i] is not None:
        return raw.errors[i]
    geometry = raw.film_geometry(prep)[i]
    if st == _k.ST_NO_CAPACITY:
        b, f = (int(v) for v in raw.fail_bf[i])
        name = prep.names[b]
        label = _film_label(prep, b, f)
        why = ("its surfaces do not move (surface-speed sum 0), and a short film without "
               "surface motion has no static load capacity")
        hint = "; give a rotor speed > 0" if w == 0 else ""
        return EquilibriumError(
            f"no hydrodynamic static equilibrium at {rpm:.6g} rpm: bearing {name!r}, {label} "
            f"must carry a static load but {why}{hint}", bearing=name, film=_film_key(prep, b, f),
            speed_rad_s=w, diagnostics={"status": "no_load_capacity"})
    ecc = raw_eccentricities(prep, raw.U[i], geometry)
    worst = np.nanargmax(ecc) if np.isfinite(ecc).any() else None
    if st != _k.ST_OK:
        diag = {"status": {1: "max_iterations", 2: "line_search", 3: "singular_jacobian",
                           5: "non_finite"}.get(st, str(st)), "residual": float(raw.resid[i]),
                "iterations": int(raw.iters[i])}
        if worst is None:
            return EquilibriumError(f"static equilibrium solver failed at {rpm:.6g} rpm "
                                    f"({diag['status']})", speed_rad_s=w, diagnostics=diag)
        b, f = divmod(int(worst), 2)
        name = prep.names[b]
        label = _film_label(prep, b, f)
        e = float(ecc[b, f])
        diag["eccentricity_ratio"] = e
        if e > max_eccentricity:
            msg = (f"no hydrodynamic static equilibrium at {rpm:.6g} rpm: bearing {name!r}, "
                   f"{label} cannot carry its load (the iteration drove its eccentricity ratio "
                   f"to {e:.6g}, limit {max_eccentricity:g}){_remedy(prep, b, f)}"
                   f"{_starved_hint(prep, raw, i, b, f)}")
        else:
            msg = (f"static equilibrium solver did not converge at {rpm:.6g} rpm "
                   f"({diag['status']}, scaled residual {raw.resid[i]:.3g}); most eccentric: "
                   f"bearing {name!r}, {label}, eccentricity ratio {e:.6g}"
                   f"{_starved_hint(prep, raw, i, b, f)}")
        return EquilibriumError(msg, bearing=name, film=_film_key(prep, b, f), speed_rad_s=w,
                                diagnostics=diag)
    if worst is not None and ecc.flat[worst] > max_eccentricity:
        b, f = divmod(int(worst), 2)
        name = prep.names[b]
        label = _film_label(prep, b, f)
        e = float(ecc[b, f])
        load = float(np.hypot(*raw.states[i, b, f, 2:4]))
        return EquilibriumError(
            f"no acceptable hydrodynamic static equilibrium at {rpm:.6g} rpm: bearing {name!r}, "
            f"{label} cannot carry its load of {load:.4g} N: eccentricity ratio {e:.6g} exceeds "
            f"the limit {max_eccentricity:g} (minimum film thickness "
            f"{(1 - e) * geometry[b, f, 2]:.3g} m){_remedy(prep, b, f)}"
            f"{_starved_hint(prep, raw, i, b, f)}", bearing=name, film=_film_key(prep, b, f),
            speed_rad_s=w, diagnostics={"status": "eccentricity_limit", "eccentricity_ratio": e,
                                        "load_n": load})
    return None


def raw_eccentricities(prep: _Prepared, u: np.ndarray, films: np.ndarray | None = None
                       ) -> np.ndarray:
    """(nb, 2) film eccentricity ratios at the unknown vector u (NaN: no such film); `films`:
    the (nb, 2, 4) film geometry (default: the model's cold one)."""
    films = prep.films if films is None else films
    out = np.full((len(prep.names), 2), np.nan)
    for b in range(len(prep.names)):
        bt = prep.btype[b]
        if bt == _k.B_LINEAR:
            continue
        j = u[prep.jidx[b]:prep.jidx[b] + 2]
        if bt == _k.B_PLAIN:
            out[b, 0] = np.hypot(*j) / films[b, 0, 2]
        else:
            r = u[prep.ridx[b]:prep.ridx[b] + 2]
            out[b, 0] = np.hypot(*(j - r)) / films[b, 0, 2]
            if bt == _k.B_FRB_FULL:  # a semi-floating ring's position is prescribed, not solved
                out[b, 1] = np.hypot(*r) / films[b, 1, 2]
    return out
