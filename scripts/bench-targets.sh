#!/usr/bin/env bash
# The whole-process figures of issue 9's targets (docs/performance.md, "Summary"), by hand, not in
# CI: `lvsim data` of the reference vehicle, `lvsim run` of the reference case from its coefficient
# file (full and half flight), and RKG exact at dt = 1 ms. The cases are alternated in each round,
# so the ratios come from one run on this shared machine; prints the median of ROUNDS of the CPU
# (user + sys of the process, /usr/bin/time) and of the integration (the run file's /solver
# cpu_time_s). --instructions: instead, each process once under valgrind's callgrind, and its
# instruction count (repeatable where times on a shared machine are not).
#   scripts/bench-targets.sh [--instructions] [BUILD_DIR] [ROUNDS]     (defaults: build 5)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
instructions=0
[ "${1:-}" = --instructions ] && { instructions=1; shift; }
build=$(cd "${1:-$here/build}" && pwd) rounds=${2:-5}
[[ $instructions == 1 ]] && rounds=1
lvsim=$build/lvsim
[ -x "$lvsim" ] || { echo "bench-targets.sh: $lvsim not built" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

case=$here/configs/saturn_v_as506_case.toml
t0=$(sed -n 's/^t0 *= *\([0-9.]*\).*/\1/p' "$case")
t1=$(sed -n 's/^t_final *= *\([0-9.]*\).*/\1/p' "$case")
half_t=$(/usr/bin/python3 -c "print(($t0 + $t1) / 2)")
# The half-flight case: the reference case with t_final at the middle and its paths made absolute.
sed -e "s|^vehicle = \"|vehicle = \"$here/configs/|" -e "s|^profile = \"|profile = \"$here/configs/|" \
  -e "s|^t_final = .*|t_final = $half_t|" "$case" >"$work/half.toml"

cpu() {  # cpu LABEL COMMAND...: runs it, appends "user+sys" to $work/LABEL.cpu
  local label=$1; shift
  if [[ $instructions == 1 ]]; then
    valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" "$@" >/dev/null 2>"$work/err" ||
      { cat "$work/err" >&2; exit 1; }
    sed -n 's/^summary: //p' "$work/cg.out" >>"$work/$label.cpu"
    return
  fi
  /usr/bin/time -f "%U %S" -o "$work/time" "$@" >/dev/null 2>"$work/err" || { cat "$work/err" >&2; exit 1; }
  awk '{print $1 + $2}' "$work/time" >>"$work/$label.cpu"
}
integration() {  # integration LABEL RUNFILE: appends the run's /solver cpu_time_s
  [[ $instructions == 1 ]] && { echo nan >>"$work/$1.int"; return; }
  /usr/bin/python3 -c "import h5py,sys; print(h5py.File(sys.argv[1])['solver'].attrs['cpu_time_s'])" "$2" \
    >>"$work/$1.int"
}

"$lvsim" data "$here/configs/saturn_v_as506.toml" -o "$work/c.h5" -j 1 -q
for ((r = 1; r <= rounds; ++r)); do
  cpu data "$lvsim" data "$here/configs/saturn_v_as506.toml" -o "$work/d.h5" -j 1 -q
  cpu full "$lvsim" run "$case" --coefficients "$work/c.h5" -o "$work/full.h5" -q
  integration full "$work/full.h5"
  cpu half "$lvsim" run "$work/half.toml" --coefficients "$work/c.h5" -o "$work/half.h5" -q
  integration half "$work/half.h5"
  cpu rkg "$lvsim" run "$case" --coefficients "$work/c.h5" --solver rkg --dt 0.001 -o "$work/rkg.h5" -q
  integration rkg "$work/rkg.h5"
done

median() { sort -g "$1" | awk '{v[NR] = $1} END {print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2)}'; }
all() { paste -sd' ' "$1"; }
echo "medians of $rounds rounds, $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
echo
unit=$([[ $instructions == 1 ]] && echo "instructions" || echo "CPU s")
echo "| case | process $unit | integration CPU s | each process |"
echo "|---|---:|---:|---|"
echo "| lvsim data, reference vehicle, -j 1 | $(median "$work/data.cpu") | | $(all "$work/data.cpu") |"
for c in full half rkg; do
  name=$(case $c in full) echo "lvsim run, reference case from the coefficient file" ;;
    half) echo "the same, t_final = $half_t s (half the flight)" ;; rkg) echo "the same, --solver rkg --dt 0.001 (exact)" ;; esac)
  echo "| $name | $(median "$work/$c.cpu") | $(median "$work/$c.int") | $(all "$work/$c.cpu") |"
done
echo
/usr/bin/python3 - "$(median "$work/half.cpu")" "$(median "$work/full.cpu")" "$(median "$work/half.int")" \
  "$(median "$work/full.int")" <<'EOF'
import sys
hp, fp, hi, fi = map(float, sys.argv[1:])
print(f"half / full: process {hp / fp:.3f}" + ("" if hi != hi else f", integration {hi / fi:.3f}"))
EOF
