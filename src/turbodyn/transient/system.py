"""The nonlinear rotor-bearing equations packed into flat arrays, with compiled RHS and Jacobian.

State vector y (n = 2 np + n_spin, np = ng + 2 n_ring positions):

    y = [ q (ng) | ring X, Y (2 per ring) | q' (ng) | ring X', Y' (2 per ring) | Omega_r (1 per full-floating ring) ]

positions first, then their velocities in the same order (P' = V exactly, which the integrator
uses to condense its linear systems), then the ring spin speeds; with the dynamic thermal
state (`run_up(..., thermal="dynamic")`) then the temperatures [C] of every film (film-table
order) and every ring (`RotorSystem.temperature_slice`; `_thermal_ode_kernels.py`).

q are the rotor generalized coordinates: all 4N FE DOFs (T = I), or mass-normalised free-free
modal coordinates (rotor DOFs = T q, T the kept modes). With Mg = T^T M T, Kg = T^T K T,
Gg = T^T G T, Gag = T^T Ga T:

    Mg q'' + Omega(t) Gg q' + (Kg + Omega'(t) Gag) q = T^T (f_gravity + f_unbalance(t) + sum_b f_b)
    m_r R''        = -F_inner + F_outer + m_r g
    I_r Omega_r'   = torque_outer(inner film, on the ring) + torque_inner(outer film, on the ring)

A floating ring bearing b at node n: the journal (x, y) = rows of T of node n; the inner film is
the journal relative to the ring with surface speeds (Omega, Omega_r); the outer film is the ring
relative to the housing u_h(t) with speeds (Omega_r, 0); semi-floating rings have Omega_r = 0 and
no spin state. A plain bearing is one film, journal relative to the housing, speeds (Omega, 0).
A linear bearing is F = -K(Omega)(x - u_h) - C(Omega)(x' - u_h').

The rotor speed Omega(t) is a prescribed piecewise-linear profile (knots t_k, Omega_k, with the
rotor angle phi_k at the knots); `seg` selects the piece (the integrator guarantees no step
straddles a knot). Ga is the angular-acceleration matrix of `fe.timoshenko`
(docs/runup.md, "The Omega' term"); `angular_acceleration_term=False` packs zeros in its place
(the equations without it, for comparisons). Unbalance (dissertation eq. 2.2), per unbalance
m e at phase delta: Fx = m e (phi'^2 cos(phi+delta) + phi'' sin(phi+delta)),
Fy = m e (phi'^2 sin(phi+delta) - phi'' cos(phi+delta)). Housing (engine) excitation: u_h = (ax cos(w t + px), ay cos(w t + py)),
the same for every bearing housing.

Which bodies every film couples and which speeds it sees comes from the film table
(`turbodyn.bearings.film_table`), packed into the arrays here; the compiled right-hand side,
Jacobian and eccentricity event (`_system_kernels.py`) loop over its rows and evaluate each
film through the one film-model dispatch (`bearings._film_kernels.film_model_forces` /
`film_model_jacobian`): the product has one film kernel. This module is the Python side: it
builds the packed arrays (`build_system`) and describes the state layout (`RotorSystem`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .._args import as_float
from ..bearings.film_table import (Body, FilmEntry, FilmTable, Speed, film_table,
                                   require_compiled_film_models)
from ..errors import AnalysisInputError
from ..fe.assemble import DOFS_PER_NODE, assemble_rotor, gravity_load
from ..model.components import LinearBearing, Model
from ._system_kernels import (BI, BI_TABLE, BI_TABLE_N, BI_TYPE, LP_C, LP_K, NBPAR, NRPAR,
                              O_AG, O_AGA, O_AGRAV, O_BPAR, O_EVT, O_FILMS, O_FPAR, O_GRAV, O_HOUS,
                              O_KNOT, O_KSEG, O_MTB, O_RING, O_TB, O_UNB, P_ARC, P_BEARINGS, P_HOUSING,
                              P_NB, P_NFILM, P_NG, P_NKNOT, P_NRING, P_NSPIN, P_NSTATE, P_NUNB,
                              P_RMODE, RP_INV_INERTIA, RP_INV_MASS, O_AK)
from ._thermal_kernels import (O_TH, P_NTH, TH_ELIM, TH_HMIN, eccentricity_event_thermal,
                               rotor_jac_thermal, rotor_rhs_thermal)
from ._thermal_ode_kernels import (O_TD, P_NTEMP, TD_ELIM, TD_HMIN, eccentricity_event_dynamic,
                                   rotor_jac_dynamic, rotor_rhs_dynamic)
# the compiled kernels, under the names the integrator and the tests use
from ._system_kernels import BT_FRB_FULL as BT_FRB_FULL  # noqa: F401
from ._system_kernels import BT_FRB_SEMI as BT_FRB_SEMI  # noqa: F401
from ._system_kernels import BT_LINEAR as BT_LINEAR  # noqa: F401
from ._system_kernels import BT_PLAIN as BT_PLAIN  # noqa: F401
from ._system_kernels import eccentricity_event as eccentricity_event  # noqa: F401
from ._system_kernels import profile_at as profile_at  # noqa: F401
from ._system_kernels import rotor_jac as rotor_jac  # noqa: F401
from ._system_kernels import rotor_rhs as rotor_rhs  # noqa: F401


@dataclass(frozen=True)
class HousingExcitation:
    """Harmonic base motion of every bearing housing (engine excitation).

    u_x = amplitude_x cos(w t + phase_x), u_y = amplitude_y cos(w t + phase_y), with
    w = frequency_rad_s, or w = engine_order * engine_speed_rad_s (rad/s like the rest of the
    Python API: `turbodyn.units.hz(f)`, `rpm(n)` convert).
    """

    amplitude_x_m: float = 0.0
    amplitude_y_m: float = 0.0
    frequency_rad_s: float | None = None
    engine_order: float | None = None
    engine_speed_rad_s: float | None = None
    phase_x_rad: float = 0.0
    phase_y_rad: float = 0.0

    @property
    def omega_rad_s(self) -> float:
        if self.frequency_rad_s is not None:
            if self.engine_order is not None:
                raise AnalysisInputError("housing_excitation: give frequency_rad_s or "
                                         "engine_order with engine_speed_rad_s, not both")
            return float(self.frequency_rad_s)
        if self.engine_order is None or self.engine_speed_rad_s is None:
            raise AnalysisInputError("housing_excitation: frequency_rad_s, or engine_order and "
                                     "engine_speed_rad_s, are required")
        return float(self.engine_order) * float(self.engine_speed_rad_s)


@dataclass
class RotorSystem:
    """The packed equations of one model (see the module docstring)."""

    model: Model
    pf: np.ndarray
    pi: np.ndarray
    T: np.ndarray                 # rotor DOFs = T q   (4N x ng)
    n_state: int
    ng: int
    ring_bearings: tuple[int, ...]   # bearing index of each ring
    spin_bearings: tuple[int, ...]   # bearing index of each spin state
    bearing_types: tuple[int, ...]
    films: FilmTable | None = None   # the film table the arrays were packed from
    modal_cutoff_hz: float | None = None
    modal_frequencies_hz: np.ndarray | None = None
    unbalance_info: list = field(default_factory=list)
    angular_acceleration_term: bool = True  # the Omega' Ga q term is in the equations
    thermal: object = None  # transient.thermal.QuasiStaticThermal: film properties vs speed
    thermal_ode: object = None  # transient.thermal.DynamicThermal: temperatures as states

    @property
    def n_temperatures(self) -> int:
        """Temperature states (dynamic thermal state: films, then rings; else 0)."""
        return 0 if self.thermal_ode is None else self.thermal_ode.n_temperatures

    @property
    def temperature_slice(self) -> slice:
        """The temperature states [C] in the state vector (the last n_temperatures)."""
        return slice(self.n_state - self.n_temperatures, self.n_state)

    # slices of the state
    @property
    def sl_q(self):
        return slice(0, self.ng)

    @property
    def n_positions(self) -> int:
        return self.ng + 2 * len(self.ring_bearings)

    @property
    def sl_v(self):
        return slice(self.n_positions, self.n_positions + self.ng)

    def ring_index(self, b: int) -> int:
        return self.ring_bearings.index(b)

    def ring_pos_cols(self, k: int) -> tuple[int, int]:
        c = self.ng + 2 * k
        return c, c + 1

    def ring_vel_cols(self, k: int) -> tuple[int, int]:
        c = self.n_positions + self.ng + 2 * k
        return c, c + 1

    def spin_col(self, s: int) -> int:
        return 2 * self.ng + 4 * len(self.ring_bearings) + s

    def body_motion(self, body, bearing: int, ring: int, rotor: np.ndarray, Y: np.ndarray,
                    housing) -> tuple:
        """(x, y, vx, vy) of a film table body over samples: the journal of `bearing` (from the
        physical rotor DOFs `rotor` = (positions, velocities), each (m, 4N)), ring `ring` (from
        the states Y (m, n_state)), or the housing (`housing` = (ux, uy, vx, vy))."""
        if body == Body.JOURNAL:
            row = DOFS_PER_NODE * (self.model.bearings[bearing].node - 1)
            q, v = rotor
            return q[:, row], q[:, row + 1], v[:, row], v[:, row + 1]
        if body == Body.RING:
            cx, cy = self.ring_pos_cols(ring)
            vx, vy = self.ring_vel_cols(ring)
            return Y[:, cx], Y[:, cy], Y[:, vx], Y[:, vy]
        return housing

    def film_position(self, film: FilmEntry, rotor_q, Y, ux, uy) -> tuple:
        """Relative (x, y) of a film's inner body over samples (positions only: `rotor_q` the
        physical rotor DOFs (m, 4N), `Y` the states, (ux, uy) the housing)."""
        xy = []
        for body in (film.inner_body, film.outer_body):
            if body == Body.JOURNAL:
                row = DOFS_PER_NODE * (film.node - 1)
                xy.append((rotor_q[:, row], rotor_q[:, row + 1]))
            elif body == Body.RING:
                c = self.ng + 2 * film.ring
                xy.append((Y[:, c], Y[:, c + 1]))
            else:
                xy.append((ux, uy))
        (xi, yi), (xo, yo) = xy
        return xi - xo, yi - yo

    def film_motion(self, film: FilmEntry, rotor, Y, omega, housing) -> tuple:
        """Film of the table over samples: relative (x, y, vx, vy) of its inner body, and its
        surface speeds (omega_inner, omega_outer); see `body_motion` for the arguments."""
        inner = self.body_motion(film.inner_body, film.bearing_index, film.ring, rotor, Y,
                                 housing)
        outer = self.body_motion(film.outer_body, film.bearing_index, film.ring, rotor, Y,
                                 housing)

        def speed(src):
            if src == Speed.ROTOR:
                return omega
            if src == Speed.RING:
                return Y[:, self.spin_col(film.spin)]
            return np.zeros_like(omega)

        rel = tuple(a - b for a, b in zip(inner, outer))
        return rel + (speed(film.inner_speed), speed(film.outer_speed))

    def set_profile(self, t_knots, w_knots, phi_knots):
        o = int(self.pi[O_KNOT])
        nk = int(self.pi[P_NKNOT])
        if len(t_knots) != nk:
            raise ValueError("profile knots changed in number")
        self.pf[o:o + nk] = t_knots
        self.pf[o + nk:o + 2 * nk] = w_knots
        self.pf[o + 2 * nk:o + 3 * nk] = phi_knots
        # the stiffness of each piece with the angular-acceleration term folded in:
        # AK + Omega'_piece AGA, Omega'_piece as `profile_at` computes it
        t = np.asarray(t_knots, dtype=float)
        w = np.asarray(w_knots, dtype=float)
        ng = self.ng
        AK = self.pf[int(self.pi[O_AK]):int(self.pi[O_AK]) + ng * ng]
        AGA = self.pf[int(self.pi[O_AGA]):int(self.pi[O_AGA]) + ng * ng]
        ok = int(self.pi[O_KSEG])
        for s in range(nk - 1):
            omd = (w[s + 1] - w[s]) / (t[s + 1] - t[s])
            self.pf[ok + s * ng * ng:ok + (s + 1) * ng * ng] = AK + omd * AGA

    def set_stop_radii(self, radii_m):
        """Stop radius of every film (film table order) [m]: the eccentricity event fires when
        a film's relative displacement reaches it (inf: never)."""
        r = np.broadcast_to(np.asarray(radii_m, dtype=float), (self.films.n_films,))
        o = int(self.pi[O_EVT])
        self.pf[o:o + r.size] = r * r  # the event compares squares

    def kernels(self) -> tuple:
        """(rhs, jac, event) of the integrator for this system: the quasi-static thermal
        variants (`_thermal_kernels.py`) when it has a thermal block, else the plain ones."""
        if self.thermal_ode is not None:
            return rotor_rhs_dynamic, rotor_jac_dynamic, eccentricity_event_dynamic
        if self.thermal is None:
            return rotor_rhs, rotor_jac, eccentricity_event
        return rotor_rhs_thermal, rotor_jac_thermal, eccentricity_event_thermal

    def set_thermal_stops(self, min_film_thickness_m: float | None,
                          eccentricity_limit: float | None):
        """The stop limits of the event with the quasi-static thermal state: the stop radius of
        a film is min(C(Omega) - h_min, e_lim C(Omega)) at the hot clearance C(Omega)."""
        if self.thermal_ode is not None:  # the same rule at the clearance of the temperatures
            o, hmin, elim = int(self.pi[O_TD]), TD_HMIN, TD_ELIM
        else:
            o, hmin, elim = int(self.pi[O_TH]), TH_HMIN, TH_ELIM
        self.pf[o + hmin] = -1.0 if min_film_thickness_m is None else float(min_film_thickness_m)
        self.pf[o + elim] = -1.0 if eccentricity_limit is None else float(eccentricity_limit)

    def film_clearances_m(self, omega_rad_s, Y=None) -> np.ndarray:
        """(m, n_films) clearance of every film at the rotor speeds `omega_rad_s` (m,): the hot
        clearances of the quasi-static thermal state, of the temperatures of the states Y
        (m, n_state) with the dynamic one, else the film table's."""
        om = np.atleast_1d(np.asarray(omega_rad_s, dtype=float))
        if self.thermal_ode is not None:
            return self.thermal_ode.properties(np.atleast_2d(Y)[:, self.temperature_slice])[0]
        if self.thermal is None:
            c = np.array([f.clearance_m for f in self.films.films])
            return np.broadcast_to(c, (om.size, c.size))
        return self.thermal.at(om)[0]

    def films_at(self, omega_rad_s, Y=None) -> tuple:
        """The film table's rows with the clearances and viscosities at the rotor speeds
        `omega_rad_s` (arrays of their length; the rows themselves without a thermal state);
        with the dynamic thermal state, at the temperatures of the states Y (m, n_state)."""
        if self.thermal is None and self.thermal_ode is None:
            return self.films.films
        import dataclasses
        if self.thermal_ode is not None:
            c, mu = self.thermal_ode.properties(np.atleast_2d(Y)[:, self.temperature_slice])
        else:
            c, mu = self.thermal.at(np.asarray(omega_rad_s, dtype=float))
        return tuple(dataclasses.replace(f, clearance_m=c[:, m], viscosity_pa_s=mu[:, m])
                     for m, f in enumerate(self.films.films))


