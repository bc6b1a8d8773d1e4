#!/bin/bash
# lvsim study, end to end on the reduced accuracy grid (configs/studies/accuracy_small.toml: the
# synthetic test vehicle, 10 s): -j 1 and -j 2 give bitwise-identical study files (timings and the
# provenance of the invocation excluded); a study killed halfway and restarted finishes with the same
# file; the study file opens in xarray with its named dimensions; bad input is one line naming the
# key, exit 2, and leaves nothing behind.
# Usage: bash check_study.sh LVSIM_BINARY SOURCE_DIR
set -u
LVSIM=$1
SRC=$2
STUDY=$SRC/configs/studies/accuracy_small.toml
. "$SRC/tests/support/study_check.sh"

# 1. -j 1 and -j 2
"$LVSIM" study accuracy "$STUDY" -o "$W/j1" -j 1 --no-report 2> "$W/j1.err" || { cat "$W/j1.err"; fail "-j 1 study"; }
grep -q "reference a = cvode-adams" "$W/j1.err" || fail "reference agreement not printed"
grep -q "14/14 runs, elapsed" "$W/j1.err" || fail "no progress line"
"$LVSIM" study accuracy "$STUDY" -o "$W/j2" -j 2 --no-report 2> /dev/null || fail "-j 2 study"
same "$W/j1/study.h5" "$W/j2/study.h5"

# 2. Kill halfway (once some runs are stored), restart, same file.
"$LVSIM" study accuracy "$STUDY" -o "$W/k" -j 1 --no-report 2> /dev/null &
pid=$!
for _ in $(seq 1 600); do
  n=$(ls "$W/k/runs" 2>/dev/null | grep -c '\.h5$')
  [ "$n" -ge 3 ] && break
  sleep 0.05
done
kill -9 $pid 2>/dev/null
wait $pid 2>/dev/null
[ -e "$W/k/study.h5" ] && fail "the study finished before it was killed (the kill test proves nothing)"
done_before=$(ls "$W/k/runs" | grep -c '\.h5$')
[ "$done_before" -lt 14 ] || fail "all runs were stored before the kill"
"$LVSIM" study accuracy "$STUDY" -o "$W/k" -j 2 --no-report 2> "$W/k.err" || { cat "$W/k.err"; fail "restart"; }
grep -q "$((14 - done_before))/$((14 - done_before)) runs" "$W/k.err" || { cat "$W/k.err"; fail "the restart did not skip the $done_before stored runs"; }
same "$W/j1/study.h5" "$W/k/study.h5"

# 3. xarray: named dimensions.
$PY - "$W/j1/study.h5" <<'PYEOF' || fail "xarray"
import sys, xarray as xr
c = xr.open_dataset(sys.argv[1], group="cvode", engine="h5netcdf")
assert c.max_rel_peak_bending.dims == ("config", "rtol"), c.max_rel_peak_bending.dims
assert list(c.rtol.values) == [1e-4, 1e-6, 1e-8], c.rtol.values
r = xr.open_dataset(sys.argv[1], group="rkg", engine="h5netcdf")
assert r.steps.dims == ("setting", "dt")
ref = xr.open_dataset(sys.argv[1], group="reference", engine="h5netcdf")
assert ref.agreement.dims == ("state",) and float(ref.agreement.max()) <= ref.attrs["resolve"] / 10
PYEOF
# The Python reader (python/lvsim, docs/python.md) opens the same groups on the same dimensions.
PYTHONPATH="$SRC/python" $PY - "$W/j1/study.h5" <<'PYEOF' || fail "lvsim.open_study"
import sys, lvsim
s = lvsim.open_study(sys.argv[1])
assert {"reference", "cvode", "rkg"} <= set(s), sorted(s)
assert s["cvode"].max_rel_peak_bending.dims == ("config", "rtol") and lvsim.kind(sys.argv[1]) == "study"
PYEOF

# 4. Bad input: one line naming the key, exit 2, nothing written.
sed "s#\"../../tests#\"$SRC/tests#" "$STUDY" > "$W/base.toml"
{ cat "$W/base.toml"; echo "colour = 1"; } > "$W/unknown.toml"
awk '/^\[rkg\]/{exit} {print}' "$W/base.toml" | sed 's/^rtol = .*/rtol = []/' > "$W/empty.toml"
sed 's/^resolve = .*/resolve = 1e-12/' "$W/base.toml" > "$W/refused.toml"
bad accuracy unknown "colour"
bad accuracy empty "grid\[1\].rtol: empty list"
bad accuracy refused "reference.resolve: the two reference solutions differ by" multiline
touch "$W/afile"
"$LVSIM" study accuracy "$W/base.toml" -o "$W/afile" --no-report > /dev/null 2> "$W/file.err"
[ $? -eq 2 ] || fail "DIR a file: exit code"
grep -q -- "afile: -o: exists and is not a directory" "$W/file.err" || { cat "$W/file.err"; fail "DIR a file: message"; }
[ -s "$W/afile" ] && fail "DIR a file: the file was written"
"$LVSIM" study stiff "$W/base.toml" -o "$W/ev" --no-report > /dev/null 2> "$W/kind.err"
[ $? -eq 2 ] || fail "unknown KIND: exit code"
grep -q "KIND: 'stiff' is not a study kind" "$W/kind.err" || { cat "$W/kind.err"; fail "unknown KIND: message"; }
[ -e "$W/ev" ] && fail "unknown KIND: DIR written"
echo "check_study: ok"
