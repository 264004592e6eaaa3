"""Every documented field of every model table, set to values of every TOML type and to
extreme numbers (a fixed pool, deterministic): the model either loads or fails with a
ModelError, never another exception; a value of the wrong type for a field with a unit (a
number) gets a problem that names that field (its path, or its message where the rule joins
two fields; other values may fail through another field, e.g. a shorter shaft leaves a disk
off it). Whole tables replaced by a scalar or a list are errors naming them. (Property-style fuzzing of the reader; the documented
invalid examples per field are tests/test_model_reference.py's.)"""
from __future__ import annotations

import pytest

from turbodyn.errors import ModelError
from turbodyn.model.io import load_model
from turbodyn.model.reference import FIELDS, TABLES

#: values no number field can take
WRONG_TYPE = ('"x"', '""', "true", "[1, 2, 3]", "{a = 1}", "1979-05-27")

#: one value of each TOML type, the float extremes, non-finite values, huge integers, strings
#: that are not numbers, nested arrays and inline tables
POOL = ("-1", "0", "-0.0", "3.5", "1e308", "-1e308", "1e-300", "nan", "inf", "-inf",
        "9223372036854775807", "-9223372036854775808", "true", '"x"', '""', '"\u00e9\u6f22"',
        "[]", "[1, 2, 3]", "[[1], [2]]", '["a", 1]', "{a = 1}", "{}", "1979-05-27")


def _fields():
    for heading, keys, sample in TABLES:
        if sample is None:
            continue
        model, path = sample
        for k in keys:
            f = FIELDS[heading][k]
            numeric = f.unit not in ("-", "")
            # the values of the wrong type: for an array field (its example is one) not arrays
            yield model, path, k, (() if not numeric else tuple(
                v for v in WRONG_TYPE if not (f.example.startswith("[") and v.startswith("["))))


def _load(model, override):
    """None if it loads, else the ModelError's problems (path and message each); any other
    exception fails the test."""
    try:
        load_model(model, overrides=[override])
    except ModelError as exc:
        return [f"{p.path}: {p}" for p in exc.problems]
    return None


@pytest.mark.parametrize("model, path, key, wrong", list(_fields()),
                         ids=[f"{p}.{k}" for _, p, k, _ in _fields()])
def test_any_value_of_any_field_loads_or_is_a_model_error(model, path, key, wrong):
    for value in POOL:
        problems = _load(model, f"{path}.{key}={value}")
        if value in wrong:
            assert problems is not None and any(key in p for p in problems), (
                f"{path}.{key}={value}", problems)


@pytest.mark.parametrize("value", ["3", '"x"', "[1, 2]", "true"])
def test_a_table_replaced_by_a_value_is_an_error_naming_it(value):
    seen = set()
    for model, path, _, _ in _fields():
        if (model, path) in seen:
            continue
        seen.add((model, path))
        paths = _load(model, f"{path}={value}")
        assert paths is not None, (path, value)
        head = path.split(".")[0]
        assert any(p.startswith(head) for p in paths), (path, value, paths)
