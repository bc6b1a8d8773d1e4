#!/usr/bin/env bash
# Issue 5 cross-validation on the reference case (on demand, about a minute): RKG (exact cascade)
# at dt = 1 ms and 0.5 ms against CVODE BDF at rtol 1e-10 and 1e-12, compared with lvsim compare.
# usage: bash validation/cross_validate.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
build=${1:-build}; out=${2:-out/cross}
mkdir -p "$out"
case=configs/saturn_v_as506_case.toml
"$build/lvsim" run $case -o "$out/cvode_1e-10.h5" --rtol 1e-10
"$build/lvsim" run $case -o "$out/cvode_1e-12.h5" --rtol 1e-12
"$build/lvsim" run $case -o "$out/rkg_1ms.h5" --solver rkg --dt 0.001
"$build/lvsim" run $case -o "$out/rkg_0.5ms.h5" --solver rkg --dt 0.0005
for pair in "rkg_1ms cvode_1e-10" "rkg_1ms rkg_0.5ms" "cvode_1e-10 cvode_1e-12" "rkg_0.5ms cvode_1e-12"; do
  set -- $pair
  echo "== $1 vs $2"
  "$build/lvsim" compare "$out/$1.h5" "$out/$2.h5" --csv "$out/$1_vs_$2.csv" | sort -k4 -g | tail -5 || true
done
