#!/usr/bin/python3
"""Figures and the markdown report of an `lvsim study accuracy` file (docs/study-format.md).

    /usr/bin/python3 validation/study_report.py DIR/study.h5 DIR

writes DIR/report.md and DIR/*.png. `lvsim study` calls it; it reads only the study file.
"""
import math
import os
import sys

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

GROUPS = ["all", "rigid", "bending", "slosh", "control", "actuator"]


def attr(obj, name):
    v = obj.attrs[name]
    return v.decode() if isinstance(v, bytes) else v


def flags(ds):
    return attr(ds, "flag_meanings").split()


def config_labels(g):
    """Short label per config: 'adams scaled' plus the settings that differ from the defaults."""
    out = []
    for k in range(g["config"].shape[0]):
        method = flags(g["method"])[g["method"][k]]
        parts = [method, flags(g["atol_policy"])[g["atol_policy"][k]]]
        if g["jacobian"][k]:
            parts.append("dq")
        if g["linear_solver"][k]:
            parts.append("klu")
        if g["max_order"][k]:
            parts.append("q%d" % g["max_order"][k])
        if g["stald"][k]:
            parts.append("stald")
        out.append(" ".join(parts))
    return out


def series(f):
    """(label, x-axis name, x values, dataset getter) per line: CVODE configs over rtol, RKG over dt."""
    lines = []
    if "cvode" in f:
        g = f["cvode"]
        for k, lab in enumerate(config_labels(g)):
            lines.append((lab, g["rtol"][()], lambda n, g=g, k=k: g[n][k, :]))
    if "rkg" in f:
        g = f["rkg"]
        for k, lab in enumerate(rkg_labels(g)):
            lines.append((lab, g["dt"][()], lambda n, g=g, k=k: g[n][k, :]))
    return lines


def rkg_labels(g):
    """'rkg exact held' per RKG setting."""
    coef, rule = flags(g["coefficients"]), flags(g["rule"])
    return ["rkg %s %s" % (coef[g["coefficients"][k]], rule[g["rule"][k]]) for k in range(g["setting"].shape[0])]


def rkg_order(f, outdir, name):
    """Step halving: error against dt per RKG setting, with the observed orders."""
    g = f["rkg"]
    dt = g["dt"][()]
    fig, ax = plt.subplots(figsize=(7, 5))
    for k, lab in enumerate(rkg_labels(g)):
        e = g["max_rel_peak_all"][k, :]
        ok = np.isfinite(e) & (e > 0)
        if ok.any():
            ax.loglog(dt[ok], e[ok], marker="o", label=lab)
    for p, ls in ((1, ":"), (4, "--")):
        ax.loglog(dt, (dt / dt[0]) ** p * 1e-1, color="grey", linestyle=ls, linewidth=0.8, label="slope %d" % p)
    ax.axhline(f["reference"].attrs["resolve"], color="grey", linewidth=0.8)
    ax.set_xlabel("dt [s]")
    ax.set_ylabel("max over time and states of |error| / peak")
    ax.set_title("RKG step halving: %s" % os.path.basename(attr(f, "case_file")))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, name), dpi=110)
    plt.close(fig)


def style(label):
    ls = "-" if label.startswith("adams") else ("--" if label.startswith("bdf") else ":")
    marker = "o" if "scaled" in label else ("s" if "scalar" in label else "^")
    return dict(linestyle=ls, marker=marker, markersize=4)


def is_main(label):
    """The default settings (method x atol policy) and RKG; the rest are variants."""
    return label.startswith("rkg") or len(label.split()) == 2


def work_precision(f, outdir, cost, xlabel, name, keep=is_main):
    fig, ax = plt.subplots(figsize=(7, 5))
    lines = [s for s in series(f) if keep(s[0])]
    colors = plt.cm.tab20(np.linspace(0, 1, max(len(lines), 2)))
    for (lab, _, get), color in zip(lines, colors):
        x, y = get(cost), get("max_rel_peak_all")
        ok = np.isfinite(x) & np.isfinite(y) & (y > 0)
        if ok.any():
            ax.loglog(x[ok], y[ok], label=lab, color=color, **style(lab))
    resolve = f["reference"].attrs["resolve"]
    ax.axhline(resolve, color="grey", linewidth=0.8)
    ax.text(ax.get_xlim()[0], resolve, " resolve", va="bottom", color="grey", fontsize=8)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("max over time and states of |error| / peak")
    ax.set_title("Work-precision: %s%s" % (os.path.basename(attr(f, "case_file")),
                                             "" if keep is is_main else " (variants)"))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, name), dpi=110)
    plt.close(fig)


