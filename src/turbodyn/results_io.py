"""Result files: NetCDF datasets with provenance, and tidy CSV tables.

NetCDF (`save_dataset`, `load_dataset`) uses xarray's 'scipy' engine (netCDF3, no extra
packages). netCDF3 has no complex or boolean type, so on writing

* a complex variable ``v`` becomes ``v_real`` and ``v_imag`` (attribute ``complex_of = "v"``),
* a boolean variable becomes int8 (attribute ``turbodyn_dtype = "bool"``),
* attributes that netCDF cannot hold (bool, None, sequences of strings, dicts) become numbers or
  text,

and `load_dataset` undoes all of it. Provenance attributes added on saving: ``turbodyn_version``,
``created_utc``, ``model_name``, ``model_toml`` (the model's TOML text), ``model_sha256`` (of
that text) and ``analysis_settings`` (JSON).

CSV (`dataset_to_csv`): one tidy table per set of dimensions (one row per combination of the
dimension coordinates), units in the column names (``speed_rad_s``, ``frequency_hz``...).
"""
from __future__ import annotations

import csv
import datetime as _dt
import hashlib
import json
import logging
from pathlib import Path

import numpy as np
import xarray as xr

from . import __version__
from .errors import AnalysisInputError
from .model.io import dump_model

log = logging.getLogger(__name__)

_UNIT_SLUG = {"rad/s": "rad_s", "Hz": "hz", "m": "m", "N": "n", "N/m": "n_m", "rpm": "rpm",
              "deg": "deg", "rad": "rad", "1/s": "1_s", "1/m": "1_m", "W": "w", "kg": "kg",
              "N s/m": "n_s_m", "s": "s", "Pa": "pa"}


# --------------------------------------------------------------------------- NetCDF
def model_toml_text(model) -> str:
    """The model's TOML text: its source text, else `turbodyn.model.io.dump_model(model)`."""
    text = getattr(model, "source_text", "") or ""
    if text:
        return text
    try:
        return dump_model(model)
    except Exception as exc:  # a model that cannot be written still gets its results saved
        log.warning("could not write the model %r as TOML for the provenance: %s",
                    getattr(model, "name", "?"), exc)
        return ""


def _attr(value):
    """An attribute value netCDF3 can store."""
    if isinstance(value, (bool, np.bool_)):
        return int(value)
    if value is None:
        return ""
    if isinstance(value, dict):
        return json.dumps(value, default=str)
    if isinstance(value, (list, tuple, np.ndarray)):
        arr = np.asarray(value)
        if arr.dtype.kind in "biuf":
            return arr.astype(float if arr.dtype.kind == "f" else np.int32)
        return "; ".join(str(v) for v in np.ravel(arr))
    if isinstance(value, (np.integer, int)):
        return int(value)
    return value


def provenance_attrs(attrs: dict, model=None, settings=None) -> dict:
    """`attrs` with the model (name, TOML text, sha256) and the analysis settings (JSON) added:
    the provenance every saved dataset carries."""
    attrs = dict(attrs)
    if model is not None:
        text = model_toml_text(model)
        attrs["model_name"] = model.name
        attrs["model_toml"] = text
        attrs["model_sha256"] = hashlib.sha256(text.encode("utf-8")).hexdigest()
    attrs["analysis_settings"] = json.dumps(settings or {}, default=str, sort_keys=True)
    return attrs


def save_dataset(ds: xr.Dataset, path, model=None, *, settings: dict | None = None) -> Path:
    """Write `ds` to a NetCDF file with provenance attributes.

    Parameters
    ----------
    ds : xarray.Dataset
    path : str or Path
        Output file (parent folders are created).
    model : Model, optional
        Its TOML text and name are stored (``model_toml``, ``model_sha256``, ``model_name``).
    settings : dict, optional
        Analysis settings stored as JSON (``analysis_settings``).

    Returns
    -------
    Path
    """
    if not isinstance(ds, xr.Dataset):
        raise AnalysisInputError(f"save_dataset: ds must be an xarray.Dataset (an analysis "
                                 f"result; got {type(ds).__name__})")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    out = xr.Dataset(coords={k: v for k, v in ds.coords.items()})
    for name, var in ds.data_vars.items():
        attrs = {k: _attr(v) for k, v in var.attrs.items()}
        if np.iscomplexobj(var.values):
            out[f"{name}_real"] = (var.dims, var.values.real, attrs | {"complex_of": name})
            out[f"{name}_imag"] = (var.dims, var.values.imag, attrs | {"complex_of": name})
        elif var.dtype == bool:
            out[name] = (var.dims, var.values.astype(np.int8), attrs | {"turbodyn_dtype": "bool"})
        elif var.dtype.kind == "i":
            out[name] = (var.dims, var.values.astype(np.int32), attrs)
        else:
            out[name] = (var.dims, var.values, attrs)
    for name in list(out.coords):
        c = out.coords[name]
        c.attrs = {k: _attr(v) for k, v in c.attrs.items()}
        if c.dtype.kind == "i":
            out.coords[name] = (c.dims, c.values.astype(np.int32), c.attrs)
    attrs = {k: _attr(v) for k, v in ds.attrs.items()}
    attrs["turbodyn_version"] = __version__
    attrs["created_utc"] = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
    out.attrs = provenance_attrs(attrs, model, settings)
    out.to_netcdf(path, engine="scipy")
    return path


