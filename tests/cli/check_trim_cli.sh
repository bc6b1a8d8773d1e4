#!/usr/bin/env bash
# lvsim trim and run --init trim end to end on the small vehicle (tests/data/case_small_trim.toml:
# a wind and drift feedback g3): the trim file opens in h5py and xarray with units, long_name and
# provenance; a rerun is bitwise identical; a run started at the full trim has every derivative
# (accelerations included) <= 1e-10 at t0; bad input (a time outside the vehicle's span, a singular
# trim) is one line naming the key and the time, exit 2, and leaves no file.
set -u
lvsim=$1; src=$2
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
case=$src/tests/data/case_small_trim.toml

"$lvsim" trim "$case" -o "$tmp/drift.h5" > /dev/null || fail "drift trim"
"$lvsim" trim "$case" --kind full --every 20 -o "$tmp/full.h5" > /dev/null || fail "full trim"
for f in drift full; do
  $py "$src/tests/support/h5_open_check.py" "$tmp/$f.h5" --require trim:time > "$tmp/$f.log" 2>&1 \
    || { cat "$tmp/$f.log"; fail "$f.h5 does not open cleanly"; }
done
$py - "$tmp/drift.h5" "$tmp/full.h5" <<'PY' || fail "trim file contents"
import sys, h5py, numpy as np
txt = lambda v: v.decode() if isinstance(v, bytes) else str(v)
for path, kind in zip(sys.argv[1:3], ["drift", "full"]):
    f = h5py.File(path, "r")
    g = f["trim"]
    for k in ["alpha", "beta", "beta_A", "phi", "eta_1", "eta_2", "eta_3", "Ys_1", "Ys_2", "Ys_3", "BM_x", "accel",
              "Y_ddot", "iterations", "fnorm", "fnorm_initial", "kinsol_flag", "mode"]:
        assert k in g and txt(g[k].attrs["units"]) and txt(g[k].attrs["long_name"]), k
    assert txt(f.attrs["trim_kind"]) == kind and txt(f.attrs["git_commit"]) and "trim" in txt(f.attrs["command_line"])
    assert "vehicle_small" in txt(f["input_text"][()])  # a root dataset (docs/hdf5-schema.md)
    flag, it = g["kinsol_flag"][:], g["iterations"][:]
    # KIN_SUCCESS after >= 1 Newton step, or KIN_INITIAL_GUESS_OK (liftoff: q = 0, the zero state is the trim)
    assert (((flag == 0) & (it >= 1)) | ((flag == 1) & (it == 0))).all() and (g["fnorm"][:] <= 1e-10).all()
    assert np.abs(g["alpha"][:]).max() > 1e-3, "the wind must trim to a finite alpha"
    if kind == "full":
        assert np.abs(g["Y_ddot"][:]).max() == 0 and np.abs(g["phi_dot"][:]).max() < 1e-12
    else:
        assert (g["Y"][:] == 0).all() and (g["Y_dot"][:] == 0).all()
    print(path.split("/")[-1], len(g["time"]), "times, max |alpha| =", np.abs(g["alpha"][:]).max())
PY

"$lvsim" trim "$case" -o "$tmp/drift2.h5" > /dev/null || fail "second trim"
$py - "$tmp/drift.h5" "$tmp/drift2.h5" <<'PY' || fail "trims are not bitwise identical"
import sys, h5py
a, b = (h5py.File(f, "r") for f in sys.argv[1:3])
for k in a["trim"]:
    assert a["trim"][k][()].tobytes() == b["trim"][k][()].tobytes(), k
PY

"$lvsim" run "$case" --init trim -o "$tmp/run.h5" > /dev/null || fail "run --init trim"
$py - "$tmp/run.h5" <<'PY' || fail "run from the trim"
import sys, h5py, numpy as np
g = h5py.File(sys.argv[1], "r")["trajectory"]
worst = max(abs(g[k][0]) for k in g if k.startswith("ddt_"))
assert worst <= 1e-10, worst
print("run --init trim: max |ydot(t0)| =", worst)
PY

source "$src/tests/support/expect_error.sh"
expect_error "time outside the span" "--times" "t = 500 s" "outside" -- trim "$case" --times 40,500
expect_error "singular trim" "--kind full" "t = 0 s" "singular" "Y is undetermined" -- \
  trim "$src/tests/data/case_small.toml" --kind full
expect_error "run --init trim, singular" "--init trim" "t = 0 s" "singular" -- \
  run "$src/tests/data/case_small.toml" --init trim -q  # -q: no placeholder warning
echo "check_trim_cli: ok"
