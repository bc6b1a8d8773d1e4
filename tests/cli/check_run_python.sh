#!/usr/bin/env bash
# usage: bash tests/cli/check_run_python.sh LVSIM_BINARY SOURCE_DIR
# Writes the sample run files of tests/io/test_run_output.cpp (RunSample.WritesSampleFiles: one with
# every group, one with empty trajectory/steps/events/solver groups) and checks with
# tests/support/h5_open_check.py that h5py and xarray read them intact, then that the run-file specifics
# (CF flags with their variable's type, /config, failure attributes) come back as written.
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: bash $0 LVSIM_BINARY SOURCE_DIR"; exit 2; }
test_bin=$(dirname "$1")/test_run_output
src=$2
py=/usr/bin/python3
fail() { echo "FAIL: $*"; exit 1; }

[ -x "$test_bin" ] || fail "$test_bin not built (cmake --build build --target test_run_output)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

full=$work/run.h5
empty=$work/empty.h5
LVSIM_RUN_SAMPLE=$full LVSIM_RUN_SAMPLE_EMPTY=$empty "$test_bin" --gtest_filter='RunSample.*' --gtest_brief=1 \
  >"$work/gtest.log" 2>&1 || { cat "$work/gtest.log"; fail "RunSample.WritesSampleFiles failed"; }
[ -f "$full" ] && [ -f "$empty" ] || fail "RunSample.WritesSampleFiles did not write both files"

require=(--require trajectory:time --require steps:step --require events:event --require events:state
         --require solver:segment --require diagnostics:time_diag --require diagnostics:eig_index)
for f in "$full" "$empty"; do
  "$py" "$src/tests/support/h5_open_check.py" "$f" "${require[@]}" || fail "$f does not open cleanly (lines above)"
done

"$py" - "$full" "$empty" <<'PY' || fail "run-file specifics (lines above)"
import sys
import math
import numpy as np
import xarray as xr

bad = []
for path in sys.argv[1:]:
    def check(cond, what):
        if not cond:
            bad.append(f"{path}: {what}")
    with xr.open_dataset(path, engine="h5netcdf") as root:
        check(root.attrs["status"] == "ok" and math.isnan(root.attrs["failure_time"]), "root status attributes")
    with xr.open_dataset(path, group="config", engine="h5netcdf") as cfg:
        check(cfg.attrs.get("solver.kind") == "cvode", f"/config attributes {dict(cfg.attrs)}")
    with xr.open_dataset(path, group="trajectory", engine="h5netcdf") as tr:
        g = tr["gimbal_flag"]
        check(g.dtype == np.int8 and g.attrs["flag_values"].dtype == np.int8, "gimbal_flag flag_values not int8")
        check(g.attrs["flag_meanings"] == "free stuck_pos stuck_neg", "gimbal_flag flag_meanings")
        check(tr["ddt_beta_dot"].attrs["units"] == "rad/s^2", "ddt_beta_dot units")
        check(tr["time"].dtype == np.float64, "time not float64")
    with xr.open_dataset(path, group="events", engine="h5netcdf") as ev:
        k = ev["kind"]
        check(k.dtype == np.int32 and k.attrs["flag_values"].dtype == np.int32, "events kind flag_values not int32")
        check(ev["y_before"].dims == ("event", "state"), f"y_before dims {ev['y_before'].dims}")
        check(ev["state"].attrs["names"] == "beta beta_dot F_a.x1", "state names")
with xr.open_dataset(sys.argv[1], group="events", engine="h5netcdf") as ev:
    if ev.sizes["event"] != 1 or ev["kind"].values.tolist() != [0]:
        bad.append("full sample: expected one stick_pos event")
for line in bad:
    print("FAIL", line)
sys.exit(1 if bad else 0)
PY
echo "OK: lvsim run files (full and empty groups) open in h5py and xarray with the run-file schema"
