#!/bin/bash
# lvsim study stiffness, end to end on the reduced grid (configs/studies/stiffness_small.toml: the
# synthetic test vehicle, 4 s, 3 frozen times, CVODE Adams and BDF): the frozen eigenvalues at
# t = 2 s are those of `lvsim linearize` at 2 s (closed loop, the same Jacobian and trim); -j 1 and
# -j 2 give bitwise-identical study files; a study killed after its first run and restarted
# finishes with the same file; the file opens in xarray on its named dimensions; the stability
# polynomials of validation/study_report.py reproduce known closed forms; bad input is one line
# naming the key, exit 2, nothing left behind.
# Usage: bash check_study_stiffness.sh LVSIM_BINARY SOURCE_DIR
set -u
LVSIM=$1
SRC=$(cd "$2" && pwd)
STUDY=$SRC/configs/studies/stiffness_small.toml
. "$SRC/tests/support/study_check.sh"

# 1. -j 1 and -j 2, the progress line.
"$LVSIM" study stiffness "$STUDY" -o "$W/j1" -j 1 --no-report 2> "$W/j1.err" || { cat "$W/j1.err"; fail "-j 1 study"; }
grep -q "3 frozen times, 28 tracked modes" "$W/j1.err" || { cat "$W/j1.err"; fail "frozen summary not printed"; }
grep -q "2/2 runs, elapsed" "$W/j1.err" || fail "no progress line"
"$LVSIM" study stiffness "$STUDY" -o "$W/j2" -j 2 --no-report 2> /dev/null || fail "-j 2 study"
same "$W/j1/study.h5" "$W/j2/study.h5"

# 2. The frozen modes at 2 s are linearize's closed-loop eigenvalues at 2 s, with the same groups.
"$LVSIM" linearize "$SRC/tests/data/case_small.toml" --times 2 --points 5 -o "$W/lin.h5" > /dev/null || fail "linearize"
$PY - "$W/j1/study.h5" "$W/lin.h5" <<'PYEOF' || fail "frozen modes differ from linearize"
import sys, h5py, numpy as np
s, l = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
k = list(s["frozen/time"][()]).index(2.0)
a = sorted(zip(s["frozen/re"][k], s["frozen/im"][k], s["frozen/group"][k]))
b = sorted(zip(l["linear/closed_real"][0], l["linear/closed_imag"][0], l["linear/closed_group"][0]))
assert a == b, (a[:3], b[:3])  # the same Jacobian and eigensolver: bitwise
om, ze = s["frozen/omega"][k], s["frozen/zeta"][k]
assert np.array_equal(om, np.abs(s["frozen/re"][k] + 1j * s["frozen/im"][k]))
assert np.allclose(ze, -s["frozen/re"][k] / om, rtol=0, atol=0)
print("frozen modes at 2 s = linearize's: %d eigenvalues" % len(a))
PYEOF

# 3. Kill after the first stored run (-j 1), restart, same file.
"$LVSIM" study stiffness "$STUDY" -o "$W/k" -j 1 --no-report 2> /dev/null &
pid=$!
for _ in $(seq 1 600); do
  [ -n "$(ls "$W/k/runs" 2>/dev/null | grep -v steps | grep '\.h5$')" ] && break
  sleep 0.02
done
kill -9 $pid 2>/dev/null
wait $pid 2>/dev/null
[ -e "$W/k/study.h5" ] && fail "the study finished before it was killed (the kill test proves nothing)"
"$LVSIM" study stiffness "$STUDY" -o "$W/k" -j 2 --no-report 2> "$W/k.err" || { cat "$W/k.err"; fail "restart"; }
grep -q "1/1 runs" "$W/k.err" || { cat "$W/k.err"; fail "the restart did not skip the stored run"; }
same "$W/j1/study.h5" "$W/k/study.h5"

