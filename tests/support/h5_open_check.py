#!/usr/bin/python3
"""Opens an lvsim HDF5 file the way its users will and checks that nothing is lost on the way.

usage: /usr/bin/python3 tests/support/h5_open_check.py FILE [--require GROUP:DIM ...]

Every group holding datasets is opened with h5py and with xarray.open_dataset(engine="h5netcdf"),
and with engine="netcdf4" when python3-netcdf4 is installed. Per group and engine: the variables
are the group's datasets; each has the dimensions of its attached scales, each dimension has a
coordinate variable, units and long_name are non-empty str, the dtype is the stored one (float64
stays float64: no timedelta/datetime decoding) and the values equal h5py's exactly. Root, group and
variable attributes must come back equal to h5py's. Prints one line per failure; exit status 1 on any.
"""
import argparse
import sys

import h5py
import numpy as np
import xarray as xr

# Attributes that implement dimension scales; netCDF readers hide them.
HIDDEN = {"CLASS", "NAME", "REFERENCE_LIST", "DIMENSION_LIST", "_Netcdf4Dimid", "_Netcdf4Coordinates",
          "_NCProperties"}

failures = []


def fail(where, what):
    failures.append(f"{where}: {what}")


def plain(value):
    """An attribute value as a comparable Python object (bytes decoded, arrays as lists)."""
    if isinstance(value, bytes):
        return value.decode("utf-8")
    if isinstance(value, np.ndarray):
        return [plain(v) for v in value.tolist()] if value.ndim else plain(value.item())
    if isinstance(value, np.generic):
        return value.item()
    return value


def h5_attrs(obj):
    return {k: plain(v) for k, v in obj.attrs.items() if k not in HIDDEN}


def same_value(a, b):
    """Equality in which NaN equals NaN (a run file stores failure_time = NaN when nothing failed)."""
    if isinstance(a, float) and isinstance(b, float) and np.isnan(a) and np.isnan(b):
        return True
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same_value(x, y) for x, y in zip(a, b))
    return a == b


def compare_attrs(where, expected, got):
    got = {k: v for k, v in got.items() if k not in HIDDEN}
    if set(expected) != set(got):
        fail(where, f"attribute names {sorted(got)} != stored {sorted(expected)}")
    for k in set(expected) & set(got):
        if isinstance(got[k], bytes):
            fail(where, f"attribute {k!r} came back as bytes {got[k]!r}, not str")
        elif not same_value(plain(got[k]), expected[k]):
            fail(where, f"attribute {k!r} = {plain(got[k])!r}, stored {expected[k]!r}")


def data_groups(f):
    """Paths of all groups that hold datasets."""
    found = []

    def visit(name, obj):
        if isinstance(obj, h5py.Group) and any(isinstance(v, h5py.Dataset) for v in obj.values()):
            found.append("/" + name)
    f.visititems(visit)
    return found


def stored_dims(where, ds):
    """Dimension names of an HDF5 dataset, from its attached scales (a scale is its own dimension)."""
    if ds.attrs.get("CLASS") == b"DIMENSION_SCALE":
        return (plain(ds.attrs["NAME"]),)
    dims = []
    for axis, dim in enumerate(ds.dims):
        names = list(dim.keys())
        if len(names) != 1:
            fail(where, f"axis {axis} has {len(names)} dimension scales attached, need exactly 1")
            return None
        dims.append(names[0])
    return tuple(dims)


def check_variable(where, h5ds, var, ds):
    dims = stored_dims(where, h5ds)
    if dims is not None and var.dims != dims:
        fail(where, f"dims {var.dims} != attached scales {dims}")
    for d in var.dims:
        if d not in ds.coords:
            fail(where, f"dimension {d!r} has no coordinate variable")
    for key in ("units", "long_name"):
        value = var.attrs.get(key)
        if not isinstance(value, str) or not value:
            fail(where, f"{key} missing or not a non-empty str: {value!r}")
    if var.dtype.kind in "mM":
        units = var.encoding.get("units", var.attrs.get("units"))
        fail(where, f"decoded as {var.dtype} (units {units!r}); must stay numeric")
    elif var.dtype != h5ds.dtype:
        fail(where, f"dtype {var.dtype} != stored {h5ds.dtype}")
    elif var.dtype.kind == "f" and var.dtype != np.float64:
        fail(where, f"float dtype {var.dtype}, expected float64")
    elif not np.array_equal(var.values, h5ds[()], equal_nan=True):
        fail(where, "values differ from h5py's")
    compare_attrs(where, h5_attrs(h5ds), var.attrs)


def check_group(path, f, group, engine):
    where = f"{engine} {group}"
    try:
        ds = xr.open_dataset(path, group=group, engine=engine)
    except Exception as e:  # any failure to open is what this script reports
        fail(where, f"cannot open: {type(e).__name__}: {e}")
        return None
    with ds:
        h5group = f[group]
        stored = {k for k, v in h5group.items() if isinstance(v, h5py.Dataset)}
        seen = set(ds.variables)
        if seen != stored:
            fail(where, f"variables {sorted(seen)} != datasets {sorted(stored)}")
        for name in sorted(stored & seen):
            check_variable(f"{where}/{name}", h5group[name], ds[name], ds)
        compare_attrs(where, h5_attrs(h5group), ds.attrs)
        return {d: ds.sizes[d] for d in ds.dims}


def check_root(path, f, engine):
    try:
        with xr.open_dataset(path, engine=engine) as ds:
            compare_attrs(f"{engine} /", h5_attrs(f), ds.attrs)
    except Exception as e:
        fail(f"{engine} /", f"cannot open: {type(e).__name__}: {e}")


def netcdf4_available():
    try:
        import netCDF4  # noqa: F401  (only asks whether the engine can be used)
    except ImportError:
        return False
    return True


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("file")
    parser.add_argument("--require", action="append", default=[], metavar="GROUP:DIM",
                        help="group that must exist with this dimension (repeatable)")
    args = parser.parse_args()
    engines = ["h5netcdf"] + (["netcdf4"] if netcdf4_available() else [])
    try:
        f = h5py.File(args.file, "r")
    except Exception as e:
        print(f"FAIL {args.file}: h5py cannot open it: {e}")
        return 1
    with f:
        groups = data_groups(f)
        if not groups:
            fail(args.file, "no group holds datasets")
        dims = {}
        for engine in engines:
            check_root(args.file, f, engine)
            for g in groups:
                found = check_group(args.file, f, g, engine)
                if found is not None:
                    dims[g] = found
        for req in args.require:
            group, _, dim = req.partition(":")
            group = "/" + group.strip("/")
            if dim not in dims.get(group, {}):
                fail(args.file, f"required group {group} with dimension {dim!r} not found")
    for line in failures:
        print("FAIL", line)
    sizes = "; ".join(f"{g} {d}" for g, d in dims.items())
    print(f"{'FAILED' if failures else 'OK'}: {args.file}, engines {', '.join(engines)}, groups: {sizes}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
