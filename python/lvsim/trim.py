"""Trim files (`lvsim trim CASE.toml -o trim.h5`): the trimmed states and outputs with KINSOL's
report on the frozen flight times. Layout: docs/hdf5-schema.md, "Trim file"."""
from __future__ import annotations

import xarray as xr

from ._h5 import attrs, open_h5, register_kind, require_kind

register_kind("trim", lambda f: "trim" in f and "trim_kind" in f.attrs)


def open_trim(path) -> xr.Dataset:
    """The /trim group as a Dataset on ``time``; the root attributes (trim kind, drift, KINSOL
    settings, provenance) are its attrs."""
    path = str(path)
    with open_h5(path) as f:
        require_kind(f, path, "trim")
        root = attrs(f)
    with xr.open_dataset(path, group="trim", engine="h5netcdf") as ds:
        out = ds.load()
    out.attrs.update(root)
    return out
