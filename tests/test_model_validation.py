"""Models built in Python are validated on construction with the rules of the model files."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import turbodyn as td
from turbodyn.errors import ModelError
from turbodyn.model.components import (Disk, Film, FloatingRingBearing, LinearBearing, Material,
                                       Model, ShaftSection, disk_from_geometry)

STEEL = Material("steel", 7810.0, 211e9, 81.2e9)


def _rotor(**kw) -> Model:
    k = np.diag([1e7, 1e7])
    return Model("code", (ShaftSection(0.4, 0.02, 0.0, STEEL, 4),),
                 disks=(Disk("d", 3, 1.0, 0.01, 0.005),),
                 bearings=(LinearBearing("a", 1, k, 0 * k), LinearBearing("b", 5, k, 0 * k)), **kw)


def test_a_valid_model_from_code_builds_and_has_no_warnings():
    m = _rotor()
    assert m.n_nodes == 5 and m.warnings == ()


def test_an_invalid_model_from_code_raises_the_file_message_with_its_path():
    bad = dataclasses.replace(STEEL, density_kg_m3=-1.0)
    with pytest.raises(ModelError) as info:
        Model("code", (ShaftSection(0.4, 0.02, 0.0, bad, 4), ShaftSection(-0.1, 0.02, 0.0, STEEL)))
    text = str(info.value)
    assert "'code' (built in Python)" in text
    assert [p.path for p in info.value.problems] == ["materials.steel.density_kg_m3",
                                                     "shaft.sections[1].length_mm"]
    assert "materials.steel.density_kg_m3: must be >= 0 kg/m^3 and <= 1e9 kg/m^3 (got -1)" in text
    assert "shaft.sections[1].length_mm: must be >= 0.001 mm (1 um)" in text


def test_replace_validates_too_and_names_the_film_field_in_file_units():
    seed = td.load_model("seed")
    b = seed.bearing("FRB1")
    thin = dataclasses.replace(b, inner=dataclasses.replace(b.inner, clearance_m=-2e-5))
    with pytest.raises(ModelError, match=r"bearings\.FRB1\.inner\.clearance_um: must be >= 1 um "
                                         r"and <= 100000 um \(100 mm\) \(got -20\)"):
        dataclasses.replace(seed, bearings=(thin, seed.bearings[1]))


def test_non_finite_values_and_node_references_are_caught():
    with pytest.raises(ModelError, match=r"disks\.d\.mass_kg: must be a finite number \(got nan\)"):
        _rotor().__class__("code", _rotor().sections, disks=(Disk("d", 3, math.nan, 0.01, 0.005),))
    with pytest.raises(ModelError, match=r"disks\.d\.node"):
        dataclasses.replace(_rotor(), disks=(Disk("d", 9, 1.0, 0.01, 0.005),))


def test_fields_of_the_wrong_kind_are_a_model_error_not_a_traceback():
    with pytest.raises(ModelError, match="cannot be written as a model file"):
        Model("code", (ShaftSection(0.4, 0.02, 0.0, "steel", 4),))


def test_plausibility_warnings_of_a_model_from_code_are_those_of_its_file():
    soft = Material("soft", 7.81, 211e9, 81.2e9)  # g/cm^3 typed as kg/m^3
    m = dataclasses.replace(_rotor(), sections=(ShaftSection(0.4, 0.02, 0.0, soft, 4),))
    assert [w.path for w in m.warnings] == ["materials.soft.density_kg_m3"]
    text = td.dump_model(m)
    from turbodyn.model.io import loads_model
    assert [str(w) for w in loads_model(text).warnings] == [str(w) for w in m.warnings]


def test_textbook_idealisations_are_valid_models():
    """A massless shaft (all mass in the disks) and shear-rigid elements ("none")."""
    massless = Material("massless", 0.0, 211e9, 81.2e9)
    film = Film(1e-4, 0.03, 0.1)
    m = Model("jeffcott", (ShaftSection(1.0, 0.05, 0.0, massless, 2),),
              disks=(disk_from_geometry("d", 2, 0.07, 0.35, 0.05, 7810.0),),
              bearings=(FloatingRingBearing("f1", 1, 0.025, 0.03, film, film, 0.01, 1e-6),
                        FloatingRingBearing("f2", 3, 0.025, 0.03, film, film, 0.01, 1e-6)),
              shear_coefficient="none")
    assert m.warnings == ()
    from turbodyn.fe.assemble import element_sections
    assert all(s.shear_parameter == 0.0 for s in element_sections(m))


def test_validation_is_silent_about_values_without_a_short_file_value(caplog):
    length = 0.02782435265017195  # no decimal in mm maps back onto it exactly
    with caplog.at_level("WARNING"):
        m = Model("code", (ShaftSection(length, 0.02, 0.0, STEEL, 2),))
    assert m.sections[0].length_m == length and caplog.records == []
