#!/usr/bin/env bash
# The CMake package end to end: install the build into a temporary prefix, build examples/ against
# it with find_package(lvsim), and run both programs. (a) run_case writes the same run file as
# `lvsim run` (every number equal). (b) the user-written RK4 integrator, registered in the factory,
# flies the stop case (gimbal-stop events) and agrees with a tight CVODE Adams reference within its
# stated tolerance, 4th order: halving the step divides the error by 2^4 (measured order in [3.5, 4.5];
# docs/api.md).
set -u
lvsim=$1; src=$2
build=$(dirname "$lvsim")
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log" 2>&1 || { cat "$tmp/install.log"; fail "install"; }
cmake -S "$src/examples" -B "$tmp/ex" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$tmp/prefix" \
  $(command -v ccache > /dev/null && echo -DCMAKE_CXX_COMPILER_LAUNCHER=ccache) > "$tmp/cfg.log" 2>&1 \
  || { cat "$tmp/cfg.log"; fail "configure examples against the installed package"; }
cmake --build "$tmp/ex" -j"$(nproc)" > "$tmp/build.log" 2>&1 || { tail -30 "$tmp/build.log"; fail "build examples"; }

# (a) the API run equals the command's run.
small=$src/tests/data/case_small.toml
"$tmp/ex/run_case" "$small" "$tmp/api.h5" > /dev/null || fail "run_case"
"$lvsim" run -q "$small" -o "$tmp/cli.h5" || fail "lvsim run"
"$lvsim" compare "$tmp/api.h5" "$tmp/cli.h5" --tol 0 > "$tmp/same.log" || { cat "$tmp/same.log"; fail "run_case differs from lvsim run"; }

# (b) RK4 on the stop case at two steps against CVODE Adams at rtol 1e-12 with atol 1e-16 (no
# absolute floor on the small bending rates), trusted because BDF at the same tolerances agrees with
# it to 1e-8 of peak, 100x below RK4's error at 1 ms.
stop=$src/configs/studies/stop_small.toml
sed -e "s#^vehicle = .*#vehicle = \"$src/tests/data/vehicle_small.toml\"#" -e 's#^atol = .*#atol = 1e-16#' \
  "$stop" > "$tmp/ref_case.toml"
"$lvsim" run -q "$tmp/ref_case.toml" --method adams --rtol 1e-12 -o "$tmp/ref.h5" || fail "reference run (Adams)"
"$lvsim" run -q "$tmp/ref_case.toml" --method bdf --rtol 1e-12 -o "$tmp/ref_bdf.h5" || fail "reference run (BDF)"
"$lvsim" compare "$tmp/ref_bdf.h5" "$tmp/ref.h5" --tol 1e-8 > "$tmp/ref.log" \
  || { cat "$tmp/ref.log"; fail "the two references disagree by more than 1e-8 of peak"; }
for dt in 0.002 0.001; do
  "$tmp/ex/rk4_integrator" "$stop" $dt "$tmp/rk4_$dt.h5" > "$tmp/rk4.log" || { cat "$tmp/rk4.log"; fail "rk4 dt=$dt"; }
  "$lvsim" compare "$tmp/rk4_$dt.h5" "$tmp/ref.h5" --csv "$tmp/err_$dt.csv" > /dev/null
done
grep -q "events" "$tmp/rk4.log" || fail "rk4 printed no event count"
"$lvsim" compare "$tmp/rk4_0.001.h5" "$tmp/ref.h5" --tol 1e-5 > "$tmp/tol.log" \
  || { cat "$tmp/tol.log"; fail "RK4 at dt = 1 ms is not within 1e-5 of peak of CVODE"; }
$py - "$tmp/err_0.002.csv" "$tmp/err_0.001.csv" "$tmp/rk4_0.001.h5" <<'PY' || fail "RK4 order"
import csv, math, sys, h5py
def worst(path):
    rows = [r for r in csv.DictReader(open(path)) if r["record"] == "variable"]
    return max(float(r["max_rel_peak"]) for r in rows)
e2, e1 = worst(sys.argv[1]), worst(sys.argv[2])
order = math.log2(e2 / e1)
print(f"rk4: max error {e2:.3e} (dt 2 ms), {e1:.3e} (dt 1 ms) of peak: order {order:.2f}")
assert 3.5 <= order <= 4.5, order
f = h5py.File(sys.argv[3], "r")
integ = f["config"].attrs["solver.integrator"]
assert (integ.decode() if isinstance(integ, bytes) else integ) == "rk4", integ
PY
echo "check_examples: ok"
