#!/usr/bin/env bash
# The whole test suite: configure, build (warnings are errors) and run ctest.
#   scripts/test.sh             optimized build (-O2, no debug info) in build-test/, every test
#   scripts/test.sh --sanitize  the sanitized build in build-asan/ (scripts/configure-sanitized.sh:
#                               clang, ASan + UBSan), every test but the slow and package ones
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--sanitize" ]; then
  dir=build-asan
  bash scripts/configure-sanitized.sh "$dir"
else
  # The flags of RelWithDebInfo without the debug info, which would only slow the build and links.
  dir=build-test
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" \
    -DCMAKE_C_FLAGS_RELEASE="-O2 -DNDEBUG" > /dev/null
fi
cmake --build "$dir" -j"$(nproc)"
ctest --test-dir "$dir" --output-on-failure -j"$(nproc)"
