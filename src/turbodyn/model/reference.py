"""The user reference of the model file, generated from the schema's field lists.

`FIELDS` documents every key of every table of `turbodyn.model.fields` (a test checks that the
two lists are the same, so a new field cannot go undocumented) with its unit, default, rule,
an example and its meaning. The rules are checked against the reader: for every field with
`invalid` values, tests/test_model_reference.py loads a built-in model with each value and
asserts the ModelError names that field; every `example` value loads. `render()` writes
docs/model_reference.md (a test regenerates it)::

    python -m turbodyn.model.reference > docs/model_reference.md
"""
from __future__ import annotations

from dataclasses import dataclass

from . import fields as F

__all__ = ["Field", "TABLES", "FIELDS", "render"]


@dataclass(frozen=True)
class Field:
    unit: str
    default: str  # "required", "-" (optional, no default) or the default value
    rule: str
    example: str  # a TOML value
    meaning: str
    invalid: tuple[str, ...] = ()  # TOML values the reader must reject, naming this field


# (table heading, fields tuple, sample path of a built-in model to check rules against)
TABLES = (
    ("[model]", F.MODEL_KEYS, ("seed", "model")),
    ("[materials.NAME]", F.MATERIAL_KEYS, ("seed", "materials.steel")),
    ("[[shaft.sections]]", F.SECTION_KEYS, ("seed", "shaft.sections[0]")),
    ("[disks.NAME]", F.DISK_KEYS, ("seed", "disks.compressor")),
    ("[point_masses.NAME]", F.POINT_MASS_KEYS, None),
    ("[bearings.NAME] type = \"linear\"", F.LINEAR_KEYS, ("friswell_5_9_1", "bearings.left")),
    ("[bearings.NAME] type = \"floating_ring\"", F.FLOATING_RING_KEYS, ("seed", "bearings.FRB1")),
    ("[bearings.NAME] type = \"plain\"", F.PLAIN_KEYS, ("plain_bearing_rotor", "bearings.B1")),
    ("films: [bearings.NAME.inner], [bearings.NAME.outer], [bearings.NAME.film]", F.FILM_KEYS,
     ("seed", "bearings.FRB1.inner")),
    ("[unbalances.NAME]", F.UNBALANCE_KEYS, ("seed", "unbalances.compressor")),
    ("[operating]", F.OPERATING_KEYS, ("seed", "operating")),
    ("[gravity]", F.GRAVITY_KEYS, ("seed", "gravity")),
    ("[oil]", F.OIL_KEYS, ("seed_thermal", "oil")),
    ("[thermal]", F.THERMAL_KEYS, ("seed_thermal", "thermal")),
)

_POS_RULE = ("0 .. the shaft's length (within 0.001 mm); a node is put there (an element "
             "inside a section is split)")
_NODE_RULE = "integer in 1 .. N, a node of the model's mesh (moves when elements change)"
_INVALID_POS = ("-1.0", "1e6", "nan")
_SIZE = "1 um .. 100 m (0.001 .. 1e5 mm)"
_L = "length, 0.001 .. 1e5 mm"

