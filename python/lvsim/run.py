"""Run files (`lvsim run CASE.toml -o run.h5`): trajectory, events, configuration, solver
statistics and the stored inputs. Layout: docs/hdf5-schema.md, "Run file"."""
from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import os

import numpy as np
import pandas as pd
import xarray as xr

from ._h5 import (LvsimFileError, RunFailedError, attrs, describe, flag_meanings, members, open_h5, python_name, read,
                  register_kind, require_kind, text)

register_kind("run", lambda f: "trajectory" in f and "integrator" in f.attrs)

# Gimbal side of a model mode (mode = side + 3 when the nonlinear aero table is active).
_SIDES = {0: "free", 1: "stuck_pos", -1: "stuck_neg"}


@contextlib.contextmanager
def _open_run_file(path):
    """The open run file (an LvsimFileError for a file of any other kind)."""
    with open_h5(path) as f:
        require_kind(f, path, "run")
        yield f


def _state_names(f, path):
    st = f["events/state"]
    if "names" not in st.attrs:
        raise LvsimFileError(path, "/events/state: no 'names' attribute")
    names = text(st.attrs["names"]).split()
    units = text(st.attrs["units_list"]).split(", ") if "units_list" in st.attrs else [""] * len(names)
    return names, units


def _check_status(f, path, allow_failed):
    if text(f.attrs.get("status", b"ok")) == "failed" and not allow_failed:
        raise RunFailedError(
            path, f"the run failed at t = {float(f.attrs['failure_time']):.9g} s "
            f"({text(f.attrs['failure_flag'])}): {text(f.attrs['status_message'])}; "
            "open_run(..., allow_failed=True) reads the part computed before the failure")


def _variable(d, values, pyname):
    a = describe(d)
    a["lvsim_name"] = d.name.rsplit("/", 1)[-1]
    if "flag_values" in d.attrs:  # CF flags -> their meanings, as strings
        m = flag_meanings(d)
        a["flag_meanings"] = " ".join(m.values())
        a.pop("units", None)
        return xr.Variable("time", np.array([m.get(int(v), "?") for v in values], dtype=object), a)
    if pyname == "is_event_sample":
        return xr.Variable("time", values.astype(bool), a)
    return xr.Variable("time", values, a)


def open_run(path, *, unique_times=False, allow_failed=False, python_names=True) -> xr.Dataset:
    """The trajectory of a run as an xarray Dataset.

    Coordinates: ``time`` [s] and ``state`` (the state names); ``y`` and ``ydot`` [time, state] hold
    the states and the model's right-hand side (``ds.y.sel(state="phi")``), next to one variable per
    output. CF flags (``gimbal_flag``) are decoded to their meanings; ``is_event_sample`` is bool.
    The root attributes (status, integrator, provenance) are the Dataset's attrs.

    unique_times: drop the pre-event sample of every event pair (the post-event one is kept), so
        ``sel(time=..., method="nearest")`` and ``interp`` work.
    allow_failed: read a failed run's partial result instead of raising RunFailedError.
    python_names: 'F_pg.x1' -> 'F_pg_x1' (attribute access); the original is attrs['lvsim_name'].
    """
    with _open_run_file(path) as f:
        _check_status(f, path, allow_failed)
        tr = f["trajectory"]
        t = read(f, path, "trajectory/time")
        names, units = _state_names(f, path)
        rename = python_name if python_names else (lambda s: s)
        data = {}
        for key in members(tr):
            if key == "time":
                continue
            values = read(f, path, f"trajectory/{key}")
            if values.shape != t.shape:
                raise LvsimFileError(path, f"/trajectory/{key}: {values.shape[0]} values, time has {t.size}")
            data[rename(key)] = _variable(tr[key], values, rename(key))
        root = attrs(f)
    snames = [rename(s) for s in names]
    missing = [s for s in snames if s not in data or "ddt_" + s not in data]
    if missing:
        raise LvsimFileError(path, f"/trajectory: no series for state(s) {', '.join(missing)}")
    y = np.stack([data[s].values for s in snames], axis=1) if snames else np.empty((t.size, 0))
    ydot = np.stack([data["ddt_" + s].values for s in snames], axis=1) if snames else np.empty((t.size, 0))
    ds = xr.Dataset(data, coords={"time": ("time", t, {"units": "s", "long_name": "flight time"}),
                                  "state": ("state", np.array(snames, dtype=object)),
                                  "state_units": ("state", np.array(units, dtype=object))},
                    attrs=root)
    ds["y"] = (("time", "state"), y, {"long_name": "state vector (units: state_units)"})
    ds["ydot"] = (("time", "state"), ydot, {"long_name": "model right-hand side (units: state_units per s)"})
    if unique_times:
        ds = ds.isel(time=unique_time_index(t))
    return ds


def unique_time_index(t) -> np.ndarray:
    """Indices of the samples kept when each repeated time keeps only its last (post-event) sample."""
    t = np.asarray(t)
    keep = np.ones(t.size, dtype=bool)
    keep[:-1] = t[1:] != t[:-1]
    return np.flatnonzero(keep)


