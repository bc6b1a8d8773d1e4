#!/usr/bin/env bash
# usage: bash tests/cli/check_h5_python.sh LVSIM_BINARY SOURCE_DIR
# Writes the run-like sample of tests/io/test_h5file.cpp (H5Sample.WritesSampleFile) with lvsim's HDF5
# writer and checks with tests/support/h5_open_check.py that h5py and xarray (engines h5netcdf, and netcdf4
# when python3-netcdf4 is installed) read it intact. Then checks that the checker rejects a file that
# breaks the conventions, so a passing run means something.
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: bash $0 LVSIM_BINARY SOURCE_DIR"; exit 2; }
test_bin=$(dirname "$1")/test_h5file
src=$2
py=/usr/bin/python3
fail() { echo "FAIL: $*"; exit 1; }

[ -x "$test_bin" ] || fail "$test_bin not built (cmake --build build --target test_h5file)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

sample=$work/sample.h5
LVSIM_H5_SAMPLE=$sample "$test_bin" --gtest_filter='H5Sample.*' --gtest_brief=1 >"$work/gtest.log" 2>&1 ||
  { cat "$work/gtest.log"; fail "H5Sample.WritesSampleFile failed"; }
[ -f "$sample" ] || fail "H5Sample.WritesSampleFile wrote no $sample"
leftover=$(find "$work" -name '*.tmp.*')
[ -z "$leftover" ] || fail "temporary file left behind: $leftover"

"$py" "$src/tests/support/h5_open_check.py" "$sample" --require trajectory:time --require steps:step \
  --require events:event --require solver:segment --require diagnostics:time_diag --require diagnostics:mode ||
  fail "lvsim's sample file does not open cleanly (lines above)"

# A broken file: units "seconds" and a float32 series without long_name in one group, a dataset
# without dimension scale in another (h5netcdf refuses that whole group).
"$py" - "$work/bad.h5" <<'PY'
import sys
import h5py
import numpy as np
with h5py.File(sys.argv[1], "w") as f:
    g = f.create_group("trajectory")
    t = g.create_dataset("time", data=np.arange(3.0))
    t.make_scale("time")
    t.attrs["units"] = "seconds"
    t.attrs["long_name"] = "flight time"
    b = g.create_dataset("beta", data=np.zeros(3, dtype=np.float32))
    b.dims[0].attach_scale(t)
    b.attrs["units"] = "rad"
    f.create_group("steps").create_dataset("orphan", data=np.zeros(3))
PY
if "$py" "$src/tests/support/h5_open_check.py" "$work/bad.h5" >"$work/bad.log" 2>&1; then
  cat "$work/bad.log"
  fail "h5_open_check.py accepted a broken file"
fi
for expect in "no dimension scale associated with axis 0" "float dtype float32" "long_name missing" \
              "decoded as timedelta64"; do
  grep -q "$expect" "$work/bad.log" || { cat "$work/bad.log"; fail "checker did not report: $expect"; }
done
echo "OK: lvsim HDF5 sample opens in h5py and xarray; broken file rejected"
