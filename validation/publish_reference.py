#!/usr/bin/python3
"""Publishes a study's reference solution (validation/reference/README.md).

    /usr/bin/python3 validation/publish_reference.py STUDY_DIR NAME EVERY_S

reads STUDY_DIR/reference/a.h5 and b.h5 (the two reference solutions of `lvsim study`) and writes
validation/reference/NAME.csv: the state of solution a at t0, t0 + EVERY_S, ... and t_final, one row
per time; then rows `peak` (max |a| over the flight), `agreement` (max over the published times of
|b - a| / peak) and `scd` (-log10 agreement: the digits the two solutions share). If the solutions
have state events (stop contacts and releases, aero switches), NAME_events.csv lists each with its
time in a and the difference b - a.
"""
import math
import os
import sys

import h5py
import numpy as np


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def trajectory(path, names):
    """Time, event-sample flags, the states and the /config attributes of a run file."""
    with h5py.File(path, "r") as f:
        tr = f["trajectory"]
        cfg = {k: text(v) for k, v in f["config"].attrs.items()}
        return tr["time"][()], tr["is_event_sample"][()], {n: tr[n][()] for n in names}, cfg


def event_list(path):
    with h5py.File(path, "r") as f:
        e = f["events"]
        kinds = text(e["kind"].attrs["flag_meanings"]).split()
        return [(kinds[k], t) for k, t in zip(e["kind"][()], e["t"][()]) if kinds[k] != "breakpoint"]


def events(refdir, out):
    a, b = event_list(os.path.join(refdir, "a.h5")), event_list(os.path.join(refdir, "b.h5"))
    if not a:
        return
    if [k for k, _ in a] != [k for k, _ in b]:
        sys.exit("the two solutions have different event sequences")
    with open(out, "w") as o:
        o.write("# state events of solution a and the difference of solution b (validation/reference/README.md)\n")
        o.write("kind,t,dt_b_minus_a\n")
        for (k, ta), (_, tb) in zip(a, b):
            o.write("%s,%.17g,%.3g\n" % (k, ta, tb - ta))
    print("%s: %d events, max |dt| = %.3g s" % (out, len(a), max(abs(tb - ta) for (_, ta), (_, tb) in zip(a, b))))


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    study, name, every = sys.argv[1], sys.argv[2], float(sys.argv[3])
    with h5py.File(os.path.join(study, "study.h5"), "r") as f:
        names = text(f["reference"].attrs["state_names"]).split()
        sol_a = text(f["reference"].attrs["solution_a"])
        sol_b = text(f["reference"].attrs["solution_b"])
        case = os.path.normpath(text(f.attrs["case_file"]))
    ta, eva, a, cfg = trajectory(os.path.join(study, "reference", "a.h5"), names)
    tb, evb, b, _ = trajectory(os.path.join(study, "reference", "b.h5"), names)
    ka, kb = eva == 0, evb == 0  # the non-event samples (one per output time)
    ta, tb = ta[ka], tb[kb]
    t0, t1 = ta[0], ta[-1]
    want = list(np.arange(t0, t1, every)) + [t1]
    peak, agree = [], []
    idx_a = [int(np.argmin(np.abs(ta - t))) for t in want]
    idx_b = [int(np.argmin(np.abs(tb - t))) for t in want]
    for ia, ib in zip(idx_a, idx_b):
        if abs(ta[ia] - tb[ib]) > 1e-9:
            sys.exit("the two solutions have no common sample at t = %.17g" % ta[ia])
    for n in names:
        ya, yb = a[n][ka], b[n][kb]
        p = float(np.max(np.abs(ya)))
        peak.append(p)
        d = max(abs(ya[i] - yb[j]) for i, j in zip(idx_a, idx_b))
        agree.append(d / p if p > 0 else 0.0)
    rows = [[ta[i]] + [a[n][ka][i] for n in names] for i in idx_a]
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "reference", name + ".csv")
    with open(out, "w") as o:
        o.write("# lvsim published reference solution '%s' (validation/reference/README.md)\n" % name)
        o.write("# case: %s (as resolved: variant %s, span %s .. %s s)\n"
                % (case, cfg.get("variant", "?"), cfg.get("t0", "?"), cfg.get("t_final", "?")))
        o.write("# solution a (the values): %s\n# solution b (the check): %s\n" % (sol_a, sol_b))
        o.write("# atol_i = rtol * peak_i (peaks of a first pass); rows: the state of a at each time [SI units],\n")
        o.write("# then peak (max |a| over the output grid), agreement (max over these times |b - a| / peak),\n")
        o.write("# scd (-log10 agreement)\n")
        o.write("t," + ",".join(names) + "\n")
        for r in rows:
            o.write(",".join("%.17g" % x for x in r) + "\n")
        o.write("peak," + ",".join("%.17g" % x for x in peak) + "\n")
        o.write("agreement," + ",".join("%.3g" % x for x in agree) + "\n")
        o.write("scd," + ",".join("%.2f" % (-math.log10(x) if x > 0 else 99.0) for x in agree) + "\n")
    events(os.path.join(study, "reference"), out[:-4] + "_events.csv")
    print("%s: %d times, scd >= %.2f" % (out, len(rows), min(-math.log10(x) if x > 0 else 99.0 for x in agree)))


if __name__ == "__main__":
    main()