FIELDS: dict[str, dict[str, Field]] = {
    "[model]": {
        "name": Field("-", "required", "a string", '"my_turbocharger"', "the model's name"),
        "description": Field("-", '""', "a string", '"passenger-car turbocharger"',
                             "free text, shown by check and in reports"),
        "shear_coefficient": Field(
            "-", '"cowper"', '"cowper", "none" (no shear deformation) or 0 < kappa <= 1',
            '"cowper"', "Timoshenko shear coefficient kappa (Cowper 1966 from the section)",
            ('"fancy"', "0", "1.5")),
    },
    "[materials.NAME]": {
        "density_kg_m3": Field("kg/m^3", "required", ">= 0 (0: a massless shaft); warns "
                               "outside 500 .. 25 000", "7850.0", "density", ("-1",)),
        "youngs_modulus_gpa": Field("GPa", "required", "> 0; warns outside 1 .. 1000",
                                    "205.0", "Young's modulus E", ("0", "-200")),
        "shear_modulus_gpa": Field("GPa", "exactly one of shear_modulus_gpa, poisson_ratio",
                                   "> 0; warns outside 1 .. 1000", "79.3", "shear modulus G"),
        "poisson_ratio": Field("-", "exactly one of shear_modulus_gpa, poisson_ratio",
                               "-1 < nu < 0.5 (G = E / (2 (1 + nu)))", "0.3", "Poisson's ratio",
                               ("0.5", "-1.5")),
    },
    "[[shaft.sections]]": {
        "length_mm": Field("mm", "required", _SIZE, "33.0", "axial length", ("0", "-5", "1e-6")),
        "outer_diameter_mm": Field("mm", "required", _SIZE, "11.0", "outer diameter",
                                   ("0", "1e9")),
        "inner_diameter_mm": Field("mm", "0", "0, or a bore leaving a wall >= 1 um", "0.0",
                                   "bore diameter (0: solid)", ("-1", "11.0")),
        "material": Field("-", "required", "a name of [materials]", '"steel"',
                          "the section's material", ('"unobtainium"',)),
        "elements": Field("-", "1", "integer >= 1; at most 500 elements in all", "2",
                          "equal finite elements in this section, a minimum: the mesher splits "
                          "an element at a component position inside it", ("0", "501", "1.5")),
    },
    "[disks.NAME]": {
        "node": Field("-", "one of node, position_mm", _NODE_RULE, "1",
                      "the node the disk sits on (position_mm is the robust way)"),
        "position_mm": Field("mm", "one of node, position_mm", _POS_RULE, "0.0",
                             "axial position from the compressor end", _INVALID_POS),
        "mass_kg": Field("kg", "required without geometry", "> 0", "0.118", "disk mass",
                         ("-1",)),
        "polar_inertia_kg_m2": Field("kg m^2", "required without geometry", ">= 0", "44.0e-6",
                                     "polar moment of inertia Ip", ("-1e-6",)),
        "transverse_inertia_kg_m2": Field("kg m^2", "required without geometry", ">= 0",
                                          "32.7e-6", "transverse (diametral) moment Id",
                                          ("-1e-6",)),
        "width_mm": Field("mm", "geometry only", _SIZE, "70.0",
                          "axial width of a uniform annular disk (with outer_diameter_mm, "
                          "inner_diameter_mm, material instead of the masses)"),
        "outer_diameter_mm": Field("mm", "geometry only", _SIZE, "280.0",
                                   "outer diameter of the uniform disk"),
        "inner_diameter_mm": Field("mm", "0 (geometry only)", "below the outer diameter",
                                   "50.0", "bore of the uniform disk"),
        "material": Field("-", "geometry only", "a name of [materials]", '"steel"',
                          "material of the uniform disk"),
    },
    "[point_masses.NAME]": {
        "node": Field("-", "one of node, position_mm", _NODE_RULE, "4",
                      "the node of the mass"),
        "position_mm": Field("mm", "one of node, position_mm", _POS_RULE, "105.0",
                             "axial position from the compressor end"),
        "mass_kg": Field("kg", "required", "> 0", "2.0", "lumped translational mass"),
    },
    "[bearings.NAME] type = \"linear\"": {
        "type": Field("-", "required", '"linear", "floating_ring" or "plain"', '"linear"',
                      "the bearing model", ('"magnetic"',)),
        "node": Field("-", "one of node, position_mm", _NODE_RULE, "1",
                      "the node it supports"),
        "position_mm": Field("mm", "one of node, position_mm", _POS_RULE, "0.0",
                             "axial position of the support", _INVALID_POS),
        "speeds_rpm": Field("rpm", "-", "strictly increasing, >= 0; then each coefficient may "
                            "be an array of the same length", "[0.0, 5000.0]",
                            "speeds of tabulated coefficients (linear interpolation)",
                            ("[5000.0, 0.0]",)),
        **{k: Field("N/m", "required" if k in ("kxx_n_m", "kyy_n_m") else "0",
                    "finite, |k| <= 1e20; negative direct values warn", "1.0e6",
                    f"stiffness {k[1:3]}: F = -K q on the journal", ("nan",))
           for k in F.STIFFNESS_KEYS},
        **{k: Field("N s/m", "required" if k in ("cxx_n_s_m", "cyy_n_s_m") else "0",
                    "finite, |c| <= 1e20; negative direct values warn", "100.0",
                    f"damping {k[1:3]}: F = -C q' on the journal", ("inf",))
           for k in F.DAMPING_KEYS},
    },
    "[bearings.NAME] type = \"floating_ring\"": {
        "type": Field("-", "required", '"linear", "floating_ring" or "plain"', '"floating_ring"',
                      "the bearing model", ('"magnetic"',)),
        "kind": Field("-", "required", '"full_floating" (the ring spins) or "semi_floating" '
                      "(pinned ring, outer film a squeeze film)", '"full_floating"',
                      "ring kind", ('"rolling"',)),
        "node": Field("-", "one of node, position_mm", _NODE_RULE + "; one film bearing per "
                      "node", "2", "the journal's node"),
        "position_mm": Field("mm", "one of node, position_mm", _POS_RULE + "; one film bearing "
                             "per node", "33.0", "axial position of the journal (bearing "
                             "centre)", _INVALID_POS),
        "journal_radius_mm": Field("mm", "required", _SIZE + "; not below the shaft radius at "
                                   "the node (warns > 2 % above)", "5.5", "journal radius R_j",
                                   ("0", "2.0")),
        "ring_outer_radius_mm": Field("mm", "required", "ring wall R_o - (R_j + C_inner) >= 1 um",
                                      "8.0", "ring outer radius R_o", ("5.5",)),
        "ring_mass_kg": Field("kg", "required", "> 0", "7.2e-3", "ring mass", ("0",)),
        "ring_polar_inertia_kg_m2": Field("kg m^2", "geometric m (Ri^2 + Ro^2) / 2", "> 0",
                                          "3.41e-7", "ring polar moment of inertia", ("-1",)),
        "outer_static_eccentricity_ratio": Field(
            "-", "0 (centred)", "0 <= value < 1; semi_floating only", "0.5",
            "prescribed static ring eccentricity in the outer (squeeze) film"),
        "outer_static_angle_deg": Field("deg", "-90 (bottom)", "finite; semi_floating only",
                                        "-90.0", "angle of that position from +x towards +y"),
        "inner": Field("table", "required", "a film table (below)", "[bearings.NAME.inner]",
                       "journal - ring film"),
        "outer": Field("table", "required", "a film table (below)", "[bearings.NAME.outer]",
                       "ring - housing film"),
    },
    "[bearings.NAME] type = \"plain\"": {
        "type": Field("-", "required", '"linear", "floating_ring" or "plain"', '"plain"',
                      "the bearing model", ('"magnetic"',)),
        "node": Field("-", "one of node, position_mm", _NODE_RULE + "; one film bearing per "
                      "node", "2", "the journal's node"),
        "position_mm": Field("mm", "one of node, position_mm", _POS_RULE + "; one film bearing "
                             "per node", "33.0", "axial position of the journal",
                             _INVALID_POS),
        "journal_radius_mm": Field("mm", "required", _SIZE + "; not below the shaft radius",
                                   "5.5", "journal radius", ("-1",)),
        "film": Field("table", "required", "a film table (below)", "[bearings.NAME.film]",
                      "journal - housing film"),
    },
    "films: [bearings.NAME.inner], [bearings.NAME.outer], [bearings.NAME.film]": {
        "clearance_um": Field("um", "required", "1 .. 1e5 um and below the film radius; warns "
                              "for C/R outside 1e-4 .. 2e-2", "34.0", "radial clearance C",
                              ("0", "0.5", "6000")),
        "length_mm": Field("mm", "required", _L + "; not longer than the rotor", "6.5",
                           "axial film length L", ("0", "500")),
        "viscosity_pa_s": Field("Pa s", "the oil's", "> 0; warns outside 1e-4 .. 1", "6.4e-3",
                                "dynamic viscosity of this film (one source: the oil's unless "
                                "given here)", ("0", "-1")),
        "film_model": Field("-", '"short"', '"short" or "reynolds"', '"reynolds"',
                            "short: the short-bearing closed form (half-Sommerfeld); reynolds: "
                            "the finite-length Reynolds equation (docs/film_model.md section 7; "
                            "every analysis with every cavitation model, with or without a "
                            "feed, through interpolation tables cached per L/D, mesh and feed)",
                            ('"long"', "1")),
        "cavitation": Field("-", '"mass_conserving" (reynolds), "half_sommerfeld" (short)',
                            '"mass_conserving", "half_sommerfeld" or "reynolds_swift_stieber"; '
                            'short: half_sommerfeld only', '"half_sommerfeld"',
                            "cavitation model of the film (mass_conserving: quasi-static in "
                            "the frame of the line of centres, docs/film_model.md section 7.11)",
                            ('"elrod"',)),
        "mesh": Field("-", "[96, 32] (reynolds)", "[n_circumferential, n_axial]: integers, the "
                      "first even in 8 .. 720, the second in 2 .. 200, at most 40000 cells; "
                      "reynolds only", "[96, 32]", "finite-volume cells of a reynolds film",
                      ("[7, 8]", "[96]", '"fine"')),
        "feed": Field("-", '"none"', '"none", "groove" or "holes"; reynolds only', '"holes"',
                      "oil feed in the film's outer surface (the ring's bore for an inner "
                      "film: holes through the ring, turning with it; the housing's bore "
                      "otherwise), held at oil.supply_pressure_bar (the inner film of a "
                      "full-floating ring at that less the turning ring's centrifugal drop, "
                      "rho omega_ring^2 (r_o^2 - r_b^2) / 2, at least 0); none: a film that needs "
                      "a supply is fed at ambient pressure along its max-film line "
                      "(docs/film_model.md section 7.3)", ('"slot"',)),
        "feed_axial_position_mm": Field("mm", "0.0 (mid-plane)", "feed inside the film: "
                                        "|position| + width (or diameter) / 2 < length / 2",
                                        "0.0", "axial position of the groove / hole centres "
                                        "from the film's mid-plane (+z)"),
        "feed_groove_width_mm": Field("mm", 'required with feed = "groove"', "> 0, inside "
                                      "the film", "1.0", "axial width of a circumferential "
                                      "groove"),
        "feed_holes": Field("-", 'required with feed = "holes"', "integer 1 .. 64", "4",
                            "number of feed holes, equally spaced around the circumference"),
        "feed_hole_diameter_mm": Field("mm", 'required with feed = "holes"', "> 0, inside the "
                                       "film (mesh: the cells whose centre lies in a hole; at "
                                       "least the nearest one)", "1.0", "diameter of each hole"),
        "feed_hole_angle_deg": Field("deg", "0.0", "finite", "45.0", "angle of the first hole "
                                     "from +x towards +y (in the ring's frame for holes through "
                                     "a ring; the analyses average over the hole passage)"),
    },
    "[unbalances.NAME]": {
        "disk": Field("-", "required", "a name of [disks]", '"compressor"', "the unbalanced disk",
                      ('"impeller"',)),
        "offset_um": Field("um", "one of offset_um, magnitude_g_mm", ">= 0, <= 1e6",
                           "5.0", "mass-centre offset e: magnitude = disk mass x e", ("-1",)),
        "magnitude_g_mm": Field("g mm", "one of offset_um, magnitude_g_mm", ">= 0, <= 1e9",
                                "0.5", "unbalance m e"),
        "phase_deg": Field("deg", "0", "finite", "90.0", "angle of the unbalance at t = 0",
                           ("nan",)),
    },
    "[operating]": {
        "speed_range_rpm": Field("rpm", "-", "[min, max], 0 <= min < max <= 1e7",
                                 "[20000.0, 200000.0]", "operating speed range: API 684 "
                                 "separation margins, balance grade, check's speed",
                                 ("[1000, 500]", "[1000]")),
    },
    "[gravity]": {
        "enabled": Field("-", "true", "a boolean", "true", "include gravity (static loads)",
                         ('"yes"',)),
        "acceleration_m_s2": Field("m/s^2", "9.80665", ">= 0", "9.81", "acceleration of gravity",
                                   ("-9.81",)),
        "direction": Field("-", "[0, -1]", "a nonzero 2-vector [dx, dy]", "[0.0, -1.0]",
                           "direction in the x-y plane (y up: [0, -1] is down)",
                           ("[0.0, 0.0]", "[1.0]")),
    },
    "[oil]": {
        "name": Field("-", '"oil"', "a string", '"5W-30"', "the oil's name"),
        "viscosity_pa_s": Field("Pa s", "6.4e-3", "> 0; warns outside 1e-4 .. 1", "8.0e-3",
                                "dynamic viscosity of every film without its own", ("0",)),
        "density_kg_m3": Field("kg/m^3", "850.0 (with grade: the grade's)", "> 0", "840.0",
                               "oil density (at 15 C when the viscosity law is used)", ("-1",)),
        "grade": Field("-", "- (none)", '"0W-20", "5W-30", "10W-40" or "15W-40"', '"5W-30"',
                       "built-in engine oil (turbodyn.model.oils.GRADES: one named oil's "
                       "data-sheet values per grade): fills the fields below it", ('"20W-50"',)),
        "kinematic_viscosity_40c_mm2_s": Field(
            "mm^2/s", "the grade's", "> 0; with kinematic_viscosity_100c_mm2_s", "61.7",
            "kinematic viscosity at 40 C (data sheet, ASTM D445): Walther law, ASTM D341",
            ("0",)),
        "kinematic_viscosity_100c_mm2_s": Field(
            "mm^2/s", "the grade's", ">= 2 and below the 40 C value", "11.0",
            "kinematic viscosity at 100 C (data sheet)", ("1.5", "100.0")),
        "specific_heat_j_kg_k": Field("J/(kg K)", "2000.0", "> 0", "2100.0",
                                      "specific heat c_p (heat carried by the oil flow)", ("0",)),
        "thermal_conductivity_w_m_k": Field("W/(m K)", "0.13", "> 0, <= 100", "0.14",
                                            "thermal conductivity (conduction across the film)",
                                            ("0",)),
        "supply_temperature_c": Field("C", "90.0", "-50 .. 300", "80.0",
                                      "oil supply (inlet) temperature; the isothermal viscosity "
                                      "is the law's at it when viscosity_pa_s is not given",
                                      ("400",)),
        "supply_pressure_bar": Field("bar", "3.0", "0 .. 1000 (gauge)", "4.0",
                                     "supply pressure (gauge) at the films' feed: the "
                                     "lumped thermal model's mid-length groove and the feed "
                                     "of Reynolds films with a feed geometry; the inner film "
                                     "of a full-floating ring sees it less the turning ring's "
                                     "centrifugal drop (docs/film_model.md section 7.3)",
                                     ("-1",)),
        "shear_thinning": Field("-", "false", "a boolean; true needs hths_viscosity_mpa_s",
                                "true", "Cross law of the viscosity against shear rate, "
                                "anchored at the HTHS viscosity", ('"yes"',)),
        "hths_viscosity_mpa_s": Field("mPa s", "the grade's", "> 0; below the law's 150 C "
                                      "value", "3.5", "high-temperature high-shear viscosity "
                                      "(150 C, 1e6 1/s; ASTM D4683)", ("0",)),
    },
    "[thermal]": {
        "model": Field("-", '"isothermal"', '"isothermal" or "lumped"', '"lumped"',
                       "film thermal model (docs/thermal.md); lumped needs the oil's viscosity "
                       "law and no film viscosity_pa_s", ('"thd"',)),
        "reference_temperature_c": Field("C", "20.0", "-50 .. 300", "20.0",
                                         "temperature at which the clearances are given",
                                         ("-300",)),
        "shaft_temperature_c": Field("C", "the oil supply temperature", "-50 .. 300", "110.0",
                                     "journal (shaft) temperature", ("1e4",)),
        "housing_temperature_c": Field("C", "the oil supply temperature", "-50 .. 300", "90.0",
                                       "housing temperature", ("nan",)),
        "shaft_heat_transfer_w_m2_k": Field("W/(m^2 K)", "1000.0", "> 0, <= 1e9", "1500.0",
                                            "heat-transfer coefficient film -> journal",
                                            ("0",)),
        "ring_heat_transfer_w_m2_k": Field("W/(m^2 K)", "1000.0", "> 0, <= 1e9", "1500.0",
                                           "heat-transfer coefficient film -> ring (both films)",
                                           ("-5",)),
        "housing_heat_transfer_w_m2_k": Field("W/(m^2 K)", "1000.0", "> 0, <= 1e9", "1500.0",
                                              "heat-transfer coefficient film -> housing",
                                              ("0",)),
        "shaft_expansion_um_m_k": Field("um/(m K)", "11.5 (steel)", "0 .. 100", "12.0",
                                        "thermal expansion coefficient of the shaft", ("-1",)),
        "ring_expansion_um_m_k": Field("um/(m K)", "18.5 (brass, bronze)", "0 .. 100", "19.0",
                                       "thermal expansion coefficient of the ring", ("500",)),
        "housing_expansion_um_m_k": Field("um/(m K)", "10.5 (cast iron)", "0 .. 100", "23.0",
                                          "thermal expansion coefficient of the housing",
                                          ("-1",)),
        "ring_specific_heat_j_kg_k": Field("J/(kg K)", "380.0 (brass)", "> 0, <= 1e5", "376.0",
                                           "specific heat of the ring (its heat capacity: "
                                           "ring_mass_kg times it; run-ups with "
                                           "thermal = dynamic)", ("0",)),
    },
}


