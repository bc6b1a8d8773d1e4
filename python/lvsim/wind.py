"""Wind files (`lvsim wind ... --h5 wind.h5`): the profile on altitude and, with a trajectory,
alpha_w on time. Layout: docs/hdf5-schema.md, "Wind file"."""
from __future__ import annotations

import xarray as xr

from ._h5 import attrs, describe, members, open_h5, read, register_kind, require_kind

register_kind("wind", lambda f: "profile" in f and "wind" in f.attrs)


def _dataset(f, path, group, dim):
    g = f[group]
    data = {k: xr.Variable(dim, read(f, path, f"{group}/{k}"), describe(g[k])) for k in members(g) if k != dim}
    return xr.Dataset(data, coords={dim: (dim, read(f, path, f"{group}/{dim}"), describe(g[dim]))})


def open_wind(path) -> dict:
    """{"profile": Dataset on altitude, "alpha_w": Dataset on time (if written)}; the root
    attributes (wind description, placeholder flag, provenance) are each Dataset's attrs."""
    path = str(path)
    with open_h5(path) as f:
        require_kind(f, path, "wind")
        root = attrs(f)
        out = {"profile": _dataset(f, path, "profile", "altitude")}
        if "alpha_w" in f:
            out["alpha_w"] = _dataset(f, path, "alpha_w", "time")
    for ds in out.values():
        ds.attrs.update(root)
    return out
