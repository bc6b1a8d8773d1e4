#!/usr/bin/env bash
# The benchmarks, by hand (not in CI; docs/performance.md reads their figures). Builds the
# Google Benchmark programs (bench/bench_*.cpp), runs each with repeats and prints the median of
# each case (the box the figures were taken on is shared and noisy: medians, ratios from one run).
#   scripts/bench.sh [--build DIR] [--repeats N] [--filter REGEX] [--callgrind]
# --callgrind: instead, each whole-flight case once under valgrind's callgrind with only the
# integration instrumented, and its instructions split into solver, model (RHS, Jacobian,
# witnesses), recording and the lvsim loop (bench/callgrind_split.py). Instruction counts are
# repeatable where times on a shared machine are not.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=$here/build repeats=5 filter=. callgrind=0
while [[ $# -gt 0 ]]; do
  case $1 in
    --build) build=$2; shift 2 ;;
    --repeats) repeats=$2; shift 2 ;;
    --filter) filter=$2; shift 2 ;;
    --callgrind) callgrind=1; shift ;;
    *) echo "bench.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
cd "$here"
mapfile -t programs < <(for f in bench/bench_*.cpp; do basename "$f" .cpp; done)
cmake --build "$build" -j2 --target "${programs[@]}"

if [[ $callgrind == 1 ]]; then
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
  for case in $("$build/bench_flight" --benchmark_list_tests | grep '^BM_Flight' | grep -E "$filter"); do
    echo "== $case"
    valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file="$out/$case.out" \
      "$build/bench_flight" --benchmark_filter="^$case\$" --benchmark_min_time=1e-9 >/dev/null 2>"$out/$case.log"
    /usr/bin/python3 bench/callgrind_split.py "$out/$case.out"
  done
  exit 0
fi

for p in "${programs[@]}"; do
  "$build/$p" --benchmark_filter="$filter" --benchmark_repetitions="$repeats" \
    --benchmark_report_aggregates_only=true | grep -E '^(Benchmark|-----|.*_median)'
done
