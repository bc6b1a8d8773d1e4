"""Trim files (`lvsim trim CASE.toml -o trim.h5`): the trimmed states and outputs with KINSOL's
report on the frozen flight times. Layout: docs/hdf5-schema.md, "Trim file"."""
from __future__ import annotations

from ._h5 import open_group, register_kind

register_kind("trim", lambda f: "trim" in f and "trim_kind" in f.attrs)


def open_trim(path):
    """The /trim group as a Dataset on ``time``; the root attributes (trim kind, drift, KINSOL
    settings, provenance) are its attrs."""
    return open_group(path, "trim", "trim")
