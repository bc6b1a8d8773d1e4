"""Data Program files (`lvsim data VEHICLE.toml -o coeffs.h5`): Section 2 coefficients, both
cascade sets, physical inputs, mass-matrix diagnostics and mode shapes. Layout: docs/hdf5-schema.md,
"Data Program file"."""
from __future__ import annotations

import numpy as np
import xarray as xr

from ._h5 import LvsimFileError, attrs, describe, members, open_h5, read, register_kind, require_kind

register_kind("coefficients", lambda f: "section2" in f and "cascade_free" in f)

# Groups on the node-time axis; the two cascade sets share their names and go on a `gimbal` axis.
_TIME_GROUPS = ("section2", "physical", "diagnostics")
_CASCADE = {"free": "cascade_free", "locked": "cascade_locked"}


def _group_vars(f, path, group, dims):
    out = {}
    for k in members(f[group]):
        d = f[group][k]
        if k in ("time", "x") or d.ndim != len(dims):
            continue
        a = describe(d)
        a["group"] = group
        out[k] = xr.Variable(dims, read(f, path, f"{group}/{k}"), a)
    return out


def open_coefficients(path) -> xr.Dataset:
    """The Data Program file as one Dataset on the node times.

    Section 2 coefficients, physical inputs and diagnostics are variables on ``time`` (each with
    attrs['group'] naming its group; a quantity stored in two groups, such as m or V in /section2
    and /physical, appears once); the cascade coefficients (K067 ..., C_ji, Q1..9, cond_A_se) are
    on (``gimbal``, ``time``) with gimbal = ["free", "locked"]; mode shapes, when the file has
    /modes, are ``Y_i``/``Yp_i`` on (time, ``x``). Root attributes (variant, placeholders,
    provenance) are the Dataset's attrs.
    """
    path = str(path)
    with open_h5(path) as f:
        require_kind(f, path, "coefficients")
        t = read(f, path, "section2/time")
        data = {}
        for g in _TIME_GROUPS:
            if g not in f:
                raise LvsimFileError(path, f"/{g}: no such group")
            if not np.array_equal(read(f, path, f"{g}/time"), t):
                raise LvsimFileError(path, f"/{g}/time differs from /section2/time")
            for k, v in _group_vars(f, path, g, ("time",)).items():
                if k not in data:
                    data[k] = v
                elif np.array_equal(data[k].values, v.values) and data[k].attrs.get("units") == v.attrs["units"]:
                    data[k].attrs["group"] += ", " + g  # the same quantity in two groups (m, V, q ...)
                else:
                    raise LvsimFileError(path, f"/{g}/{k} differs from /{data[k].attrs['group']}/{k}")
        sets = [_group_vars(f, path, g, ("time",)) for g in _CASCADE.values()]
        for k in sets[0]:
            if k in data:
                raise LvsimFileError(path, f"/cascade_free/{k}: name also used in /{data[k].attrs['group']}")
            a = dict(sets[0][k].attrs, group="cascade_free, cascade_locked")
            data[k] = xr.Variable(("gimbal", "time"), np.stack([s[k].values for s in sets]), a)
        coords = {"time": ("time", t, {"units": "s", "long_name": "flight time"}),
                  "gimbal": ("gimbal", np.array(list(_CASCADE), dtype=object))}
        if "modes" in f:
            coords["x"] = ("x", read(f, path, "modes/x"), {"units": "m", "long_name": "beam station"})
            data.update(_group_vars(f, path, "modes", ("time", "x")))
        root = attrs(f)
    return xr.Dataset(data, coords=coords, attrs=root)
