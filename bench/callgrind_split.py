#!/usr/bin/python3
"""Where the instructions of an instrumented integration go (scripts/bench.sh --callgrind).

Reads a callgrind.out file of bench_flight run under `valgrind --tool=callgrind --instr-atstart=no`
(only simulate() is instrumented) and splits its instruction count (Ir, inclusive, via
callgrind_annotate) into:
  model (RHS)       the integrator's right-hand-side callbacks (cvRhs, arkFe/arkFi, RKG's rhs)
  model (Jacobian)  the analytic Jacobian callbacks (cvJacDense, cvJacSparse)
  model (witness)   the root-function callbacks (cvRoots, arkRoots)
  solver            the SUNDIALS step (CVode / ARKStepEvolve) minus the callbacks above it made
  recording         the run recorder's samples (rhs and outputs at each sample, the vectors kept)
  lvsim loop        the rest: the hybrid driver, grid interpolation, segment restarts, statistics
and prints the solver's own work over the RHS + Jacobian work it calls.
"""
import re
import subprocess
import sys

PARTS = {
    "rhs": [r":cvRhs \[", r":arkFe \[", r":arkFi \[", r"RkgRun::rhs\("],
    "jacobian": [r":cvJacDense \[", r":cvJacSparse \["],
    "witness": [r":cvRoots \[", r":arkRoots \["],
    "step": [r":CVode \[", r":ARKStepEvolve \["],
    "recording": [r"RunRecorder::sample\("],
}


def inclusive(path):
    out = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", path],
                         check=True, capture_output=True, text=True).stdout
    total, rows = None, []
    for line in out.splitlines():
        m = re.match(r"\s*([\d,]+)\s+\(?[\d.%\s)]*\s*(.*)$", line)
        if not m:
            continue
        ir = int(m.group(1).replace(",", ""))
        name = m.group(2)
        if "PROGRAM TOTALS" in line:
            total = ir
        else:
            rows.append((ir, name))
    return total, rows


def main():
    total, rows = inclusive(sys.argv[1])
    part = {}
    for key, pats in PARTS.items():
        # The outermost frame of a recursive callback is counted once: take the largest match.
        part[key] = sum(max([ir for ir, n in rows if re.search(p, n)] or [0]) for p in pats)
    model = part["rhs"] + part["jacobian"] + part["witness"]
    solver = part["step"] - model
    loop = total - part["step"] - part["recording"]
    share = lambda v: f"{v / 1e6:10.1f} M  {100 * v / total:5.1f} %"
    print(f"instructions in simulate(): {total / 1e6:.1f} M")
    print(f"  model (RHS)        {share(part['rhs'])}")
    print(f"  model (Jacobian)   {share(part['jacobian'])}")
    print(f"  model (witness)    {share(part['witness'])}")
    print(f"  solver (SUNDIALS)  {share(solver)}")
    print(f"  recording          {share(part['recording'])}")
    print(f"  lvsim loop         {share(loop)}")
    if part["rhs"] + part["jacobian"] > 0 and part["step"] > 0:
        print(f"solver / (RHS + Jacobian) = {solver / (part['rhs'] + part['jacobian']):.2f}")


if __name__ == "__main__":
    main()
