#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on the shipped default vehicle.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build build -j"$(nproc)" --target lvsim
mkdir -p out
./build/lvsim data configs/saturn_v_as506.toml -o out/saturn_v_as506_coefficients.h5 \
  --listing out/saturn_v_as506_coefficients.txt