def free_free_modes(model: Model, cutoff_hz: float):
    """Mass-normalised free-free rotor modes with f <= cutoff_hz (rigid modes included)."""
    import scipy.linalg as sla
    rot = assemble_rotor(model)
    w2, phi = sla.eigh(rot.K, rot.M)
    w2 = np.clip(w2, 0.0, None)
    f = np.sqrt(w2) / (2.0 * math.pi)
    keep = f <= cutoff_hz * (1.0 + 1e-9)
    # keep degenerate pairs together: include a mode within 1e-6 relative of a kept one
    if keep.any():
        fmax = f[keep].max()
        keep |= np.abs(f - fmax) <= 1e-6 * max(fmax, 1.0)
    return f[keep], phi[:, keep]


def resolve_unbalances(model: Model, unbalance_offset_m: float | None):
    """List of (node, m e [kg m], phase [rad], label) used by the run."""
    out = []
    if unbalance_offset_m is None:
        for u in model.unbalances:
            d = model.disk(u.disk)
            out.append((d.node, float(u.magnitude_kg_m), float(u.phase_rad), u.name))
        return out
    e = as_float(unbalance_offset_m, "unbalance_offset_m", "m")
    if not math.isfinite(e) or e < 0:
        raise AnalysisInputError(f"unbalance_offset_m: must be finite and >= 0 (got {e})")
    phases = {u.disk: u.phase_rad for u in model.unbalances}
    for d in model.disks:
        if e > 0:
            out.append((d.node, d.mass_kg * e, float(phases.get(d.name, 0.0)), d.name))
    return out


