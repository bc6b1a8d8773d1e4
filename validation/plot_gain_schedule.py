#!/usr/bin/python3
"""The applied gains of a run (outputs a0, a1, a2, K_N, g2, g3, g4 on /trajectory) against time:
the B.4 schedule as the closed loop saw it (docs/gain-schedule.md).

usage: /usr/bin/python3 validation/plot_gain_schedule.py RUN.h5 [-o docs/img/gain_schedule.png]

For the figure of the reference schedule, run the reference case without --list-states first:
    build/lvsim run configs/saturn_v_as506_case.toml -o /tmp/ref.h5
    /usr/bin/python3 validation/plot_gain_schedule.py /tmp/ref.h5 -o docs/img/gain_schedule.png
"""
import argparse
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "python"))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import lvsim  # noqa: E402

GAINS = ["a0", "a1", "a2", "K_N", "g2", "g3", "g4"]

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("run")
ap.add_argument("-o", "--output", default="gain_schedule.png")
args = ap.parse_args()

ds = lvsim.open_run(args.run, allow_failed=True)
fig, axes = plt.subplots(len(GAINS), 1, figsize=(7, 9), sharex=True)
for ax, g in zip(axes, GAINS):
    ax.plot(ds.time, ds[g], lw=1.2)
    ax.set_ylabel(f"{g}\n[{ds[g].attrs['units']}]", fontsize=8)
    ax.grid(alpha=0.3)
axes[-1].set_xlabel("flight time [s]")
case = pathlib.Path(lvsim.config(args.run)["case.file"]).name
fig.suptitle(f"applied gains (B.4 schedule), run of {case}")
fig.tight_layout()
fig.savefig(args.output, dpi=110)
print("figure:", args.output)
