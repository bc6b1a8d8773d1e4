#!/usr/bin/python3
"""Plots an lvsim run file: alpha, beta (with the gimbal stops), BM_x and q_alpha versus time, with
the events marked.

usage: /usr/bin/python3 validation/plot_run.py RUN.h5 [-o RUN.png] [--beta-max-deg DEG]

The stop limit is taken from /config (the key ending in "beta_max", in rad) unless --beta-max-deg
is given; 5.15 deg if neither is there. Angles are drawn in degrees. Event times are vertical lines
coloured by kind (stick_pos, stick_neg, graze, release, aero_switch, breakpoint; breakpoints are
faint). The title names the integrator and the status; a failed run is drawn up to its failure.
Schema: docs/hdf5-schema.md.
"""
import argparse
import math
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend choice)

KIND_COLOURS = {"stick_pos": "tab:red", "stick_neg": "tab:blue", "graze": "tab:orange",
                "release": "tab:green", "aero_switch": "tab:purple", "breakpoint": "0.8"}


def text(value):
    """An attribute as str (older h5py returns fixed-length strings as bytes)."""
    if isinstance(value, bytes):
        return value.decode("utf-8")
    if hasattr(value, "item"):
        return text(value.item())
    return str(value)


def beta_max_from_config(f):
    if "config" not in f:
        return None
    for key, value in f["config"].attrs.items():
        if key.endswith("beta_max"):
            try:
                return float(text(value))
            except ValueError:
                return None
    return None


def events(f):
    """(time, kind) of every event."""
    if "events" not in f or "t" not in f["events"]:
        return []
    kind = f["events/kind"]
    meanings = text(kind.attrs["flag_meanings"]).split()
    values = [int(v) for v in kind.attrs["flag_values"]]
    names = dict(zip(values, meanings))
    return [(float(t), names.get(int(k), str(k))) for t, k in zip(f["events/t"][()], kind[()])]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run")
    parser.add_argument("-o", "--output", help="PNG file (default: RUN with .png)")
    parser.add_argument("--beta-max-deg", type=float, help="gimbal stop [deg] (default: from /config)")
    args = parser.parse_args()
    out = args.output or (args.run.rsplit(".", 1)[0] + ".png")

    with h5py.File(args.run, "r") as f:
        tr = f["trajectory"]
        for name in ("time", "alpha", "beta", "BM_x", "q_alpha"):
            if name not in tr:
                sys.exit(f"{args.run}: /trajectory/{name} missing")
        t = tr["time"][()]
        series = {name: tr[name][()] for name in ("alpha", "beta", "BM_x", "q_alpha")}
        units = {name: text(tr[name].attrs["units"]) for name in series}
        integrator = text(f.attrs.get("integrator", "?"))
        status = text(f.attrs.get("status", "?"))
        message = text(f.attrs.get("status_message", ""))
        beta_max = (math.radians(args.beta_max_deg) if args.beta_max_deg is not None
                    else beta_max_from_config(f) or math.radians(5.15))
        evs = events(f)

    deg = 180.0 / math.pi
    fig, axes = plt.subplots(4, 1, sharex=True, figsize=(9, 10))
    panels = [("alpha", deg, "alpha [deg]"), ("beta", deg, "beta [deg]"),
              ("BM_x", 1.0, f"BM_x [{units['BM_x']}]"), ("q_alpha", 1.0, f"q_alpha [{units['q_alpha']}]")]
    for ax, (name, scale, label) in zip(axes, panels):
        ax.plot(t, series[name] * scale, lw=0.9, color="k")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        for te, kind in evs:
            ax.axvline(te, color=KIND_COLOURS.get(kind, "0.5"), lw=0.6, alpha=0.4 if kind == "breakpoint" else 0.8)
    for s in (+1, -1):
        axes[1].axhline(s * beta_max * deg, color="tab:red", ls="--", lw=0.8)
    axes[1].text(t[0] if len(t) else 0.0, beta_max * deg, f" stop {beta_max * deg:.2f} deg", va="bottom",
                 fontsize=8, color="tab:red")
    seen = sorted({k for _, k in evs})
    if seen:
        handles = [plt.Line2D([], [], color=KIND_COLOURS.get(k, "0.5"), label=k) for k in seen]
        axes[0].legend(handles=handles, fontsize=8, loc="upper right", title="events")
    axes[-1].set_xlabel("flight time [s]")
    title = f"{args.run}: {integrator}, {status}" + (f" ({message})" if status != "ok" and message else "")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}: {len(t)} samples, {len(evs)} events")


if __name__ == "__main__":
    main()
