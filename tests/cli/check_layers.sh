#!/usr/bin/env bash
# The layering model < solvers < sim < io < study < cli holds in src/ and in tests/ (scripts/check_layers.py),
# and the check itself fails on a tree where a lower layer, or a test of a lower layer, includes a
# higher one.
set -euo pipefail
src_dir="$2"
/usr/bin/python3 "$src_dir/scripts/check_layers.py" "$src_dir/src" "$src_dir/tests"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/src/model" "$tmp/src/io"
printf '#include "lvsim/model/ok.hpp"\n' > "$tmp/src/io/ok.cpp"
/usr/bin/python3 "$src_dir/scripts/check_layers.py" "$tmp/src" || { echo "check_layers: a clean tree failed"; exit 1; }
for bad in 'model:#include "lvsim/cli/app.hpp"' 'io:#include "lvsim/solvers/rkg.hpp"' 'sim:#include "lvsim/io/h5file.hpp"'; do
  layer=${bad%%:*}; mkdir -p "$tmp/src/$layer"; printf '%s\n' "${bad#*:}" > "$tmp/src/$layer/bad.hpp"
  if /usr/bin/python3 "$src_dir/scripts/check_layers.py" "$tmp/src" > /dev/null; then
    echo "check_layers: missed a forbidden include in $layer: ${bad#*:}"; exit 1
  fi
  rm "$tmp/src/$layer/bad.hpp"
done
# A model test that includes the simulation layer would link against a library it does not get.
mkdir -p "$tmp/tests/model"; printf '#include "lvsim/model/table.hpp"\n' > "$tmp/tests/model/test_ok.cpp"
/usr/bin/python3 "$src_dir/scripts/check_layers.py" "$tmp/src" "$tmp/tests" || { echo "check_layers: a clean test tree failed"; exit 1; }
printf '#include "lvsim/sim/problem.hpp"\n' > "$tmp/tests/model/test_bad.cpp"
if /usr/bin/python3 "$src_dir/scripts/check_layers.py" "$tmp/src" "$tmp/tests" > /dev/null; then
  echo "check_layers: missed a model test that includes sim"; exit 1
fi
echo "check_layers: ok"