def proportionality(f, outdir, name):
    if "cvode" not in f:
        return
    g = f["cvode"]
    fig, axes = plt.subplots(2, 3, figsize=(12, 7), sharex=True)
    rtol = g["rtol"][()]
    for ax, grp in zip(axes.flat, GROUPS):
        for k, lab in enumerate(config_labels(g)):
            y = g["max_rel_peak_" + grp][k, :]
            ok = np.isfinite(y) & (y > 0)
            if ok.any() and is_main(lab):
                s = g["slope_" + grp][k]
                ax.loglog(rtol[ok], y[ok], label="%s (slope %.2f)" % (lab, s), **style(lab))
        ax.loglog(rtol, rtol, color="grey", linewidth=0.8, label="error = rtol")
        ax.axhline(f["reference"].attrs["resolve"], color="grey", linestyle=":", linewidth=0.8)
        ax.set_title("states: " + grp)
        ax.grid(True, which="both", alpha=0.3)
        ax.invert_xaxis()
        ax.legend(fontsize=6)
    for ax in axes[1]:
        ax.set_xlabel("rtol")
    for ax in axes[:, 0]:
        ax.set_ylabel("max |error| / peak")
    fig.suptitle("Tolerance proportionality (slope of log error vs log rtol, errors >= resolve)")
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, name), dpi=110)
    plt.close(fig)


def rtol_for(rtol, err, target):
    """rtol at which the error crosses `target` (log-log interpolation), or None."""
    ok = np.isfinite(err) & (err > 0)
    r, e = rtol[ok], err[ok]
    for i in range(len(r) - 1):
        lo, hi = sorted((e[i], e[i + 1]))
        if lo <= target <= hi and e[i] != e[i + 1]:
            u = (math.log10(target) - math.log10(e[i])) / (math.log10(e[i + 1]) - math.log10(e[i]))
            return 10 ** (math.log10(r[i]) + u * (math.log10(r[i + 1]) - math.log10(r[i])))
    return None


def fmt(x, digits=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    return "%.*g" % (digits, x)


EVENT_CLASSES = [("contact", "-"), ("release", "--"), ("aero", ":")]


def event_figure(f, outdir, gname, labels, xname, xlabel, name, slopes=()):
    """Event-time error (max |t - t_ref| per class) against rtol (CVODE) or dt (RKG)."""
    g = f[gname]
    x = g[xname][()]
    fig, ax = plt.subplots(figsize=(7, 5))
    for k, lab in enumerate(labels):
        for cls, ls in EVENT_CLASSES:
            e = g["event_err_" + cls][k, :]
            ok = np.isfinite(e) & (e > 0)
            if ok.any():
                ax.loglog(x[ok], e[ok], marker="o", markersize=4, linestyle=ls, label="%s, %s" % (lab, cls))
    for p in slopes:
        ax.loglog(x, (x / x[0]) ** p * 1e-3, color="grey", linewidth=0.8, linestyle=":", label="slope %d" % p)
    agree = f["reference"].attrs["event_agreement_max"]
    if np.isfinite(agree):
        ax.axhline(agree, color="grey", linewidth=0.8, label="reference agreement")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("max |t_event - t_ref| [s]")
    ax.set_title("Event-time error: %s" % os.path.basename(attr(f, "case_file")))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, name), dpi=110)
    plt.close(fig)


def observed_order(x, e, j):
    if j > 0 and np.isfinite(e[j]) and np.isfinite(e[j - 1]) and e[j] > 0 and e[j - 1] > 0:
        return fmt(math.log(e[j - 1] / e[j]) / math.log(x[j - 1] / x[j]))
    return "–"


