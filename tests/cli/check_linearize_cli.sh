#!/usr/bin/env bash
# lvsim linearize end to end on the small vehicle (tests/data/case_small_trim.toml): the file opens
# in h5py and xarray with units, long_name, provenance and /config; the crossings and modes are
# consistent with L(jw) on the grid; a rerun is bitwise identical; bad input (a time outside the
# vehicle's span, an empty frequency grid, a case without the actuator) is one line naming the key,
# exit 2, and leaves no file.
set -u
lvsim=$1; src=$2
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
case=$src/tests/data/case_small_trim.toml

"$lvsim" linearize "$case" --times 40,80 --points 20 -o "$tmp/lin.h5" > /dev/null || fail "linearize"
$py "$src/tests/support/h5_open_check.py" "$tmp/lin.h5" --require linear:time > "$tmp/open.log" 2>&1 \
  || { cat "$tmp/open.log"; fail "lin.h5 does not open cleanly"; }
$py - "$tmp/lin.h5" <<'PY' || fail "linearization file contents"
import sys, h5py, numpy as np, xarray as xr
txt = lambda v: v.decode() if isinstance(v, bytes) else str(v)
f = h5py.File(sys.argv[1], "r")
g = f["linear"]
for k in g:
    assert txt(g[k].attrs["units"]) and txt(g[k].attrs["long_name"]), k
assert txt(f.attrs["git_commit"]) and "linearize" in txt(f.attrs["command_line"]) and "config" in f
ds = xr.open_dataset(sys.argv[1], group="linear")
assert list(ds.time.values) == [40.0, 80.0] and ds.sizes["omega"] > 60
L = ds.L_real.values + 1j * ds.L_imag.values
assert np.allclose(ds.gain_dB.values, 20 * np.log10(np.abs(L)), rtol=0, atol=1e-12)
# every crossing lies on the grid's sign changes of |L| - 1 (gain) or Im L with Re L < 0 (phase)
w = ds.omega.values
for i in range(2):
    n = [0, 0]
    for wc, kind in zip(ds.crossing_omega.values[i], ds.crossing_kind.values[i]):
        if not np.isfinite(wc): continue
        n[int(kind)] += 1
        k = np.searchsorted(w, wc) - 1
        a, b = L[i, k], L[i, k + 1]
        assert (abs(a) < 1) != (abs(b) < 1) if kind == 0 else ((a.imag < 0) != (b.imag < 0)), (i, wc, kind)
    assert n[0] == np.count_nonzero(np.diff(np.abs(L[i]) < 1)), n  # every gain crossover is found
    assert 0 < n[1] <= np.count_nonzero(np.diff(L[i].imag < 0)), n  # phase: the sign changes of Im L with Re L < 0
    # each bending and slosh group owns exactly one oscillatory pole (Im > 0) of the closed loop
    grp, im = ds.closed_group.values[i], ds.closed_imag.values[i]
    for code in range(2, 8):
        assert np.count_nonzero((grp == code) & (im > 0)) == 1, (i, code, grp)
print("linearize:", ds.sizes["omega"], "frequencies,", int(np.isfinite(ds.crossing_omega.values).sum()), "crossings")
PY

"$lvsim" linearize "$case" --times 40,80 --points 20 -o "$tmp/lin2.h5" > /dev/null || fail "second linearize"
$py - "$tmp/lin.h5" "$tmp/lin2.h5" <<'PY' || fail "linearizations are not bitwise identical"
import sys, h5py
a, b = (h5py.File(f, "r") for f in sys.argv[1:3])
for k in a["linear"]:
    assert a["linear"][k][()].tobytes() == b["linear"][k][()].tobytes(), k
PY
# The Python reader (python/lvsim, docs/python.md) opens it on the same dimensions.
PYTHONPATH="$src/python" $py - "$tmp/lin.h5" <<'PY' || fail "lvsim.open_linear"
import sys, lvsim
ln = lvsim.open_linear(sys.argv[1])
assert ln.gain_dB.dims == ("time", "omega") and lvsim.kind(sys.argv[1]) == "linearization"
try:
    lvsim.open_trim(sys.argv[1])
    raise SystemExit("open_trim accepted a linearization file")
except lvsim.LvsimFileError as e:
    assert "is a linearization file, not a trim file" in str(e), e
PY

source "$src/tests/support/expect_error.sh"
expect_error "time outside the span" "--times" "t = 500 s" "outside" -- linearize "$case" --times 40,500
expect_error "empty grid" "--omega-max" "empty" -- linearize "$case" --omega-min 10 --omega-max 1
expect_error "too few points" "--points" "got 1" -- linearize "$case" --points 1
sed -e 's/^notch = "A"/notch = "A"\nactuator = false/' -e "s|\"vehicle_small.toml\"|\"$src/tests/data/vehicle_small.toml\"|" \
    -e "s|\"\\.\\./\\.\\./|\"$src/|" "$case" > "$tmp/noact.toml"
expect_error "no actuator" "control.actuator" -- linearize "$tmp/noact.toml" --times 40
echo "check_linearize_cli: ok"
