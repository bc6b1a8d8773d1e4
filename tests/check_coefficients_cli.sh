#!/usr/bin/env bash
# The coefficient file as simulation input (lvsim data -> lvsim run --coefficients): the Data Program
# output is bitwise the same for 1 and 2 threads; a run from the file equals the run that computes its
# coefficients in memory, bitwise, and records the file and its content hash; a half-flight run in
# memory (only the nodes covering [t0, t_final]) equals the half-flight run from the whole file; a
# file of another vehicle, a truncated or foreign HDF5 file and another schema version are one-line
# errors with exit 2 and no output file.
set -u
lvsim=$1; src=$(cd "$2" && pwd)
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
case=$src/tests/data/case_small.toml

"$lvsim" data "$src/tests/data/vehicle_small.toml" -o "$tmp/c1.h5" -j 1 > /dev/null || fail "data -j 1"
"$lvsim" data "$src/tests/data/vehicle_small.toml" -o "$tmp/c2.h5" -j 2 > /dev/null || fail "data -j 2"
# Byte for byte: every dataset and attribute as h5dump prints them (17 digits), except the creation
# time and the command line (which names the thread count and the output file).
dump() { h5dump -m %.17g "$1" | sed -e '/ATTRIBUTE "created"/,/^   }/d' -e '/ATTRIBUTE "command_line"/,/^   }/d' -e 1d; }
diff <(dump "$tmp/c1.h5") <(dump "$tmp/c2.h5") > "$tmp/diff.txt" || { head "$tmp/diff.txt"; fail "-j 1 and -j 2 differ"; }
[ "$(dump "$tmp/c1.h5" | wc -l)" -gt 1000 ] || fail "h5dump printed too little"
echo "data: -j 1 and -j 2 identical"

"$lvsim" run "$case" -o "$tmp/mem.h5" > /dev/null || fail "run in memory"
"$lvsim" run "$case" --coefficients "$tmp/c1.h5" -o "$tmp/file.h5" > /dev/null || fail "run from file"
$py - "$tmp/mem.h5" "$tmp/file.h5" "$tmp/c1.h5" <<'PY' || fail "run from the coefficient file differs"
import sys, h5py
a, b, c = (h5py.File(f, "r") for f in sys.argv[1:4])
for g in ["trajectory", "events", "steps"]:
    for k in a[g]:
        assert a[g][k][()].tobytes() == b[g][k][()].tobytes(), (g, k)
h = lambda f, k: f.attrs[k].decode() if isinstance(f.attrs[k], bytes) else f.attrs[k]
assert h(b, "coefficient_file") == sys.argv[3], h(b, "coefficient_file")
assert h(b, "coefficient_content_hash") == h(c, "content_hash") == h(a, "coefficient_content_hash")
assert h(a, "coefficient_file") == ""
assert h(c, "content_hash").startswith("sha256:") and len(h(c, "content_hash")) == 71
print("run: from the file = in memory, bitwise; file and hash recorded")
PY

# Half flight: in memory the Data Program covers only [t0, t_final]; the tables are the same there.
sed -e 's|^vehicle = "|vehicle = "'"$src"'/tests/data/|' "$case" > "$tmp/half.toml"
grep -q '^t_final' "$tmp/half.toml" && sed -i 's|^t_final.*|t_final = 5.0|' "$tmp/half.toml" || sed -i '1i t_final = 5.0' "$tmp/half.toml"
"$lvsim" run "$tmp/half.toml" -o "$tmp/half_mem.h5" > /dev/null || fail "half run in memory"
"$lvsim" run "$tmp/half.toml" --coefficients "$tmp/c1.h5" -o "$tmp/half_file.h5" > /dev/null || fail "half run from file"
$py - "$tmp/half_mem.h5" "$tmp/half_file.h5" <<'PY' || fail "half-flight runs differ"
import sys, h5py
a, b = (h5py.File(f, "r") for f in sys.argv[1:3])
assert a["trajectory/time"][-1] == 5.0, a["trajectory/time"][-1]
for g in ["trajectory", "events", "steps"]:
    for k in a[g]:
        assert a[g][k][()].tobytes() == b[g][k][()].tobytes(), (g, k)
print("half flight: window in memory = whole file, bitwise")
PY

# Bad coefficient files: one line, exit 2, no output file.
expect_bad() {  # file, message fragment
  rm -f "$tmp/bad.h5"
  "$lvsim" run "$case" --coefficients "$1" -o "$tmp/bad.h5" > "$tmp/out.txt" 2> "$tmp/err.txt"
  rc=$?
  [ $rc -eq 2 ] || { cat "$tmp/err.txt"; fail "$1: exit $rc, expected 2"; }
  [ "$(wc -l < "$tmp/err.txt")" -eq 1 ] || { cat "$tmp/err.txt"; fail "$1: not one line"; }
  grep -q -- "$2" "$tmp/err.txt" || { cat "$tmp/err.txt"; fail "$1: message lacks '$2'"; }
  [ ! -e "$tmp/bad.h5" ] || fail "$1: an output file was written"
  ls "$tmp" | grep -q 'bad.h5.tmp' && fail "$1: a temporary file was left"
  echo "bad input ok: $(cat "$tmp/err.txt")"
}
"$lvsim" data "$src/configs/saturn_v_as506.toml" -o "$tmp/other.h5" > /dev/null || fail "data of the reference vehicle"
expect_bad "$tmp/other.h5" "vehicle_small.toml"
grep -q "other.h5" "$tmp/err.txt" || fail "the mismatch does not name the coefficient file"
head -c 20000 "$tmp/c1.h5" > "$tmp/trunc.h5"
expect_bad "$tmp/trunc.h5" "trunc.h5"
expect_bad "$tmp/mem.h5" "not a coefficient file"
cp "$tmp/c1.h5" "$tmp/v2.h5"
$py -c "import h5py, numpy as np; f = h5py.File('$tmp/v2.h5', 'r+'); f.attrs['coefficient_schema_version'] = np.int64(2)"
expect_bad "$tmp/v2.h5" "schema version 2"
printf 'not hdf5\n' > "$tmp/text.h5"
expect_bad "$tmp/text.h5" "text.h5"
expect_bad "$tmp/missing.h5" "missing.h5"
echo "PASS"
