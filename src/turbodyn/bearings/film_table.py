"""The film table: which bodies every oil film couples, which speeds it sees, what it is made of.

Built once, in Python, from a `Model` (`film_table(model)`), and the only place where bearing
topology is decided. Every consumer (static equilibrium, linearisation, run-up right-hand side
and Jacobian, energy balance, derived outputs) reads it instead of re-deriving "film f of
bearing b lies between journal and ring, sees (Omega, Omega_r), has R = R_j".

One row per film, in model order (bearing by bearing, inner film before outer film):

| field | meaning |
|---|---|
| `bearing`, `bearing_index`, `node` | the bearing (name, index in `model.bearings`, rotor node) |
| `film`, `slot` | 'inner' (slot 0; the only film of a plain bearing) or 'outer' (slot 1) |
| `model` | `FilmModel` code: which kernel evaluates the film (one dispatch, `_film_kernels`) |
| `inner_body`, `outer_body` | `Body`: JOURNAL (the rotor at `node`), RING (the bearing's ring), HOUSING |
| `inner_speed`, `outer_speed` | `Speed` source of each surface: ZERO, ROTOR (Omega), RING (Omega_r) |
| `ring`, `spin` | index of the bearing's ring among all rings / of its spin state among the spinning rings (-1: none) |
| `radius_m`, `length_m`, `clearance_m` | film radius R (inner surface), axial length L, radial clearance C |
| `viscosity_pa_s`, `viscosity_source` | mu, resolved by `model.components.film_viscosity`: 'film' (its own) or 'oil' |
| `params` | the film model's parameter block (layout: the `SP_*` offsets for `FilmModel.SHORT`) |

Packed for compiled code (`FilmTable.ints`, `FilmTable.params`): one int row per film with the
named columns `FI_*` below, and a flat float array holding every film's parameter block at
offset ``ints[f, FI_PAR]`` (``ints[f, FI_NPAR]`` values). A film model with more parameters
(a thermal film, a finite-length grid) gets a longer block; nothing else changes.

Bearing kinds (`BearingKind`, the one type code of every kernel): LINEAR, PLAIN, FRB_FULL,
FRB_SEMI. Rings (`RingEntry`): one per floating ring bearing, mass and polar inertia, whether it
spins.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from enum import IntEnum

import numpy as np

from ..errors import AnalysisInputError
from ..model.components import (Feed, FloatingRingBearing, LinearBearing, Model,
                                PlainJournalBearing, film_viscosity)
from ._reynolds_layout import FED_TABULATED_CAVITATION, TABULATED_CAVITATION

__all__ = ["BearingKind", "Body", "Speed", "FilmModel", "Cavitation", "FilmEntry", "RingEntry",
           "FilmTable", "film_table", "bearing_kind", "centrifugal_head_kg_m",
           "require_compiled_film_models"]


class BearingKind(IntEnum):
    """Type code of a bearing in every compiled kernel."""

    LINEAR = 0
    PLAIN = 1
    FRB_FULL = 2
    FRB_SEMI = 3


class Body(IntEnum):
    """A body a film touches."""

    JOURNAL = 0   # the rotor at the bearing node
    RING = 1      # the bearing's floating ring
    HOUSING = 2   # the (possibly moving) housing


class Speed(IntEnum):
    """Where a film surface's angular speed comes from."""

    ZERO = 0    # housing, or a semi-floating (pinned) ring
    ROTOR = 1   # the rotor speed Omega
    RING = 2    # the spin speed of the bearing's full-floating ring


class FilmModel(IntEnum):
    """Film models; each has one kernel and one parameter block layout."""

    SHORT = 0   # short-bearing (Ocvirk) film, half-Sommerfeld cavitation (docs/film_model.md)
    REYNOLDS = 1  # finite-length Reynolds film: tables of bearings/reynolds_table.py


class Cavitation(IntEnum):
    """Cavitation model of a film (the code in a REYNOLDS parameter block)."""

    HALF_SOMMERFELD = 0
    REYNOLDS_SWIFT_STIEBER = 1
    MASS_CONSERVING = 2


# --- packed int row of a film (FilmTable.ints[f, FI_*]) ------------------------------------
(FI_BEARING, FI_SLOT, FI_MODEL, FI_INNER, FI_OUTER, FI_SPEED_INNER, FI_SPEED_OUTER, FI_RING,
 FI_SPIN, FI_PAR, FI_NPAR) = range(11)
FI_N = 11

