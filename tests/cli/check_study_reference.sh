#!/bin/bash
# The published reference solutions (validation/reference/, README there) against fresh runs:
# CVODE Adams, rtol 1e-10, atol_i = 1e-10 * peak_i (the published peaks). The smooth full flight is
# shortened to 0.3 .. 20.3 s to keep the suite fast (the trajectory up to 20.3 s does not depend on
# the later span; the Data Program of the reference vehicle still costs a few seconds); the stop and
# nonlinear-aero cases (test vehicle, 10 s) run whole. The accuracy studies measure this setting at
# 1.7e-7 (flight), 6.1e-8 (stop), 8.2e-8 (aero) of peak over the whole span; the check asks for 1e-6
# at every published time, and for the stop and aero cases the same event sequence with times within
# 1e-6 s, so a wrong reference (or a changed model) fails it.
# Usage: bash check_study_reference.sh LVSIM_BINARY SOURCE_DIR
set -u
LVSIM=$1
SRC=$2
PY=/usr/bin/python3
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT

check() {  # check NAME CASE T_FINAL|-
  local name=$1 case=$2 tf=$3 ref=$SRC/validation/reference/$1.csv
  $PY - "$case" "$ref" "$tf" "$W/$name.toml" <<'PYEOF' || { echo "FAIL: $name: case"; exit 1; }
import os, re, sys
case, ref, tf, out = sys.argv[1:]
rows = {l.split(",")[0]: l.strip().split(",")[1:] for l in open(ref) if not l.startswith("#")}
text = open(case).read()
base = os.path.dirname(os.path.abspath(case))
# File keys relative to the case's directory become absolute (the copy lives elsewhere).
text = re.sub(r'^(vehicle|table|profile) = "([^"/][^"]*)"', lambda m: '%s = "%s/%s"' % (m[1], base, m[2]), text, flags=re.M)
if tf != "-":
    text = re.sub(r"^t_final = [0-9.]+", "t_final = " + tf, text, flags=re.M)
atol = ", ".join("%.17g" % (1e-10 * max(float(p), 1e-30)) for p in rows["peak"])
text = re.sub(r"\[solver\].*?(\n\[|\Z)", lambda m: '[solver]\nkind = "cvode"\nmethod = "adams"\nrtol = 1e-10\n'
              'atol = [%s]\njacobian = "analytic"\nbreakpoints = "reinit"\nmax_steps = 100000\n%s' % (atol, m[1]),
              text, flags=re.S)
text = re.sub(r"^dt_out = .*", "dt_out = 0.05", text, flags=re.M)
open(out, "w").write(text)
PYEOF
  "$LVSIM" run "$W/$name.toml" -o "$W/$name.h5" > /dev/null || { echo "FAIL: $name: the run"; exit 1; }
  $PY - "$ref" "$W/$name.h5" "$tf" <<'PYEOF' || exit 1
import os, sys, h5py
ref, run, tf = sys.argv[1:]
lines = [l.strip().split(",") for l in open(ref) if not l.startswith("#")]
names = lines[0][1:]
peak = [float(x) for x in next(l for l in lines if l[0] == "peak")[1:]]
times = [[float(x) for x in l] for l in lines[1:] if l[0] not in ("peak", "agreement", "scd")]
f = h5py.File(run, "r")
tr = f["trajectory"]
t, ev = tr["time"][()], tr["is_event_sample"][()]
t_end = float(tf) if tf != "-" else t[-1]
worst, where, checked = 0.0, None, 0
for row in times:
    if row[0] > t_end + 1e-9:
        continue
    i = [k for k in range(len(t)) if ev[k] == 0 and abs(t[k] - row[0]) < 1e-9]
    if not i:
        sys.exit("FAIL: %s: the run has no sample at t = %g" % (run, row[0]))
    checked += 1
    for n, v, p in zip(names, row[1:], peak):
        e = abs(tr[n][i[0]] - v) / p
        if e > worst:
            worst, where = e, (n, row[0])
if checked < 3:
    sys.exit("FAIL: only %d published times checked" % checked)
msg = "%s: %d times, worst |run - ref| / peak = %.3g (%s at t = %g)" % (os.path.basename(ref), checked, worst, *where)
evfile = ref[:-4] + "_events.csv"
if os.path.exists(evfile):
    pub = [l.strip().split(",") for l in open(evfile) if not l.startswith("#")][1:]
    e = f["events"]
    kinds = e["kind"].attrs["flag_meanings"].decode().split()
    mine = [(kinds[k], x) for k, x in zip(e["kind"][()], e["t"][()]) if kinds[k] != "breakpoint"]
    if [k for k, _ in mine] != [p[0] for p in pub]:
        sys.exit("FAIL: %s: event sequence differs from the published one" % run)
    dt = max(abs(x - float(p[1])) for (_, x), p in zip(mine, pub))
    msg += ", %d events, worst |dt| = %.3g s" % (len(pub), dt)
    if not dt <= 1e-6:
        sys.exit("FAIL: " + msg)
print(msg)
if not worst <= 1e-6:
    sys.exit("FAIL: above 1e-6")
PYEOF
}

check flight "$SRC/configs/saturn_v_as506_case.toml" 20.3
check stop "$SRC/configs/studies/stop_small.toml" -
check aero "$SRC/configs/studies/aero_small.toml" -
echo "check_study_reference: ok"
