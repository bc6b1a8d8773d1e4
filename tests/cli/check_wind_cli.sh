#!/usr/bin/env bash
# lvsim wind through the binary: alpha_w(t) along the reference vehicle's trajectory as CSV and HDF5;
# the HDF5 opens in xarray; alpha_w equals the seed's formula recomputed from the stored V, chi_c and
# V_w (pitch plane, E18); a malformed measured profile gives one line and a non-zero exit.
set -u
lvsim=$1; src=$2
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$lvsim" wind --profile "$src/configs/wind/msfc_synthetic_placeholder.toml" --vehicle "$src/configs/saturn_v_as506.toml" \
  --trigger max_q --h5 "$tmp/wind.h5" -o "$tmp/wind.csv" 2> "$tmp/warn" || fail "wind run"
grep -q placeholder "$tmp/warn" || fail "no placeholder warning"
$py "$src/tests/support/h5_open_check.py" "$tmp/wind.h5" --require profile:altitude --require alpha_w:time > "$tmp/log" 2>&1 \
  || { cat "$tmp/log"; fail "wind.h5 does not open cleanly"; }
$py - "$tmp/wind.h5" <<'PY' || fail "alpha_w formula"
import sys, h5py, numpy as np
g = h5py.File(sys.argv[1], "r")["alpha_w"]
V, chi, Vw, a = (g[k][:] for k in ("V", "chi_c", "V_w", "alpha_w"))
expect = np.arctan2(Vw * np.cos(chi), V - Vw * np.sin(chi))
err = np.abs(a - expect).max()
assert err < 1e-15, err
assert np.abs(Vw).max() > 1.0, "no wind"
print("alpha_w: seed formula reproduced to", err, "rad at", len(a), "times; max", np.degrees(np.abs(a[V > 50]).max()), "deg above 50 m/s")
PY
"$lvsim" wind --profile "$src/tests/data/wind_nan.csv" > /dev/null 2> "$tmp/err" && fail "malformed profile accepted"
[ "$(wc -l < "$tmp/err")" -eq 1 ] || fail "error is not one line: $(cat "$tmp/err")"
grep -q "wind_nan.csv:" "$tmp/err" || fail "error does not name the file and line: $(cat "$tmp/err")"
echo ok
