#!/usr/bin/python3
"""Checks configs/saturn_v_as506.toml + trajectory.csv against the issue-3 targets (exit 1 on a miss).

Reads the files only (not as506.py), so it checks what lvsim will read.
    /usr/bin/python3 configs/saturn_v_as506/tools/check_numbers.py
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from beam_check import load  # noqa: E402

XI1 = 1.8412


def main():
    cfg, table = load()
    tb = {k: table(v) for k, v in cfg["tables"].items()}
    fails = []

    def check(label, value, lo, hi):
        ok = lo <= value <= hi
        print(f"{'ok  ' if ok else 'FAIL'} {label}: {value:.6g}  [{lo:.6g}, {hi:.6g}]")
        if not ok:
            fails.append(label)
    for t, m, i, x in ((0.3, 2899008.0, 9.143e8, 27.74), (161.63, 827292.0, 4.405e8, 43.91)):
        check(f"m({t})", tb["m"](t), m * 0.999, m * 1.001)
        check(f"I({t})", tb["I"](t), i * 0.99, i * 1.01)
        check(f"x_cg({t})", tb["x_cg"](t), x - 0.2, x + 0.2)
    tt = np.arange(0.3, 161.63, 0.01)
    q = np.array([tb["q"](t) for t in tt])
    check("max q (Pa)", q.max(), 35.2e3 * 0.98, 35.2e3 * 1.02)
    check("t(max q) (s)", tt[q.argmax()], 82.0, 84.0)
    mach = np.array([tb["mach"](t) for t in tt])
    check("t(Mach 1) (s)", tt[np.argmax(mach >= 1.0)], 65.3, 67.3)
    check("V(83 s) (m/s)", tb["V"](83.0), 503.9 * 0.99, 503.9 * 1.01)
    check("V(135.2 s) (m/s), PFT B-III 1621.8", tb["V"](135.2), 1621.8 * 0.995, 1621.8 * 1.005)
    xcp, xcg = table(cfg["aero"]["x_cp"]), tb["x_cg"]
    margin = min(xcp(t) - xcg(t) for t in np.arange(75.0, 95.01, 0.5))
    check("min x_cp - x_cg over 75-95 s (m), > 0 = unstable", margin, 0.0, 1e9)
    print("slosh (Hz):   t    S-IC fuel  S-IC LOX  S-II LOX")
    for t in (0.3, 30, 60, 80, 100, 120, 135.2, 140, 150, 161.63):
        u_t = (tb["F"](t) - tb["D"](t)) / tb["m"](t)
        f = []
        for s in cfg["slosh"]:
            if s["model"] == "cylinder":
                tk = next(k for k in cfg["tanks"] if k["name"] == s["tank"])
                r = tk["radius"]["value"]
                h = table(tk["liquid_mass"])(t) / (tk["density"]["value"] * np.pi * r * r)
                f.append(np.sqrt(u_t * XI1 / r * np.tanh(XI1 * h / r)) / (2 * np.pi))
            else:
                f.append(table(s["omega_s"])(t) / (2 * np.pi))
        print(f"          {t:7.2f}  {f[0]:8.3f}  {f[1]:8.3f}  {f[2]:8.3f}")
    print("FAILED: " + ", ".join(fails) if fails else "all checks passed")
    sys.exit(1 if fails else 0)


if __name__ == "__main__":
    main()
