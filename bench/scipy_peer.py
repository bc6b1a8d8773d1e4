#!/usr/bin/python3
"""The SciPy peer: lvsim's closed-loop right-hand side written a second time, in NumPy, from the
coefficient file `lvsim data` writes and the case TOML, integrated with scipy.integrate.solve_ivp.

    scipy_peer.py check CASE COEFFS.h5 WIND PROBE [--n 1000] [--seed 1]
        the self-check: this RHS against lvsim's (bench/rhs_probe) at N random (t, mode, state)
        points, every component within 1e-12 of that component's largest magnitude over the
        points; exit 1 if not.
    scipy_peer.py run CASE COEFFS.h5 WIND --method M --rtol R --atol-scale FILE --out OUT.npz
        one whole flight (the process the benchmark times: start, loading, integration).
    The timing and the table: bench/scipy_bench.py (scripts/bench-scipy.sh).

WIND is the wind angle table the lvsim model uses (`rhs_probe CASE --wind WIND`: lines "t alpha_w",
or "# calm"): an input like the coefficients, not part of the RHS (docs/performance.md, "SciPy peer").

What the RHS implements (what configs/saturn_v_as506_case.toml and tests/data/case_small.toml use)
and refuses otherwise, naming the key: control Option 1 with notch A, no a2/s integrator, the
actuator on or off, gains of form "steps" (a0, a1, K_N; g2 = g3 = g4 = 0), linear coefficient
interpolation, linear aerodynamics, the gimbal stop as an event (seed impact law, release_eps),
any wind given as the table above. Not implemented: Option 2, notches B and C, z_I, the B.4 gain
form, cubic interpolation, the nonlinear aero switch, the momentum impact law, the 1967 clamp.

Equations (docs/conventions.md, src/model/mass_matrix.cpp is the other implementation): the
Section 2 mass-matrix system M(t) q'' = f(t, q, q', beta_A, alpha), alpha = phi - Y'/max(V, v_floor)
+ alpha_w; gimbal held on a stop: the beta row becomes beta'' = 0, beta leaves the other rows'
left side and enters f at s beta_max. Filters and actuator in the companion form of equations-notes
section 6, section by section in series (the state layout of lvsim, so states compare one to one).
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile
import tomllib

import h5py
import numpy as np

N_MODES = N_TANKS = 3
BETA, Y, PHI, ETA, YS = 0, 1, 2, 3, 6  # generalised coordinates q (docs/symbols.md)
NQ = 9
UNITS = {"rad": 1.0, "deg": math.pi / 180, "rad/s": 1.0, "Hz": 2 * math.pi, "rad/s^2": 1.0}
ACTUATOR_K = 3.3e3 * 2547.0 / (1188.0 * 7090.0)  # DC gain of A(s) (equations-notes E15)


class CaseError(Exception):
    pass


# ------------------------------------------------------------------------------------------------
# The case


def quantity(v, where):
    """A bare SI number or { value, units }."""
    if isinstance(v, dict):
        if v.get("units") not in UNITS:
            raise CaseError(f"{where}: units {v.get('units')!r} not handled by the peer")
        return float(v["value"]) * UNITS[v["units"]]
    return float(v)


def refuse(case, path, value, allowed):
    """The peer implements only `allowed` values of this key (default taken when absent)."""
    if value not in allowed:
        raise CaseError(f"{case}: {path} = {value!r} is not implemented by the SciPy peer (only {allowed})")


class Case:
    def __init__(self, path):
        with open(path, "rb") as f:
            d = tomllib.load(f)
        self.path = path
        self.variant = d.get("variant", "resolved")
        refuse(path, "interp", d.get("interp", "linear"), ["linear"])
        self.t0, self.t_final = float(d["t0"]), float(d["t_final"])
        ctl = d.get("control", {})
        refuse(path, "control.option", ctl.get("option", 1), [1])
        refuse(path, "control.notch", ctl.get("notch", "A"), ["A"])
        refuse(path, "control.use_integral", ctl.get("use_integral", False), [False])
        self.actuator = bool(ctl.get("actuator", True))
        fl = ctl.get("filters", {})
        self.filters = {k: quantity(v, f"control.filters.{k}") for k, v in fl.items()}
        g = ctl.get("gains", {})
        refuse(path, "control.gains.form", g.get("form"), ["steps"])
        for k in ("g3", "g4", "a2", "a2_equals_a0"):
            refuse(path, f"control.gains.{k}", g.get(k, 0), [0, False])
        self.switch_times = [float(x) for x in g.get("switch_times", [])]
        self.a0 = [float(x) for x in g["a0"]]
        self.a1 = [float(x) for x in g["a1"]]
        kn = g.get("K_N", 1.0)
        self.K_N = [float(x) for x in kn] if isinstance(kn, list) else [float(kn)]
        st = d.get("stop", {})
        self.stop = bool(st.get("enabled", True))
        self.beta_max = quantity(st.get("beta_max", {"value": 5.15, "units": "deg"}), "stop.beta_max")
        refuse(path, "stop.impact", st.get("impact", "seed"), ["seed"])
        refuse(path, "stop.rule", st.get("rule", "event"), ["event"])
        self.release_eps = quantity(st.get("release_eps", 0.0), "stop.release_eps")
        aero = d.get("aero", {})
        refuse(path, "aero.nonlinear", aero.get("nonlinear", False), [False])
        self.v_floor = quantity(aero.get("v_floor", 1.0), "aero.v_floor")
        self.initial = {k: quantity(v, f"initial.{k}") for k, v in d.get("initial", {}).items()}
        self.dt_out = float(d.get("output", {}).get("dt_out", 0.01))

    def gains(self, t):
        """(a0, a1, K_N) right-continuous at the switch times (steps form, docs/case-format.md)."""
        k = int(np.searchsorted(self.switch_times, t, side="right"))
        pick = lambda v: v[min(k, len(v) - 1)]
        kn = self.K_N[0] if len(self.K_N) == 1 else pick(self.K_N)
        return pick(self.a0), pick(self.a1), kn


# ------------------------------------------------------------------------------------------------
# Filters: companion form (equations-notes section 6), unit-DC-gain factors in series


def quad(zeta, omega):
    return [1.0, 2 * zeta / omega, 1 / omega**2]


def lag(omega):
    return [1.0, 1 / omega]


def companion(num, den):
    """x = (e, e', ..), x_m-1' = (u - sum den_k x_k)/den_m; y = sum (num_k - d den_k) x_k + d u."""
    m, n = len(den) - 1, len(num) - 1
    d = num[m] / den[m] if n == m else 0.0
    A = np.zeros((m, m))
    A[np.arange(m - 1), np.arange(1, m)] = 1.0
    A[m - 1, :] = -np.array(den[:m]) / den[m]
    B = np.zeros(m)
    B[m - 1] = 1 / den[m]
    C = np.array([(num[k] if k <= n else 0.0) - d * den[k] for k in range(m)])
    return A, B, C, d


def in_series(sections, gain=1.0):
    """The first section's output drives the next; states stacked in order; gain on the output."""
    A, B, C, D = np.zeros((0, 0)), np.zeros(0), np.zeros(0), 1.0
    for num, den in sections:
        a, b, c, d = companion(num, den)
        n1, n2 = len(B), len(b)
        An = np.zeros((n1 + n2, n1 + n2))
        An[:n1, :n1], An[n1:, :n1], An[n1:, n1:] = A, np.outer(b, C), a
        A, B, C, D = An, np.concatenate([B, b * D]), np.concatenate([d * C, c]), d * D
    return A, B, gain * C, gain * D


def control_filters(fc):
    need = lambda k: fc[k] if k in fc else (_ for _ in ()).throw(CaseError(f"control.filters.{k} missing"))
    F_N = in_series([(quad(need("zeta1"), need("omega1")), quad(need("zeta2"), need("omega2"))),
                     ([1.0], quad(need("zeta3"), need("omega3")))])
    F_rg = in_series([(lag(need("omega_r1")), lag(need("omega_r2")))])
    F_a = in_series([([1.0], lag(need("omega_a")))])
    act = in_series([([1.0, 5.35 / 2547.0, 1 / 2547.0], [1.0, 29.9 / 1188.0, 1 / 1188.0]),
                     ([1.0], [1.0, 135.0 / 7090.0, 1 / 7090.0])], ACTUATOR_K)
    return F_N, F_rg, F_a, act


# ------------------------------------------------------------------------------------------------
# Coefficients from the Data Program file (/section2, docs/hdf5-schema.md)


class Coefficients:
    def __init__(self, path):
        with h5py.File(path, "r") as f:
            g = f["section2"]
            self.variant = f.attrs["variant"].decode() if "variant" in f.attrs else "?"
            self.t = g["time"][()]
            self.names = [k for k in g.keys() if k != "time"]
            self.v = np.array([g[k][()] for k in self.names])  # (field, node)
        self.index = {k: i for i, k in enumerate(self.names)}

    def field(self, name):
        """Index (scalar) or indices (vector: _1.._3) of a field."""
        if name in self.index:
            return self.index[name]
        return [self.index[f"{name}_{i}"] for i in range(1, 4)]


def read_wind(path):
    rows = [l.split() for l in open(path) if l.strip() and not l.startswith("#")]
    if not rows:
        return np.array([0.0]), np.array([0.0])
    a = np.array(rows, dtype=float)
    return a[:, 0], a[:, 1]


# ------------------------------------------------------------------------------------------------
# The closed loop


# The Section 2 equations as entries: M (row, column, field, sign) and f (row, z column, field,
# sign) with z = (q, q', beta_A, alpha), the free gimbal. Every entry is one coefficient, so the
# matrices at a node interpolate exactly as the coefficients do (the sign flip is exact): they are
# assembled once per node and interpolated per call, the cheap form of the same equations.
QD, BETA_A, ALPHA, NZ = NQ, 2 * NQ, 2 * NQ + 1, 2 * NQ + 2
R3 = range(3)
M_ENTRIES = ([(BETA, Y, "L_E", -1), (BETA, PHI, "J_E", 1), (Y, BETA, "B_E", -1), (PHI, BETA, "C_E", -1)]
             + [(BETA, ETA + k, f"K_E_{k + 1}", -1) for k in R3]
             + [(Y, YS + l, f"Nbar_tl_{l + 1}", 1) for l in R3] + [(PHI, YS + l, f"Nbar_rl_{l + 1}", -1) for l in R3]
             + [(ETA + i, BETA, f"D_E_{i + 1}", -1) for i in R3] + [(ETA + i, PHI, f"G_E_{i + 1}", -1) for i in R3]
             + [(ETA + i, YS + l, f"Nbar_bl_{i + 1}{l + 1}", 1) for i in R3 for l in R3]
             + [(YS + j, Y, None, 1) for j in R3] + [(YS + j, PHI, f"Ubar_sl_{j + 1}", -1) for j in R3]
             + [(YS + j, ETA + k, f"Gbar_sl_{j + 1}{k + 1}", 1) for j in R3 for k in R3])
F_ENTRIES = ([(BETA, QD + BETA, "Nbar_E", -1), (BETA, BETA, "N_E", -1), (BETA, BETA_A, "N_E", 1), (BETA, PHI, "P_E", -1),
              (Y, PHI, "U_t", 1), (Y, ALPHA, "A_t", 1), (Y, BETA, "B_t", 1),
              (PHI, ALPHA, "A_r", -1), (PHI, BETA, "B_r", -1)]
             + [(Y, ETA + k, f"G_tl_{k + 1}", 1) for k in R3]
             + [(PHI, YS + l, f"N_rl_{l + 1}", 1) for l in R3] + [(PHI, ETA + k, f"G_rl_{k + 1}", 1) for k in R3]
             + [(ETA + i, QD + ETA + i, f"Gbar_bl_{i + 1}", -1) for i in R3]
             + [(ETA + i, ETA + i, f"G_bl_{i + 1}", -1) for i in R3]
             + [(ETA + i, BETA, f"B_bl_{i + 1}", 1) for i in R3] + [(ETA + i, ALPHA, f"N_alpha_{i + 1}", 1) for i in R3]
             + [(ETA + i, YS + l, f"N_bl_{i + 1}{l + 1}", 1) for i in R3 for l in R3]
             + [(ETA + i, ETA + k, f"N_eta_{i + 1}{k + 1}", 1) for i in R3 for k in R3]
             + [(ETA + i, QD + ETA + k, f"N_etadot_{i + 1}{k + 1}", -1) for i in R3 for k in R3]
             + [(YS + j, QD + YS + j, f"Nbar_sl_{j + 1}", -1) for j in R3] + [(YS + j, YS + j, f"N_sl_{j + 1}", -1) for j in R3]
             + [(YS + j, PHI, "U_t", 1) for j in R3]
             + [(YS + j, ETA + k, f"G_sl_{j + 1}{k + 1}", 1) for j in R3 for k in R3])


class ClosedLoop:
    def __init__(self, case, coefficients, wind):
        self.case, self.k = case, coefficients
        if coefficients.variant != case.variant:
            raise CaseError(f"{case.path}: variant {case.variant} but the coefficient file has {coefficients.variant}")
        self.wind_t, self.wind_a = wind
        F_N, F_rg, F_a, act = control_filters(case.filters)
        blocks = [F_N, F_rg, F_a] + ([act] if case.actuator else [])
        sizes = [len(b[1]) for b in blocks]
        starts = np.cumsum([2 * NQ] + sizes)
        self.s_pos, self.s_rate, self.s_acc = (slice(a, a + n) for a, n in zip(starts[:3], sizes[:3]))
        self.s_act = slice(starts[3], starts[3] + (sizes[3] if case.actuator else 0))
        self.n = int(starts[-1])
        # The filters and the actuator as one block-diagonal x' = A x + B u, u = (u_pos, r_i, accel, beta_c).
        nf = self.n - 2 * NQ
        self.A_f, self.B_f = np.zeros((nf, nf)), np.zeros((nf, 4))
        for k, (A, B, _, _) in enumerate(blocks):
            s = slice(starts[k] - 2 * NQ, starts[k] - 2 * NQ + sizes[k])
            self.A_f[s, s], self.B_f[s, k] = A, B
        self.F_N, self.F_rg, self.F_a, self.act = F_N, F_rg, F_a, act
        ix = coefficients.index
        v = coefficients.v
        nn = v.shape[1]
        self.M_nodes, self.F_nodes = np.tile(np.eye(NQ), (nn, 1, 1)), np.zeros((nn, NQ, NZ))
        for r, col, name, sign in M_ENTRIES:
            self.M_nodes[:, r, col] = sign * (v[ix[name]] if name else 1.0)
        for r, col, name, sign in F_ENTRIES:
            self.F_nodes[:, r, col] += sign * v[ix[name]]
        # The coefficients used outside M and f (alpha and the instruments), a table of their own.
        rows, self.i = [], {}
        for name in "U_t V l_a Y_a Yp_a Yp_G Yp_RG".split():
            idx = coefficients.field(name)
            self.i[name] = len(rows) if isinstance(idx, int) else slice(len(rows), len(rows) + 3)
            rows += [idx] if isinstance(idx, int) else idx
        self.v_sensors = v[rows]

    def segment(self, x, t):
        """(i, b): t = (1 - b) x_i + b x_i+1, clamped (the end values hold outside the knots)."""
        if t <= x[0] or len(x) == 1:
            return 0, 0.0
        if t >= x[-1]:
            return len(x) - 2, 1.0
        i = int(np.searchsorted(x, t, side="right")) - 1
        return i, (t - x[i]) / (x[i + 1] - x[i])

    def alpha_w(self, t):
        i, b = self.segment(self.wind_t, t)
        return self.wind_a[0] if len(self.wind_t) == 1 else (1 - b) * self.wind_a[i] + b * self.wind_a[i + 1]

    def at(self, t):
        """Coefficients (the sensor ones, by name), M and the f matrix at t, linear between nodes."""
        i, b = self.segment(self.k.t, t)
        if len(self.k.t) == 1:
            cv, M, F = self.v_sensors[:, 0], self.M_nodes[0].copy(), self.F_nodes[0].copy()
        else:
            v = self.v_sensors
            cv = (1 - b) * v[:, i] + b * v[:, i + 1]
            M = (1 - b) * self.M_nodes[i] + b * self.M_nodes[i + 1]
            F = (1 - b) * self.F_nodes[i] + b * self.F_nodes[i + 1]
        c = {name: cv[idx] for name, idx in self.i.items()}
        return c, M, F

    def evaluate(self, t, Yk, side, gains, wind=True):
        """ydot (n x k) at the states Yk (n x k); side 0: gimbal free, +1/-1: held on that stop."""
        c, M, F = self.at(t)
        a0, a1, K_N = gains
        q, qd = Yk[:NQ], Yk[NQ:2 * NQ]
        eta, etad = q[ETA:ETA + 3], qd[ETA:ETA + 3]
        alpha = q[PHI] - qd[Y] / max(c["V"], self.case.v_floor) + (self.alpha_w(t) if wind else 0.0)
        phi_i = q[PHI] + c["Yp_G"] @ eta
        r_i = qd[PHI] + c["Yp_RG"] @ etad
        xN, xr = Yk[self.s_pos], Yk[self.s_rate]
        u_pos = a0 * phi_i + a1 * (self.F_rg[2] @ xr + self.F_rg[3] * r_i)
        beta_c = K_N * (self.F_N[2] @ xN + self.F_N[3] * u_pos)  # + g2 F_a + g3 Y + g4 Y' with g = 0
        beta_A = self.act[2] @ Yk[self.s_act] + self.act[3] * beta_c if self.case.actuator else beta_c
        z = np.concatenate([Yk[:2 * NQ], beta_A[None], alpha[None]])
        if side != 0:  # held: beta'' = 0, beta at the stop in f, the engine column out of M
            z[BETA] = side * self.case.beta_max
            M[BETA, :], M[:, BETA], M[BETA, BETA] = 0.0, 0.0, 1.0
            F[BETA, :] = 0.0
        qdd = np.linalg.solve(M, F @ z)
        accel = (qdd[Y] - c["l_a"] * qdd[PHI] + c["Y_a"] @ qdd[ETA:ETA + 3]
                 - c["U_t"] * (q[PHI] + c["Yp_a"] @ eta))
        ydot = np.empty_like(Yk)
        ydot[:NQ], ydot[NQ:2 * NQ] = qd, qdd
        if side != 0:
            ydot[BETA] = ydot[NQ + BETA] = 0.0
        ydot[2 * NQ:] = self.A_f @ Yk[2 * NQ:] + self.B_f @ np.array([u_pos, r_i, accel, beta_c])
        return ydot

    def rhs(self, t, y, side, gains):
        return self.evaluate(t, y.reshape(-1, 1), side, gains)[:, 0]

    def jacobian(self, t, side, gains):
        """The loop is affine in y at fixed t and mode: J = f(t, I) without its constant part."""
        Z = np.hstack([np.eye(self.n), np.zeros((self.n, 1))])
        F = self.evaluate(t, Z, side, gains)
        return F[:, :-1] - F[:, -1:]

    def free_gimbal_acceleration(self, t, y, s, gains):
        """beta'' of the free equations with beta held at s beta_max, beta' = 0 (the release test)."""
        w = y.copy()
        w[BETA], w[NQ + BETA] = s * self.case.beta_max, 0.0
        return self.rhs(t, w, 0, gains)[NQ + BETA]

    def initial_state(self, names):
        y = np.zeros(self.n)
        for k, v in self.case.initial.items():
            y[names.index(k)] = v
        return y


def state_names(model):
    q = ["beta", "Y", "phi", "eta_1", "eta_2", "eta_3", "Ys_1", "Ys_2", "Ys_3"]
    names = q + [n + "_dot" for n in q]
    for prefix, s in (("F_N", model.s_pos), ("F_rg", model.s_rate), ("F_a", model.s_acc), ("A", model.s_act)):
        names += [f"{prefix}.x{k + 1}" for k in range(s.stop - s.start)]
    return names


def load(case_path, coeff_path, wind_path):
    case = Case(case_path)
    return ClosedLoop(case, Coefficients(coeff_path), read_wind(wind_path))


# ------------------------------------------------------------------------------------------------
# The self-check against lvsim's RHS


def random_points(model, n, rng):
    """Times over the span (and the node times themselves), each gimbal mode, states of flight size."""
    case = model.case
    t = rng.uniform(case.t0, case.t_final, n)
    t[: n // 10] = rng.choice(model.k.t[(model.k.t >= case.t0) & (model.k.t <= case.t_final)], n // 10)
    t[n // 10: n // 10 + len(case.switch_times)] = case.switch_times  # on a gain switch
    modes = rng.choice([0, 1, -1], n) if case.stop else np.zeros(n, dtype=int)
    scale = np.array([0.09, 5.0, 0.05, 0.01, 0.005, 0.002, 0.3, 0.3, 0.3,
                      0.3, 2.0, 0.05, 0.1, 0.1, 0.1, 1.0, 1.0, 1.0] + [0.05] * (model.n - 2 * NQ))
    return t, modes, rng.standard_normal((n, model.n)) * scale


def self_check(args):
    model = load(args.case, args.coefficients, args.wind)
    rng = np.random.default_rng(args.seed)
    t, modes, ys = random_points(model, args.n, rng)
    with tempfile.TemporaryDirectory() as d:
        names = subprocess.run([args.probe, args.case, "--names"], check=True, capture_output=True, text=True)
        lv_names = names.stdout.split()
        if lv_names != state_names(model):
            print(f"state layout differs: lvsim {lv_names} peer {state_names(model)}")
            return 1
        with open(os.path.join(d, "in.txt"), "w") as f:
            for k in range(args.n):
                f.write(f"{t[k]!r} {modes[k]} " + " ".join(repr(float(v)) for v in ys[k]) + "\n")
        subprocess.run([args.probe, args.case, "--rhs", os.path.join(d, "in.txt"), os.path.join(d, "out.txt")],
                       check=True)
        ref = np.loadtxt(os.path.join(d, "out.txt"), ndmin=2)
    peer = np.array([model.rhs(t[k], ys[k], int(modes[k]), model.case.gains(t[k])) for k in range(args.n)])
    # Per component, relative to that component's largest magnitude over the points: the RHS is a
    # sum of terms of either sign, so a component can vanish by cancellation where a pointwise
    # relative error would measure rounding of the terms, not of the result.
    scale = np.max(np.abs(ref), axis=0)
    scale[scale == 0] = 1.0
    err = np.max(np.abs(peer - ref), axis=0) / scale
    worst = int(np.argmax(err))
    ok = bool(np.all(err <= 1e-12))
    print(f"self-check: {args.n} points (modes {sorted(set(int(m) for m in modes))}), {model.n} states: "
          f"largest difference {err[worst]:.2e} of the component's peak ({lv_names[worst]}); "
          f"bound 1e-12: {'ok' if ok else 'FAILED'}")
    return 0 if ok else 1


# ------------------------------------------------------------------------------------------------
# The hybrid flight with solve_ivp


def flight(model, method, rtol, atol, t_out):
    """The flight in segments: each ends at a gain switch, t_final or a stop event (terminal). At an
    event the model's reset is applied as lvsim applies it (src/model/closed_loop.cpp handleWitness,
    checkModeExit): contact puts beta on the stop with beta' = 0 (seed impact) and sticks if the
    free gimbal acceleration pushes outward, else grazes; on the stop, the release fires when
    s beta''_free + eps falls through 0. After every event and at every switch time the mode exit
    test runs until no more switch (lvsim's settle). Returns samples at t_out, the event times and the RHS count."""
    from scipy.integrate import solve_ivp

    case = model.case
    bmax, eps = case.beta_max, case.release_eps
    stops = [s for s in case.switch_times if case.t0 < s < case.t_final] + [case.t_final]
    t, y, side = case.t0, model.initial_state(state_names(model)), 0
    out = np.full((len(t_out), model.n), np.nan)
    n_rhs = same_instant = 0
    event_times = []

    def contact(t, y, s, gains):
        y[BETA], y[NQ + BETA] = s * bmax, 0.0
        return s if s * model.free_gimbal_acceleration(t, y, s, gains) > 0 else 0

    def settle(t, y, side, gains):
        while case.stop:
            if side == 0:
                for s in (1, -1):
                    if s * y[BETA] >= bmax and (s * y[BETA] > bmax or s * y[NQ + BETA] > 0
                                                or s * model.free_gimbal_acceleration(t, y, s, gains) > 0):
                        side = contact(t, y, s, gains)
                        break
                else:
                    return side
            elif side * model.free_gimbal_acceleration(t, y, side, gains) + eps < 0:
                side = 0
            else:
                return side

    while t < case.t_final:
        t_end = next(s for s in stops if s > t)
        # Constant within the segment (it ends at the next switch). lvsim's exit test at a switch
        # sees the old gains, this one the new: the same result with the actuator on, as A(s) is
        # strictly proper and beta''_free does not depend on the gains; without the actuator, a
        # switch while on the stop could differ (not in the cases the peer is run on).
        gains = case.gains(t)
        side = settle(t, y, side, gains)
        if side == 0 and case.stop:
            ev = [lambda t, y: y[BETA] - bmax, lambda t, y: y[BETA] + bmax]
            ev[0].direction, ev[1].direction = 1, -1
        elif case.stop:
            ev = [lambda t, y, s=side: s * model.free_gimbal_acceleration(t, y, s, gains) + eps]
            ev[0].direction = -1
        else:
            ev = []
        for e in ev:
            e.terminal = True
        fun = lambda t, y, s=side: model.rhs(t, y, s, gains)
        jac = (lambda t, y, s=side: model.jacobian(t, s, gains)) if method in ("BDF", "LSODA", "Radau") else None
        sel = np.flatnonzero((t_out >= t) & (t_out < t_end))
        t_eval = np.append(t_out[sel], t_end)  # the end too: its state starts the next segment
        kw = {"jac": jac} if jac else {}
        sol = solve_ivp(fun, (t, t_end), y, method=method, rtol=rtol, atol=atol, events=ev or None,
                        t_eval=t_eval, **kw)
        if sol.status < 0:
            raise RuntimeError(f"{method} failed at t = {sol.t[-1]}: {sol.message}")
        ys = np.reshape(np.asarray(sol.y, dtype=float), (model.n, -1))  # [] when no t_eval point was reached
        got = min(ys.shape[1], len(sel))
        out[sel[:got]] = ys[:, :got].T
        n_rhs += sol.nfev
        hit = [k for k, te in enumerate(sol.t_events or []) if len(te)]
        if hit:
            k = hit[0]
            t_ev, y = past_crossing(float(sol.t_events[k][0]), sol.y_events[k][0].copy(), ev[k], fun)
            same_instant = same_instant + 1 if t_ev == t else 0
            if same_instant > 10:
                raise RuntimeError(f"chattering: more than 10 events at t = {t}")
            t = t_ev
            event_times.append(t)
            side = contact(t, y, 1 if k == 0 else -1, gains) if side == 0 else 0
        else:
            t, y = t_end, ys[:, -1].copy()
    out[t_out == case.t_final] = y
    return out, np.array(event_times), n_rhs


def past_crossing(t, y, g, fun):
    """The event's state on the far side of the witness's zero, as CVODE's root finding returns it:
    brentq on the step's interpolant returns a time within rounding of the zero on either side, and
    on the near side the mode exit test would undo the event (a release at s beta''_free = +0 would
    stick again at once). Euler steps of 1e-12 s upward (a state change of 1e-12 of its rate) until
    the witness has crossed."""
    dt = 1e-12
    while g.direction * g(t, y) <= 0 and dt < 1e-6:
        y = y + dt * fun(t, y)
        t, dt = t + dt, 2 * dt
    return t, y


def output_times(case):
    n = int(math.floor((case.t_final - case.t0) / case.dt_out + 1e-9))
    t = case.t0 + case.dt_out * np.arange(n + 1)
    return np.unique(np.append(t[t <= case.t_final], case.t_final))


def run(args):
    model = load(args.case, args.coefficients, args.wind)
    scale = np.loadtxt(args.atol_scale)
    t_out = output_times(model.case)
    samples, event_times, n_rhs = flight(model, args.method, args.rtol, args.rtol * scale, t_out)
    np.savez(args.out, t=t_out, y=samples, names=np.array(state_names(model)), event_times=event_times, n_rhs=n_rhs)
    return 0


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("check")
    for k in ("case", "coefficients", "wind", "probe"):
        c.add_argument(k)
    c.add_argument("--n", type=int, default=1000)
    c.add_argument("--seed", type=int, default=1)
    r = sub.add_parser("run")
    for k in ("case", "coefficients", "wind"):
        r.add_argument(k)
    r.add_argument("--method", required=True)
    r.add_argument("--rtol", type=float, required=True)
    r.add_argument("--atol-scale", required=True, help="file: one number per state; atol = rtol * scale")
    r.add_argument("--out", required=True)
    a = p.parse_args()
    try:
        return self_check(a) if a.cmd == "check" else run(a)
    except (CaseError, OSError, KeyError) as e:
        print(f"scipy_peer: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