def load_dataset(path) -> xr.Dataset:
    """Read a dataset written by `save_dataset`, restoring complex, boolean and string data."""
    path = Path(path)
    try:
        with xr.open_dataset(path, engine="scipy") as f:
            raw = f.load()
    except (TypeError, ValueError, OSError) as exc:
        if isinstance(exc, (FileNotFoundError, IsADirectoryError, PermissionError)):
            raise
        first = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
        raise AnalysisInputError(f"{path}: not a dataset written by turbodyn (a NetCDF 3 "
                                 f"file: save_dataset; the reader says: {first})") from None
    out = xr.Dataset(coords={k: v for k, v in raw.coords.items()}, attrs=dict(raw.attrs))
    done = set()
    for name, var in raw.data_vars.items():
        if name in done:
            continue
        base = var.attrs.get("complex_of")
        if base and name in (f"{base}_real", f"{base}_imag"):
            re, im = raw[f"{base}_real"], raw[f"{base}_imag"]
            attrs = {k: v for k, v in re.attrs.items() if k != "complex_of"}
            out[base] = (re.dims, re.values + 1j * im.values, attrs)
            done |= {f"{base}_real", f"{base}_imag"}
            continue
        attrs = dict(var.attrs)
        values = var.values
        if attrs.pop("turbodyn_dtype", None) == "bool":
            values = values.astype(bool)
        elif values.dtype == object:
            values = values.astype(str)
        elif values.dtype == np.int32:  # written as int32: netCDF3 has no 64-bit integers
            values = values.astype(np.int64)
        out[name] = (var.dims, values, attrs)
    for name in list(out.coords):
        c = out.coords[name]
        if c.dtype == object:
            out.coords[name] = (c.dims, c.values.astype(str), c.attrs)
        elif c.dtype == np.int32:
            out.coords[name] = (c.dims, c.values.astype(np.int64), c.attrs)
    return out


# --------------------------------------------------------------------------- CSV
def column_name(name: str, units) -> str:
    """`name` with its unit appended unless the name already ends with it (or it is '1')."""
    if units in (None, "", "1"):
        return name
    slug = _UNIT_SLUG.get(str(units), str(units).lower().replace("/", "_").replace(" ", "_"))
    return name if name.endswith("_" + slug) else f"{name}_{slug}"


def _fmt(v) -> str:
    if isinstance(v, (float, np.floating)):
        return "" if np.isnan(v) else repr(float(v))
    if isinstance(v, (np.integer, np.bool_, bool)):
        return str(int(v))
    return str(v)


def dataset_to_csv(ds: xr.Dataset, path, primary: tuple[str, ...] | None = None) -> list[Path]:
    """Write the data variables of `ds` as tidy CSV tables.

    Variables are grouped by their dimensions. The `primary` group (default: the one with the
    most variables) goes to `path`, every other group to ``<stem>_<dim>_<dim>.csv`` beside it.
    Each table has one column per dimension (its coordinate values, or the index for a
    dimension without coordinate), the non-index coordinates along those dimensions (e.g.
    ``speed_rpm``, ``z_m``), then the variables; complex variables as ``*_real`` and
    ``*_imag``. 0-d variables are skipped (they are attributes of the NetCDF file).

    Returns
    -------
    list of Path
        The files written, the main table first.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    groups: dict[tuple[str, ...], list[str]] = {}
    for name, var in ds.data_vars.items():
        if var.ndim:
            groups.setdefault(tuple(var.dims), []).append(name)
    if not groups:
        return []
    order = sorted(groups, key=lambda d: (d != tuple(primary or ()), -len(groups[d]), len(d)))
    written = []
    for i, dims in enumerate(order):
        target = path if i == 0 else path.with_name(f"{path.stem}_{'_'.join(dims)}{path.suffix}")
        _write_table(ds, dims, groups[dims], target)
        written.append(target)
    return written


def _write_table(ds: xr.Dataset, dims: tuple[str, ...], names: list[str], target: Path) -> None:
    shape = tuple(ds.sizes[d] for d in dims)
    idx = np.indices(shape).reshape(len(dims), -1) if shape else np.zeros((0, 1), int)
    header, columns = [], []
    for k, d in enumerate(dims):
        if d in ds.coords:
            c = ds.coords[d]
            header.append(column_name(d, c.attrs.get("units")))
            columns.append(np.asarray(c.values)[idx[k]])
        else:
            header.append(d)
            columns.append(idx[k])
    for cname, c in ds.coords.items():
        if cname in dims or not c.dims or not set(c.dims) <= set(dims):
            continue
        vals = c.transpose(*[d for d in dims if d in c.dims]).values
        sub = tuple(idx[dims.index(d)] for d in dims if d in c.dims)
        header.append(column_name(cname, c.attrs.get("units")))
        columns.append(np.asarray(vals)[sub])
    for name in names:
        v = ds[name].transpose(*dims).values.reshape(-1)
        units = ds[name].attrs.get("units")
        if np.iscomplexobj(v):
            header += [column_name(f"{name}_real", units), column_name(f"{name}_imag", units)]
            columns += [v.real, v.imag]
        else:
            header.append(column_name(name, units))
            columns.append(v)
    with open(target, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        cols = [list(map(_fmt, c.tolist() if isinstance(c, np.ndarray) else c)) for c in columns]
        w.writerows(zip(*cols))