def event_tables(f):
    """The events kind's tables: reference event list agreement, then per run."""
    ref = f["reference"]
    L = ["## Events", ""]
    L.append("Reference event list: solution a, %d events; solution b's event times against a's: max %s s "
             "(contact %s, release %s, aero switch %s), count difference %s. Events are matched within their "
             "kind, k-th to k-th (docs/study-format.md, \"Events\")."
             % (ref.attrs["n_events"], fmt(ref.attrs["event_agreement_max"]), fmt(ref.attrs["event_agreement_contact"]),
                fmt(ref.attrs["event_agreement_release"]), fmt(ref.attrs["event_agreement_aero"]),
                fmt(ref.attrs["event_agreement_count_diff"])))
    L.append("")
    for gname, labels, xname in (("cvode", config_labels, "rtol"), ("rkg", rkg_labels, "dt")):
        if gname not in f:
            continue
        g = f[gname]
        x = g[xname][()]
        L.append("| setting | %s | contact err [s] | release err [s] | aero err [s] | observed order (max) | "
                 "missed/extra events | root evals | segments | chattering guard |" % xname)
        L.append("|---|---|---|---|---|---|---|---|---|---|")
        for k, lab in enumerate(labels(g)):
            emax = g["event_err_max"][k, :]
            for j in range(len(x)):
                if not np.isfinite(g["status"][k, j]):
                    continue
                L.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |"
                         % (lab, fmt(x[j]), fmt(g["event_err_contact"][k, j]), fmt(g["event_err_release"][k, j]),
                            fmt(g["event_err_aero"][k, j]), observed_order(x, emax, j),
                            fmt(g["event_count_diff"][k, j], 4), fmt(g["root_evals"][k, j], 6),
                            fmt(g["segments"][k, j], 4), "hit" if g["chatter"][k, j] == 1 else "–"))
        L.append("")
    return L


