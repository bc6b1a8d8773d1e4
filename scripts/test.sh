#!/usr/bin/env bash
# The whole test suite: configure, build (warnings are errors) and run ctest.
#   scripts/test.sh             RelWithDebInfo build in build/, every test
#   scripts/test.sh --sanitize  AddressSanitizer + UndefinedBehaviorSanitizer build in build-asan/,
#                               every test but those labelled slow (the reference flight, studies)
set -euo pipefail
cd "$(dirname "$0")/.."
dir=build; extra=(); select=()
if [ "${1:-}" = "--sanitize" ]; then
  dir=build-asan; extra=(-DLVSIM_SANITIZE=ON -DLVSIM_BENCH=OFF); select=(-LE slow)
fi
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo "${extra[@]}" > /dev/null
cmake --build "$dir" -j"$(nproc)"
ctest --test-dir "$dir" --output-on-failure -j"$(nproc)" "${select[@]}"
