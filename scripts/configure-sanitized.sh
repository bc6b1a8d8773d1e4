#!/usr/bin/env bash
# Configures the one sanitized build (build-asan/) that both the sanitizer test pass
# (scripts/test.sh --sanitize) and the fuzz harnesses (scripts/fuzz.sh) use: clang with
# AddressSanitizer + UndefinedBehaviorSanitizer, libFuzzer's coverage instrumentation on all code
# (-fsanitize=fuzzer-no-link; it costs the tests little and lets the harnesses share the build),
# -O1 with line tables only (sanitizer reports still name functions and lines; the build is the
# slow part of CI), assertions on. No benchmarks, no slow or package tests.
#   scripts/configure-sanitized.sh [DIR]    (default build-asan)
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build-asan}
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
CC=clang CXX=clang++ cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Sanitize \
  -DCMAKE_CXX_FLAGS_SANITIZE="-O1 -gline-tables-only" -DCMAKE_C_FLAGS_SANITIZE="-O1 -gline-tables-only" \
  -DLVSIM_SANITIZE=ON -DLVSIM_FUZZ=ON -DLVSIM_BUILD_BENCH=OFF -DLVSIM_SLOW_TESTS=OFF -DLVSIM_WERROR=OFF \
  "${launcher[@]}" > /dev/null
