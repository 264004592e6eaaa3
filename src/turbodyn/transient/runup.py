"""`run_up`: nonlinear time integration of a rotor on its bearings while the speed follows a
prescribed profile. The dataset schema is documented in docs/runup.md."""
from __future__ import annotations

import datetime as _dt
import json
import logging
import contextlib
import dataclasses
import math
import signal
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np
import xarray as xr

from .._args import as_float, as_float_array
from .. import __version__
from ..errors import AnalysisInputError
from ..fe.assemble import DOFS_PER_NODE
from ..bearings.film_table import BearingKind
from ..model.components import Model
from ..units import RPM_PER_RAD_S
from . import integrate as rb
from .options import (OUTPUT_FIELDS, SOLVER_FIELDS, STOP_FIELDS, OutputOptions, SolverOptions,
                      StopConditions)
from .interrupts import DeferredInterrupts
from .profile import ConstantSpeed, SpeedProfile, TableProfile
from .stream import NetCDFStream, SampleSink
from .thermal import TEMPERATURE_VARIABLES, thermal_state
from .system import (BT_FRB_FULL, BT_FRB_SEMI, BT_LINEAR, BT_PLAIN, HousingExcitation,
                     RotorSystem, build_system)

log = logging.getLogger(__name__)

TWO_PI = 2.0 * math.pi
BTYPE_NAMES = {BT_LINEAR: "linear", BT_PLAIN: "plain", BT_FRB_FULL: "floating_ring",
               BT_FRB_SEMI: "floating_ring"}


@dataclass
class RunUpResult:
    """Result of `run_up`: the dataset plus the integration outcome."""

    dataset: xr.Dataset
    status: str
    message: str
    stats: dict
    wall_time_s: float
    system: RotorSystem = field(repr=False)
    final_state: np.ndarray = field(repr=False)
    final_time_s: float = 0.0
    path: Path | None = None
    interrupt_signal: int | None = None  # the signal that stopped the run (SIGINT for Ctrl-C)


# --------------------------------------------------------------------------------------------
def equilibrium_state(system: RotorSystem, speed_rad_s: float, film_options=None) -> np.ndarray:
    """State at the static equilibrium at `speed_rad_s` (bearings.static_equilibrium), zero
    velocities, ring speeds at their equilibrium values."""
    from ..bearings.equilibrium import static_equilibrium
    from ..bearings.film import FilmOptions
    model = system.model
    eq = static_equilibrium(model, speed_rad_s, options=film_options or FilmOptions())
    y = np.zeros(system.n_state)
    q_phys = np.asarray(eq.rotor_displacement_m, float)
    T = system.T
    if T.shape[0] == T.shape[1] and np.allclose(T, np.eye(T.shape[0])):
        y[system.sl_q] = q_phys
    else:  # M-orthogonal projection on the kept modes (T^T M T = I)
        from ..fe.assemble import assemble_rotor
        y[system.sl_q] = T.T @ assemble_rotor(model).M @ q_phys
    for k, b in enumerate(system.ring_bearings):
        st = eq.bearings[model.bearings[b].name]
        c = system.ring_pos_cols(k)
        y[c[0]], y[c[1]] = st.ring_position_m
    for s, b in enumerate(system.spin_bearings):
        st = eq.bearings[model.bearings[b].name]
        y[system.spin_col(s)] = st.ring_speed_rad_s
    if system.thermal_ode is not None:  # the temperatures of the thermal equilibrium
        y[system.temperature_slice] = system.thermal_ode.equilibrium_temperatures(system, eq)
    return y


