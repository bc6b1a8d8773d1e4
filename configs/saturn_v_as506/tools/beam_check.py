#!/usr/bin/python3
"""Standalone free-free Euler-Bernoulli beam check of configs/saturn_v_as506.toml.

Reads the TOML (tomllib) and trajectory.csv directly, builds the beam the way the format describes
it (mu_dry + [[tanks]] liquid columns + [[bending.lumped]] point masses with rotary inertia, EI),
uniform Hermite-cubic elements, consistent mass by 5-point Gauss quadrature, and prints the first
three elastic frequencies and their ratios. With --tune it prints the EI scale factor that puts f1
at 1.000 Hz at 0.3 s (the value to set as EI_SIC in as506.py).
    /usr/bin/python3 configs/saturn_v_as506/tools/beam_check.py [--tune]
"""
import csv
import os
import sys
import tomllib

import numpy as np

CONFIG = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "saturn_v_as506.toml")
GAUSS_X, GAUSS_W = np.polynomial.legendre.leggauss(5)


def load():
    with open(CONFIG, "rb") as f:
        cfg = tomllib.load(f)
    cache = {}

    def table(spec):
        if "file" in spec:
            path = os.path.join(os.path.dirname(CONFIG), spec["file"])
            if path not in cache:
                with open(path) as f:
                    rows = list(csv.DictReader(ln for ln in f if not ln.startswith("#")))
                cache[path] = rows
            rows = cache[path]
            ts = np.array([float(r[spec["time_column"]]) for r in rows])
            vs = np.array([float(r[spec["column"]]) for r in rows])
            return lambda t: float(np.interp(t, ts, vs))
        return lambda t: float(np.interp(t, spec["t"], spec["value"]))
    return cfg, table


def hermite(xi, h):
    """Shape functions and x-derivatives on [0, 1] (xi) for an element of length h."""
    n = np.array([1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3), 3 * xi**2 - 2 * xi**3,
                  h * (-xi**2 + xi**3)])
    dn = np.array([-6 * xi + 6 * xi**2, h * (1 - 4 * xi + 3 * xi**2), 6 * xi - 6 * xi**2,
                   h * (-2 * xi + 3 * xi**2)]) / h
    ddn = np.array([-6 + 12 * xi, h * (-4 + 6 * xi), 6 - 12 * xi, h * (-2 + 6 * xi)]) / h**2
    return n, dn, ddn


def frequencies(cfg, table, t, ei_scale=1.0, n_modes=3):
    b = cfg["bending"]
    xm, vm = np.array(b["mu_dry"]["x"]), np.array(b["mu_dry"]["value"])
    xe, ve = np.array(b["EI"]["x"]), np.array(b["EI"]["value"]) * ei_scale
    x0, x1 = min(xm[0], xe[0]), max(xm[-1], xe[-1])
    tanks = [(tk["radius"]["value"], tk["bottom"]["value"], tk["density"]["value"],
              table(tk["liquid_mass"])(t)) for tk in cfg["tanks"]]

    def mu(x):
        m = np.interp(x, xm, vm, left=0, right=0)
        for r, bot, rho, ml in tanks:
            a = rho * np.pi * r * r
            m = m + np.where((x >= bot) & (x <= bot + ml / a), a, 0.0)
        return m
    ne = b["elements"]
    nodes = np.linspace(x0, x1, ne + 1)
    ndof = 2 * (ne + 1)
    K, M = np.zeros((ndof, ndof)), np.zeros((ndof, ndof))
    # kinks and steps of the integrands: distribution stations, column bottoms and tops
    breaks = np.concatenate([xm, xe] + [[bot, bot + ml / (rho * np.pi * r * r)] for r, bot, rho, ml in tanks])
    for e in range(ne):
        h = nodes[e + 1] - nodes[e]
        idx = slice(2 * e, 2 * e + 4)
        inner = breaks[(breaks > nodes[e]) & (breaks < nodes[e + 1])]
        cuts = np.concatenate([[nodes[e]], np.sort(inner), [nodes[e + 1]]])
        for ca, cb in zip(cuts[:-1], cuts[1:]):
            for gx, gw in zip(GAUSS_X, GAUSS_W):
                x = (ca + cb) / 2 + gx * (cb - ca) / 2
                n, _, ddn = hermite((x - nodes[e]) / h, h)
                w = gw * (cb - ca) / 2
                M[idx, idx] += w * mu(x) * np.outer(n, n)
                K[idx, idx] += w * np.interp(x, xe, ve) * np.outer(ddn, ddn)
    for lp in b.get("lumped", []):
        x = lp["x"]["value"]
        e = min(int(np.searchsorted(nodes, x, side="right") - 1), ne - 1)
        h = nodes[e + 1] - nodes[e]
        n, dn, _ = hermite((x - nodes[e]) / h, h)
        idx = slice(2 * e, 2 * e + 4)
        M[idx, idx] += lp["mass"]["value"] * np.outer(n, n) + lp["inertia"]["value"] * np.outer(dn, dn)
    L = np.linalg.cholesky(M)
    Li = np.linalg.inv(L)
    w2 = np.linalg.eigvalsh(Li @ K @ Li.T)
    f = np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)
    mass = float(np.sum(M[0::2, 0::2]))   # sum of translational entries = total mass
    return f[2:2 + n_modes], mass


def main():
    cfg, table = load()
    if "--tune" in sys.argv:
        f1, _ = frequencies(cfg, table, 0.3)
        s = (1.0 / f1[0]) ** 2   # f ~ sqrt(EI) at fixed mass
        f1b, _ = frequencies(cfg, table, 0.3, s)
        print(f"EI scale x{s:.6f} -> f1(0.3 s) = {f1b[0]:.4f} Hz")
        return
    m_tab = table(cfg["tables"]["m"])
    print("   t (s)   f1     f2     f3   (Hz)   f2/f1  f3/f1   beam mass / m table")
    for t in (0.3, 30.0, 60.0, 80.0, 100.0, 120.0, 135.2, 140.0, 161.0, 161.63):
        f, mass = frequencies(cfg, table, t)
        print(f"{t:8.2f} {f[0]:6.3f} {f[1]:6.3f} {f[2]:6.3f}        {f[1]/f[0]:5.2f}  {f[2]/f[0]:5.2f}"
              f"   {mass / m_tab(t):.6f}")


if __name__ == "__main__":
    main()