def report(f, outdir, figures):
    ref = f["reference"]
    L = []
    L.append("# %s study: %s" % ({"accuracy": "Accuracy", "events": "Event", "rkg-order": "RKG order"}.get(attr(f, "study_kind"), "?"),
                                 os.path.basename(attr(f, "study_file"))))
    L.append("")
    L.append("Case `%s`, t = %s … %s s, output grid %s s; scalar atol %s. Generated by `lvsim study "
             "%s` (%s); numbers from `study.h5` (docs/study-format.md)."
             % (os.path.normpath(attr(f, "case_file")), fmt(f.attrs["t0"], 6), fmt(f.attrs["t_final"], 6), fmt(f.attrs["dt_out"]),
                fmt(f.attrs["scalar_atol"]), attr(f, "study_kind"), attr(f, "source") if "source" in f.attrs else "lvsim"))
    L.append("")
    L.append("## Reference")
    L.append("")
    L.append("- a: `%s`" % attr(ref, "solution_a"))
    L.append("- b: `%s`" % attr(ref, "solution_b"))
    L.append("- scaled atol_i = rtol × peak_i, peaks from a first pass (CVODE Adams, rtol %s, scalar atol)."
             % fmt(ref.attrs["first_pass_rtol"]))
    L.append("- Agreement, max over time |b − a| / peak: " +
             ", ".join("%s %s" % (g, fmt(ref.attrs["agreement_" + g])) for g in GROUPS) + ".")
    L.append("- Smallest error reported (resolve): %s; the study refuses a reference whose agreement exceeds "
             "resolve / 10." % fmt(ref.attrs["resolve"]))
    L.append("")
    L.append("Runs: %d, failed: %d, inapplicable settings left out: %d."
             % (f.attrs["n_runs"], f.attrs["n_failed"], f.attrs["n_skipped_inapplicable"]))
    failed = attr(f, "failed_runs")
    if failed:
        L.append("")
        L.append("Failed runs:")
        L.append("")
        for line in failed.split("\n"):
            L.append("- " + line)
    L.append("")
    for title, png in figures:
        L.append("![%s](%s)" % (title, png))
        L.append("")
    if attr(f, "study_kind") == "events":
        L += event_tables(f)
    if "cvode" in f:
        g = f["cvode"]
        labels = config_labels(g)
        rtol = g["rtol"][()]
        L.append("## Tolerance proportionality")
        L.append("")
        L.append("Slope of log10(max |error| / peak) against log10(rtol), fitted over the runs with error ≥ resolve.")
        L.append("")
        L.append("| setting | " + " | ".join(GROUPS) + " |")
        L.append("|---|" + "---|" * len(GROUPS))
        for k, lab in enumerate(labels):
            L.append("| %s | " % lab + " | ".join(fmt(g["slope_" + grp][k]) for grp in GROUPS) + " |")
        L.append("")
        L.append("## BDF versus Adams")
        L.append("")
        L.append("rtol each setting needs for a given error (log-log interpolation between grid points; – : "
                 "not reached in the grid).")
        L.append("")
        targets = [1e-4, 1e-5, 1e-6, 1e-7]
        L.append("| setting | group | " + " | ".join("error %s" % fmt(t) for t in targets) + " |")
        L.append("|---|---|" + "---|" * len(targets))
        for k, lab in enumerate(labels):
            for grp in ("all", "bending"):
                e = g["max_rel_peak_" + grp][k, :]
                L.append("| %s | %s | " % (lab, grp) + " | ".join(fmt(rtol_for(rtol, e, t), 2) for t in targets) + " |")
        L.append("")
        L.append("## Runs (CVODE)")
        L.append("")
        L.append("| setting | rtol | steps | RHS (incl. DQ) | Jacobians | LU setups | CPU [s] | err all | "
                 "err bending | err final | scd | mescd |")
        L.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
        for k, lab in enumerate(labels):
            for j, r in enumerate(rtol):
                st = g["status"][k, j]
                if not np.isfinite(st):
                    continue
                row = [lab, fmt(r), fmt(g["steps"][k, j], 6), fmt(g["rhs_total"][k, j], 7),
                       fmt(g["jac_evals"][k, j], 6), fmt(g["lin_setups"][k, j], 6), fmt(g["cpu_s"][k, j], 2),
                       fmt(g["max_rel_peak_all"][k, j]), fmt(g["max_rel_peak_bending"][k, j]),
                       fmt(g["final_rel_peak_all"][k, j]), fmt(g["scd_all"][k, j]), fmt(g["mescd_all"][k, j])]
                if st == 0:
                    row[7] = "failed"
                L.append("| " + " | ".join(row) + " |")
        L.append("")
    if "rkg" in f:
        g = f["rkg"]
        dt = g["dt"][()]
        L.append("## Runs (RKG)")
        L.append("")
        L.append("Observed order: log(e(2dt) / e(dt)) / log 2 between consecutive steps (step halving).")
        L.append("")
        L.append("| setting | dt [s] | steps | RHS | CPU [s] | err all | err bending | observed order |")
        L.append("|---|---|---|---|---|---|---|---|")
        for k, lab in enumerate(rkg_labels(g)):
            e = g["max_rel_peak_all"][k, :]
            for j in range(len(dt)):
                if not np.isfinite(g["status"][k, j]):
                    continue
                order = "–"
                if j > 0 and np.isfinite(e[j]) and np.isfinite(e[j - 1]) and e[j] > 0:
                    order = fmt(math.log(e[j - 1] / e[j]) / math.log(dt[j - 1] / dt[j]))
                L.append("| %s | %s | %s | %s | %s | %s | %s | %s |"
                         % (lab[4:], fmt(dt[j]), fmt(g["steps"][k, j], 7), fmt(g["rhs_total"][k, j], 8),
                            fmt(g["cpu_s"][k, j], 2), fmt(e[j]), fmt(g["max_rel_peak_bending"][k, j]), order))
        L.append("")
    L.append("CPU times are thread CPU seconds of the integration (median over %d repeat(s)); they are the only "
             "numbers that change between identical studies." % f.attrs["repeats"])
    L.append("")
    with open(os.path.join(outdir, "report.md"), "w") as out:
        out.write("\n".join(L))


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: study_report.py STUDY.h5 DIR")
    path, outdir = sys.argv[1], sys.argv[2]
    with h5py.File(path, "r") as f:
        figures = [("error vs CPU", "error_vs_cpu.png"), ("error vs RHS evaluations", "error_vs_rhs.png")]
        # (the figures are written for every kind; an rkg-order study has RKG lines only)
        work_precision(f, outdir, "cpu_s", "CPU time of the integration [s]", "error_vs_cpu.png")
        work_precision(f, outdir, "rhs_total", "right-hand side evaluations (incl. difference quotients)",
                       "error_vs_rhs.png")
        if any(not is_main(s[0]) for s in series(f)):
            work_precision(f, outdir, "cpu_s", "CPU time of the integration [s]", "error_vs_cpu_variants.png",
                           keep=lambda lab: not lab.startswith("rkg"))
            figures.append(("error vs CPU, every CVODE setting", "error_vs_cpu_variants.png"))
        if "rkg" in f:
            rkg_order(f, outdir, "rkg_order.png")
            figures.append(("RKG step halving", "rkg_order.png"))
        if "cvode" in f:
            proportionality(f, outdir, "tolerance_proportionality.png")
            figures.append(("tolerance proportionality", "tolerance_proportionality.png"))
        if attr(f, "study_kind") == "events":
            if "cvode" in f:
                event_figure(f, outdir, "cvode", config_labels(f["cvode"]), "rtol", "rtol", "event_error_vs_rtol.png")
                figures.insert(0, ("event-time error vs rtol", "event_error_vs_rtol.png"))
            if "rkg" in f:
                event_figure(f, outdir, "rkg", rkg_labels(f["rkg"]), "dt", "dt [s]", "event_error_vs_dt.png", (1, 4))
                figures.insert(1, ("RKG event-time error vs dt", "event_error_vs_dt.png"))
        report(f, outdir, figures)


if __name__ == "__main__":
    main()
