"""The thermal state of a run-up of the lumped thermal model (docs/thermal.md, "Run-ups").

Quasi-static (the default): the thermal time constants of the films and the ring (about a
second, docs/thermal.md) are long against the time the oil spends in a film and short against
a turbocharger's load change, so the temperatures are taken as those of the thermal
equilibrium at the current rotor speed. Before the run the equilibrium is solved on a grid of
speeds over the profile's range (`thermal_grid`, continued from the lowest speed); every film's
hot clearance and viscosity are cubic splines (not-a-knot) in the rotor speed through them
(`QuasiStaticThermal`), packed for the compiled right-hand side (`_thermal_kernels.py`).
Frozen (`run_up(..., thermal_speed_rad_s=w)`): the hot isothermal model of one speed for the
whole run (`bearings.equilibrium.hot_model`).
Dynamic (`run_up(..., thermal="dynamic")`): the film and ring temperatures are states of the
run-up, integrated with their heat capacities (`DynamicThermal`, compiled kernels in
`_thermal_ode_kernels.py`), started from the thermal equilibrium at the starting speed.
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..errors import AnalysisInputError
from ..model.components import Model
from ..units import RPM_PER_RAD_S
from ._thermal_kernels import TH_GRID

log = logging.getLogger(__name__)

__all__ = ["QuasiStaticThermal", "DynamicThermal", "thermal_grid", "thermal_state",
           "THERMAL_GRID_STEP_RAD_S", "THERMAL_GRID_POINTS", "THERMAL_MODES",
           "TEMPERATURE_ATOL_K", "TEMPERATURE_VARIABLES"]

THERMAL_MODES = ("quasi_static", "dynamic", "frozen")
"""The thermal states of a run-up of the lumped thermal model (`run_up(..., thermal=...)`)."""
TEMPERATURE_VARIABLES = {"inner_film_temperature_c": ("C", "inner (or only) film temperature"),
                         "outer_film_temperature_c": ("C", "outer film temperature"),
                         "ring_temperature_c": ("C", "ring temperature")}
"""The run-up dataset variables of the dynamic thermal state: (units, long name)."""
TEMPERATURE_ATOL_K = 1e-4
"""Absolute tolerance of the temperature states of a dynamic thermal run-up [K] (the relative
tolerance times ~100 C dominates at any rtol above 1e-6)."""


@dataclass(frozen=True)
class QuasiStaticThermal:
    """The film clearances and viscosities of the lumped thermal model against the rotor
    speed, from its static equilibria on a speed grid (`speeds_rad_s`, ascending), as cubic
    splines (not-a-knot) per film; constant beyond the grid's ends."""

    speeds_rad_s: np.ndarray         # (n,)
    clearance_m: np.ndarray          # (n, n_films) hot clearances at the grid speeds
    viscosity_pa_s: np.ndarray       # (n, n_films)

    @cached_property
    def _splines(self):
        from scipy.interpolate import CubicSpline
        return (CubicSpline(self.speeds_rad_s, self.clearance_m, axis=0),
                CubicSpline(self.speeds_rad_s, self.viscosity_pa_s, axis=0))

    def at(self, omega_rad_s) -> tuple[np.ndarray, np.ndarray]:
        """((m, nf) clearances, (m, nf) viscosities) at the rotor speeds (m,)."""
        om = np.clip(np.atleast_1d(np.asarray(omega_rad_s, dtype=float)),
                     self.speeds_rad_s[0], self.speeds_rad_s[-1])
        sc, sm = self._splines
        return sc(om), sm(om)

    def block(self) -> np.ndarray:
        """The thermal block of the packed float array (layout: `_thermal_kernels.TH_*`)."""
        sc, sm = self._splines
        n = self.speeds_rad_s.size
        nf = self.clearance_m.shape[1]
        coefs = []
        for m in range(nf):  # (4, n - 1) per film and quantity, stored interval-major
            coefs.append(np.ascontiguousarray(sc.c[:, :, m].T).ravel())
            coefs.append(np.ascontiguousarray(sm.c[:, :, m].T).ravel())
        head = np.full(TH_GRID, -1.0)
        out = np.concatenate([head, self.speeds_rad_s] + coefs)
        assert out.size == TH_GRID + n + 8 * (n - 1) * nf
        return out


THERMAL_GRID_STEP_RAD_S = 500.0
"""Largest spacing of the quasi-static thermal grid (about 4800 rpm)."""
THERMAL_GRID_POINTS = (5, 41)
"""Fewest and most grid speeds of the quasi-static thermal state."""