def render() -> str:
    """docs/model_reference.md."""
    out = ["# Model file reference",
           "",
           "Generated from the schema (`python -m turbodyn.model.reference > "
           "docs/model_reference.md`; tests/test_model_reference.py regenerates it and checks "
           "every rule marked * against the reader). Units are part of every field name; all "
           "values are converted to SI once, at load. Positions (`position_mm`) are measured "
           "from the compressor end along +z; the mesher divides each section into at least "
           "its `elements` equal elements and puts a node at every section boundary and "
           "component position, numbered 1..N from the compressor end; x horizontal, y up. Paths in error messages use the same "
           "names: `bearings.FRB1.inner.clearance_um`, `shaft.sections[0].length_mm` (0-based).",
           "",
           "`turbodyn check MODEL` validates a file and reports every problem at once; "
           "implausible values are warnings (`--strict` makes them errors). "
           "`--set PATH=VALUE` overrides any field below from the command line.",
           ""]
    for heading, keys, _ in TABLES:
        docs = FIELDS[heading]
        out += [f"## {heading}", "",
                "| field | unit | default | rule | example | meaning |",
                "|---|---|---|---|---|---|"]
        for k in keys:
            f = docs[k]
            star = " *" if f.invalid else ""
            out.append(f"| `{k}` | {f.unit} | {f.default} | {f.rule}{star} | `{f.example}` | "
                       f"{f.meaning} |")
        out.append("")
    out += ["\\* the reader's rejection of a value breaking this rule is tested.", ""]
    return "\n".join(out)


if __name__ == "__main__":  # pragma: no cover  (the regeneration command above)
    import sys

    sys.stdout.write(render())