# --- parameter block of FilmModel.SHORT (FilmTable.params[ints[f, FI_PAR] + SP_*]) ----------
SP_RADIUS, SP_LENGTH, SP_CLEARANCE, SP_VISCOSITY = range(4)
SP_N = 4

# --- parameter block of FilmModel.REYNOLDS: the SHORT block, then the cavitation code and the
# mesh (RP_*; same first four offsets as SP_*), RP_TABLE (1.0: an interpolation table follows,
# 0.0: none), then from RP_N on the table block of
# `reynolds_table.table_block` (its own offsets TB_*) --------------------------------------------
(RP_RADIUS, RP_LENGTH, RP_CLEARANCE, RP_VISCOSITY, RP_CAVITATION, RP_N_CIRC, RP_N_AXIAL,
 RP_TABLE, RP_SUPPLY, RP_CENTRIFUGAL) = range(10)
RP_N = 10  # RP_SUPPLY: the supply pressure [Pa] of a fed film (0 without a feed);
# RP_CENTRIFUGAL: k [kg/m] of the feed's centrifugal drop k omega_outer^2 (`FilmEntry`)

#: defaults of a reynolds film (the schema leaves them None)
REYNOLDS_DEFAULT_CAVITATION = "mass_conserving"
REYNOLDS_DEFAULT_MESH = (96, 32)

SLOT_NAMES = ("inner", "outer")


@dataclass(frozen=True)
class FilmEntry:
    """One film of the table (see the module docstring for the fields)."""

    bearing: str
    bearing_index: int
    node: int
    film: str
    slot: int
    model: FilmModel
    inner_body: Body
    outer_body: Body
    inner_speed: Speed
    outer_speed: Speed
    ring: int
    spin: int
    radius_m: float
    length_m: float
    clearance_m: float
    viscosity_pa_s: float
    viscosity_source: str
    cavitation: str = "half_sommerfeld"   # the short film's; a reynolds film's resolved model
    mesh: tuple[int, int] | None = None   # (n_circumferential, n_axial) of a reynolds film
    feed: Feed | None = None              # a reynolds film's feed (groove / holes)
    supply_pressure_pa: float = 0.0       # the oil's, where the film has a feed; else 0
    # the inner film of a full-floating ring is fed through the turning ring: its feed pressure
    # is p_s - k omega_ring^2 (`supply_pressure_at`), k = rho (r_o^2 - r_b^2) / 2 [kg/m]
    centrifugal_head_kg_m: float = 0.0

    def supply_pressure_at(self, omega_outer_rad_s):
        """The pressure [Pa] at the film's feed when its outer surface turns at
        omega_outer_rad_s [rad/s]: the oil's supply pressure less the centrifugal drop across a
        full-floating ring's wall, k omega^2 (oil turning with the ring in its radial feed
        passages: dp/dr = rho omega^2 r from the bore r_b to the outer surface r_o), at least 0
        (the passages then run empty: the film is fed at ambient pressure). Broadcasts."""
        w = np.asarray(omega_outer_rad_s, dtype=float)
        return np.maximum(self.supply_pressure_pa - self.centrifugal_head_kg_m * w * w, 0.0)

    @property
    def params(self) -> tuple[float, ...]:
        """The parameter block of the film's model (`SP_*` layout for `FilmModel.SHORT`,
        `RP_*` for `FilmModel.REYNOLDS`)."""
        return tuple(self.block())

    def block(self) -> np.ndarray:
        """`params` as an array; for a REYNOLDS film with a tabulated cavitation model the
        header is followed by its interpolation table (built or read from the cache on first
        use: `reynolds_table.reynolds_table`)."""
        base = [self.radius_m, self.length_m, self.clearance_m, self.viscosity_pa_s]
        if self.model == FilmModel.SHORT:
            return np.array(base)
        tabulated = self.tabulated
        head = np.array(base + [float(Cavitation[self.cavitation.upper()]), float(self.mesh[0]),
                                float(self.mesh[1]), 1.0 if tabulated else 0.0,
                                float(self.supply_pressure_pa),
                                float(self.centrifugal_head_kg_m)])
        if not tabulated:
            return head
        from .reynolds_table import nondimensional_feed, reynolds_block  # scipy, numba
        return np.concatenate([head, reynolds_block(
            self.length_m / (2.0 * self.radius_m), self.cavitation, self.mesh,
            nondimensional_feed(self.feed, self.radius_m))])

    @property
    def tabulated(self) -> bool:
        """Whether the compiled kernels evaluate this REYNOLDS film from a table."""
        if self.feed is not None:
            return self.cavitation in FED_TABULATED_CAVITATION
        return self.cavitation in TABULATED_CAVITATION

    @property
    def path(self) -> str:
        """The film's TOML table, e.g. 'bearings.FRB1.inner' ('film' for a plain bearing)."""
        key = self.film if self.inner_body != Body.JOURNAL or self.outer_body != Body.HOUSING \
            else "film"
        return f"bearings.{self.bearing}.{key}"

    @property
    def geometry(self) -> tuple[float, float, float, float]:
        """(R, L, C, mu), the argument order of the film kernels."""
        return (self.radius_m, self.length_m, self.clearance_m, self.viscosity_pa_s)


