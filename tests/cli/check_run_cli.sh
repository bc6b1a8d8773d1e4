#!/usr/bin/env bash
# lvsim run end to end on the small test case: both integrator paths write run files that h5py and
# xarray (both engines) open; a rerun is bitwise identical; the summed statistics equal the per-segment ones; lvsim compare agrees
# within the CVODE tolerance; a forced solver failure exits 3 and keeps a file marked "failed".
set -u
lvsim=$1; src=$2
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$lvsim" run "$src/tests/data/case_small.toml" -o "$tmp/cvode.h5" || fail "cvode run"
"$lvsim" run "$src/tests/data/case_small.toml" -o "$tmp/rkg.h5" --solver rkg --dt 0.001 || fail "rkg run"
for f in cvode rkg; do
  $py "$src/tests/support/h5_open_check.py" "$tmp/$f.h5" --require trajectory:time --require events:event \
    --require solver:segment > "$tmp/$f.log" 2>&1 || { cat "$tmp/$f.log"; fail "$f.h5 does not open cleanly"; }
done

$py - "$tmp/cvode.h5" <<'PY' || fail "statistics"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
s = f["solver"]
for key in ["steps", "rhs_evals", "rhs_evals_ls", "jac_evals", "lin_setups", "err_test_fails", "root_evals"]:
    total, per_segment = float(s.attrs[key]), float(np.nansum(s[key][:]))
    assert total == per_segment, (key, total, per_segment)
assert s.attrs["n_segments"] == len(s["segment"][:]) > 1, "expected several ReInit segments"
status = f.attrs["status"]
assert (status.decode() if isinstance(status, bytes) else status) == "ok"
print("statistics: summed over", len(s["segment"][:]), "segments, equal to the per-segment sums")
PY

# Reproducible: the same inputs give bitwise-identical numbers.
"$lvsim" run "$src/tests/data/case_small.toml" -o "$tmp/cvode2.h5" > /dev/null || fail "second cvode run"
$py - "$tmp/cvode.h5" "$tmp/cvode2.h5" <<'PY' || fail "runs are not bitwise identical"
import sys, h5py, numpy as np
a, b = (h5py.File(f, "r") for f in sys.argv[1:3])
for g in ["trajectory", "events", "steps"]:
    for k in a[g]:
        assert a[g][k][()].tobytes() == b[g][k][()].tobytes(), (g, k)
print("reproducible: /trajectory, /events, /steps bitwise identical")
PY

# The case's CVODE rtol is 1e-6: the paths agree to well within 1e-3 of each state's peak.
"$lvsim" compare "$tmp/rkg.h5" "$tmp/cvode.h5" --vars beta,phi,Y,eta_1,Ys_1 --tol 1e-3 > "$tmp/cmp.txt" \
  || { cat "$tmp/cmp.txt"; fail "compare"; }

# ARKODE (an explicit and an implicit table, the mass-matrix form) writes the same run file, named
# by its table, and agrees with CVODE as the RKG path does.
for table in ARKODE_DORMAND_PRINCE_7_4_5 ARKODE_KVAERNO_7_4_5; do
  "$lvsim" run "$src/tests/data/case_small.toml" -o "$tmp/arkode.h5" --solver arkode --table $table > /dev/null \
    || fail "arkode $table run"
  $py - "$tmp/arkode.h5" "arkode:$table" <<'PY' || fail "arkode $table run file"
import sys, h5py
f = h5py.File(sys.argv[1], "r")
txt = lambda v: v.decode() if isinstance(v, bytes) else str(v)
assert txt(f.attrs["integrator"]) == sys.argv[2] == txt(f["config"].attrs["solver.integrator"]), txt(f.attrs["integrator"])
assert txt(f.attrs["status"]) == "ok" and f["solver"].attrs["mass_solves"] > 0
PY
  "$lvsim" compare "$tmp/arkode.h5" "$tmp/cvode.h5" --vars beta,phi,Y,eta_1,Ys_1 --tol 1e-3 > "$tmp/cmp.txt" \
    || { cat "$tmp/cmp.txt"; fail "compare arkode $table"; }
done

