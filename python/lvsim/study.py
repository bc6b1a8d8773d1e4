"""Study files (`lvsim study KIND STUDY.toml -o DIR`: DIR/study.h5): one Dataset per group on its
named dimensions (/reference on state, /cvode on config x rtol, /rkg on setting x dt, ...).
Layout: docs/study-format.md, "The study file study.h5"."""
from __future__ import annotations

import h5py
import xarray as xr

from ._h5 import attrs, open_h5, register_kind, require_kind

register_kind("study", lambda f: "reference" in f and "trajectory" not in f)


def open_study(path) -> dict:
    """{group name: Dataset}; the root attributes (kind, study file, provenance) are each
    Dataset's attrs."""
    path = str(path)
    with open_h5(path) as f:
        require_kind(f, path, "study")
        root = attrs(f)
        groups = [k for k in f if isinstance(f[k], h5py.Group)]
    out = {}
    for g in groups:
        with xr.open_dataset(path, group=g, engine="h5netcdf") as ds:
            out[g] = ds.load()
        out[g].attrs.update(root)
    return out