def absolute_tolerances(system: RotorSystem, atol_m: float, omega_ref: float) -> np.ndarray:
    """Per-state absolute tolerances from a displacement tolerance [m].

    Generalised coordinates: atol / (largest displacement a unit coordinate produces, rotations
    times the mean element length); velocities: times omega_ref; ring spin: omega_ref atol / C.
    """
    model = system.model
    T = system.T
    n_nodes = model.n_nodes
    le = (model.node_positions_m[-1] - model.node_positions_m[0]) / max(n_nodes - 1, 1)
    trans = np.zeros(T.shape[0], bool)
    trans[0::DOFS_PER_NODE] = True
    trans[1::DOFS_PER_NODE] = True
    s = np.maximum(np.abs(T[trans]).max(axis=0), le * np.abs(T[~trans]).max(axis=0))
    s = np.where(s > 0, s, 1.0)
    a = np.empty(system.n_state)
    a[system.sl_q] = atol_m / s
    a[system.sl_v] = atol_m / s * omega_ref
    for k in range(len(system.ring_bearings)):
        a[list(system.ring_pos_cols(k))] = atol_m
        a[list(system.ring_vel_cols(k))] = atol_m * omega_ref
    for k, b in enumerate(system.spin_bearings):
        c_in = model.bearings[b].inner.clearance_m
        a[system.spin_col(k)] = omega_ref * atol_m / c_in
    if system.thermal_ode is not None:
        from .thermal import TEMPERATURE_ATOL_K
        a[system.temperature_slice] = TEMPERATURE_ATOL_K
    return a


def derived_outputs(system: RotorSystem, t: np.ndarray, Y: np.ndarray, omega: np.ndarray,
                    housing: HousingExcitation | None) -> dict[str, np.ndarray]:
    """Dataset variables of a block of samples (t: (m,), Y: (m, n_state))."""
    model = system.model
    T = system.T
    q = Y[:, system.sl_q]
    rot = q @ T.T
    nb = len(model.bearings)
    m = t.size
    out = {"x_m": rot[:, 0::DOFS_PER_NODE], "y_m": rot[:, 1::DOFS_PER_NODE]}
    if housing is not None:
        w = housing.omega_rad_s
        ux = housing.amplitude_x_m * np.cos(w * t + housing.phase_x_rad)
        uy = housing.amplitude_y_m * np.cos(w * t + housing.phase_y_rad)
    else:
        ux = np.zeros(m)
        uy = np.zeros(m)
    names = ("ring_x_m", "ring_y_m", "journal_rel_x_m", "journal_rel_y_m", "ring_speed_ratio",
             "inner_eccentricity_ratio", "outer_eccentricity_ratio")
    arrs = {k: np.full((m, nb), np.nan) for k in names}
    with np.errstate(invalid="ignore", divide="ignore"):
        for b, br in enumerate(model.bearings):  # a bearing without film: relative to the housing
            if system.films.kinds[b] == BearingKind.LINEAR:
                row = DOFS_PER_NODE * (br.node - 1)
                arrs["journal_rel_x_m"][:, b] = rot[:, row] - ux
                arrs["journal_rel_y_m"][:, b] = rot[:, row + 1] - uy
        for k, r in enumerate(system.films.rings):
            cx, cy = system.ring_pos_cols(k)
            arrs["ring_x_m"][:, r.bearing_index] = Y[:, cx]
            arrs["ring_y_m"][:, r.bearing_index] = Y[:, cy]
            if r.spin >= 0:
                wr = Y[:, system.spin_col(r.spin)]
                arrs["ring_speed_ratio"][:, r.bearing_index] = np.where(omega != 0, wr / omega,
                                                                        np.nan)
            else:
                arrs["ring_speed_ratio"][:, r.bearing_index] = 0.0
        clearance = system.film_clearances_m(omega, Y)  # (m, n_films): hot ones when thermal
        for k, f in enumerate(system.films.films):  # every film: its eccentricity ratio
            x, y = system.film_position(f, rot, Y, ux, uy)
            arrs[f"{f.film}_eccentricity_ratio"][:, f.bearing_index] = (np.hypot(x, y)
                                                                        / clearance[:, k])
            if f.slot == 0:  # the inner (or only) film: journal relative to its outer body
                arrs["journal_rel_x_m"][:, f.bearing_index] = x
                arrs["journal_rel_y_m"][:, f.bearing_index] = y
    out.update(arrs)
    if system.thermal_ode is not None:  # the temperature states, per bearing
        out.update(system.thermal_ode.outputs(system, Y[:, system.temperature_slice]))
    out["housing_x_m"] = ux
    out["housing_y_m"] = uy
    return out