# An override the integrator does not read, a NaN, an unknown table or integrator: one line naming
# the option, exit 2, no file.
bad_override() {  # EXPECTED-FRAGMENT ARGS...
  local expect=$1; shift
  rm -f "$tmp/bad.h5"
  "$lvsim" run "$src/tests/data/case_small.toml" -o "$tmp/bad.h5" "$@" 2> "$tmp/err"; rc=$?
  [ $rc -eq 2 ] && [ "$(wc -l < "$tmp/err")" -eq 1 ] && grep -qF -- "$expect" "$tmp/err" && [ ! -e "$tmp/bad.h5" ] \
    || fail "lvsim run $*: rc $rc: $(cat "$tmp/err")"
}
bad_override "--dt: applies to RKG only" --dt 0.001
bad_override "--rtol: applies to CVODE and ARKODE only" --solver rkg --dt 0.001 --rtol 1e-6
bad_override "--rtol: must be finite and > 0, got nan" --rtol nan
bad_override "--dt: must be finite and > 0, got nan" --solver rkg --dt nan
bad_override "--table: applies to ARKODE only" --table ARKODE_VERNER_8_5_6
bad_override "--table: unknown ARKODE table 'ARKODE_DOPRI'" --solver arkode --table ARKODE_DOPRI
bad_override "--method: applies to CVODE only" --solver arkode --method adams
bad_override "--solver: unknown integrator 'lsoda'" --solver lsoda
bad_override "--breakpoints: applies to CVODE and ARKODE only" --solver rkg --dt 0.001 --breakpoints stop
bad_override "--method: applies to CVODE only" --solver rkg --dt 0.001 --method bdf
bad_override "--rtol: must be finite and > 0, got -1e-6" --rtol -1e-6
bad_override "--dt: must be finite and > 0, got inf" --solver rkg --dt inf
bad_override "--rtol: must be finite and > 0, got 0" --solver arkode --rtol 0
# --method must leave the case's own BDF-only settings valid (not drop them).
sed -e "s|^vehicle = .*|vehicle = \"$(cd "$src" && pwd)/tests/data/vehicle_small.toml\"|" -e 's|^kind = "cvode"|&\nstald = true|' \
  "$src/tests/data/case_small.toml" > "$tmp/stald.toml"
rm -f "$tmp/bad.h5"
"$lvsim" run "$tmp/stald.toml" -o "$tmp/bad.h5" --method adams 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && [ "$(wc -l < "$tmp/err")" -eq 1 ] && grep -qF -- "--method: adams, but the case sets solver.stald = true" "$tmp/err" \
  && [ ! -e "$tmp/bad.h5" ] || fail "--method adams on a STALD case: rc $rc: $(cat "$tmp/err")"

"$lvsim" run "$src/tests/data/case_fail.toml" -o "$tmp/fail.h5" -q 2> "$tmp/err"; rc=$?  # -q: no placeholder warning
[ $rc -eq 3 ] || fail "forced failure exit code $rc (expected 3)"
[ "$(wc -l < "$tmp/err")" -eq 1 ] || fail "failure message is not one line: $(cat "$tmp/err")"
grep -q "case_fail.toml" "$tmp/err" || fail "failure message does not name the case: $(cat "$tmp/err")"
$py - "$tmp/fail.h5" <<'PY' || fail "failed-run file"
import sys, h5py
f = h5py.File(sys.argv[1], "r")
txt = lambda v: v.decode() if isinstance(v, bytes) else str(v)
assert txt(f.attrs["status"]) == "failed"
assert txt(f.attrs["failure_flag"]) == "CV_TOO_MUCH_WORK", txt(f.attrs["failure_flag"])
assert len(f["trajectory/time"][:]) >= 1 and txt(f.attrs["failure_worst"]).strip()
print("failed run kept:", len(f["trajectory/time"][:]), "samples;", txt(f.attrs["status_message"]))
PY
for sub in data run; do  # a missing input file: one line naming it, exit 2
  "$lvsim" $sub "$tmp/missing.toml" -o "$tmp/x.h5" 2> "$tmp/err"; rc=$?
  [ $rc -eq 2 ] && [ "$(wc -l < "$tmp/err")" -eq 1 ] && grep -q "missing.toml: cannot open file" "$tmp/err" \
    || fail "lvsim $sub with a missing file: rc $rc: $(cat "$tmp/err")"
done
ls "$tmp" | grep -q tmp && fail "temporary file left behind"
echo "ok"
