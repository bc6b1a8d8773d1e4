"""Linearization files (`lvsim linearize CASE.toml -o lin.h5`): modes, L(jw) and the classified
crossings on the frozen flight times. Layout: docs/hdf5-schema.md, "Linearization file"."""
from __future__ import annotations

import xarray as xr

from ._h5 import attrs, open_h5, register_kind, require_kind

register_kind("linearization", lambda f: "linear" in f and "linearization" in f.attrs)


def open_linear(path) -> xr.Dataset:
    """The /linear group as a Dataset on its named dimensions (time, omega, eigen, crossing,
    state, flex_mode); the root attributes are its attrs."""
    path = str(path)
    with open_h5(path) as f:
        require_kind(f, path, "linearization")
        root = attrs(f)
    with xr.open_dataset(path, group="linear", engine="h5netcdf") as ds:
        out = ds.load()
    out.attrs.update(root)
    return out
