"""Study files (`lvsim study KIND STUDY.toml -o DIR`: DIR/study.h5): one Dataset per group on its
named dimensions (/reference on state, /cvode on config x rtol, /rkg on setting x dt, ...; the
stiffness kind: /frozen on time x mode, /cvode on run, /cvode/run_<k> on step x mode).
Layout: docs/study-format.md, "The study file study.h5"."""
from __future__ import annotations

import h5py

from ._h5 import open_group, open_h5, register_kind, require_kind

# The stiffness kind has no /reference; every study file has the root attribute study_kind.
register_kind("study", lambda f: "study_kind" in f.attrs or ("reference" in f and "trajectory" not in f))


def open_study(path) -> dict:
    """{group name: Dataset}; the root attributes (kind, study file, provenance) are each
    Dataset's attrs."""
    path = str(path)
    with open_h5(path) as f:
        require_kind(f, path, "study")
        groups = [k for k in f if isinstance(f[k], h5py.Group)]
        groups += [g + "/" + k for g in groups for k in f[g] if isinstance(f[g][k], h5py.Group)]  # cvode/run_<k>
    return {g: open_group(path, "study", g) for g in groups}
