#!/usr/bin/python3
"""Notebook-style example of the lvsim Python package (docs/python.md): two runs of the small test
case, CVODE and RKG, read, compared and plotted. Each "# %%" block is a notebook cell.

usage: /usr/bin/python3 validation/example_python_reader.py [--lvsim build/lvsim] [-o docs/img/python_example.png]
"""
# %% Setup: the package from the source tree, two run files in a temporary directory.
import argparse
import pathlib
import subprocess
import sys
import tempfile

SRC = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(SRC / "python"))  # an installed lvsim package needs no path

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import lvsim  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--lvsim", default=str(SRC / "build" / "lvsim"))
ap.add_argument("-o", "--output", default=str(SRC / "docs" / "img" / "python_example.png"))
args = ap.parse_args()

work = pathlib.Path(tempfile.mkdtemp(prefix="lvsim-example-"))
case = SRC / "tests" / "data" / "case_small.toml"
subprocess.run([args.lvsim, "run", case, "-o", work / "cvode.h5", "-q"], check=True)
subprocess.run([args.lvsim, "run", case, "-o", work / "rkg.h5", "--solver", "rkg", "--dt", "0.002", "-q"],
               check=True)

# %% The trajectory: states by name, unique times for selection by time.
tr = lvsim.open_run(work / "cvode.h5", unique_times=True)
print(tr.attrs["integrator"], tr.attrs["status"], "-", tr.time.size, "samples")
print("phi at t = 5 s:", float(tr.phi.sel(time=5.0, method="nearest")), tr.phi.attrs["units"])
print("states:", " ".join(tr.state.values))

# %% The case as the run resolved it, typed; solver statistics.
cfg = lvsim.config(work / "cvode.h5")
print("rtol", cfg["solver.rtol"], "- a0 switches at TGC1 =", cfg["control.gains.TGC1"], "s")
st = lvsim.solver_stats(work / "cvode.h5")
print("steps", st["steps"], "in", st["n_segments"], "segments; rhs evals", st["rhs_evals"])

# %% RKG against CVODE, as `lvsim compare` computes it.
cmp = lvsim.compare(work / "rkg.h5", work / "cvode.h5", ["beta", "phi", "Y", "eta_1", "Ys_1"])
print(cmp[["units", "max_abs", "max_rel_peak", "scd"]])

# %% Figure: attitude and gimbal angle of both runs, the applied gain a0, the RKG error in phi.
rk = lvsim.open_run(work / "rkg.h5", unique_times=True)
err = rk.phi.values - lvsim.interpolate(work / "cvode.h5", rk.time.values, ["phi"]).phi.values
fig, ax = plt.subplots(3, 1, figsize=(7, 7.5), sharex=True)
for ds, style, label in ((tr, "-", "CVODE BDF"), (rk, "--", "RKG 2 ms")):
    ax[0].plot(ds.time, ds.phi * 1e3, style, label=f"phi, {label}")
    ax[0].plot(ds.time, ds.beta * 1e3, style, label=f"beta, {label}")
ax[0].set_ylabel("mrad")
ax[0].legend(fontsize=8, ncol=2)
ax[1].step(tr.time, tr.a0, where="post", label="a0 (applied)")
ax[1].step(tr.time, tr.a1, where="post", label="a1 [s] (applied)")
ax[1].legend(fontsize=8)
ax[1].set_ylabel("gain")
ax[2].plot(rk.time, err, lw=0.8)
ax[2].set_ylabel("phi RKG - CVODE [rad]")
ax[2].set_xlabel("time [s]")
fig.suptitle("lvsim Python reader: the small test case (tests/data/case_small.toml)")
fig.tight_layout()
fig.savefig(args.output, dpi=110)
print("figure:", args.output)
