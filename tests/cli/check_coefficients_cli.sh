#!/usr/bin/env bash
# The coefficient file as simulation input (lvsim data -> lvsim run --coefficients / case key
# coefficient_file): the Data Program output is byte for byte the same for 1 and 2 threads; a run
# from the file equals the run that computes its coefficients in memory, bitwise, and records the
# file and its content hash; a half-flight run in memory (only the nodes covering [t0, t_final])
# equals the half-flight run from the whole file; a file of other inputs (an edited vehicle,
# another variant), a truncated or foreign HDF5 file, a run file, another schema version, a text
# file and a missing file are one-line errors with exit 2 and no output file.
set -u
lvsim=$1; src=$(cd "$2" && pwd)
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
vehicle=$src/tests/data/vehicle_small.toml
# The case with absolute paths, so that copies of it can live in $tmp.
sed -e 's|^vehicle = "|vehicle = "'"$src"'/tests/data/|' "$src/tests/data/case_small.toml" > "$tmp/case.toml"
case=$tmp/case.toml

"$lvsim" data "$vehicle" -o "$tmp/c1.h5" -j 1 > /dev/null || fail "data -j 1"
"$lvsim" data "$vehicle" -o "$tmp/c2.h5" -j 2 > /dev/null || fail "data -j 2"
# Byte for byte: every dataset and attribute as h5dump prints them (17 digits), except the creation
# time and the command line (which names the thread count and the output file).
dump() { h5dump -m %.17g "$1" | sed -e '/ATTRIBUTE "created"/,/^   }/d' -e '/ATTRIBUTE "command_line"/,/^   }/d' -e 1d; }
diff <(dump "$tmp/c1.h5") <(dump "$tmp/c2.h5") > "$tmp/diff.txt" || { head "$tmp/diff.txt"; fail "-j 1 and -j 2 differ"; }
[ "$(dump "$tmp/c1.h5" | wc -l)" -gt 1000 ] || fail "h5dump printed too little"
dump "$tmp/c1.h5" | grep -q 'ATTRIBUTE "content_hash"' || fail "no content_hash in the dump"
echo "data: -j 1 and -j 2 identical"

# The same coefficients as the previous Data Program (dense double eigensolver). That reference's
# own modes err by 4.4e-11 (vectors) and 3.0e-11 (eigenvalues) on this vehicle against a
# long-double dense decomposition (the Lanczos modes by 3e-14, tests/io/test_beam_modes.cpp), so
# its coefficients, products of up to four mode values, err by up to ~2e-10 of their peak: bound
# 5e-10 (measured 1.2e-10). The cascade eliminations amplify that by up to cond(A_se) <= 108 on
# this vehicle: bound 2e-8 (measured 6e-10). Closer agreement would be agreement with its error.
$py "$src/tests/support/same_coefficients.py" "$tmp/c1.h5" "$src/tests/data/reference/coeffs_dense_small.h5" 5e-10 2e-8 \
  || fail "coefficients differ from the previous Data Program's beyond its own error"

"$lvsim" run "$case" -o "$tmp/mem.h5" > /dev/null || fail "run in memory"
"$lvsim" run "$case" --coefficients "$tmp/c1.h5" -o "$tmp/file.h5" > /dev/null || fail "run from --coefficients"
{ echo "coefficient_file = \"$tmp/c1.h5\""; cat "$case"; } > "$tmp/case_key.toml"
"$lvsim" run "$tmp/case_key.toml" -o "$tmp/key.h5" > /dev/null || fail "run from the case key"
$py - "$tmp/mem.h5" "$tmp/file.h5" "$tmp/key.h5" "$tmp/c1.h5" <<'PY' || fail "a run from the coefficient file differs"
import sys, h5py
a, b, k, c = (h5py.File(f, "r") for f in sys.argv[1:5])
s = lambda f, key: f.attrs[key].decode() if isinstance(f.attrs[key], bytes) else str(f.attrs[key])
for g in ["trajectory", "events", "steps"]:
    for name in a[g]:
        for other in (b, k):
            assert a[g][name][()].tobytes() == other[g][name][()].tobytes(), (g, name)
for f in (b, k):
    assert s(f, "coefficient_file") == sys.argv[4], s(f, "coefficient_file")
    assert s(f, "coefficient_content_hash") == s(c, "content_hash"), s(f, "coefficient_content_hash")
