"""Run-to-run comparison as `lvsim compare` does it (src/io/compare.hpp): run B interpolated at
run A's times segment-wise (never across an event pair; a time equal to an event time takes the
after-event segment), cubic Hermite from B's stored rates ``ddt_<name>``, linear without them."""
from __future__ import annotations

import numpy as np
import pandas as pd

from ._h5 import LvsimFileError, attrs, flag_meanings, members, open_h5, read, register_kind, require_kind, text

register_kind("compare", lambda f: "variables" in f and "file_a" in f.attrs)


class _Run:
    """Time axis, event-pair segments and the raw /trajectory datasets of one run file."""

    def __init__(self, path):
        self.path = str(path)
        with open_h5(path) as f:
            require_kind(f, path, "run")
            self.t = read(f, path, "trajectory/time").astype(float)
            self.is_event = read(f, path, "trajectory/is_event_sample").astype(bool)
            self.series, self.units, self.float_names = {}, {}, []
            for k in members(f["trajectory"]):
                d = f["trajectory"][k]
                self.series[k] = read(f, path, f"trajectory/{k}")
                self.units[k] = text(d.attrs.get("units", b""))
                if (d.dtype == np.float64 and k not in ("time", "gimbal_mode") and not k.startswith("ddt_")
                        and "flag_values" not in d.attrs):
                    self.float_names.append(k)
            kinds = flag_meanings(f["events/kind"])
            self.event_t = read(f, path, "events/t")
            self.event_kind = [kinds[int(k)] for k in read(f, path, "events/kind")]
        if self.t.size == 0:
            raise LvsimFileError(path, "/trajectory/time has no samples")
        self.seg_begin = [0]
        for i in range(1, self.t.size):
            if self.t[i] > self.t[i - 1]:
                continue
            if self.t[i] < self.t[i - 1]:
                raise LvsimFileError(path, f"/trajectory/time decreases at sample {i}")
            if not (self.is_event[i - 1] and self.is_event[i]):
                raise LvsimFileError(path, f"/trajectory/time repeats t = {self.t[i]!r} outside an event pair")
            self.seg_begin.append(i)
        self.seg_begin = np.array(self.seg_begin)

    def values(self, name):
        if name not in self.series:
            raise LvsimFileError(self.path, f"/trajectory/{name}: no such dataset")
        return self.series[name]


def _hermite(t, y, dydt, tq, seg_begin):
    """y at tq from samples (t, y, dydt) cut into segments at seg_begin (dydt None: linear)."""
    tq = np.asarray(tq, dtype=float)
    out = np.empty(tq.shape)
    k = np.maximum(np.searchsorted(t[seg_begin], tq, side="right") - 1, 0)
    ends = np.append(seg_begin[1:], t.size)
    for i_q, (x, seg) in enumerate(zip(tq, k)):
        lo, hi = seg_begin[seg], ends[seg]
        j = lo + np.searchsorted(t[lo:hi], x, side="right")
        if j >= hi:
            out[i_q] = y[hi - 1]
            continue
        i = j - 1
        h = t[j] - t[i]
        u = (x - t[i]) / h
        if dydt is None:
            out[i_q] = y[i] + u * (y[j] - y[i])
            continue
        v = 1.0 - u
        out[i_q] = ((1.0 + 2.0 * u) * v * v * y[i] + u * v * v * h * dydt[i] + u * u * (3.0 - 2.0 * u) * y[j]
                    - u * u * v * h * dydt[j])
    return out


def interpolate(path, times, variables=None) -> pd.DataFrame:
    """Variables of the run file `path` at `times` (segment-wise cubic Hermite with the stored
    rates, as `lvsim compare` evaluates run B); default: every float64 trajectory variable."""
    r = _Run(path)
    names = r.float_names if variables is None else list(variables)
    out = {}
    for n in names:
        rates = r.series.get("ddt_" + n)
        out[n] = _hermite(r.t, r.values(n), rates, times, r.seg_begin)
    return pd.DataFrame(out, index=pd.Index(np.asarray(times, dtype=float), name="time"))


