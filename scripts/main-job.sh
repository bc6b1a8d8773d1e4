#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on the shipped default vehicle.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build build -j"$(nproc)" --target lvsim
mkdir -p out
vehicle=configs/saturn_v_as506.toml
[ -f "$vehicle" ] || vehicle=tests/data/vehicle_small.toml
./build/lvsim data "$vehicle" -o out/coefficients.h5 --listing out/coefficients.txt