def _squared_radii(radii_m, n_films: int) -> np.ndarray:
    r = np.inf if radii_m is None else np.asarray(radii_m, dtype=float)
    r = np.broadcast_to(r, (n_films,))
    return r * r


def build_system(model: Model, *, modal_cutoff_hz: float | None = None,
                 unbalance_offset_m: float | None = None,
                 housing: HousingExcitation | None = None, n_knots: int = 2,
                 film_options=None, stop_radii_m=None,
                 angular_acceleration_term: bool = True,
                 thermal=None, thermal_ode=None) -> RotorSystem:
    """Pack `model` into the arrays of the compiled right-hand side.

    `stop_radii_m`: per film (film table order) the relative displacement [m] at which the
    eccentricity event fires (None: never; `StopConditions.stop_ratios` x clearance).
    `angular_acceleration_term=False` leaves out the Omega' Ga q term (zeros in its block;
    for comparisons with the equations without it)."""
    from ..bearings.film import FilmOptions
    film_options = film_options or FilmOptions()
    if not model.bearings:
        raise AnalysisInputError(f"model {model.name!r} has no bearings: a run-up needs support")
    rot = assemble_rotor(model)
    nr = rot.M.shape[0]
    modal_f = None
    if modal_cutoff_hz is None:
        T = np.eye(nr)
    else:
        modal_cutoff_hz = as_float(modal_cutoff_hz, "modal_reduction", "Hz")
        if not (math.isfinite(modal_cutoff_hz) and modal_cutoff_hz > 0):
            raise AnalysisInputError(f"modal_reduction: cut-off must be > 0 Hz (got {modal_cutoff_hz})")
        modal_f, T = free_free_modes(model, modal_cutoff_hz)
        if T.shape[1] < 4:
            raise AnalysisInputError(
                f"modal_reduction: {modal_cutoff_hz:g} Hz keeps {T.shape[1]} modes; at least the "
                "4 rigid-body modes are needed")
    ng = T.shape[1]
    Mg = T.T @ rot.M @ T
    Kg = T.T @ rot.K @ T
    Gg = T.T @ rot.G @ T
    Minv = np.linalg.inv(Mg)
    AK = Minv @ Kg
    AG = Minv @ Gg
    AGA = Minv @ (T.T @ rot.Ga @ T) if angular_acceleration_term else np.zeros_like(AK)
    agrav = Minv @ (T.T @ gravity_load(model, rot.M))
    g = model.gravity.vector_m_s2

    table = film_table(model)
    require_compiled_film_models(table, "run-up")
    nb = len(model.bearings)
    btypes = [int(k) for k in table.kinds]
    ring_b = [r.bearing_index for r in table.rings]
    spin_b = [r.bearing_index for r in table.rings if r.spin >= 0]
    TB = np.zeros((nb, 2, ng))
    MTB = np.zeros((nb, ng, 2))
    BP = np.zeros((nb, NBPAR))
    RP = np.zeros((len(table.rings), NRPAR))
    tables = []
    bints = np.zeros((nb, BI), dtype=np.int64)
    for b, br in enumerate(model.bearings):
        row = DOFS_PER_NODE * (br.node - 1)
        TB[b, 0] = T[row]
        TB[b, 1] = T[row + 1]
        MTB[b] = Minv @ TB[b].T
        bints[b, BI_TYPE] = btypes[b]
        if isinstance(br, LinearBearing):
            if br.speeds_rad_s is None:
                BP[b, LP_K:LP_K + 4] = np.asarray(br.stiffness_n_m, float).ravel()
                BP[b, LP_C:LP_C + 4] = np.asarray(br.damping_n_s_m, float).ravel()
            else:
                s = np.asarray(br.speeds_rad_s, float)
                kt = np.asarray(br.stiffness_n_m, float).reshape(s.size, 4)
                ct = np.asarray(br.damping_n_s_m, float).reshape(s.size, 4)
                tables.append((b, np.concatenate([s, np.hstack([kt, ct]).ravel()]), s.size))
    for k, r in enumerate(table.rings):
        RP[k, RP_INV_MASS] = 1.0 / r.mass_kg
        if r.spin >= 0:
            RP[k, RP_INV_INERTIA] = 1.0 / r.polar_inertia_kg_m2

    unb = resolve_unbalances(model, unbalance_offset_m)
    # the unbalance forces of all disks as two vectors (rotor_rhs): the force of unbalance u,
    # me_u Omega^2 (cos, sin)(phi + p_u) + me_u Omega' (sin, -cos)(phi + p_u), through
    # MTB_u = Minv T_u^T is  P (Omega^2 cos phi + Omega' sin phi) + Q (Omega^2 sin phi - Omega' cos phi)
    UNB = np.zeros((2, ng))
    for node, me, ph, _ in unb:
        row = DOFS_PER_NODE * (node - 1)
        mtb = Minv @ T[row:row + 2].T  # (ng, 2): columns x, y
        cp, sp = math.cos(ph), math.sin(ph)
        UNB[0] += me * (cp * mtb[:, 0] + sp * mtb[:, 1])
        UNB[1] += me * (-sp * mtb[:, 0] + cp * mtb[:, 1])

    hous = np.zeros(5)
    if housing is not None:
        hous[:] = (housing.amplitude_x_m, housing.amplitude_y_m, housing.phase_x_rad,
                   housing.phase_y_rad, housing.omega_rad_s)

    blocks = [(O_AK, AK.ravel()), (O_AG, AG.ravel()), (O_AGRAV, agrav), (O_TB, TB.ravel()),
              (O_MTB, MTB.ravel()), (O_BPAR, BP.ravel()), (O_UNB, UNB.ravel()),
              (O_KNOT, np.zeros(3 * n_knots)), (O_HOUS, hous), (O_GRAV, np.asarray(g, float)),
              (O_EVT, _squared_radii(stop_radii_m, table.n_films)), (O_AGA, AGA.ravel()),
              (O_KSEG, np.tile(AK.ravel(), max(n_knots - 1, 1))),  # set_profile: + Omega' AGA
              (O_RING, RP.ravel()), (O_FPAR, np.asarray(table.params, float))]
    offs = {}
    parts = []
    pos = 0
    for slot, arr in blocks:
        offs[slot] = pos
        parts.append(arr)
        pos += arr.size
    if thermal is not None:
        offs[O_TH] = pos
        arr = thermal.block()
        parts.append(arr)
        pos += arr.size
    if thermal_ode is not None:
        offs[O_TD] = pos
        arr = thermal_ode.block()
        parts.append(arr)
        pos += arr.size
    for b, arr, ns in tables:
        bints[b, BI_TABLE] = pos
        bints[b, BI_TABLE_N] = ns
        parts.append(arr)
        pos += arr.size
    pf = np.concatenate(parts) if parts else np.zeros(1)
    n_temp = 0 if thermal_ode is None else thermal_ode.n_temperatures
    n_state = 2 * ng + 4 * len(ring_b) + len(spin_b) + n_temp  # temperatures last
    nf = table.n_films
    pi = np.zeros(P_BEARINGS + BI * nb + table.ints.size, dtype=np.int64)
    pi[P_NG], pi[P_NB], pi[P_NRING], pi[P_NSPIN] = ng, nb, len(ring_b), len(spin_b)
    pi[P_NUNB], pi[P_NKNOT], pi[P_HOUSING] = len(unb), n_knots, int(housing is not None)
    pi[P_ARC], pi[P_RMODE] = int(film_options.couette_arc), int(film_options.torque_radius)
    pi[P_NSTATE], pi[P_NFILM] = n_state, nf
    pi[P_NTH] = 0 if thermal is None else thermal.speeds_rad_s.size
    pi[P_NTEMP] = n_temp
    for slot, o in offs.items():
        pi[slot] = o
    pi[P_BEARINGS:P_BEARINGS + BI * nb] = bints.ravel()
    pi[O_FILMS] = P_BEARINGS + BI * nb  # the film table's int rows (FI_* columns)
    pi[pi[O_FILMS]:] = table.ints.ravel()
    return RotorSystem(model, pf, pi, T, n_state, ng, tuple(ring_b), tuple(spin_b),
                       tuple(btypes), table, modal_cutoff_hz, modal_f,
                       [dict(node=n, magnitude_kg_m=me, phase_rad=ph, name=lab)
                        for n, me, ph, lab in unb], bool(angular_acceleration_term), thermal,
                       thermal_ode)