_UNITS = {"x_m": ("m", "rotor node displacement x"), "y_m": ("m", "rotor node displacement y"),
          "ring_x_m": ("m", "ring centre x"), "ring_y_m": ("m", "ring centre y"),
          "journal_rel_x_m": ("m", "journal centre relative to ring (or housing), x"),
          "journal_rel_y_m": ("m", "journal centre relative to ring (or housing), y"),
          "ring_speed_ratio": ("1", "ring speed / rotor speed"),
          "inner_eccentricity_ratio": ("1", "inner film eccentricity ratio"),
          "outer_eccentricity_ratio": ("1", "outer film eccentricity ratio"),
          "housing_x_m": ("m", "housing displacement x"),
          "housing_y_m": ("m", "housing displacement y"),
          "state": ("SI", "raw integrator state (see turbodyn.transient.system)"),
          **TEMPERATURE_VARIABLES}  # the dynamic thermal state's


def _dataset(system, arrays, t, omega, phi, attrs) -> xr.Dataset:
    model = system.model
    node = np.arange(1, model.n_nodes + 1)
    names = [b.name for b in model.bearings]
    coords = {  # `time`: the index (ds.sel(time=0.25, method="nearest")); time_s: the same values
        "time": ("time", t, {"units": "s", "long_name": "time"}),
        "time_s": ("time", t, {"units": "s", "long_name": "time"}),
        "speed_hz": ("time", omega / TWO_PI, {"units": "Hz", "long_name": "rotor speed"}),
        "rotor_angle_rad": ("time", phi, {"units": "rad", "long_name": "rotor angle"}),
        "node": ("node", node),
        "node_z_m": ("node", model.node_positions_m, {"units": "m"}),
        "bearing": ("bearing", np.array(names, dtype=object).astype(str)),
        "bearing_node": ("bearing", np.array([b.node for b in model.bearings])),
        "bearing_type": ("bearing", np.array([BTYPE_NAMES[x] for x in system.bearing_types])),
    }
    data = {}
    for k, v in arrays.items():
        if k in ("x_m", "y_m"):
            dims = ("time", "node")
        elif k in ("housing_x_m", "housing_y_m"):
            dims = ("time",)
        elif k == "state":
            dims = ("time", "state")
        else:
            dims = ("time", "bearing")
        u, ln = _UNITS[k]
        data[k] = (dims, v, {"units": u, "long_name": ln})
    ds = xr.Dataset(data, coords=coords, attrs=attrs)
    return ds


def _empty_block(system, n_state, store_state):
    nb = len(system.model.bearings)
    nn = system.model.n_nodes
    d = {"x_m": np.zeros((0, nn)), "y_m": np.zeros((0, nn))}
    for k in ("ring_x_m", "ring_y_m", "journal_rel_x_m", "journal_rel_y_m", "ring_speed_ratio",
              "inner_eccentricity_ratio", "outer_eccentricity_ratio"):
        d[k] = np.zeros((0, nb))
    if system.thermal_ode is not None:
        d.update({k: np.zeros((0, nb)) for k in TEMPERATURE_VARIABLES})
    d["housing_x_m"] = np.zeros(0)
    d["housing_y_m"] = np.zeros(0)
    if store_state:
        d["state"] = np.zeros((0, n_state))
    return d


def _profile_or_error(profile) -> SpeedProfile:
    if isinstance(profile, SpeedProfile):
        return profile
    if isinstance(profile, (int, float)):
        return ConstantSpeed(float(profile))  # rad/s
    if isinstance(profile, (tuple, list)) and len(profile) == 2:
        return TableProfile(tuple(profile[0]), tuple(profile[1]))
    raise AnalysisInputError(
        "profile: expected a SpeedProfile (ConstantSpeed, LinearProfile, TableProfile), a "
        f"speed in rad/s or a (times_s, speeds_rad_s) pair (got {type(profile).__name__})")


