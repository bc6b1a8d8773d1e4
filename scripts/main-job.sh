#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on the shipped default vehicle: the Data
# Program on the Saturn V class (AS-506 based) vehicle, then the reference case (Option 1 control,
# synthetic wind, 5.15 deg stop) through the whole S-IC flight with CVODE from the Data Program's
# coefficient file (the 1967 hand-off: the run checks the file's content hash against the vehicle),
# and a plot of the run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build build -j"$(nproc)" --target lvsim
mkdir -p out
./build/lvsim data configs/saturn_v_as506.toml -o out/saturn_v_as506_coefficients.h5 \
  --listing out/saturn_v_as506_coefficients.txt
./build/lvsim run configs/saturn_v_as506_case.toml --coefficients out/saturn_v_as506_coefficients.h5 \
  -o out/saturn_v_as506_run.h5
/usr/bin/python3 validation/plot_run.py out/saturn_v_as506_run.h5 -o out/saturn_v_as506_run.png
echo "outputs in out/: coefficients (HDF5 + listing), run file, run plot"