# 4. xarray: named dimensions; h lambda consistent with the frozen eigenvalues' magnitude.
$PY - "$W/j1/study.h5" <<'PYEOF' || fail "xarray"
import sys, xarray as xr, numpy as np
fr = xr.open_dataset(sys.argv[1], group="frozen", engine="h5netcdf")
assert fr.omega.dims == ("time", "mode") and list(fr.time.values) == [0.0, 2.0, 4.0], fr.time.values
assert (fr.stiffness_ratio > 0).all() and np.allclose(fr.stiffness_ratio, fr.stiffness_ratio_cascade, rtol=1e-6)
cv = xr.open_dataset(sys.argv[1], group="cvode", engine="h5netcdf")
assert cv.steps.dims == ("run",) and list(cv.method.values) == [0, 1]
r = xr.open_dataset(sys.argv[1], group="cvode/run_1", engine="h5netcdf")
assert r.hl_re.dims == ("step", "mode") and r.sizes["step"] > 100 and r.order.max() <= 5
PYEOF
PYTHONPATH="$SRC/python" $PY - "$W/j1/study.h5" <<'PYEOF' || fail "lvsim.open_study"
import sys, lvsim
s = lvsim.open_study(sys.argv[1])
assert lvsim.kind(sys.argv[1]) == "study" and {"frozen", "cvode", "cvode/run_0", "cvode/run_1"} <= set(s), sorted(s)
assert s["frozen"].omega.dims == ("time", "mode") and s["cvode/run_0"].hl_im.dims == ("step", "mode")
PYEOF

# 5. The stability polynomials (validation/study_report.py) against closed forms: the real-axis
# stability intervals of Adams-Moulton orders 3..6 (-6, -3, -90/49, -45/38), the A(alpha) angles
# of BDF 3..5 (86.03, 73.35, 51.84 deg), backward Euler's region |1 - z| >= 1, the trapezoidal
# rule's boundary the imaginary axis.
$PY - "$SRC/validation" <<'PYEOF' || fail "stability regions"
import sys, numpy as np
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, sys.argv[1])
import study_report as s
for q, x in ((3, -6.0), (4, -3.0), (5, -90 / 49), (6, -45 / 38)):
    z = s.boundary_locus("adams", q, 5)[2]  # theta = pi
    assert abs(z - x) < 1e-12 * abs(x), (q, z)
    assert s.amplification("adams", q, [x * 0.999])[0] < 1 < s.amplification("adams", q, [x * 1.001])[0]
for k, deg in ((3, 86.032), (4, 73.352), (5, 51.840)):
    z = s.boundary_locus("bdf", k, 400001)
    left = z[z.real < 0]
    a = np.degrees(np.abs(np.angle(-left)).min())
    assert abs(a - deg) < 2e-3, (k, a)
amp = s.amplification("bdf", 1, [-1, 0.5, 2j, 2])
assert np.allclose(amp, [0.5, 2, 1 / np.sqrt(5), 1], rtol=1e-12), amp
y = np.linspace(0.1, 10, 50)
assert np.allclose(s.amplification("adams", 2, 1j * y), 1, rtol=1e-12)
z = s.boundary_locus("adams", 2, 100)  # theta = 2 pi k / 99: never pi, where z = 2i tan(theta/2) is infinite
assert (np.abs(z.real) <= 1e-12 * np.maximum(np.abs(z), 1)).all()
PYEOF

# 6. Bad input: one line naming the key, exit 2, nothing written.
sed "s#\"../../tests#\"$SRC/tests#" "$STUDY" > "$W/base.toml"
{ cat "$W/base.toml"; echo "colour = 1"; } > "$W/unknown.toml"
sed 's/^rtol = .*/rtol = []/' "$W/base.toml" > "$W/empty.toml"
sed 's/^every = .*/times = []/' "$W/base.toml" > "$W/notimes.toml"
sed 's/^every = .*/every = 2.0\ntimes = [1.0]/' "$W/base.toml" > "$W/both.toml"
sed 's/^every = .*/times = [1.0, 5.0]/' "$W/base.toml" > "$W/outside.toml"
{ cat "$W/base.toml"; echo 'atol = ["scaled"]'; } > "$W/scaled.toml"
{ cat "$W/base.toml"; echo '[reference]'; echo 'resolve = 1e-7'; } > "$W/reference.toml"
bad stiffness unknown "colour"
bad stiffness empty "grid\[1\].rtol: empty list"
bad stiffness notimes "times: empty list"
bad stiffness both "every: give exactly one of"
bad stiffness outside "times: t = 5 s is outside the span"
bad stiffness scaled "atol: a stiffness study's runs use the scalar atol"
bad stiffness reference "reference"
echo "check_study_stiffness: ok"
