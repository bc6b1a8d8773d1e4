#!/usr/bin/python3
"""Where the instructions of an instrumented integration go (scripts/bench.sh --callgrind).

Reads a callgrind.out file of bench_flight run under `valgrind --tool=callgrind --instr-atstart=no`
(only simulate() is instrumented) and splits its instruction count (Ir, inclusive, via
the file's call records) into:
  model (RHS)       the integrator's right-hand-side callbacks (cvRhs, arkFe/arkFi, RKG's rhs)
  model (Jacobian)  the analytic Jacobian callbacks (cvJacDense, cvJacSparse)
  model (witness)   the root-function callbacks (cvRoots, arkRoots)
  solver            the SUNDIALS step (CVode / ARKStepEvolve) minus the callbacks above it made
  recording         the run recorder's samples (rhs and outputs at each sample, the vectors kept)
  lvsim loop        the rest: the hybrid driver, grid interpolation, segment restarts, statistics
and prints the solver's own work over the RHS + Jacobian work it calls.
"""
import re
import sys

PARTS = {
    "rhs": [r"^cvRhs$", r"^arkFe$", r"^arkFi$", r"RkgRun::rhs\("],
    "jacobian": [r"^cvJacDense$", r"^cvJacSparse$"],
    "witness": [r"^cvRoots$", r"^arkRoots$"],
    "step": [r"^CVode$", r"^ARKStepEvolve$"],
    "recording": [r"RunRecorder::sample\("],
}


def inclusive(path):
    """The total and each function's inclusive count, read from the file's call records.

    A function's inclusive count is the sum of the inclusive costs of its calls (the `calls=`
    lines and the cost line after each), over every call site but its own (direct recursion).
    Read from the file itself rather than from callgrind_annotate, whose per-file rows split a
    function with inlined code into several rows, differently by the working directory.
    """
    names, total = {}, None
    cost = {}
    fn = cfn = None
    pending = False

    def name(field):  # "(id) name" defines a compressed name, "(id)" refers to it
        m = re.match(r"\((\d+)\)(?: (.*))?$", field)
        if not m:
            return field
        if m.group(2):
            names[m.group(1)] = m.group(2)
        return names[m.group(1)]

    with open(path) as f:
        for line in f:
            if pending:  # the cost line of a call: position, inclusive cost
                pending = False
                parts = line.split()
                if fn != cfn and len(parts) >= 2:
                    cost[cfn] = cost.get(cfn, 0) + int(parts[1])
            elif line.startswith("fn="):
                fn = name(line[3:].strip())
            elif line.startswith("cfn="):
                cfn = name(line[4:].strip())
            elif line.startswith("calls="):
                pending = True
            elif line.startswith("totals:"):
                total = int(line.split()[1])
    return total, [(ir, n) for n, ir in cost.items()]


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
