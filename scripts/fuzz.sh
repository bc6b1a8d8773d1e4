#!/usr/bin/env bash
# libFuzzer harnesses of the input readers (fuzz/): build them (the sanitized build, build-asan/)
# and run each for SECONDS (default 60) from its seed corpus (configs/, tests/), as many harnesses
# at a time as there are cores (FUZZ_JOBS overrides). Any crash, sanitizer report, timeout (> 20 s
# per input) or out-of-memory is a failure (exit 1): the reproducer is left in build-asan/fuzz/findings/
# and must become a regression file in a bad-input corpus (tests/bad_*). Prints executions and
# time per harness, and the total. CI (.ci/run) runs a short slice.
#   scripts/fuzz.sh [SECONDS] [HARNESS...]     harnesses: vehicle case csv wind (default: all)
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-60}; shift || true
harnesses=("$@"); [ ${#harnesses[@]} -gt 0 ] || harnesses=(vehicle case csv wind)
dir=build-asan  # the sanitized build of scripts/test.sh --sanitize (scripts/configure-sanitized.sh)
bash scripts/configure-sanitized.sh "$dir"
mkdir -p "$dir/fuzz"
cmake --build "$dir" -j"$(nproc)" --target "${harnesses[@]/#/fuzz_}" > "$dir/fuzz/build.log" 2>&1 || { tail -30 "$dir/fuzz/build.log"; exit 1; }

# Seed corpora: every file of the kind the harness reads, from configs/ and tests/ (good and bad).
seed() {
  case $1 in
    vehicle) ls configs/*.toml tests/data/vehicle*.toml tests/bad_vehicles/*.toml ;;
    case) ls configs/*case*.toml tests/data/case*.toml tests/bad_cases/*.toml ;;
    csv) ls configs/saturn_v_as506/*.csv configs/wind/*.csv tests/data/*.csv tests/bad_csv/*.csv 2>/dev/null ;;
    wind) ls configs/wind/*.toml tests/bad_wind/*.toml tests/bad_cases/wind*.toml 2>/dev/null ;;
  esac
}
mkdir -p "$dir/fuzz/findings"
# run_one H: fuzzes harness H for $secs s; its result line goes to $dir/fuzz/H.result.
run_one() {
  local h=$1 corpus=$dir/fuzz/corpus/$1 log=$dir/fuzz/$1.log start n rc=0
  mkdir -p "$corpus"
  for f in $(seed "$h"); do cp "$f" "$corpus/"; done
  start=$(date +%s)
  "$dir/fuzz_$h" -max_total_time="$secs" -timeout=20 -rss_limit_mb=2048 -max_len=16384 \
    -artifact_prefix="$dir/fuzz/findings/$h-" -print_final_stats=1 "$corpus" > "$log" 2>&1 || rc=$?
  n=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  { [ $rc -eq 0 ] || { echo "FAIL fuzz_$h: finding in $dir/fuzz/findings/ (log $log)"
      grep -m3 -E "ERROR|runtime error|Timeout|out-of-memory|terminate" "$log" || true; }
    echo "fuzz_$h: ${n:-0} executions in $(( $(date +%s) - start )) s"; } > "$dir/fuzz/$h.result"
  return $rc
}
jobs=${FUZZ_JOBS:-$(nproc)}; status=0; running=0
for h in "${harnesses[@]}"; do
  if [ $running -ge "$jobs" ]; then wait -n || status=1; running=$((running - 1)); fi
  run_one "$h" & running=$((running + 1))
done
while [ $running -gt 0 ]; do wait -n || status=1; running=$((running - 1)); done
total=0
for h in "${harnesses[@]}"; do
  cat "$dir/fuzz/$h.result"
  total=$((total + $(sed -n 's/^fuzz_.*: \([0-9]*\) executions.*/\1/p' "$dir/fuzz/$h.result")))
done
echo "fuzz: $total executions in total"
exit $status
