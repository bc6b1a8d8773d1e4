"""HDF5 access shared by the readers: one-line errors, attribute decoding, file-kind detection.

Every reader opens its file through :func:`open_h5` and checks the kind with :func:`require_kind`, so
a wrong, truncated or missing file is one ``LvsimFileError`` line naming the file, never a stack of
h5py internals.
"""
from __future__ import annotations

import contextlib
import os

import h5py
import numpy as np


class LvsimFileError(ValueError):
    """A file lvsim cannot read as asked: ``FILE: what is wrong`` (one line)."""

    def __init__(self, path, what):
        self.path = os.fspath(path)
        self.what = what
        super().__init__(f"{self.path}: {what}")


class RunFailedError(LvsimFileError):
    """A run file whose status is ``failed`` (open it with ``allow_failed=True`` to read the part
    computed before the failure)."""


# File kinds: name -> predicate on an open h5py.File. A reader module for a new kind (study, trim,
# linearization) adds one entry with register_kind(); the first predicate that holds names the file.
_KINDS: list[tuple[str, object]] = []


def register_kind(name, predicate):
    _KINDS.append((name, predicate))


def file_kind(f: h5py.File) -> str:
    for name, pred in _KINDS:
        if pred(f):
            return name
    return "unknown"


@contextlib.contextmanager
def open_h5(path):
    """h5py.File opened read-only; a missing, unreadable or truncated file is an LvsimFileError."""
    p = os.fspath(path)
    if not os.path.exists(p):
        raise LvsimFileError(p, "no such file")
    try:
        f = h5py.File(p, "r")
    except OSError as e:  # truncated, not HDF5, permission: h5py's message without its internals
        raise LvsimFileError(p, f"not a readable HDF5 file ({_short(e)})") from None
    try:
        yield f
    except (KeyError, OSError) as e:  # a damaged object inside an otherwise readable file
        raise LvsimFileError(p, f"damaged or incomplete file ({_short(e)})") from None
    finally:
        f.close()


def _short(e):
    """The first line of h5py's message ("Unable to open file (truncated file: eof = ...)")."""
    return str(e).splitlines()[0] if str(e) else type(e).__name__


def require_kind(f: h5py.File, path, want: str):
    kind = file_kind(f)
    if kind != want:
        article = "an" if want[0] in "aeiou" else "a"
        raise LvsimFileError(path, f"is a {kind} file, not {article} {want} file"
                             if kind != "unknown" else f"is not {article} {want} file written by lvsim")


def text(v) -> str:
    """A string attribute as str (h5py returns lvsim's fixed-length strings as bytes)."""
    if isinstance(v, bytes):
        return v.decode("utf-8")
    if isinstance(v, np.ndarray) and v.dtype.kind == "S":
        return v.tobytes().decode("utf-8").rstrip("\0")
    return str(v)


def attr_value(v):
    """An attribute as a Python value: str, float, int or a numpy array."""
    if isinstance(v, (bytes, np.bytes_)):
        return v.decode("utf-8")
    if isinstance(v, np.ndarray):
        return v if v.size != 1 else v.reshape(()).item()
    if isinstance(v, np.generic):
        return v.item()
    return v


def attrs(obj) -> dict:
    return {k: attr_value(v) for k, v in obj.attrs.items()}


def read(f: h5py.File, path, name):
    """Dataset `name` as a numpy array (an empty null-dataspace dataset as an empty array)."""
    if name not in f:
        raise LvsimFileError(path, f"{name}: no such dataset")
    d = f[name]
    if d.shape is None:
        return np.empty(0, dtype=d.dtype)
    return d[()]


def describe(d) -> dict:
    """units and long_name of a dataset (read by name: iterating every attribute also decodes the
    dimension-scale references, which is slow)."""
    out = {}
    for k in ("units", "long_name"):
        if k in d.attrs:
            out[k] = text(d.attrs[k])
    return out


def members(group) -> list:
    """Names in a group in creation order (lvsim's writer tracks it; h5py iterates by name)."""
    names = []
    try:
        group.id.links.iterate(lambda n: names.append(n.decode()), idx_type=h5py.h5.INDEX_CRT_ORDER)
    except (ValueError, RuntimeError, KeyError):  # a file written without creation-order tracking
        names = list(group)
    return names


def flag_meanings(ds) -> dict:
    """CF flag attributes of a dataset as {code: meaning}."""
    codes = np.atleast_1d(ds.attrs["flag_values"]).tolist()
    names = text(ds.attrs["flag_meanings"]).split()
    return dict(zip(codes, names))


def python_name(name: str) -> str:
    """A variable name usable as a Python attribute: 'F_pg.x1' -> 'F_pg_x1'."""
    return name.replace(".", "_")


def open_group(path, kind: str, group: str):
    """The netCDF-4 group `group` of a file of `kind` as an xarray Dataset on its named dimensions
    (loaded, the file closed), with the root attributes as its attrs."""
    import xarray as xr  # the readers that need it import it too; _h5 itself stays on h5py

    path = str(path)
    with open_h5(path) as f:
        require_kind(f, path, kind)
        root = attrs(f)
    with xr.open_dataset(path, group=group, engine="h5netcdf") as ds:
        out = ds.load()
    out.attrs.update(root)
    return out
