"""Natural frequencies of the seed dissertation, Tables 4-1..4-4, with their viscosity cases.

Source: A. Singh (2015), M.Tech. dissertation, MNIT Jaipur, chapter 4 ("Results and
Discussions"), section 4.3, Tables 4-1..4-4. Each
table lists eight natural frequencies [Hz] of the turbocharger on two floating ring bearings for
one pair of oil viscosities (FRB1 = compressor-side bearing at node 2, FRB2 = turbine-side
bearing at node 3; both films of a bearing take the bearing's viscosity). The dissertation states
neither the rotor speed nor the unbalance at which the frequencies hold, nor whether they are
damped (Im lambda / 2 pi) or undamped (|lambda| / 2 pi) frequencies.

The values are copied from the tables. Where the running text of chapter 4 quotes a different
number, the table value is kept and the text value is recorded in `TEXT_DIFFERENCES`.
"""
from __future__ import annotations

from dataclasses import dataclass

SOURCE = ("A. Singh (2015), M.Tech. dissertation, MNIT Jaipur, ch. 4, Tables 4-1..4-4 "
          "(natural frequencies; rotor speed and unbalance not stated)")

#: the tabled rows by kind: rows 1-3 film dominated (0.4-65 Hz), rows 4-8 rotor modes
#: (conical and bending, 151-3055 Hz)
FILM_ROWS = slice(0, 3)
ROTOR_ROWS = slice(3, 8)
ROW_GROUPS = {"film rows": FILM_ROWS, "rotor rows": ROTOR_ROWS}


@dataclass(frozen=True)
class DissertationTable:
    """One of Tables 4-1..4-4: a viscosity case and its eight natural frequencies [Hz]."""

    table: str                      # "4-1"
    section: str                    # dissertation section discussing the case
    frb1_viscosity_pa_s: float      # both films of FRB1 (node 2, compressor side)
    frb2_viscosity_pa_s: float      # both films of FRB2 (node 3, turbine side)
    frequencies_hz: tuple[float, ...]
    figures: str                    # the dissertation's figures of this case


TABLES: tuple[DissertationTable, ...] = (
    DissertationTable("4-1", "4.1", 6.4e-3, 4.9e-3,
                      (0.43312, 43.6159, 47.7062, 152.0857, 540.5939, 1492.3063, 1876.017,
                       3054.502),
                      "Figs. 4-2..4-8"),
    DissertationTable("4-2", "4.2.1", 6.4e-3, 6.4e-3,
                      (0.40862, 35.2844, 65.0819, 152.1474, 540.0986, 1492.3066, 1876.461,
                       3054.5127),
                      "Figs. 4-9..4-13"),
    DissertationTable("4-3", "4.2.2", 4.9e-3, 6.4e-3,
                      (0.43311, 41.1339, 57.0151, 151.116, 540.3214, 1492.9732, 1876.1639,
                       3053.9634),
                      "Figs. 4-14..4-17"),
    DissertationTable("4-4", "4.2.3", 4.9e-3, 4.9e-3,
                      (0.46068, 47.9981, 55.6237, 151.0804, 540.8129, 1492.9732, 1876.7195,
                       3053.9527),
                      "Figs. 4-18..4-21"),
)

#: where the running text of chapter 4 disagrees with a table (table value kept above)
TEXT_DIFFERENCES: dict[str, str] = {
    "4-4": "mode 7: the text (section 4.2.3) says 1875.7195 Hz, the table 1876.7195 Hz",
    "4-3": "mode 6: 1492.9732 Hz is the same number as in Table 4-4 (text and table agree)",
    "4-1": "the text lists modes 1-7 only; the table adds mode 8 (3054.502 Hz)",
}


def table(name: str) -> DissertationTable:
    """The table called `name` ('4-1' .. '4-4'); KeyError if there is none."""
    for t in TABLES:
        if t.table == name:
            return t
    raise KeyError(name)