@dataclass(frozen=True)
class RingEntry:
    """One floating ring: its bearing, mass, polar inertia, and spin state index (-1: pinned)."""

    bearing: str
    bearing_index: int
    mass_kg: float
    polar_inertia_kg_m2: float
    spin: int


@dataclass(frozen=True)
class FilmTable:
    """All films (and rings) of a model; `film_table(model)` builds it."""

    films: tuple[FilmEntry, ...]
    rings: tuple[RingEntry, ...]
    kinds: tuple[BearingKind, ...]        # per bearing, model order
    names: tuple[str, ...]                # bearing names, model order
    # packed for compiled code (derived from `films`, so not compared)
    ints: np.ndarray = field(compare=False, repr=False)    # (n_films, FI_N) int64, read-only
    params: np.ndarray = field(compare=False, repr=False)  # flat float64, read-only

    @property
    def n_films(self) -> int:
        return len(self.films)

    def of_bearing(self, b: int) -> tuple[FilmEntry, ...]:
        """Films of bearing index `b` (inner first)."""
        return tuple(f for f in self.films if f.bearing_index == b)

    def film(self, bearing: str, film: str) -> FilmEntry:
        for f in self.films:
            if f.bearing == bearing and f.film == film:
                return f
        raise KeyError((bearing, film))

    def ring_of(self, b: int) -> RingEntry | None:
        for r in self.rings:
            if r.bearing_index == b:
                return r
        return None

    def geometry_array(self) -> np.ndarray:
        """(n_bearings, 2, 4): (R, L, C, mu) per [bearing, slot]; NaN where there is no film."""
        out = np.full((len(self.kinds), 2, 4), np.nan)
        for f in self.films:
            out[f.bearing_index, f.slot] = f.geometry
        return out


def bearing_kind(bearing) -> BearingKind:
    """The kind code of one bearing."""
    if isinstance(bearing, LinearBearing):
        return BearingKind.LINEAR
    if isinstance(bearing, PlainJournalBearing):
        return BearingKind.PLAIN
    if isinstance(bearing, FloatingRingBearing):
        return BearingKind.FRB_FULL if bearing.kind == "full_floating" else BearingKind.FRB_SEMI
    raise TypeError(type(bearing).__name__)


def centrifugal_head_kg_m(model: Model, b: int, slot: int) -> float:
    """k [kg/m] of the centrifugal pressure drop k omega_ring^2 between the oil supply and film
    `slot` of bearing index `b` (`FilmEntry.centrifugal_head_kg_m`; the feed pressure is
    `FilmEntry.supply_pressure_at`). The inner film (slot 0) of a full-floating ring is reached
    through passages in the turning ring, from its outer surface r_o (at the supply pressure)
    to its bore r_b = journal radius + inner clearance: k = rho (r_o^2 - r_b^2) / 2 (rho:
    `oil.density_kg_m3`). Every other film has k = 0: outer films and plain bearings are fed
    from the still housing, and a semi-floating ring does not turn. The one place of this rule:
    the film table of fed Reynolds films and the lumped thermal model's feed flow use it."""
    br = model.bearings[b]
    if slot != 0 or bearing_kind(br) != BearingKind.FRB_FULL:
        return 0.0
    r_b = br.journal_radius_m + br.inner.clearance_m
    return float(0.5 * model.oil.density_kg_m3 * (br.ring_outer_radius_m ** 2 - r_b ** 2))


