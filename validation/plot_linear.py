#!/usr/bin/env python3
"""Plots of a linearization file (lvsim linearize ... -o lin.h5, docs/linear-analysis.md).

usage: plot_linear.py LIN.h5 OUTDIR [--times T1,T2,...] [--prefix NAME]

Writes PREFIX_bode.png and PREFIX_nichols.png (L(jw) at the chosen times, default: three spread
over the file), PREFIX_margins.png (the classified margins vs time) and PREFIX_modes.png (closed-loop
modal frequency and damping of each identified mode vs time, with the largest Re lambda).
"""
import argparse
import os

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr


def meanings(path, name):
    with h5py.File(path, "r") as f:
        v = f["linear/" + name].attrs["flag_meanings"]
    return (v.decode() if isinstance(v, bytes) else str(v)).split()


def chosen(ds, times):
    t = ds.time.values
    if times:
        return [int(np.argmin(np.abs(t - float(x)))) for x in times.split(",")]
    return sorted(set([0, len(t) // 2, len(t) - 1]))


def bode_nichols(ds, idx, out, prefix):
    w = ds.omega.values
    fig, (ag, ap) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    fn, an = plt.subplots(figsize=(8, 7))
    for i in idx:
        lab = "t = %g s" % ds.time.values[i]
        g = ds.gain_dB.values[i]
        ph = np.degrees(np.unwrap(np.arctan2(ds.L_imag.values[i], ds.L_real.values[i])))
        ag.semilogx(w, g, label=lab)
        ap.semilogx(w, ph)
        an.plot(ph, g, label=lab)
    ag.axhline(0, color="k", lw=0.6)
    ag.set_ylabel("|L| (dB)")
    ag.legend()
    ap.set_ylabel("arg L (deg, unwrapped)")
    ap.set_xlabel("omega (rad/s)")
    for k in range(-5, 3):
        ap.axhline(-180 + 360 * k, color="k", lw=0.4, ls=":")
        an.axvline(-180 + 360 * k, color="k", lw=0.4, ls=":")
    ag.set_title("Loop broken at beta_c: L(j omega) (closed loop 1 + L = 0)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, prefix + "_bode.png"), dpi=110)
    an.axhline(0, color="k", lw=0.6)
    an.set_xlabel("arg L (deg, unwrapped)")
    an.set_ylabel("|L| (dB)")
    an.set_title("Nichols chart of L(j omega); critical points (-180 + 360 k deg, 0 dB)")
    an.legend()
    fn.tight_layout()
    fn.savefig(os.path.join(out, prefix + "_nichols.png"), dpi=110)


def margins(ds, path, out, prefix):
    names = meanings(path, "crossing_class")
    t = ds.time.values
    cls, kind = ds.crossing_class.values, ds.crossing_kind.values
    marg, wc = ds.crossing_margin.values, ds.crossing_omega.values
    fig, (ag, ap) = plt.subplots(2, 1, figsize=(10, 8), sharex=True)
    for code, name in enumerate(names):
        for k, ax, unit in ((1, ag, "dB"), (0, ap, "deg")):
            sel = (cls == code) & (kind == k)
            if sel.any():
                tt = np.broadcast_to(t[:, None], cls.shape)[sel]
                ax.plot(tt, marg[sel], "os^v"[code // 10 % 4], color="C%d" % (code % 10), ms=4, label=name)
    ag.axhline(0, color="k", lw=0.6)
    ap.axhline(0, color="k", lw=0.6)
    ag.set_ylabel("gain margin -20 log|L| at arg L = -180 (dB)")
    ap.set_ylabel("phase margin 180 + arg L at |L| = 1 (deg)")
    ap.set_xlabel("flight time (s)")
    ag.legend(fontsize=7, ncol=3)
    ap.legend(fontsize=7, ncol=3)
    ag.set_title("Every crossing of L(j omega), classified (docs/linear-analysis.md)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, prefix + "_margins.png"), dpi=110)


def modes(ds, path, out, prefix):
    names = meanings(path, "closed_group")
    t = ds.time.values
    grp, im = ds.closed_group.values, ds.closed_imag.values
    fig, (aw, az, ar) = plt.subplots(3, 1, figsize=(10, 10), sharex=True)
    for code, name in enumerate(names):
        if name in ("filter", "actuator", "engine"):
            continue
        sel = (grp == code) & (im > 0)
        if not sel.any():
            continue
        tt = np.broadcast_to(t[:, None], grp.shape)[sel]
        aw.semilogy(tt, ds.closed_omega.values[sel], "o", color="C%d" % (code % 10), ms=3, label=name)
        az.plot(tt, ds.closed_zeta.values[sel], "o", color="C%d" % (code % 10), ms=3, label=name)
    az.axhline(0, color="k", lw=0.6)
    ar.plot(t, ds.closed_max_real.values, "k.-")
    ar.axhline(0, color="k", lw=0.6)
    aw.set_ylabel("omega = |lambda| (rad/s)")
    az.set_ylabel("zeta = -Re lambda / |lambda|")
    ar.set_ylabel("max Re lambda (1/s)")
    ar.set_xlabel("flight time (s)")
    aw.legend(fontsize=7, ncol=4)
    aw.set_title("Closed-loop oscillatory modes (identified by participation factors)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, prefix + "_modes.png"), dpi=110)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("lin")
    p.add_argument("outdir")
    p.add_argument("--times", default="")
    p.add_argument("--prefix", default="linear")
    a = p.parse_args()
    os.makedirs(a.outdir, exist_ok=True)
    ds = xr.open_dataset(a.lin, group="linear")
    bode_nichols(ds, chosen(ds, a.times), a.outdir, a.prefix)
    margins(ds, a.lin, a.outdir, a.prefix)
    modes(ds, a.lin, a.outdir, a.prefix)


if __name__ == "__main__":
    main()
