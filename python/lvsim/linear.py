"""Linearization files (`lvsim linearize CASE.toml -o lin.h5`): modes, L(jw) and the classified
crossings on the frozen flight times. Layout: docs/hdf5-schema.md, "Linearization file"."""
from __future__ import annotations

from ._h5 import open_group, register_kind

register_kind("linearization", lambda f: "linear" in f and "linearization" in f.attrs)


def open_linear(path):
    """The /linear group as a Dataset on its named dimensions (time, omega, eigen, crossing,
    state, flex_mode); the root attributes are its attrs."""
    return open_group(path, "linearization", "linear")