def thermal_grid(w_min: float, w_max: float) -> np.ndarray:
    """The speeds [rad/s] of the quasi-static thermal state of a run over [w_min, w_max]:
    equally spaced, at most `THERMAL_GRID_STEP_RAD_S` apart (5 to 41 of them); the lower end
    at least 1 % of the top speed (no hydrodynamic equilibrium at rest; below the grid the
    films keep its lowest speed's state)."""
    lo = max(float(w_min), 0.01 * float(w_max))
    lo_n, hi_n = THERMAL_GRID_POINTS
    n = int(np.clip(math.ceil((w_max - lo) / THERMAL_GRID_STEP_RAD_S) + 1, lo_n, hi_n))
    return np.linspace(lo, float(w_max), n)


def _check_mode(model: Model, mode, thermal_speed_rad_s):
    if mode is not None and mode not in THERMAL_MODES:
        raise AnalysisInputError(
            f"thermal: must be one of {', '.join(repr(m) for m in THERMAL_MODES)} or None (the "
            f"thermal state of a lumped-thermal run-up; got {mode!r})")
    if thermal_speed_rad_s is not None and mode not in (None, "frozen"):
        raise AnalysisInputError(
            f"thermal_speed_rad_s: only with thermal='frozen' (or thermal=None), the films "
            f"frozen at the equilibrium of that speed (got thermal={mode!r} with "
            f"thermal_speed_rad_s={thermal_speed_rad_s!r})")
    if mode == "frozen" and thermal_speed_rad_s is None:
        raise AnalysisInputError("thermal='frozen': needs thermal_speed_rad_s, the speed whose "
                                 "thermal equilibrium the run keeps (got None)")
    if mode == "dynamic":
        if model.thermal.model != "lumped":
            raise AnalysisInputError(
                f"thermal='dynamic': needs a model with thermal.model = \"lumped\" (model "
                f"{model.name!r} has thermal.model = {model.thermal.model!r})")
        if model.oil.shear_thinning:
            raise AnalysisInputError(
                "thermal='dynamic': oil.shear_thinning = true is not supported by the dynamic "
                "thermal state (the film viscosity would depend on the ring speed; use "
                "thermal='quasi_static' or oil.shear_thinning = false)")


def thermal_state(model: Model, wk: np.ndarray, thermal_speed_rad_s, film_options,
                  mode=None):
    """(model, thermal state or None, note) of a run-up: an isothermal model as it is; a
    lumped one frozen at `thermal_speed_rad_s` (hot model), dynamic (`mode="dynamic"`: a
    `DynamicThermal`, started from the thermal equilibrium at the profile's first speed) or,
    by default, quasi-static over the profile's speed range (a `QuasiStaticThermal`; a
    constant speed: frozen at it, the same thing)."""
    from ..bearings.equilibrium import hot_film_properties, hot_model
    from ..bearings.film import FilmOptions
    film_options = film_options or FilmOptions()
    _check_mode(model, mode, thermal_speed_rad_s)
    if model.thermal.model != "lumped":
        return model, None, "isothermal"
    if thermal_speed_rad_s is not None and not (math.isfinite(float(thermal_speed_rad_s))
                                                and float(thermal_speed_rad_s) > 0):
        raise AnalysisInputError(f"thermal_speed_rad_s: must be finite and > 0 rad/s (the "
                                 f"speed whose thermal equilibrium the run keeps; got "
                                 f"{thermal_speed_rad_s!r})")
    if mode == "dynamic":
        dyn = DynamicThermal.of(model)
        note = ("lumped thermal model, dynamic: film and ring temperatures integrated with "
                "their heat capacities (film oil rho c_p 2 pi R C L, ring m c), started from "
                "the thermal equilibrium at the first speed")
        log.info("run-up: %s", note)
        return model, dyn, note
    w_min, w_max = float(np.min(wk)), float(np.max(wk))
    frozen = thermal_speed_rad_s
    if frozen is None and w_max - max(w_min, 0.01 * w_max) <= 1e-9 * w_max:
        frozen = w_max
    if frozen is not None:
        w_th = float(frozen)
        note = (f"lumped thermal model frozen at the equilibrium temperatures of "
                f"{w_th * RPM_PER_RAD_S:.6g} rpm (hot clearances and viscosities)")
        log.info("run-up: %s", note)
        return hot_model(model, w_th, options=film_options), None, note
    grid = thermal_grid(w_min, w_max)
    c, mu = hot_film_properties(model, grid, options=film_options)
    qs = QuasiStaticThermal(grid, c, mu)
    note = (f"lumped thermal model, quasi-static: film clearances and viscosities of the "
            f"thermal equilibria at {grid.size} speeds from {grid[0] * RPM_PER_RAD_S:.6g} to "
            f"{grid[-1] * RPM_PER_RAD_S:.6g} rpm, cubic splines in the rotor speed")
    log.info("run-up: %s", note)
    return model, qs, note