assert s(a, "coefficient_file") == "" and s(a, "coefficient_content_hash") == ""
assert s(k["config"], "coefficient_file") == sys.argv[4]
assert s(a["config"], "coefficient_file") == ""
assert s(c, "content_hash").startswith("sha256:") and len(s(c, "content_hash")) == 71
assert int(c.attrs["coefficient_schema_version"]) == 1
print("run: from the file (option and case key) = in memory, bitwise; file and hash recorded")
PY

# Half flight: in memory the Data Program covers only [t0, t_final]; the tables are the same there.
sed -i 's|^t_final.*|t_final = 5.0|' "$tmp/case.toml"
"$lvsim" run "$case" -o "$tmp/half_mem.h5" > /dev/null || fail "half run in memory"
"$lvsim" run "$case" --coefficients "$tmp/c1.h5" -o "$tmp/half_file.h5" > /dev/null || fail "half run from file"
$py - "$tmp/half_mem.h5" "$tmp/half_file.h5" <<'PY' || fail "half-flight runs differ"
import sys, h5py
a, b = (h5py.File(f, "r") for f in sys.argv[1:3])
assert a["trajectory/time"][-1] == 5.0, a["trajectory/time"][-1]
for g in ["trajectory", "events", "steps"]:
    for k in a[g]:
        assert a[g][k][()].tobytes() == b[g][k][()].tobytes(), (g, k)
print("half flight: window in memory = whole file, bitwise")
PY

# Bad coefficient files: one line naming the file, exit 2, no output file.
expect_bad() {  # file, message fragments...
  local file=$1; shift
  rm -f "$tmp/bad.h5"
  "$lvsim" run "$case" --coefficients "$file" -o "$tmp/bad.h5" > "$tmp/out.txt" 2> "$tmp/err.txt"
  local rc=$?
  [ $rc -eq 2 ] || { cat "$tmp/err.txt"; fail "$file: exit $rc, expected 2"; }
  [ "$(wc -l < "$tmp/err.txt")" -eq 1 ] || { cat "$tmp/err.txt"; fail "$file: not one line"; }
  grep -qF -- "$file" "$tmp/err.txt" || { cat "$tmp/err.txt"; fail "$file: the message does not name the file"; }
  for f in "$@"; do grep -qF -- "$f" "$tmp/err.txt" || { cat "$tmp/err.txt"; fail "$file: message lacks '$f'"; }; done
  ls "$tmp" | grep -q 'bad.h5' && fail "$file: an output file was left"
  echo "bad input ok: $(cat "$tmp/err.txt")"
}
# Another vehicle: the small one with one byte more in its TOML (a copy next to its tables).
cp "$vehicle" "$tmp/vehicle_edit.toml" && echo "# edited" >> "$tmp/vehicle_edit.toml"
for f in $(sed -n 's/.*file = "\([^"]*\)".*/\1/p' "$vehicle" | sort -u); do
  mkdir -p "$tmp/$(dirname "$f")" && cp "$src/tests/data/$f" "$tmp/$f"
done
"$lvsim" data "$tmp/vehicle_edit.toml" -o "$tmp/other.h5" > /dev/null || fail "data of the edited vehicle"
expect_bad "$tmp/other.h5" "$vehicle" "content_hash" "rerun lvsim data"
"$lvsim" data "$vehicle" --variant 1967-literal -o "$tmp/literal.h5" > /dev/null || fail "data, 1967-literal"
expect_bad "$tmp/literal.h5" "$vehicle" "variant resolved"
head -c 20000 "$tmp/c1.h5" > "$tmp/trunc.h5"
expect_bad "$tmp/trunc.h5"
expect_bad "$tmp/mem.h5" "not a coefficient file"
cp "$tmp/c1.h5" "$tmp/v2.h5"
$py -c "import h5py, numpy as np; f = h5py.File('$tmp/v2.h5', 'r+'); f.attrs['coefficient_schema_version'] = np.int64(2)"
expect_bad "$tmp/v2.h5" "schema version 2"
cp "$tmp/c1.h5" "$tmp/nodata.h5"
$py -c "import h5py; f = h5py.File('$tmp/nodata.h5', 'r+'); del f['cascade_free/K100']"
expect_bad "$tmp/nodata.h5" "cascade_free/K100"
printf 'not hdf5\n' > "$tmp/text.h5"
expect_bad "$tmp/text.h5" "not an HDF5 file"
expect_bad "$tmp/missing.h5"
echo "PASS"