def film_table(model: Model) -> FilmTable:
    """Build the film table of `model` (every film's bodies, speeds, geometry and viscosity)."""
    films: list[FilmEntry] = []
    rings: list[RingEntry] = []
    kinds = []
    for b, br in enumerate(model.bearings):
        kind = bearing_kind(br)
        kinds.append(kind)
        if kind == BearingKind.LINEAR:
            continue
        ring = spin = -1
        if kind in (BearingKind.FRB_FULL, BearingKind.FRB_SEMI):
            ring = len(rings)
            if kind == BearingKind.FRB_FULL:
                spin = sum(r.spin >= 0 for r in rings)
            rings.append(RingEntry(br.name, b, float(br.ring_mass_kg),
                                   float(br.ring_polar_inertia_kg_m2), spin))
            ring_speed = Speed.RING if kind == BearingKind.FRB_FULL else Speed.ZERO
            # (film, radius, inner body, outer body, inner speed, outer speed)
            layout = [(br.inner, br.journal_radius_m, Body.JOURNAL, Body.RING, Speed.ROTOR,
                       ring_speed),
                      (br.outer, br.ring_outer_radius_m, Body.RING, Body.HOUSING, ring_speed,
                       Speed.ZERO)]
        else:
            layout = [(br.film, br.journal_radius_m, Body.JOURNAL, Body.HOUSING, Speed.ROTOR,
                       Speed.ZERO)]
        for slot, (fm, radius, bi, bo, si, so) in enumerate(layout):
            reynolds = getattr(fm, "film_model", "short") == "reynolds"
            fed = reynolds and getattr(fm, "feed", None) is not None
            head = centrifugal_head_kg_m(model, b, slot) if fed else 0.0
            films.append(FilmEntry(
                br.name, b, int(br.node), SLOT_NAMES[slot], slot,
                FilmModel.REYNOLDS if reynolds else FilmModel.SHORT, bi, bo, si,
                so, ring, spin, float(radius), float(fm.length_m), float(fm.clearance_m),
                film_viscosity(fm, model.oil), "oil" if fm.viscosity_pa_s is None else "film",
                (fm.cavitation or REYNOLDS_DEFAULT_CAVITATION) if reynolds else "half_sommerfeld",
                (fm.mesh or REYNOLDS_DEFAULT_MESH) if reynolds else None,
                getattr(fm, "feed", None) if reynolds else None,
                float(model.oil.supply_pressure_pa) if fed else 0.0, float(head)))
    ints = np.zeros((len(films), FI_N), dtype=np.int64)
    blocks = []
    pos = 0
    for k, f in enumerate(films):
        block = f.block()
        ints[k] = (f.bearing_index, f.slot, int(f.model), int(f.inner_body), int(f.outer_body),
                   int(f.inner_speed), int(f.outer_speed), f.ring, f.spin, pos, block.size)
        blocks.append(block)
        pos += block.size
    params = np.concatenate(blocks) if blocks else np.zeros(0)
    ints.flags.writeable = False
    params.flags.writeable = False
    return FilmTable(tuple(films), tuple(rings), tuple(kinds),
                     tuple(b.name for b in model.bearings), ints, params)


def require_compiled_film_models(table: FilmTable, analysis: str) -> None:
    """Raise AnalysisInputError naming every film whose model the compiled kernels do not
    evaluate: a REYNOLDS film whose cavitation model has no interpolation table (none of the
    model file's today: the short film in closed form, every cavitation model of a REYNOLDS
    film, with or without a feed, through its table; docs/film_model.md sections 7.8, 7.11)."""
    fed = [f for f in table.films if f.model == FilmModel.REYNOLDS and f.feed is not None
           and not f.tabulated]
    if fed:
        names = ", ".join(f"{f.path} (cavitation = \"{f.cavitation}\", feed = "
                          f"\"{f.feed.kind}\")" for f in fed)
        raise AnalysisInputError(
            f"{analysis}: {names}: this Reynolds film with a feed (groove or holes) has no "
            f"interpolation table and is solved film by film by "
            f"turbodyn.bearings.reynolds.solve_reynolds only; set cavitation to one of "
            f"{', '.join(repr(c) for c in FED_TABULATED_CAVITATION)}")
    bad = [f for f in table.films
           if f.model == FilmModel.REYNOLDS and f.cavitation not in TABULATED_CAVITATION]
    if bad:
        names = ", ".join(f"{f.path}.cavitation = \"{f.cavitation}\"" for f in bad)
        raise AnalysisInputError(
            f"{analysis}: {names}: this Reynolds film has no interpolation table and is solved "
            f"film by film by turbodyn.bearings.reynolds.solve_reynolds only; set cavitation "
            f"to one of {', '.join(repr(c) for c in TABULATED_CAVITATION)}")