def run_up(model: Model, profile, *, duration_s: float,
           solver: SolverOptions | str | None = None, output: OutputOptions | None = None,
           stop: StopConditions | None = None, modal_reduction: float | None = None,
           unbalance_offset_m: float | None = None,
           housing_excitation: HousingExcitation | None = None,
           initial_state: np.ndarray | None = None, film_options=None,
           angular_acceleration_term: bool = True,
           progress: Callable[[dict], None] | None = None,
           interrupts: DeferredInterrupts | None = None,
           thermal_speed_rad_s: float | None = None, thermal: str | None = None,
           **flat) -> RunUpResult:
    """Integrate the nonlinear rotor-bearing equations along a speed profile.

    With the lumped thermal model (``thermal.model = "lumped"``) the thermal state follows the
    rotor speed quasi-statically (default): before the run the thermal equilibrium is solved on
    a grid of speeds over the profile's range (`thermal_grid`, continued from the lowest
    speed), and the right-hand side takes every film's clearance and viscosity at the current
    speed from cubic splines through them (docs/thermal.md, "Run-ups"). With
    `thermal_speed_rad_s` the films are instead frozen for the whole run at the thermal state
    of that one speed. With ``thermal="dynamic"`` the film and ring temperatures are states,
    integrated from the thermal equilibrium at the first speed (the dataset gets
    ``*_film_temperature_c``, ``ring_temperature_c``); its attribute ``thermal_state`` says which.

    Parameters
    ----------
    model : Model
    profile : SpeedProfile, float [rad/s] or (times_s, speeds_rad_s)
        Prescribed rotor speed; the integrator lands exactly on every knot.
    duration_s : float
        Simulated time [s].
    solver : SolverOptions, method name or RosenbrockMethod, optional
        Method ('rodas4p' default, 'ros34pw2'), rtol, atol [m], max_steps, h_max_s,
        jac_reuse, chunking (`transient.options.SolverOptions`).
    output : OutputOptions, optional
        What to save: sample_rate_hz, store_state, out_path (stream into this NetCDF file
        while integrating: after every chunk the file is valid and holds all samples so far;
        at the end its attributes carry the final status), keep_in_memory (False: memory
        stays flat, `.dataset` reads the file lazily), spool_dir.
    stop : StopConditions, optional
        min_film_thickness_um (default 1.0: contact), eccentricity_limit (default None): stop
        (status 'event') when a film first gets thinner / more eccentric than that; None
        disables a limit. The message and the `event_*` attributes say where and when.
    modal_reduction : float, optional
        Keep the free-free rotor modes up to this frequency [Hz] (None: all FE DOFs). Check
        convergence with `modal_convergence`.
    unbalance_offset_m : float, optional
        None: the model's unbalances. A number e: every disk gets m_disk e, at the phase the
        model gives that disk (0 otherwise) — the same offset on every disk, in phase.
    housing_excitation : HousingExcitation, optional
    initial_state : array, optional
        Full state vector; default: static equilibrium at the starting speed.
    progress : callable(dict), optional
        Called after each chunk with t_s, duration_s, speed_hz, fraction, wall_s, eta_s.
    angular_acceleration_term : bool
        Include the Omega' Ga q term of the rotor equation (default; docs/runup.md, "The
        Omega' term"). False gives the equations without it, for comparison only.
    interrupts : DeferredInterrupts, optional
        Signals that stop the run at the next safe point (between chunks, with the samples so
        far in memory and in the file): status 'interrupted', `.interrupt_signal` set. Default:
        SIGINT only (Ctrl-C), installed around the chunk loop in the main thread (a Ctrl-C
        during the set-up raises KeyboardInterrupt as usual); a SIGINT that arrives after the
        last chunk is re-delivered on return. The `turbodyn
        runup` command passes its own, entered before the model is loaded, for SIGINT, SIGTERM
        and SIGHUP. A KeyboardInterrupt raised by `progress` also stops the run (SIGINT).
    **flat
        The fields of the option objects as keywords (`rtol=1e-6`, `method='ros34pw2'`,
        `sample_rate_hz=...`, `min_film_thickness_um=...`, ...), applied on top of `solver`,
        `output` and `stop`: the older flat call style, kept for compatibility.

    Returns
    -------
    RunUpResult
        `.dataset` (schema: docs/runup.md), `.status` ('completed' | 'event' | 'interrupted' |
        'failed'), `.message`, `.stats` (n_accepted, n_rejected, n_rhs, n_jacobian, n_lu),
        `.wall_time_s`.
    """
    from ..bearings.film import FilmOptions
    solver, output, stop = _options(solver, output, stop, flat)
    rtol, atol = solver.rtol, solver.atol
    sample_rate_hz = output.sample_rate_hz
    method = solver.method_name
    film_options = film_options or FilmOptions()
    prof = _profile_or_error(profile)
    duration_s = as_float(duration_s, "duration_s", "s")
    if not (math.isfinite(duration_s) and duration_s > 0):
        raise AnalysisInputError(f"duration_s: must be > 0 s (got {duration_s})")
    tk, wk, pk = prof.arrays(duration_s)
    from .thermal import DynamicThermal
    model, qs, thermal_note = thermal_state(model, wk, thermal_speed_rad_s, film_options,
                                            mode=thermal)
    dyn = qs if isinstance(qs, DynamicThermal) else None
    qs = None if dyn is not None else qs
    system = build_system(model, modal_cutoff_hz=modal_reduction,
                          unbalance_offset_m=unbalance_offset_m, housing=housing_excitation,
                          n_knots=tk.size, film_options=film_options,
                          angular_acceleration_term=angular_acceleration_term, thermal=qs,
                          thermal_ode=dyn)
    films = system.films.films
    names = [f"bearing {f.bearing}, {f.film} film" for f in films]
    stop_ratio, stop_which = stop.stop_ratios([f.clearance_m for f in films], names)
    if qs is not None or dyn is not None:  # stop radii at the current hot clearances
        for c in (qs.clearance_m if qs is not None else ()):  # all must leave room for h_min
            stop.stop_ratios(c, names)
        system.set_thermal_stops(None if stop.min_film_thickness_um is None
                                 else stop.min_film_thickness_um * 1e-6, stop.eccentricity_limit)
    elif stop.active:
        system.set_stop_radii(stop_ratio * np.array([f.clearance_m for f in films]))
    system.set_profile(tk, wk, pk)
    omega0 = float(wk[0])
    if initial_state is None:
        if omega0 <= 0:
            raise AnalysisInputError("the profile starts at 0 Hz: there is no hydrodynamic static "
                                     "equilibrium to start from; pass initial_state")
        y0 = equilibrium_state(system, omega0, film_options)
    else:
        y0 = as_float_array(initial_state, "initial_state", "SI units").copy()
        if y0.shape != (system.n_state,):
            raise AnalysisInputError(f"initial_state: expected shape ({system.n_state},), "
                                     f"got {y0.shape}")
    if dyn is not None:  # every hot clearance at the starting temperatures leaves room for h_min
        stop.stop_ratios(system.film_clearances_m(omega0, y0[None, :])[0], names)
    omega_ref = max(float(np.max(wk)), TWO_PI * 10.0)
    atol_vec = absolute_tolerances(system, atol, omega_ref)
    sample_dt = 1.0 / float(sample_rate_hz)
    rhs, jac, event = system.kernels()
    it = rb.Integration(rhs, jac, y0, 0.0, duration_s, pf=system.pf, pi=system.pi,
                        event=event if stop.active else None,
                        tstops=tk[1:-1], rtol=rtol, atol=atol_vec, sample_dt=sample_dt,
                        h0=min(1e-7, sample_dt), h_max=solver.h_max_s,
                        max_steps=solver.max_steps, chunk_s=min(solver.chunk_s, duration_s),
                        chunk_wall_s=solver.chunk_wall_s, n_second_order=system.n_positions,
                        jac_dt=True, method=solver.rosenbrock_method, jac_reuse=solver.jac_reuse)
    out_path, spool_dir = output.out_path, output.spool_dir
    keep_in_memory, store_state = output.keep_in_memory, output.store_state
    base_attrs = _base_attrs(model, system, prof, sample_rate_hz, rtol, atol, modal_reduction,
                             duration_s, stop, housing_excitation, method)
    base_attrs["thermal_state"] = thermal_note
    own_guard = interrupts is None
    guard = DeferredInterrupts() if own_guard else interrupts
    # within `guard`, SIGINT (and the caller's signals) only set guard.received: the loop
    # looks at it between chunks, where the buffer and the file hold whole blocks
    with guard if own_guard else contextlib.nullcontext():
        out = _integrate(it, system, model, prof, duration_s, base_attrs, out_path, spool_dir,
                         keep_in_memory, store_state, housing_excitation,
                         (stop, stop_ratio, stop_which), progress, guard)
    if own_guard and guard.received is not None and out[-1] is None:
        # the signal came after the last chunk: the run is complete; deliver it as usual
        log.info("%s after the last chunk: delivered on return", guard.name)
        signal.raise_signal(guard.received)
    ds, status, message, stats, wall, path, sig = out
    res = RunUpResult(ds, status, message, stats, wall, system, it.y.copy(), float(it.t))
    res.path = path
    res.interrupt_signal = sig
    return res


