#!/usr/bin/env bash
# The layering model < solvers < sim < io < study < cli holds in src/ (scripts/check_layers.py), and the
# check itself fails on a tree where a lower layer includes a higher one.
set -euo pipefail
src_dir="$2"
/usr/bin/python3 "$src_dir/scripts/check_layers.py" "$src_dir/src"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/src/model" "$tmp/src/io"
printf '#include "model/ok.hpp"\n' > "$tmp/src/io/ok.cpp"
/usr/bin/python3 "$src_dir/scripts/check_layers.py" "$tmp/src" || { echo "check_layers: a clean tree failed"; exit 1; }
for bad in 'model:#include "cli/app.hpp"' 'io:#include "solvers/rkg.hpp"' 'sim:#include "io/h5file.hpp"'; do
  layer=${bad%%:*}; mkdir -p "$tmp/src/$layer"; printf '%s\n' "${bad#*:}" > "$tmp/src/$layer/bad.hpp"
  if /usr/bin/python3 "$src_dir/scripts/check_layers.py" "$tmp/src" > /dev/null; then
    echo "check_layers: missed a forbidden include in $layer: ${bad#*:}"; exit 1
  fi
  rm "$tmp/src/$layer/bad.hpp"
done
echo "check_layers: ok"