def compare(a, b, variables=None, *, t_min=-np.inf, t_max=np.inf, reference="b",
            exclude_events=0.0) -> pd.DataFrame:
    """The variable metrics of `lvsim compare A B` (max_abs, max_rel_peak, rms, t_max, scd, peak
    per variable, indexed by name) over A's non-event samples in the common time range."""
    if reference not in ("a", "b"):
        raise ValueError(f'reference must be "a" or "b", got {reference!r}')
    ra, rb = _Run(a), _Run(b)
    t0, t1 = max(ra.t[0], rb.t[0], t_min), min(ra.t[-1], rb.t[-1], t_max)
    if not t0 <= t1:
        raise LvsimFileError(a, f"does not overlap {b} in time")
    ev = np.concatenate([ra.event_t, rb.event_t])
    ta = ra.t
    keep = (~ra.is_event) & (ta >= t0) & (ta <= t1)
    if exclude_events > 0 and ev.size:
        keep &= ~(np.abs(ta[:, None] - ev[None, :]) <= exclude_events).any(axis=1)
    idx = np.flatnonzero(keep)
    if idx.size == 0:
        raise LvsimFileError(a, "no non-event sample left in the common range")
    # Default: the float64 variables present in both, in name order (as `lvsim compare` lists them).
    names = sorted(n for n in ra.float_names if n in rb.float_names) if variables is None else list(variables)
    rows = {}
    for n in names:
        if ra.units.get(n) != rb.units.get(n):
            raise LvsimFileError(b, f"/trajectory/{n}: units {rb.units.get(n)!r} differ from {ra.units.get(n)!r} in {a}")
        ya = ra.values(n)[idx]
        yb = _hermite(rb.t, rb.values(n), rb.series.get("ddt_" + n), ta[idx], rb.seg_begin)
        rows[n] = _metrics(ta[idx], ya - yb, yb if reference == "b" else ya, ra.units[n])
    return pd.DataFrame.from_dict(rows, orient="index")


def _metrics(t, e, ref, units):
    if np.isnan(e).any() or np.isnan(ref).any():
        return dict(units=units, max_abs=np.nan, max_rel_peak=np.nan, rms=np.nan, t_max=np.nan, scd=np.nan,
                    peak=np.nan)
    ae = np.abs(e)
    i = int(np.argmax(ae))
    max_abs, peak = float(ae[i]), float(np.abs(ref).max())
    rel = 0.0 if max_abs == 0 else (np.inf if peak == 0 else max_abs / peak)
    with np.errstate(divide="ignore"):
        scd = float(-np.log10(rel))
    return dict(units=units, max_abs=max_abs, max_rel_peak=rel, rms=float(np.sqrt(np.sum(e * e) / e.size)),
                t_max=float(t[i]) if max_abs > 0 else float(t[0]), scd=scd, peak=peak)


def open_compare(path) -> dict:
    """A comparison file (`lvsim compare A B --h5 F`): {"variables": DataFrame of the metrics by
    variable name, "events": matched events, "unmatched": unmatched events, "attrs": root attrs}."""
    path = str(path)
    with open_h5(path) as f:
        require_kind(f, path, "compare")
        var = f["variables"]
        names = text(var["variable"].attrs["names"]).split()
        units = text(var["variable"].attrs["units_list"]).split(", ")
        metrics = {k: read(f, path, f"variables/{k}") for k in var if k != "variable"}
        variables = pd.DataFrame(metrics, index=pd.Index(names, name="name"))
        variables.insert(0, "units", units)
        ev = f["events"]
        events = pd.DataFrame({k: read(f, path, f"events/{k}") for k in ev if k != "event"})
        events.insert(0, "kind", text(ev["event"].attrs["kinds"]).split())
        un = f["unmatched"]
        unmatched = pd.DataFrame({"kind": text(un["unmatched"].attrs["kinds"]).split(),
                                  "t": read(f, path, "unmatched/t"),
                                  "run": ["ab"[int(r)] for r in read(f, path, "unmatched/run")]})
        root = attrs(f)
    return {"variables": variables, "events": events, "unmatched": unmatched, "attrs": root}
