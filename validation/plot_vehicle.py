#!/usr/bin/python3
"""Plots the main inputs and coefficients of a Data Program output (lvsim data ... -o FILE.h5).

usage: /usr/bin/python3 validation/plot_vehicle.py coefficients.h5 OUTDIR
Writes inputs.png, modes.png, coefficients.png and cascade.png into OUTDIR.
"""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def text(v):
    """HDF5 fixed-length string attributes arrive as bytes in h5py."""
    return v.decode() if isinstance(v, bytes) else str(v)


def panel(ax, group, names, title):
    t = group["time"][:]
    for n in names:
        ds = group[n]
        ax.plot(t, ds[:], label=f"{n} [{text(ds.attrs['units'])}]")
    ax.set_title(title)
    ax.set_xlabel("flight time [s]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)


def main(path, outdir):
    f = h5py.File(path, "r")
    name = text(f.attrs.get("input_file", path))
    p, s, c = f["physical"], f["section2"], f["cascade_free"]

    fig, axs = plt.subplots(2, 3, figsize=(14, 7))
    panel(axs[0, 0], p, ["q"], "dynamic pressure")
    panel(axs[0, 1], p, ["V"], "speed relative to the air")
    panel(axs[0, 2], p, ["mach"], "Mach number")
    panel(axs[1, 0], p, ["F", "F_c", "D"], "thrust and drag")
    panel(axs[1, 1], p, ["m"], "mass")
    panel(axs[1, 2], p, ["x_cg", "x_cp"], "CG and CP stations (x forward of the gimbal)")
    fig.suptitle(f"Data Program inputs: {name}")
    fig.tight_layout()
    fig.savefig(f"{outdir}/inputs.png", dpi=90)

    fig, axs = plt.subplots(1, 3, figsize=(14, 4))
    panel(axs[0], p, ["f_b_1", "f_b_2", "f_b_3"], "bending frequencies")
    panel(axs[1], p, ["f_s_1", "f_s_2", "f_s_3"], "slosh frequencies")
    panel(axs[2], p, ["m_s_1", "m_s_2", "m_s_3"], "slosh masses")
    fig.tight_layout()
    fig.savefig(f"{outdir}/modes.png", dpi=90)

    fig, axs = plt.subplots(2, 2, figsize=(12, 7))
    panel(axs[0, 0], s, ["A_r", "B_r"], "rotational aero and control (A_r < 0: unstable)")
    panel(axs[0, 1], s, ["A_t", "B_t", "U_t"], "translational coefficients")
    panel(axs[1, 0], s, ["G_bl_1", "G_bl_2", "G_bl_3"], "bending stiffness incl. aero")
    panel(axs[1, 1], s, ["Mp_alpha", "Mp_beta"], "bending-moment coefficients")
    fig.tight_layout()
    fig.savefig(f"{outdir}/coefficients.png", dpi=90)

    fig, axs = plt.subplots(1, 2, figsize=(12, 4))
    panel(axs[0], c, ["K105", "K123"], "cascade K105, K123 (gimbal free)")
    panel(axs[1], c, ["cond_A_se"], "condition of the slosh pivot A_se")
    fig.tight_layout()
    fig.savefig(f"{outdir}/cascade.png", dpi=90)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
