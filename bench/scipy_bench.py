#!/usr/bin/python3
"""SciPy's solve_ivp against lvsim on one case, whole processes, at equal accuracy (issue 9).

    scipy_bench.py BUILD_DIR [--case CASE] [--out DIR] [--repeats 3] [--cap 300] [--doc docs/performance.md]
                   [--lvsim NAME ...] [--methods DOP853 ...] [--lvsim-repeats 5] [--ladder-from RTOL]
                   [--start NAME=RTOL ...] [--from-known]

1. `lvsim data` writes the coefficient file (timed: the Data Program); `rhs_probe --wind` the
   wind angle table; the peer's self-check (bench/scipy_peer.py check) must pass.
2. The reference: a first pass (CVODE Adams, rtol 1e-8) gives each state's peak p_i and the
   atol scale s_i = max(p_i, 1e-6 max p); CVODE Adams and BDF at rtol 1e-12, atol 1e-12 s_i must
   agree within 1e-7 of peak on every state (10x below the accuracy asked); Adams is the reference.
3. The accuracy of a run: max over the states of max |y_i - y_ref,i| / p_i over the output grid
   (dt_out; event samples excluded, both runs sample the grid).
4. For each method (lvsim: the integrator settings of LVSIM_CANDIDATES named by --lvsim; SciPy:
   DOP853, LSODA, RK45, BDF or the subset --methods) the loosest rtol of the ladder 1e-3, 3e-4,
   1e-4, ... 3e-11 (atol_i = rtol s_i) whose accuracy is <= 1e-6 of peak (search: Bench.search,
   from 1e-5, --ladder-from, --start NAME=RTOL or --from-known: a search started at the rung found
   before costs two runs, that rung and the looser one that must fail); a SciPy process that takes longer than
   --cap wall seconds is stopped and reported with the CPU it had used, a lower bound.
5. The process at that setting timed --repeats times (the search run is the first): CPU time
   (user + sys of the process and its children: start, loading, integration, output) and wall time,
   medians; peak RSS. lvsim uses `--coefficients FILE` when `lvsim run --help` lists it, else the
   Data Program in memory (its time is then in the run; `lvsim data` is reported alone).
The table goes into --doc between the markers <!-- scipy_peer begin --> / <!-- scipy_peer end -->.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import time
import tomllib

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
PY = "/usr/bin/python3"
LADDER = [1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9, 3e-10, 1e-10, 3e-11]

# lvsim's integrator settings, by name: the [solver] keys a run of the case uses besides rtol and
# atol (docs/performance.md, "Benchmarks", compares them; the keys are docs/case-format.md's).
GAIN_BREAKS_ONLY = {"coefficient_breaks": False, "wind_breaks": False}  # the gain switches stay (the RHS jumps)
ADAMS = {"kind": "cvode", "method": "adams"}
NEWTON = {"jacobian": "analytic"}
FIXED_POINT = {"nonlinear_solver": "fixed_point"}


def arkode(table, **keys):
    return dict({"kind": "arkode", "table": table, "breakpoints": "reinit"}, **keys)


LVSIM_CANDIDATES = {
    "adams-newton": dict(ADAMS, **NEWTON, breakpoints="reinit"),
    "adams-newton-stop": dict(ADAMS, **NEWTON, breakpoints="stop"),
    "adams-newton-gains": dict(ADAMS, **NEWTON, breakpoints="reinit", **GAIN_BREAKS_ONLY),
    "adams-fp": dict(ADAMS, **FIXED_POINT, breakpoints="reinit"),
    "adams-fp-stop": dict(ADAMS, **FIXED_POINT, breakpoints="stop"),
    "adams-fp-gains": dict(ADAMS, **FIXED_POINT, breakpoints="reinit", **GAIN_BREAKS_ONLY),
    "adams-fp2": dict(ADAMS, **FIXED_POINT, fixed_point_m=2, breakpoints="reinit"),
    "bdf": {"kind": "cvode", "method": "bdf", **NEWTON, "breakpoints": "reinit"},
    "verner-mass": arkode("ARKODE_VERNER_8_5_6"),
    "verner": arkode("ARKODE_VERNER_8_5_6", mass_matrix=False),
    "verner-gains": arkode("ARKODE_VERNER_8_5_6", mass_matrix=False, **GAIN_BREAKS_ONLY),
    "fehlberg78": arkode("ARKODE_FEHLBERG_13_7_8", mass_matrix=False),
    "dormand-prince": arkode("ARKODE_DORMAND_PRINCE_7_4_5", mass_matrix=False),
}
LVSIM_DEFAULT = ["adams-newton-stop", "adams-newton", "adams-fp", "verner"]
# The rung each method reached on the reference case (2026-12-17; SciPy's from the run in
# docs/performance.md, "SciPy peer"): --from-known starts every search there, so a search costs two
# runs (that rung, and the looser one that must fail) and the whole comparison about 10 minutes.
KNOWN_RUNGS = {"adams-newton-stop": 3e-10, "adams-newton": 3e-10, "adams-newton-gains": 3e-10, "adams-fp": 3e-10,
               "adams-fp-stop": 3e-10, "adams-fp-gains": 3e-10, "adams-fp2": 3e-10, "bdf": 3e-11,
               "verner-mass": 3e-9, "verner": 3e-9, "dormand-prince": 3e-9,
               "DOP853": 1e-9, "LSODA": 3e-10, "RK45": 1e-9, "BDF": 3e-11}
# The [solver] keys of the case that a candidate's run keeps (the others are the candidate's).
KEEP_SOLVER_KEYS = ("state_bound", "max_steps", "h0", "hmin", "hmax", "coefficient_breaks", "wind_breaks")
GOAL = 1e-6
BEGIN, END = "<!-- scipy_peer begin -->", "<!-- scipy_peer end -->"


def timed(cmd, cap=None):
    """(cpu s, wall s, max RSS MiB, returncode) of one process; returncode None when stopped at
    the cap (wall seconds: the machine is shared), with the CPU it had used by then."""
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = None if cap is None else t0 + cap
    while True:
        pid, status, ru = os.wait4(p.pid, os.WNOHANG)
        if pid:
            break
        if deadline and time.perf_counter() > deadline:
            p.kill()
            _, _, ru = os.wait4(p.pid, 0)
            return ru.ru_utime + ru.ru_stime, time.perf_counter() - t0, ru.ru_maxrss / 1024, None
        time.sleep(0.02)
    wall = time.perf_counter() - t0
    err = p.stderr.read().decode()
    rc = os.waitstatus_to_exitcode(status)
    if rc != 0:
        sys.stderr.write(f"{' '.join(cmd)}: exit {rc}\n{err}")
    return ru.ru_utime + ru.ru_stime, wall, ru.ru_maxrss / 1024, rc


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, (list, tuple, np.ndarray)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return repr(float(v)) if isinstance(v, float) else str(v)


def case_copy(case, out, solver=None):
    """The case with its file paths made absolute (the copy lives in `out`) and, given `solver`
    (the [solver] keys of a run: a candidate's, rtol, atol), its [solver] section replaced by
    those keys plus the case's own KEEP_SOLVER_KEYS that `solver` does not set."""
    base = os.path.dirname(os.path.abspath(case))
    text = open(case).read()
    for key in ("vehicle", "profile", "aero_table"):
        text = re.sub(rf'^({key}\s*=\s*)"(.*?)"', lambda m: f'{m.group(1)}"{os.path.join(base, m.group(2))}"',
                      text, flags=re.M)
    if solver is not None:
        own = tomllib.loads(text).get("solver", {})
        keys = {k: own[k] for k in KEEP_SOLVER_KEYS if k in own and k not in solver}
        keys.update(solver)
        section = "[solver]\n" + "".join(f"{k} = {toml_value(v)}\n" for k, v in keys.items()) + "\n"
        pattern = re.compile(r"^\[solver\][^\n]*\n.*?(?=^\[|\Z)", re.M | re.S)
        text = pattern.sub(lambda m: section, text) if pattern.search(text) else text.rstrip("\n") + "\n\n" + section
    open(out, "w").write(text)
    return out


def grid_of_run(path, names):
    with h5py.File(path, "r") as f:
        if f.attrs["status"].decode() != "ok":
            raise RuntimeError(f"{path}: {f.attrs['status_message'].decode()}")
        tr = f["trajectory"]
        keep = tr["is_event_sample"][()] == 0
        t = tr["time"][()][keep]
        y = np.column_stack([tr[n][()][keep] for n in names])
    t, first = np.unique(np.round(t, 9), return_index=True)
    return t, y[first]


class Bench:
    def __init__(self, a):
        self.a, self.build = a, a.build
        self.lvsim, self.probe = os.path.join(a.build, "lvsim"), os.path.join(a.build, "rhs_probe")
        os.makedirs(a.out, exist_ok=True)
        self.o = lambda name: os.path.join(a.out, name)
        help_text = subprocess.run([self.lvsim, "run", "--help"], capture_output=True, text=True).stdout
        self.use_coefficients = "--coefficients" in help_text
        self.names = [l.split()[1] for l in subprocess.run([self.lvsim, "run", a.case, "--list-states"],
                      capture_output=True, text=True, check=True).stdout.splitlines() if l.startswith("state ")]
        self.rows, self.notes = [], []

    def log(self, msg):
        print(msg, flush=True)

    def setup(self):
        vehicle = re.search(r'^vehicle\s*=\s*"(.*?)"', open(self.a.case).read(), re.M).group(1)
        vehicle = os.path.join(os.path.dirname(os.path.abspath(self.a.case)), vehicle)
        data = [timed([self.lvsim, "data", vehicle, "-o", self.o("coeffs.h5")]) for _ in range(self.a.repeats)]
        self.data_cpu = statistics.median(d[0] for d in data)
        self.data_wall = statistics.median(d[1] for d in data)
        self.log(f"lvsim data: {self.data_cpu:.3f} s CPU, {self.data_wall:.3f} s wall (median of {len(data)})")
        subprocess.run([self.probe, self.a.case, "--wind", self.o("wind.txt")], check=True)
        check = subprocess.run([PY, os.path.join(HERE, "scipy_peer.py"), "check", self.a.case, self.o("coeffs.h5"),
                                self.o("wind.txt"), self.probe], capture_output=True, text=True)
        self.check_line = check.stdout.strip()
        self.log(self.check_line)
        if check.returncode != 0:
            raise SystemExit("the peer's RHS differs from lvsim's: no timing")

    def lvsim_cmd(self, name, rtol, out):
        keys = dict(LVSIM_CANDIDATES[name], rtol=rtol, atol=[float(x) for x in rtol * self.scale])
        case = case_copy(self.a.case, self.o(f"case_{name}_{rtol:.0e}.toml"), keys)
        cmd = [self.lvsim, "run", "-q", case, "-o", out]
        return cmd + (["--coefficients", self.o("coeffs.h5")] if self.use_coefficients else [])

    def reference(self):
        case = case_copy(self.a.case, self.o("pass1.toml"), None)  # the case's own atol
        subprocess.run([self.lvsim, "run", "-q", case, "--method", "adams", "--rtol", "1e-8", "-o", self.o("pass1.h5")],
                       check=True)
        _, y = grid_of_run(self.o("pass1.h5"), self.names)
        peak = np.max(np.abs(y), axis=0)
        self.scale = np.maximum(peak, 1e-6 * peak.max())
        np.savetxt(self.o("atol_scale.txt"), self.scale)
        for m in ("adams", "bdf"):
            c = timed(self.lvsim_cmd(m + "-newton" if m == "adams" else m, 1e-12, self.o(f"ref_{m}.h5")))
            self.log(f"reference {m} rtol 1e-12: {c[0]:.1f} s CPU")
        self.t_ref, self.y_ref = grid_of_run(self.o("ref_adams.h5"), self.names)
        self.peak = np.max(np.abs(self.y_ref), axis=0)
        self.ref_agree = self.error(*grid_of_run(self.o("ref_bdf.h5"), self.names))
        self.log(f"reference: Adams and BDF agree within {self.ref_agree[0]:.2e} of peak ({self.ref_agree[1]})")
        if self.ref_agree[0] > GOAL / 10:
            raise SystemExit(f"the two reference runs differ by more than {GOAL / 10:g} of peak: no reference")

    def error(self, t, y):
        """(largest |y - y_ref| / peak over states and common grid times, worst state)."""
        common, ia, ib = np.intersect1d(np.round(t, 9), np.round(self.t_ref, 9), return_indices=True)
        if len(common) < 0.9 * len(self.t_ref):
            raise RuntimeError(f"only {len(common)} of {len(self.t_ref)} reference samples in common")
        d = np.max(np.abs(y[ia] - self.y_ref[ib]), axis=0) / self.peak
        if np.isnan(d).any():
            return np.inf, "nan"
        return float(d.max()), self.names[int(np.argmax(d))]

    def search(self, who, method, command, read):
        """The loosest ladder rtol reaching GOAL, then the repeats: one table row. The error is
        close to proportional to rtol, so from the start (1e-5, --ladder-from or --start) each trial
        jumps to the ladder entry below rtol GOAL/err; after the first pass, the entries above it
        are tried until one fails."""
        tried = {}

        def trial(k):
            rtol, out = LADDER[k], self.o(f"{who}_{method}_{LADDER[k]:.0e}")
            c = timed(command(rtol, out), None if who == "lvsim" else self.a.cap)
            if c[3] is None:
                self.log(f"{who} {method} rtol {rtol:.0e}: stopped at the cap ({self.a.cap:.0f} s wall, {c[0]:.1f} s CPU)")
                tried[k] = (None, c)
            elif c[3] != 0:
                self.log(f"{who} {method} rtol {rtol:.0e}: failed (exit {c[3]})")
                tried[k] = (np.inf, c)
            else:
                err = self.error(*read(out))
                self.log(f"{who} {method} rtol {rtol:.0e}: {err[0]:.2e} of peak ({err[1]}), {c[0]:.2f} s CPU")
                tried[k] = (err, c)
            return tried[k]

        k = LADDER.index(self.start_of(method))
        while k < len(LADDER):
            err, c = trial(k)
            if err is None:
                return self.row(who, method, LADDER[k], None, [c], capped=True)
            e = err if err is np.inf else err[0]
            if e <= GOAL:
                break
            guess = LADDER[k] * GOAL / e if np.isfinite(e) else LADDER[k] / 10
            k = max(k + 1, next((j for j, r in enumerate(LADDER) if r <= guess), len(LADDER) - 1))
        else:
            return self.row(who, method, None, None, [], capped=False)
        while k > 0 and k - 1 not in tried:  # looser entries not tried yet
            err, c = trial(k - 1)
            if err is None or err is np.inf or err[0] > GOAL:
                break
            k -= 1
        err, c = tried[k]
        runs = [c] + [timed(command(LADDER[k], self.o(f"{who}_{method}_{LADDER[k]:.0e}")))
                      for _ in range(self.repeats(who) - 1)]
        return self.row(who, method, LADDER[k], err, runs)

    def repeats(self, who):
        return self.a.lvsim_repeats if who == "lvsim" else self.a.repeats

    def start_of(self, method):
        """The first rung of a method's search: --start NAME=RTOL, else --ladder-from, else 1e-5."""
        known = KNOWN_RUNGS.get(method, self.a.ladder_from) if self.a.from_known else self.a.ladder_from
        rtol = self.a.start.get(method, known)
        near = min(LADDER, key=lambda r: abs(np.log(r / rtol)))
        if abs(np.log(near / rtol)) > 1e-6:
            raise SystemExit(f"start rtol {rtol:g} ({method}) is not on the ladder {', '.join(f'{r:g}' for r in LADDER)}")
        return near

    def row(self, who, method, rtol, err, runs, capped=False):
        solver = {}
        if who == "lvsim" and rtol is not None and not capped:  # the integration alone, from the run file
            with h5py.File(self.o(f"lvsim_{method}_{rtol:.0e}.h5"), "r") as f:
                solver = {k: float(f["solver"].attrs.get(k, 0)) for k in ("cpu_time_s", "steps", "rhs_evals", "rhs_evals_ls")}
        r = {"who": who, "method": method, "rtol": rtol, "err": err, "capped": capped, "n": len(runs),
             "solver_cpu": solver.get("cpu_time_s"), "steps": solver.get("steps"),
             "rhs": solver.get("rhs_evals", 0) + solver.get("rhs_evals_ls", 0) if solver else None,
             "cpu": statistics.median(x[0] for x in runs) if runs else None,
             "wall": statistics.median(x[1] for x in runs) if runs else None,
             "rss": max(x[2] for x in runs) if runs else None,
             "cpus": [x[0] for x in runs]}
        self.rows.append(r)
        return r

    def run_all(self):
        for m in self.a.lvsim:
            self.search("lvsim", m, lambda rtol, out, m=m: self.lvsim_cmd(m, rtol, out + ".h5"),
                        lambda out: grid_of_run(out + ".h5", self.names))
        peer = os.path.join(HERE, "scipy_peer.py")
        for m in self.a.methods:
            cmd = lambda rtol, out, m=m: [PY, peer, "run", self.a.case, self.o("coeffs.h5"), self.o("wind.txt"),
                                          "--method", m, "--rtol", repr(rtol), "--atol-scale",
                                          self.o("atol_scale.txt"), "--out", out + ".npz"]
            self.search("scipy", m, cmd, self.read_peer)

    def read_peer(self, out):
        d = np.load(out + ".npz")
        if list(d["names"]) != self.names:
            raise RuntimeError("peer state names differ from lvsim's")
        return d["t"], d["y"]

    def table(self):
        done = [r for r in self.rows if r["cpu"] is not None and not r["capped"]]
        best = {w: min((r for r in done if r["who"] == w), key=lambda r: r["cpu"], default=None) for w in ("lvsim", "scipy")}
        lines = [BEGIN, "",
                 f"Case `{os.path.relpath(self.a.case, os.path.join(HERE, '..'))}`, measured {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} by "
                 f"`scripts/bench-scipy.sh` (bench/scipy_bench.py; one run, medians of {self.a.repeats} processes; "
                 f"{os.cpu_count()}-core shared machine). Accuracy: the largest difference from the reference over every "
                 f"state and output sample (dt_out, event samples excluded) as a fraction of that state's peak; goal "
                 f"{GOAL:g}. Reference: CVODE Adams at rtol 1e-12, atol_i = 1e-12 max(peak_i, 1e-6 max peak), which "
                 f"CVODE BDF at the same tolerances matches within {self.ref_agree[0]:.1e} of peak ({self.ref_agree[1]}). "
                 f"Each method at the loosest rtol of the ladder 1e-3, 3e-4, 1e-4, ... 3e-11 (atol_i = rtol max(peak_i, 1e-6 max "
                 f"peak)) that reaches the goal. CPU = user + sys of the whole process (start, loading the "
                 f"coefficients, integration, output); medians of {self.a.lvsim_repeats} processes for lvsim, "
                 f"{self.a.repeats} for SciPy. lvsim's settings ([solver] keys besides rtol, atol): "
                 + "; ".join(f"{n}: " + ", ".join(f"{k} = {toml_value(v)}" for k, v in LVSIM_CANDIDATES[n].items())
                             for n in self.a.lvsim) + ".", "",
                 f"Self-check of the peer's RHS against lvsim's (bench/rhs_probe): {self.check_line}", "",
                 "| program | method | rtol | accuracy (of peak) | worst state | steps | RHS evaluations | CPU s (median) | wall s (median) | peak RSS MiB | CPU s of each process |",
                 "|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in self.rows:
            prog = "lvsim run" if r["who"] == "lvsim" else "SciPy solve_ivp"
            if r["capped"]:
                lines.append(f"| {prog} | {r['method']} | {r['rtol']:.0e} | not reached: stopped after {self.a.cap:.0f} s wall | | | | "
                             f"> {r['cpu']:.1f} (lower bound) | | | |")
            elif r["cpu"] is None:
                lines.append(f"| {prog} | {r['method']} | none of the ladder | | | | | | | | |")
            else:
                counts = f"{r['steps']:.0f} | {r['rhs']:.0f}" if r["steps"] is not None else " | "
                lines.append(f"| {prog} | {r['method']} | {r['rtol']:.0e} | {r['err'][0]:.2e} | {r['err'][1]} | {counts} | "
                             f"{r['cpu']:.3f} | {r['wall']:.3f} | {r['rss']:.0f} | "
                             + ", ".join(f"{c:.3f}" for c in r["cpus"]) + " |")
        lines.append("")
        src = "from the coefficient file (`--coefficients`)" if self.use_coefficients else \
            (f"with the Data Program in memory (this branch has no `--coefficients`); `lvsim data` alone takes "
             f"{self.data_cpu:.3f} s CPU ({self.data_wall:.3f} s wall), median of {self.a.repeats}")
        lines.append(f"lvsim runs {src}.")
        if best["lvsim"]:
            lines.append(f"lvsim's integration alone (run file `/solver` `cpu_time_s`, {best['lvsim']['method']}): "
                         f"{best['lvsim']['solver_cpu']:.3f} s CPU.")
        if best["lvsim"] and best["scipy"]:
            ratio = best["scipy"]["cpu"] / best["lvsim"]["cpu"]
            lines.append(f"SciPy's best ({best['scipy']['method']}, {best['scipy']['cpu']:.3f} s) / lvsim's best "
                         f"({best['lvsim']['method']}, {best['lvsim']['cpu']:.3f} s), CPU: **{ratio:.1f}x**.")
            if not self.use_coefficients:
                net = best["lvsim"]["cpu"] - self.data_cpu
                if net > 0:
                    lines.append(f"With the Data Program's time taken out of lvsim's run ({best['lvsim']['cpu']:.3f} - "
                                 f"{self.data_cpu:.3f} = {net:.3f} s, an estimate of a run from the coefficient file): "
                                 f"{best['scipy']['cpu'] / net:.1f}x.")
        lines += ["", END]
        return "\n".join(lines)

    def write_doc(self, text):
        doc = self.a.doc
        old = open(doc).read() if os.path.exists(doc) else "# Performance\n"
        if BEGIN in old and END in old:
            new = old[: old.index(BEGIN)] + text + old[old.index(END) + len(END):]
        else:
            new = old.rstrip("\n") + "\n\n## SciPy peer\n\n" + SECTION_INTRO + "\n\n" + text + "\n"
        open(doc + ".tmp", "w").write(new)
        os.replace(doc + ".tmp", doc)


SECTION_INTRO = """`bench/scipy_peer.py` writes the closed-loop right-hand side a second time, in NumPy, from the
coefficient file `lvsim data` writes and the case TOML (tomllib), and integrates the flight with
SciPy's `solve_ivp`. The table below is written by `scripts/bench-scipy.sh` (on demand, not in CI);
what the peer implements, how it handles the gimbal stop and what it reads from lvsim are
described after the table."""


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("build")
    p.add_argument("--case", default=os.path.join(HERE, "..", "configs", "saturn_v_as506_case.toml"))
    p.add_argument("--out", default="/tmp/lvsim-scipy-bench")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--cap", type=float, default=300.0, help="seconds per SciPy process before it is stopped")
    p.add_argument("--methods", nargs="*", default=["DOP853", "LSODA", "RK45", "BDF"],
                   help="SciPy methods (none: lvsim only)")
    p.add_argument("--lvsim", nargs="*", default=LVSIM_DEFAULT, choices=sorted(LVSIM_CANDIDATES),
                   help="lvsim settings (LVSIM_CANDIDATES)")
    p.add_argument("--lvsim-repeats", type=int, default=5, help="processes timed per lvsim setting")
    p.add_argument("--ladder-from", type=float, default=1e-5, help="first rung of every search")
    p.add_argument("--start", nargs="*", default=[], metavar="NAME=RTOL",
                   help="first rung of one method's search (a SciPy method or an lvsim setting)")
    p.add_argument("--from-known", action="store_true",
                   help="start each search at the rung found before on the reference case (KNOWN_RUNGS)")
    p.add_argument("--doc", default=os.path.join(HERE, "..", "docs", "performance.md"), help="'' : print only")
    a = p.parse_args()
    try:
        a.start = {k: float(v) for k, v in (x.split("=", 1) for x in a.start)}
    except ValueError:
        p.error("--start takes NAME=RTOL")
    unknown = set(a.start) - set(a.methods) - set(a.lvsim)
    if unknown:
        p.error(f"--start names {', '.join(sorted(unknown))}: not among --methods or --lvsim")
    a.case = os.path.abspath(a.case)
    b = Bench(a)
    b.setup()
    b.reference()
    b.run_all()
    text = b.table()
    print(text)
    if a.doc:
        b.write_doc(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