def _options(solver, output, stop, flat):
    """The option objects of `run_up`, with the flat keywords (`rtol=...`) applied on top."""
    import dataclasses
    unknown = set(flat) - set(SOLVER_FIELDS) - set(OUTPUT_FIELDS) - set(STOP_FIELDS)
    if unknown:
        raise TypeError(f"run_up() got unexpected keyword argument(s) {sorted(unknown)}")
    solver = SolverOptions.of(solver)
    output = OutputOptions() if output is None else output
    stop = StopConditions() if stop is None else stop
    for name, obj, cls in (("solver", solver, SolverOptions), ("output", output, OutputOptions),
                           ("stop", stop, StopConditions)):
        if not isinstance(obj, cls):
            raise AnalysisInputError(f"{name}: expected a {cls.__name__} (got {obj!r})")
    sk = {k: v for k, v in flat.items() if k in SOLVER_FIELDS}
    ok = {k: v for k, v in flat.items() if k in OUTPUT_FIELDS}
    tk = {k: v for k, v in flat.items() if k in STOP_FIELDS}
    return (dataclasses.replace(solver, **sk) if sk else solver,
            dataclasses.replace(output, **ok) if ok else output,
            dataclasses.replace(stop, **tk) if tk else stop)


def _integrate(it, system, model, prof, duration_s, base_attrs, out_path, spool_dir,
               keep_in_memory, store_state, housing_excitation, stop_info, progress, guard):
    """The chunk loop of `run_up`: samples to the sink (memory, file), progress, safe-point
    checks of `guard`; then the final attributes and the dataset. Returns (dataset, status,
    message, stats, wall, path, signal that stopped the run or None)."""
    writer = None
    if out_path is not None:
        template = _dataset(system, _empty_block(system, system.n_state, store_state),
                            np.zeros(0), np.zeros(0), np.zeros(0),
                            base_attrs | {"status": "running", "message": "running",
                                          "wall_time_s": 0.0}
                            | {f"stats_{k}": 0 for k in rb.STAT_NAMES})
        writer = NetCDFStream(out_path, netcdf_ready(template, model, _settings(base_attrs)))
    sink = SampleSink(spool_dir, keep=keep_in_memory, writer=writer)

    def emit(tb, yb):
        om = prof.speed_rad_s(tb, duration_s)
        block = derived_outputs(system, tb, yb, om, housing_excitation)
        if store_state:
            block["state"] = yb
        block["time_s"] = tb
        block["time"] = tb
        block["speed_hz"] = om / TWO_PI
        block["rotor_angle_rad"] = prof.angle_rad(tb, duration_s)
        sink.append(block)

    status, message = "failed", ""
    t_wall0 = time.perf_counter()
    t_last = -np.inf
    stop_signal = None
    try:
        if guard.received is None:  # (a signal before the start: integrate nothing)
            for tb, yb in it.blocks():
                emit(tb, yb)
                t_last = tb[-1]
                if guard.received is not None and it.code == rb.CONTINUE:
                    break  # safe point (and no progress output after SIGHUP closed the tty)
                if progress is not None:
                    wall = time.perf_counter() - t_wall0
                    frac = it.t / duration_s
                    progress({"t_s": it.t, "duration_s": duration_s,
                              "speed_hz": float(prof.speed_rad_s(it.t, duration_s)) / TWO_PI,
                              "fraction": frac, "wall_s": wall,
                              "eta_s": wall * (1 - frac) / frac if frac > 0 else float("nan")})
                if guard.received is not None and it.code == rb.CONTINUE:
                    break  # safe point: every sample of the chunk is stored
        if guard.received is not None and it.code == rb.CONTINUE:
            stop_signal = guard.received
            status, message = "interrupted", _interrupt_message(guard.name, t_last)
        else:
            status, message = it.status, it.message
    except KeyboardInterrupt:  # raised by `progress` (after the chunk's samples are stored)
        stop_signal = int(signal.SIGINT)
        status, message = "interrupted", _interrupt_message("KeyboardInterrupt", t_last)
    except Exception as exc:  # keep what was computed; report the failure as data
        status = "failed"
        message = f"{type(exc).__name__}: {exc}"
        log.exception("run-up failed")
    wall = time.perf_counter() - t_wall0
    event_attrs = {}
    if status == "event":
        tev = float(it.event_time)
        y_ev = it.y
        sp = float(prof.speed_rad_s(tev, duration_s)) / TWO_PI
        ev = derived_outputs(system, np.array([tev]), y_ev[None, :], np.array([sp * TWO_PI]),
                             housing_excitation)  # where: the numpy film positions
        films = system.films_at(np.array([sp * TWO_PI]), y_ev[None, :])  # hot clearances there
        hot = system.thermal is not None or system.thermal_ode is not None
        films = tuple(f if not hot else
                      dataclasses.replace(f, clearance_m=float(f.clearance_m[0]),
                                          viscosity_pa_s=float(f.viscosity_pa_s[0]))
                      for f in films)
        stop, ratio, which = stop_info
        if hot:
            ratio, which = stop.stop_ratios([f.clearance_m for f in films])
        message, event_attrs = stop.report(
            films, [ev[f"{f.film}_eccentricity_ratio"][0, f.bearing_index] for f in films],
            ratio, which, tev, sp, duration_s,
            float(prof.speed_rad_s(duration_s, duration_s)) / TWO_PI)
        if t_last < tev:  # the state at the event as the last sample
            emit(np.array([tev]), y_ev[None, :].copy())
    sink.close()
    if status == "failed":
        log.warning("run-up %s: %s", status, message)
    elif status != "completed":  # an outcome (event, interrupt): in the result, said once by callers
        log.info("run-up %s: %s", status, message)
    stats = it.stats_dict()
    attrs = base_attrs | {"status": status, "message": message, "wall_time_s": float(wall)}
    attrs.update({f"stats_{k}": v for k, v in stats.items()})
    attrs.update(event_attrs)
    path = None
    if writer is not None:
        path = writer.close(netcdf_ready(xr.Dataset(attrs=attrs), model,
                                         _settings(base_attrs)).attrs)
    if keep_in_memory:
        if sink.n:
            arrays = sink.arrays()
        else:
            arrays = _empty_block(system, system.n_state, store_state)
            arrays |= {k: np.zeros(0) for k in ("time_s", "speed_hz", "rotor_angle_rad")}
        t = arrays.pop("time_s")
        arrays.pop("time", None)
        arrays.pop("speed_hz")
        arrays.pop("rotor_angle_rad")
        omega = prof.speed_rad_s(t, duration_s)
        phi = prof.angle_rad(t, duration_s)
        ds = _dataset(system, arrays, t, omega, phi, attrs)
    else:  # samples stay on disk; the dataset reads them lazily
        ds = xr.open_dataset(path, engine="scipy")
    return ds, status, message, stats, wall, path, stop_signal


