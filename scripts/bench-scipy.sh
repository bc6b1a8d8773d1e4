#!/usr/bin/env bash
# On demand, not in CI: the SciPy peer against lvsim at equal accuracy, whole processes, and the
# table of docs/performance.md, section "SciPy peer" (bench/scipy_bench.py says how it is measured).
# About 10 minutes on the reference case on a shared 2-core machine with
#   bash scripts/bench-scipy.sh build --from-known --methods DOP853 LSODA RK45
# (each search starts at the rung found before), 30-40 with the full searches.
#   bash scripts/bench-scipy.sh [BUILD_DIR] [scipy_bench.py options: --case --out --repeats --lvsim-repeats
#        --cap --methods --lvsim --ladder-from --start NAME=RTOL --from-known --doc]
# Needs the bench programs (LVSIM_BUILD_BENCH=ON, the default): cmake --build BUILD --target lvsim rhs_probe
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
[ $# -gt 0 ] && shift
for prog in lvsim rhs_probe; do
  [ -x "$build/$prog" ] || { echo "bench-scipy.sh: $build/$prog not built (cmake --build $build --target lvsim rhs_probe)" >&2; exit 2; }
done
exec /usr/bin/python3 bench/scipy_bench.py "$build" "$@"
