#!/usr/bin/python3
"""Figures of docs/rkg-studies.md from the CSVs the study tests write.

    mkdir -p /tmp/study && LVSIM_STUDY_CSV=/tmp/study build/test_rkg_stop_rules
    LVSIM_STUDY_CSV=/tmp/study build/test_tables_vs_exact
    /usr/bin/python3 validation/plot_stop_rules.py /tmp/study docs/img
"""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def slope(ax, x, y0, order, label):
    """Reference line through (x[0], y0) with the given log-log slope."""
    ax.loglog([x[0], x[-1]], [y0, y0 * (x[-1] / x[0]) ** order], "k:", lw=1)
    ax.annotate(label, (x[-1], y0 * (x[-1] / x[0]) ** order), fontsize=8)


def stop_rules(data, out):
    d = read(data / "stop_rules.csv")
    dt = d["dt"]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.loglog(dt, d["held"], "o-", label="held")
    ax.loglog(dt, d["located"], "s-", label="located")
    ax.loglog(dt, d["clamp1967"], "^-", label="1967-clamp")
    slope(ax, dt, 2 * d["held"][0], 1, "slope 1")
    slope(ax, dt, 3 * d["located"][0], 4, "slope 4")
    ax.invert_xaxis()
    ax.set_xlabel("RKG step dt [s]")
    ax.set_ylabel("state error / peak (max over components), 0.3 s after release")
    ax.set_title("Gimbal stop rules vs event-located CVODE (rtol 1e-13)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "stop_rules_convergence.png", dpi=120)


def tables_vs_exact(data, out):
    k = read(data / "tables_vs_exact_K.csv")
    f = read(data / "tables_vs_exact_flight.csv")
    h = k["spacing"]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.loglog(h, k["K_difference"], "o-", label="K tables - K(interpolated Section 2), mid-points 40-60 s")
    ax.loglog(f["spacing"], f["rigid_difference"], "s-", label="flight 40-45 s: rigid states (RKG tables - exact)")
    ax.loglog(f["spacing"], f["state_difference"], "^--", label="flight 40-45 s: whole state")
    slope(ax, h, 2 * k["K_difference"][0], 2, "slope 2")
    ax.set_xlabel("Data Program node spacing [s]")
    ax.set_ylabel("difference / peak")
    ax.set_title("RKG coefficient modes: tables vs exact")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "tables_vs_exact.png", dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_stop_rules.py CSV_DIR OUT_DIR")
    data, out = Path(sys.argv[1]), Path(sys.argv[2])
    stop_rules(data, out)
    tables_vs_exact(data, out)