def _interrupt_message(cause: str | None, t_last: float) -> str:
    """'interrupted by SIGTERM at t = 0.006 s (the last sample)': the stop time is the last
    stored sample's (repr: exact, never rounded past it)."""
    if not np.isfinite(t_last):
        return f"interrupted by {cause} before the first sample"
    return f"interrupted by {cause} at t = {float(t_last)!r} s (the last sample)"


def _base_attrs(model, system, prof, sample_rate_hz, rtol, atol, modal_reduction, duration_s,
                stop, housing_excitation, method="rodas4p") -> dict:
    return {"analysis": "runup", "sample_rate_hz": float(sample_rate_hz), "rtol": float(rtol),
            "atol": float(atol), "method": method,
            "angular_acceleration_term": "on" if system.angular_acceleration_term else "off",
            "modal_reduction": ("none" if modal_reduction is None else
                                f"{modal_reduction:g} Hz, {system.ng} modes"),
            "profile": prof.describe(), "duration_s": duration_s,
            "eccentricity_limit": (float(stop.eccentricity_limit)
                                   if stop.eccentricity_limit is not None else 0.0),
            "min_film_thickness_um": (float(stop.min_film_thickness_um)
                                      if stop.min_film_thickness_um is not None else 0.0),
            "unbalance": json.dumps(system.unbalance_info),
            "housing_excitation": (json.dumps(housing_excitation.__dict__)
                                   if housing_excitation is not None else "none"),
            "turbodyn_version": __version__,
            "model_name": model.name,
            "model_toml": getattr(model, "source_text", "") or "",
            "created_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")}