@dataclass(frozen=True)
class DynamicThermal:
    """The dynamic thermal state of a run-up: the lumped network of `bearings.thermal` with
    heat capacities, its temperatures (films in table order, then rings) integrated as states.

    Heat capacities (constants): a film's oil rho(T_supply) c_p 2 pi R C L (R, L and the cold
    clearance C), a ring's m_r c_r (`thermal.ring_specific_heat_j_kg_k`)."""

    net: object                      # bearings.thermal.ThermalNetwork
    film_capacity_j_k: np.ndarray    # (nf,)
    ring_capacity_j_k: np.ndarray    # (nr,)

    @classmethod
    def of(cls, model: Model) -> "DynamicThermal":
        from ..bearings import thermal as bt
        from ..bearings.film_table import film_table
        from ..model import oils
        table = film_table(model)
        net = bt.network(model, table)
        rho_s = oils.density_kg_m3(net.t_supply, net.rho15)
        cf = rho_s * net.cp * 2.0 * math.pi * net.radius * net.clearance * net.length
        cr = np.array([r.mass_kg for r in table.rings]) * model.thermal.ring_specific_heat_j_kg_k
        return cls(net, cf, cr.astype(float))

    @property
    def n_temperatures(self) -> int:
        return self.net.nf + self.net.nr

    @property
    def capacity_j_k(self) -> np.ndarray:
        """(nf + nr,) heat capacities of the temperature states."""
        return np.concatenate([self.film_capacity_j_k, self.ring_capacity_j_k])

    def block(self, min_film_thickness_m=None, eccentricity_limit=None) -> np.ndarray:
        """The block of the packed float array (layout: `_thermal_ode_kernels.TD_*`, `TF_*`)."""
        from . import _thermal_ode_kernels as k
        n = self.net
        head = np.zeros(k.TD_NH)
        head[k.TD_HMIN] = -1.0 if min_film_thickness_m is None else float(min_film_thickness_m)
        head[k.TD_ELIM] = -1.0 if eccentricity_limit is None else float(eccentricity_limit)
        head[k.TD_TSUP], head[k.TD_TSHAFT], head[k.TD_THOUS] = n.t_supply, n.t_shaft, n.t_housing
        head[k.TD_TREF], head[k.TD_PSUP], head[k.TD_RHO15] = n.t_ref, n.p_supply, n.rho15
        head[k.TD_CP], head[k.TD_KOIL] = n.cp, n.k_oil
        head[k.TD_WA], head[k.TD_WB] = n.walther
        films = np.zeros((n.nf, k.TF_N))
        films[:, k.TF_R], films[:, k.TF_L], films[:, k.TF_C0] = n.radius, n.length, n.clearance
        films[:, k.TF_NIN], films[:, k.TF_NOUT] = n.node_in, n.node_out
        films[:, k.TF_HIN], films[:, k.TF_HOUT] = n.h_in, n.h_out
        films[:, k.TF_AIN], films[:, k.TF_AOUT] = n.alpha_in, n.alpha_out
        films[:, k.TF_CAP] = self.film_capacity_j_k
        films[:, k.TF_KHEAD] = n.feed_head_kg_m
        return np.concatenate([head, films.ravel(), self.ring_capacity_j_k])

    def body_temperatures(self, T: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(m, nf) temperatures of every film's inner and outer body at the states T (m, n_T)."""
        from ..bearings.thermal import _HOUSING, _SHAFT
        n = self.net
        out = []
        for nodes in (n.node_in, n.node_out):
            b = np.where(nodes == _SHAFT, n.t_shaft, n.t_housing)[None, :].repeat(T.shape[0], 0)
            ring = nodes >= 0
            b[:, ring] = T[:, n.nf + nodes[ring]]
            out.append(b)
        return out[0], out[1]

    def properties(self, T: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """((m, nf) hot clearances [m], (m, nf) viscosities [Pa s]) at the temperature states
        T (m, n_T), as `bearings.thermal.film_properties` (without shear thinning)."""
        from ..model import oils
        n = self.net
        T = np.atleast_2d(T)
        t_in, t_out = self.body_temperatures(T)
        c = (n.clearance + n.alpha_out * (n.radius + n.clearance) * (t_out - n.t_ref)
             - n.alpha_in * n.radius * (t_in - n.t_ref))
        tf = T[:, :n.nf]
        nu = np.vectorize(oils.kinematic_viscosity_mm2_s)(tf, *n.walther)
        mu = nu * 1e-6 * n.rho15 * (1.0 - oils.DENSITY_EXPANSION_PER_K * (tf - 15.0))
        return c, mu

    def equilibrium_temperatures(self, system, eq) -> np.ndarray:
        """(n_T,) film and ring temperatures [C] of a static equilibrium `eq` (an
        `Equilibrium` of the lumped model), in the order of the temperature states."""
        films = [(eq.bearings[f.bearing].inner if f.slot == 0 else
                  eq.bearings[f.bearing].outer).temperature_c for f in system.films.films]
        rings = [eq.bearings[system.model.bearings[r.bearing_index].name].ring_temperature_c
                 for r in system.films.rings]
        return np.array(films + rings, dtype=float)

    def outputs(self, system, T: np.ndarray) -> dict[str, np.ndarray]:
        """The dataset variables (`TEMPERATURE_VARIABLES`, each (m, n_bearings), NaN where a
        bearing has no such film or ring) of the temperature states T (m, n_T)."""
        m, nb, nf = T.shape[0], len(system.model.bearings), self.net.nf
        out = {k: np.full((m, nb), np.nan) for k in TEMPERATURE_VARIABLES}
        for k, f in enumerate(system.films.films):
            out[f"{f.film}_film_temperature_c"][:, f.bearing_index] = T[:, k]
        for k, r in enumerate(system.films.rings):
            out["ring_temperature_c"][:, r.bearing_index] = T[:, nf + k]
        return out

    def heat_flows(self, system, Y: np.ndarray, omega: np.ndarray) -> dict[str, np.ndarray]:
        """Per sample and film (m, nf) [W]: `generated_w` (the power the film takes from the
        bodies), `carried_w` (G (T_f - T_s)), `to_inner_w`, `to_outer_w` (conducted to the
        inner / outer body) at the states Y (m, n_state) and rotor speeds omega (m,); the
        numpy twin of `_thermal_ode_kernels.film_heat` (no housing motion)."""
        import dataclasses

        from ..bearings.film import film_model_forces_reference
        from ..model import oils
        from ._system_kernels import P_ARC, P_RMODE
        n = self.net
        Y = np.atleast_2d(Y)
        T = Y[:, system.temperature_slice]
        c, mu = self.properties(T)
        t_in, t_out = self.body_temperatures(T)
        q, v = Y[:, system.sl_q] @ system.T.T, Y[:, system.sl_v] @ system.T.T
        zero = np.zeros(Y.shape[0])
        rho = n.rho15 * (1.0 - oils.DENSITY_EXPANSION_PER_K * (T[:, :n.nf] - 15.0))
        out = {k: np.zeros((Y.shape[0], n.nf)) for k in ("generated_w", "carried_w",
                                                          "to_inner_w", "to_outer_w")}
        for m, f in enumerate(system.films.films):
            fm = dataclasses.replace(f, clearance_m=c[:, m], viscosity_pa_s=mu[:, m])
            x, y, vx, vy, wi, wo = system.film_motion(fm, (q, v), Y, omega,
                                                      (zero, zero, zero, zero))
            fx, fy, ti, to = film_model_forces_reference(fm, x, y, vx, vy, wi, wo,
                                                         int(system.pi[P_ARC]),
                                                         int(system.pi[P_RMODE]))
            ecc = np.hypot(x, y) / c[:, m]
            r, length = n.radius[m], n.length[m]
            flow = (ecc * r * np.abs(wi + wo) * c[:, m] * length
                    + 2 * math.pi * r * c[:, m] ** 3 * (1 + 1.5 * ecc ** 2)
                    * n.feeds[m].supply_pressure_at(wo) / (3 * mu[:, m] * length))
            film_r = c[:, m] / (2 * n.k_oil)
            h_in = 2 * math.pi * r * length / (1 / n.h_in[m] + film_r)
            h_out = 2 * math.pi * (r + c[:, m]) * length / (1 / n.h_out[m] + film_r)
            tf = T[:, m]
            out["generated_w"][:, m] = -(fx * vx + fy * vy + ti * wi + to * wo)
            out["carried_w"][:, m] = rho[:, m] * n.cp * flow * (tf - n.t_supply)
            out["to_inner_w"][:, m] = h_in * (tf - t_in[:, m])
            out["to_outer_w"][:, m] = h_out * (tf - t_out[:, m])
        return out