def events(path, *, python_names=True) -> pd.DataFrame:
    """The events of a run, one row each: time, kind (categorical, by flag_meanings), witness,
    direction, mode_before/after, gimbal_before/after (free, stuck_pos, stuck_neg),
    aero_table_before/after, detail, then ``<state>_before`` and ``<state>_after`` per state."""
    with _open_run_file(path) as f:
        names, _ = _state_names(f, path)
        kinds = flag_meanings(f["events/kind"])
        cols = {k: read(f, path, f"events/{k}") for k in
                ("t", "kind", "witness", "direction", "mode_before", "mode_after", "detail")}
        yb, ya = read(f, path, "events/y_before"), read(f, path, "events/y_after")
    n = cols["t"].size
    yb, ya = yb.reshape(n, len(names)), ya.reshape(n, len(names))
    df = pd.DataFrame({"time": cols["t"]})
    df["kind"] = pd.Categorical([kinds.get(int(k), "?") for k in cols["kind"]], categories=list(kinds.values()))
    for k in ("witness", "direction", "mode_before", "mode_after"):
        df[k] = cols[k]
    for when in ("before", "after"):
        mode = cols[f"mode_{when}"]
        df[f"gimbal_{when}"] = pd.Categorical([_SIDES[int(m) - 3 if m >= 2 else int(m)] for m in mode],
                                              categories=list(_SIDES.values()))
        df[f"aero_table_{when}"] = mode >= 2
    df["detail"] = cols["detail"]
    rename = python_name if python_names else (lambda s: s)
    for j, s in enumerate(names):
        df[f"{rename(s)}_before"] = yb[:, j]
        df[f"{rename(s)}_after"] = ya[:, j]
    return df


# /config keys written from integers (runCaseAttributes, std::to_string); every other number is a
# double written in its shortest round-trip form, so "2" there means 2.0.
_INT_KEYS = {"control.option", "solver.max_order", "solver.max_steps", "output.chatter_max_events",
             "output.max_switches_per_instant"}


def _typed(key: str, s: str):
    if s in ("true", "false"):
        return s == "true"
    if s.startswith("[") and s.endswith("]"):
        inner = s[1:-1].strip()
        return [_typed(key, x.strip()) for x in inner.split(",")] if inner else []
    try:
        return int(s) if key in _INT_KEYS else float(s)
    except ValueError:
        return s


def config(path) -> dict:
    """/config as a dict "section.key" -> bool, int, float, list of float or str (the case as
    resolved, in the order written)."""
    with _open_run_file(path) as f:
        if "config" not in f:
            raise LvsimFileError(path, "/config: no such group")
        return {k: _typed(k, text(v)) for k, v in f["config"].attrs.items()}


@dataclasses.dataclass
class SolverStats:
    """Statistics of a run: totals (the /solver attributes), per-segment values and the steps."""
    integrator: str
    totals: dict
    segments: pd.DataFrame
    steps: pd.DataFrame

    def __getitem__(self, key):
        return self.totals[key]


def _number(v):
    v = float(v)
    return int(v) if v.is_integer() and abs(v) < 2 ** 53 else v


def solver_stats(path) -> SolverStats:
    """/solver and /steps: totals as int where integral, per-segment DataFrame, step DataFrame."""
    with _open_run_file(path) as f:
        s = f["solver"]
        totals = {k: _number(v) for k, v in s.attrs.items()}
        seg = read(f, path, "solver/segment")
        segments = pd.DataFrame({k: read(f, path, f"solver/{k}") for k in s if k != "segment"},
                                index=pd.Index(seg, name="segment"))
        st = f["steps"]
        steps = pd.DataFrame({k: read(f, path, f"steps/{k}") for k in st if k != "step"},
                             index=pd.Index(read(f, path, "steps/step"), name="step"))
        integrator = text(f.attrs["integrator"])
    return SolverStats(integrator, totals, segments, steps)


def provenance(path) -> dict:
    """The root attributes of any lvsim file (version, commit, command line, inputs, status ...)."""
    with open_h5(path) as f:
        return attrs(f)


@dataclasses.dataclass
class StoredInput:
    """One input file stored in an output file: its original path, the path relative to the
    common directory of all inputs (where extract_inputs puts it), its text and SHA-256."""
    file: str
    relpath: str
    text: str
    sha256: str


def _suffix(i):
    return "" if i == 0 else f"_{i + 1}"


def _input_text(path, name) -> str:
    """An input's text: a root dataset (an attribute must fit the 64 KiB object header)."""
    with open_h5(path) as f:
        if name not in f:
            raise LvsimFileError(path, f"{name}: the stored input text is missing")
        v = f[name][()]
    return v.decode("utf-8") if isinstance(v, bytes) else str(v)


def inputs(path) -> list:
    """The input files a run (or the Data Program) read, as stored in the file, case first."""
    p = provenance(path)
    out = []
    i = 0
    while f"input_file{_suffix(i)}" in p:
        s = _suffix(i)
        body = _input_text(path, f"input_text{s}")
        digest = hashlib.sha256(body.encode("utf-8")).hexdigest()
        stored = p.get(f"input_sha256{s}", digest)
        if stored != digest:
            raise LvsimFileError(path, f"input_text{s}: SHA-256 {digest} differs from the stored {stored}")
        out.append(StoredInput(p[f"input_file{s}"], p.get(f"input_relpath{s}", os.path.basename(p[f"input_file{s}"])),
                               body, digest))
        i += 1
    if not out:
        raise LvsimFileError(path, "stores no input files")
    return out


def extract_inputs(path, directory) -> str:
    """Writes every stored input under `directory` at its relative path; returns the extracted
    case (the first input). `lvsim run` on it reproduces the run (same command-line options)."""
    items = inputs(path)
    root = os.path.realpath(directory)
    for item in items:
        dest = os.path.realpath(os.path.join(root, item.relpath))
        if os.path.commonpath([root, dest]) != root:
            raise LvsimFileError(path, f"stored input path {item.relpath!r} leaves the target directory")
        os.makedirs(os.path.dirname(dest), exist_ok=True)
        with open(dest, "w", encoding="utf-8", newline="") as out:
            out.write(item.text)
    return os.path.join(root, items[0].relpath)

