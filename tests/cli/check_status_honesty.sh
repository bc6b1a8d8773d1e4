#!/usr/bin/env bash
# Status honesty (issue 13): the yaw-plane measured-wind case in RKG `tables` mode diverges and must
# end `failed` with the flag "diverged", the time and the worst components, exit 3; the same case
# on RKG `exact` and on CVODE stays bounded (exit 0), so the check does not reject a good run.
# `lvsim compare` refuses the failed run (exit 2) unless --allow-failed. A singular slosh-station
# matrix A_se (coincident slosh stations) does not stop a CVODE run, which never uses the cascade,
# and is an error on RKG; /config records the acceleration method of an overridden solver.
set -u
lvsim=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
case=$src/tests/data/case_yaw_tables_diverges.toml
fail=0
expect_rc() { [ "$2" -eq "$1" ] || { echo "FAIL: $3: exit $2, expected $1"; fail=1; }; }

"$lvsim" run "$case" -o "$tmp/tables.h5" -q 2> "$tmp/err"; rc=$?
expect_rc 3 $rc "tables run"
[ "$(wc -l < "$tmp/err")" -eq 1 ] || { echo "FAIL: tables run: not one line: $(cat "$tmp/err")"; fail=1; }
grep -q "state diverged at t = " "$tmp/err" || { echo "FAIL: no divergence message: $(cat "$tmp/err")"; fail=1; }
/usr/bin/python3 - "$tmp/tables.h5" <<'PY' || fail=1
import sys, h5py
f = h5py.File(sys.argv[1], "r")
a = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
ok = a.get("status") == "failed" and a.get("failure_flag") == "diverged" and 15.0 < float(a.get("failure_time", 0)) < 16.0
print("tables:", a.get("status"), a.get("failure_flag"), a.get("failure_time"), a.get("status_message"))
sys.exit(0 if ok else 1)
PY
sed 's/coefficients = "tables"/coefficients = "exact"/' "$case" > "$tmp/exact.toml"
sed -i "s|\.\./\.\./configs|$src/configs|; s|^vehicle = \"|vehicle = \"$src/tests/data/|" "$tmp/exact.toml"
"$lvsim" run "$tmp/exact.toml" -o "$tmp/exact.h5" > /dev/null; expect_rc 0 $? "exact run"
"$lvsim" run "$tmp/exact.toml" -o "$tmp/cvode.h5" --solver cvode > /dev/null; expect_rc 0 $? "cvode run"
"$lvsim" compare "$tmp/tables.h5" "$tmp/exact.h5" > /dev/null 2> "$tmp/err"; expect_rc 2 $? "compare of a failed run"
grep -q "allow-failed" "$tmp/err" || { echo "FAIL: compare message: $(cat "$tmp/err")"; fail=1; }
"$lvsim" compare "$tmp/tables.h5" "$tmp/exact.h5" --allow-failed > /dev/null; expect_rc 0 $? "compare --allow-failed"

# Singular A_se: CVODE runs (a one-line warning), RKG refuses (exit 2).
sed "s|^vehicle = .*|vehicle = \"$src/tests/bad_vehicles/coincident_slosh_stations.toml\"|" "$src/tests/data/case_small.toml" > "$tmp/singular.toml"
"$lvsim" run "$tmp/singular.toml" -o "$tmp/singular.h5" > /dev/null 2> "$tmp/err"; expect_rc 0 $? "cvode run, singular A_se"
grep -q "warning: .*A_se is singular.*CVODE runs the LU path" "$tmp/err" || { echo "FAIL: no warning: $(cat "$tmp/err")"; fail=1; }
"$lvsim" run "$tmp/singular.toml" -o "$tmp/singular_rkg.h5" --solver rkg --dt 0.001 > /dev/null 2> "$tmp/err"
expect_rc 2 $? "rkg run, singular A_se"
grep -q "the RKG path needs the cascade" "$tmp/err" || { echo "FAIL: rkg message: $(cat "$tmp/err")"; fail=1; }

# --solver rkg on a CVODE case: /config records the cascade, not "lu".
"$lvsim" run "$src/tests/data/case_small.toml" -o "$tmp/override.h5" --solver rkg --dt 0.001 > /dev/null; expect_rc 0 $? "override run"
/usr/bin/python3 - "$tmp/override.h5" <<'PY' || fail=1
import sys, h5py
v = h5py.File(sys.argv[1], "r")["config"].attrs["solver.accel"]
v = v.decode() if isinstance(v, bytes) else v
print("--solver rkg: /config solver.accel =", v)
sys.exit(0 if v == "cascade-exact" else 1)
PY
[ $fail -eq 0 ] && echo "ok: tables run failed (exit 3, diverged); exact and cvode ok; compare refuses it; singular A_se; accel"
exit $fail