def _settings(attrs) -> dict:
    return {k: attrs[k] for k in ("sample_rate_hz", "rtol", "atol", "profile",
                                  "modal_reduction", "duration_s") if k in attrs}


def netcdf_ready(ds: xr.Dataset, model=None, settings=None) -> xr.Dataset:
    """`ds` as `results_io.save_dataset` writes it (netCDF-3 types, provenance attributes)."""
    from ..results_io import _attr, provenance_attrs
    out = ds.copy()
    for name in list(out.coords):
        c = out.coords[name]
        attrs = {k: _attr(v) for k, v in c.attrs.items()}
        vals = c.values.astype(np.int32) if c.dtype.kind == "i" else c.values
        out.coords[name] = (c.dims, vals, attrs)
    out.attrs = provenance_attrs({k: _attr(v) for k, v in ds.attrs.items()}, model, settings)
    return out


def save_runup(ds: xr.Dataset, path, model=None) -> Path:
    """Write a run-up dataset to NetCDF with provenance (`turbodyn.results_io.save_dataset`)."""
    from ..results_io import save_dataset

    path = Path(path)
    settings = {k: ds.attrs[k] for k in ("sample_rate_hz", "rtol", "atol", "profile",
                                         "modal_reduction", "duration_s") if k in ds.attrs}
    return save_dataset(ds, path, model, settings=settings)


def modal_convergence(model: Model, profile, cutoffs_hz, *, reference_cutoff_hz=None, **kw):
    """Run the same run-up with several modal cut-offs (and all DOFs when
    reference_cutoff_hz is None) and report the largest node-displacement difference of each,
    relative to the reference's largest displacement. Returns a dict cutoff -> relative
    difference (plus 'n_modes')."""
    ref = run_up(model, profile, modal_reduction=reference_cutoff_hz, **kw).dataset
    scale = float(np.nanmax(np.hypot(ref.x_m, ref.y_m)))
    out = {}
    for f in cutoffs_hz:
        r = run_up(model, profile, modal_reduction=f, **kw)
        d = float(np.nanmax(np.hypot(r.dataset.x_m - ref.x_m, r.dataset.y_m - ref.y_m)))
        out[float(f)] = {"relative_difference": d / scale, "n_modes": r.system.ng}
    return out
