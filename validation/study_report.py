#!/usr/bin/python3
"""Figures and the markdown report of an `lvsim study` file (docs/study-format.md): accuracy, events,
rkg-order and stiffness.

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
    if "event_resolve" in ref.attrs:
        errs = [f[g]["event_err_" + cls][()] for g in ("cvode", "rkg") if g in f for cls in ("contact", "release", "aero")]
        errs = np.concatenate([e[np.isfinite(e)].ravel() for e in errs]) if errs else np.array([])
        L.append("")
        L.append("Smallest event-time error reported (event_resolve): %s s; the study refuses a reference whose "
                 "event times differ by more than event_resolve / 10 or whose event lists differ. Smallest "
                 "event-time error in the grid: %s s." % (fmt(ref.attrs["event_resolve"]),
                                                            fmt(errs.min()) if errs.size else "–"))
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


# ---------------- stiffness (docs/study-format.md, "Stiffness") ----------------

def am_gammas(q):
    """Coefficients gamma*_0 .. gamma*_{q-1} of the Adams-Moulton formula of order q in backward
    differences, y_n - y_{n-1} = h sum_j gamma*_j nabla^j f_n: gamma*_0 = 1 and
    sum_{j=0..m} gamma*_j / (m + 1 - j) = 0 for m >= 1 (Hairer, Norsett, Wanner I, III.1)."""
    g = [1.0]
    for m in range(1, q):
        g.append(-sum(g[j] / (m + 1 - j) for j in range(m)))
    return g


def stability_polynomial(method, order):
    """(A, B), ascending coefficients in x = 1/zeta, of the fixed-step stability polynomial
    A(x) - z B(x) = 0 of CVODE's formula of that order applied to y' = lambda y, z = h lambda:
    BDF k: A = sum_{j=1..k} (1 - x)^j / j, B = 1; Adams-Moulton q: A = 1 - x,
    B = sum_{j<q} gamma*_j (1 - x)^j (order 1 is backward Euler, 2 the trapezoidal rule)."""
    P = np.polynomial.polynomial
    w = np.array([1.0, -1.0])
    if method == "bdf":
        A = np.zeros(1)
        for j in range(1, order + 1):
            A = P.polyadd(A, P.polypow(w, j) / j)
        B = np.array([1.0])
    else:
        A = w
        B = np.zeros(1)
        for j, g in enumerate(am_gammas(order)):
            B = P.polyadd(B, g * P.polypow(w, j))
    d = max(len(A), len(B))
    return np.pad(A, (0, d - len(A))), np.pad(B, (0, d - len(B)))


def boundary_locus(method, order, n=2000):
    """The boundary locus z(theta) = A(e^{-i theta}) / B(e^{-i theta}), theta in [0, 2 pi]: every
    boundary point of the stability region lies on it (rho(zeta) - z sigma(zeta) = 0 with
    |zeta| = 1). BDF k: z = sum_{j=1..k} (1 - e^{-i theta})^j / j."""
    x = np.exp(-1j * np.linspace(0.0, 2 * np.pi, n))
    A, B = stability_polynomial(method, order)
    P = np.polynomial.polynomial
    return P.polyval(x, A) / P.polyval(x, B)


def amplification(method, order, z):
    """max |zeta| over the roots of the stability polynomial at each z (array): > 1 outside the
    stability region (the root condition). Roots as eigenvalues of the companion matrices of
    zeta^d (A(1/zeta) - z B(1/zeta)), batched."""
    A, B = stability_polynomial(method, order)
    z = np.asarray(z, dtype=complex).ravel()
    c = A[None, :] - z[:, None] * B[None, :]  # c[:, m]: coefficient of zeta^(d - m)
    d = c.shape[1] - 1
    amp = np.full(len(z), np.inf)  # a vanishing leading coefficient: a root at infinity
    ok = c[:, 0] != 0
    C = np.zeros((int(ok.sum()), d, d), dtype=complex)
    C[:, 0, :] = -c[ok, 1:] / c[ok, :1]
    if d > 1:
        C[:, 1:, :-1] = np.eye(d - 1)
    amp[ok] = np.abs(np.linalg.eigvals(C)).max(axis=1)
    return amp


STIFF_COLORS = {"rigid": "tab:blue", "engine": "tab:cyan", "bending": "tab:red", "slosh": "tab:green",
                "filter": "tab:purple", "actuator": "tab:orange"}


def family(name):
    """bending_2 -> bending."""
    return name.split("_")[0]


def frozen_modes(f):
    """Slots with Im >= 0 at the first time (one per complex pair), their labels and groups."""
    g = f["frozen"]
    labels = attr(g, "mode_labels").split()
    names = flags(g["group"])
    im0 = g["im"][0, :]
    grp0 = g["group"][0, :].astype(int)
    keep = [j for j in range(len(labels)) if im0[j] >= 0]
    return g, labels, names, keep, grp0


def stiffness_mode_figures(f, outdir):
    g, labels, names, keep, grp0 = frozen_modes(f)
    t = g["time"][()]
    out = []
    for var, ylabel, name, log in (("omega", "|lambda| [rad/s]", "frequency.png", True),
                                   ("zeta", "damping ratio zeta = -Re/|lambda|", "damping.png", False)):
        fig, ax = plt.subplots(figsize=(8, 5.5))
        for j in keep:
            osc = g["im"][:, j] > 0
            y = np.where(osc, g[var][:, j], np.nan)
            if not np.isfinite(y).any():
                continue
            fam = family(names[grp0[j]])
            ax.plot(t, y, color=STIFF_COLORS.get(fam, "k"), linewidth=1.2 if fam in ("bending", "slosh") else 0.7,
                    label=labels[j])
            last = np.where(np.isfinite(y))[0][-1]
            ax.text(t[last], y[last], " " + labels[j], fontsize=6, va="center")
        if log:
            ax.set_yscale("log")
        else:
            ax.set_yscale("symlog", linthresh=0.01)
            ax.axhline(0, color="grey", linewidth=0.8)
        ax.set_xlabel("t [s]")
        ax.set_ylabel(ylabel)
        ax.set_title("Tracked oscillatory modes of the frozen closed loop (%s)" % os.path.basename(attr(f, "case_file")))
        ax.grid(True, which="both", alpha=0.3)
        handles = [plt.Line2D([], [], color=c, label=k) for k, c in STIFF_COLORS.items()]
        ax.legend(handles=handles, fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(outdir, name), dpi=110)
        plt.close(fig)
        out.append(("%s of the tracked modes vs time" % ("frequency" if log else "damping"), name))
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    a1.semilogy(t, g["stiffness_ratio"][()], label="LU (mass matrix, CVODE's path)")
    a1.semilogy(t, g["stiffness_ratio_cascade"][()], linestyle="--", label="Appendix B cascade (RKG's path)")
    a1.set_ylabel("max|Re| / min|Re|")
    a1.set_title("Stiffness ratio (eigenvalues with Re >= -%g max|lambda| dropped)" % g.attrs["eigen_rounding_tol"])
    a1.legend(fontsize=8)
    a1.grid(True, which="both", alpha=0.3)
    a2.semilogy(t, g["min_kept_rel"][()], label="smallest kept |Re| / max|lambda|")
    a2.semilogy(t, g["max_dropped_rel"][()], label="largest dropped |Re| / max|lambda|")
    a2.axhline(g.attrs["eigen_rounding_tol"], color="grey", linestyle=":", label="kEigenRoundingTol")
    a2.set_xlabel("t [s]")
    a2.set_ylabel("|Re lambda| / max|lambda|")
    a2.legend(fontsize=8)
    a2.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "stiffness_ratio.png"), dpi=110)
    plt.close(fig)
    out.append(("stiffness ratio vs time", "stiffness_ratio.png"))
    return out


def run_steps(f, k):
    """Per-step arrays of CVODE run k with one column per slot of frozen_modes (Im >= 0)."""
    r = f["cvode"]["run_%d" % k]
    return r, r["order"][()], r["hl_re"][()], r["hl_im"][()], r["group"][()].astype(int)


def method_of(f, k):
    return flags(f["cvode"]["method"])[f["cvode"]["method"][k]]


def h_lambda_figure(f, outdir, k):
    """h lambda of run k's steps at each order used, over that order's stability region."""
    g, labels, names, keep, grp0 = frozen_modes(f)
    r, order, re, im, grp = run_steps(f, k)
    method = method_of(f, k)
    orders = sorted(set(order.tolist()))
    ncol = min(3, len(orders))
    nrow = int(math.ceil(len(orders) / ncol))
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.8 * nrow), squeeze=False)
    for ax, q in zip(axes.flat, orders):
        sel = order == q
        z = (re[sel] + 1j * im[sel])
        up = z.imag >= 0
        zs = z[up]
        y_hi = max(1.25 * zs.imag.max(), 0.05) if zs.size else 1.0
        x_lo = min(1.25 * zs.real.min(), -0.05) if zs.size else -1.0
        x_hi = 0.3 * (y_hi - x_lo)
        xs, ys = np.linspace(x_lo, x_hi, 240), np.linspace(0, y_hi, 200)
        X, Y = np.meshgrid(xs, ys)
        amp = amplification(method, q, (X + 1j * Y).ravel()).reshape(X.shape)
        ax.contourf(X, Y, amp > 1 + 1e-9, levels=[0.5, 1.5], colors=["0.85"])
        loc = boundary_locus(method, q)
        ax.plot(loc.real, loc.imag, color="k", linewidth=0.8)
        fams = np.array([family(names[c]) for c in grp[sel].ravel()]).reshape(grp[sel].shape)
        for fam, color in STIFF_COLORS.items():
            m = (fams == fam) & (z.imag >= 0)
            if m.any():
                ax.plot(z.real[m], z.imag[m], ".", markersize=2, color=color, label=fam)
        ax.axvline(0, color="grey", linewidth=0.6)
        ax.set_xlim(x_lo, x_hi)
        ax.set_ylim(0, y_hi)
        ax.set_title("%s order %d: %d steps" % (method, q, int(sel.sum())), fontsize=9)
        ax.set_xlabel("Re(h lambda)", fontsize=8)
        ax.set_ylabel("Im(h lambda)", fontsize=8)
    for ax in list(axes.flat)[len(orders):]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=6, markerscale=4)
    fig.suptitle("h lambda of the accepted steps of %s over the fixed-step stability region of each order "
                 "(grey: unstable)" % attr(f["cvode"], "run_labels").split(";")[k], fontsize=9)
    fig.tight_layout()
    name = "h_lambda_%d.png" % k
    fig.savefig(os.path.join(outdir, name), dpi=110)
    plt.close(fig)
    return ("h lambda of run %d (%s)" % (k, method), name)


def stiffness_tables(f):
    g, labels, names, keep, grp0 = frozen_modes(f)
    t = g["time"][()]
    L = ["## Stiffness ratio", ""]
    ratio, cas = g["stiffness_ratio"][()], g["stiffness_ratio_cascade"][()]
    rel = np.abs(cas - ratio) / ratio
    L.append("Rule (one, in code and docs): an eigenvalue with Re ≥ −%g·max|λ| (a rounding-level zero, or a "
             "growing or neutral mode) is left out; the ratio is max|Re| / min|Re| over the others. Over the %d frozen times: ratio %s … %s "
             "(LU path); the cascade path's Jacobian gives ratios within %s (relative) of it. Largest dropped "
             "|Re|/max|λ|: %s; smallest kept: %s (per time the rule lies between the two; a dropped value far above the "
             "rounding level, about 1e-8, is a physical eigenvalue with Re ≈ 0, e.g. a mode whose damping crosses zero: "
             "docs/study-format.md, \"Stiffness\")."
             % (g.attrs["eigen_rounding_tol"], len(t), fmt(ratio.min()), fmt(ratio.max()), fmt(np.nanmax(rel)),
                fmt(np.nanmax(g["max_dropped_rel"][()])), fmt(np.nanmin(g["min_kept_rel"][()]))))
    L.append("")
    L.append("| t [s] | stiffness ratio (LU) | (cascade) | max abs lambda [1/s] | largest dropped | smallest kept |")
    L.append("|---|---|---|---|---|---|")
    for i in sorted(set(np.linspace(0, len(t) - 1, min(len(t), 9)).astype(int))):
        L.append("| %s | %s | %s | %s | %s | %s |" % (fmt(t[i], 5), fmt(ratio[i]), fmt(cas[i]), fmt(g["lambda_max"][i]),
                                                      fmt(g["max_dropped_rel"][i]), fmt(g["min_kept_rel"][i])))
    L.append("")
    L.append("## Tracked modes")
    L.append("")
    L.append("Slots tracked from time to time by eigenvector share (matchModes; the least share over the flight "
             "is the tracking's confidence); one row per complex pair or real eigenvalue at t0.")
    L.append("")
    L.append("| mode | group at t0 | lambda at t0 [1/s] | omega range [rad/s] | zeta range | least track share |")
    L.append("|---|---|---|---|---|---|")
    for j in keep:
        om, ze = g["omega"][:, j], g["zeta"][:, j]
        lam = complex(g["re"][0, j], g["im"][0, j])
        L.append("| %s | %s | %s%+.4gi | %s … %s | %s … %s | %s |"
                 % (labels[j], names[grp0[j]], fmt(lam.real, 4), lam.imag, fmt(om.min(), 4), fmt(om.max(), 4),
                    fmt(np.nanmin(ze), 3), fmt(np.nanmax(ze), 3), fmt(g["track_share"][:, j].min())))
    L.append("")
    L.append("Frequency crossings of tracked oscillatory modes (|λ| of two slots change order between consecutive "
             "frozen times; sorting by |λ| would swap them there): whether each slot keeps its group of t0 "
             "over the whole flight, and its least track share.")
    L.append("")
    L.append("| modes | between t [s] | groups kept | least track share |")
    L.append("|---|---|---|---|")
    om, grp, ts, im = g["omega"][()], g["group"][()], g["track_share"][()], g["im"][()]
    osc = [j for j in keep if (im[:, j] > 0).all()]
    for a in range(len(osc)):
        for b in range(a + 1, len(osc)):
            i, j = osc[a], osc[b]
            d = np.sign(om[:, i] - om[:, j])
            for k in np.where(d[:-1] * d[1:] < 0)[0]:
                kept = (grp[:, i] == grp[0, i]).all() and (grp[:, j] == grp[0, j]).all()
                L.append("| %s, %s | %s … %s | %s | %s, %s |" % (labels[i], labels[j], fmt(t[k], 5), fmt(t[k + 1], 5),
                                                           "yes" if kept else "no", fmt(ts[:, i].min()), fmt(ts[:, j].min())))
    L.append("")
    L.append("## h λ of the CVODE steps")
    L.append("")
    L.append("Per run and order: the steps taken at that order; per mode family, over the decaying eigenvalues "
             "(Re λ < 0; a growing mode is outside every stability region, as its exact solution grows), the "
             "fraction of those steps whose h λ lies outside the fixed-step stability region of the order (root "
             "condition, max|ζ| > 1) and the largest max|ζ| (the per-step amplification of that mode by the formula "
             "alone); and for the bending modes the median of d_num / d_exact, the formula's decay per step "
             "1 − max|ζ| over the exact decay 1 − e^{Re hλ} (1: the damping is reproduced; 2: twice the physical "
             "damping, i.e. numerical damping as large as ζ = 0.005's).")
    L.append("")
    cv = f["cvode"]
    run_labels = attr(cv, "run_labels").split(";")
    fams = ["rigid", "engine", "bending", "slosh", "filter", "actuator"]
    L.append("| run | order | steps | " + " | ".join("%s outside (max amp)" % x for x in fams) +
             " | bending d_num / d_exact |")
    L.append("|---|---|---|" + "---|" * (len(fams) + 1))
    for k in range(cv["run"].shape[0]):
        r, order, re, im, grp = run_steps(f, k)
        method = method_of(f, k)
        fam_of = np.array([family(names[c]) for c in grp.ravel()]).reshape(grp.shape)
        for q in sorted(set(order.tolist())):
            sel = order == q
            z = (re[sel] + 1j * im[sel]).ravel()
            fm = fam_of[sel].ravel()
            up = (z.imag >= 0) & (z.real < 0)
            amp = np.ones_like(z.real)
            amp[up] = amplification(method, q, z[up])
            cells = []
            for x in fams:
                m = up & (fm == x)
                if not m.any():
                    cells.append("–")
                    continue
                out = amp[m] > 1 + 1e-9
                cells.append("%s (%s)" % (fmt(out.mean(), 2), fmt(amp[m].max(), 6)))
            m = up & (fm == "bending")
            ratio = (1 - amp[m]) / -np.expm1(z.real[m]) if m.any() else np.array([np.nan])
            cells.append(fmt(np.median(ratio)))
            L.append("| %s | %d | %d | " % (run_labels[k], q, int(sel.sum())) + " | ".join(cells) + " |")
    L.append("")
    L.append("| run | steps | RHS evaluations | Jacobians | LU setups | error test failures | steps ended at a root (no h λ) |")
    L.append("|---|---|---|---|---|---|---|")
    for k in range(cv["run"].shape[0]):
        L.append("| %s | %s | %s | %s | %s | %s | %s |" % (run_labels[k], fmt(cv["steps"][k], 7), fmt(cv["rhs_evals"][k], 8),
                                                      fmt(cv["jac_evals"][k], 6), fmt(cv["lin_setups"][k], 6),
                                                      fmt(cv["err_test_fails"][k], 6), fmt(cv["unmatched_steps"][k], 6)))
    L.append("")
    return L


def stiffness_report(f, outdir):
    figures = stiffness_mode_figures(f, outdir)
    for k in range(f["cvode"]["run"].shape[0]):
        figures.append(h_lambda_figure(f, outdir, k))
    L = ["# Stiffness study: %s" % os.path.basename(attr(f, "study_file")), ""]
    L.append("Case `%s`, t = %s … %s s, %d frozen times; CVODE runs with the scalar atol %s. Generated by `lvsim "
             "study stiffness`; numbers from `study.h5` (docs/study-format.md, \"Stiffness\"). Frozen point: the "
             "drift trim of `lvsim linearize`; Jacobian: the model's analytic one; modes: participation shares."
             % (os.path.normpath(attr(f, "case_file")), fmt(f.attrs["t0"], 6), fmt(f.attrs["t_final"], 6),
                f["frozen"]["time"].shape[0], fmt(f.attrs["scalar_atol"])))
    L.append("")
    failed = attr(f, "failed_runs")
    if failed:
        L += ["Failed runs:", ""] + ["- " + line for line in failed.split("\n")] + [""]
    for title, png in figures:
        L.append("![%s](%s)" % (title, png))
        L.append("")
    L += stiffness_tables(f)
    with open(os.path.join(outdir, "report.md"), "w") as out:
        out.write("\n".join(L))


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: study_report.py STUDY.h5 DIR")
    path, outdir = sys.argv[1], sys.argv[2]
    with h5py.File(path, "r") as f:
        if attr(f, "study_kind") == "stiffness":
            stiffness_report(f, outdir)
            return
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
