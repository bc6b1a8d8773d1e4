#!/usr/bin/env bash
# The SciPy peer (bench/scipy_peer.py) is a second implementation of the closed-loop right-hand
# side, not a wrapper: at 1000 random (t, gimbal mode, state) points of tests/data/case_small.toml
# its RHS, computed in NumPy from the `lvsim data` file, equals lvsim's (bench/rhs_probe, built
# from the case with buildRun) within 1e-12 of each component's peak over the points (rounding:
# 2e-15 measured). And the check can fail: the same comparison on a coefficient file with N_E
# (the engine stiffness, the dominant term of beta'') changed by 1e-9 relative must fail.
# Skipped (exit 77) when the bench programs are not built (LVSIM_BUILD_BENCH=OFF).
set -u
lvsim=$1; src=$2
probe=$(dirname "$lvsim")/rhs_probe
py=/usr/bin/python3
[ -x "$probe" ] || { echo "SKIP: $probe not built (LVSIM_BUILD_BENCH=OFF)"; exit 77; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

case_file=$src/tests/data/case_small.toml
"$lvsim" data "$src/tests/data/vehicle_small.toml" -o "$tmp/coeffs.h5" > /dev/null || fail "lvsim data"
"$probe" "$case_file" --wind "$tmp/wind.txt" || fail "rhs_probe --wind"
"$py" "$src/bench/scipy_peer.py" check "$case_file" "$tmp/coeffs.h5" "$tmp/wind.txt" "$probe" \
  || fail "the peer's RHS differs from lvsim's"

cp "$tmp/coeffs.h5" "$tmp/perturbed.h5"
"$py" -c "import h5py, sys; f = h5py.File(sys.argv[1], 'r+'); f['section2/N_E'][...] *= 1 + 1e-9" "$tmp/perturbed.h5" \
  || fail "perturbing the coefficient file"
if "$py" "$src/bench/scipy_peer.py" check "$case_file" "$tmp/perturbed.h5" "$tmp/wind.txt" "$probe" > "$tmp/perturbed.log"; then
  cat "$tmp/perturbed.log"; fail "the self-check did not see N_E changed by 1e-9"
fi
echo "ok: $(grep -o 'largest difference [^;]*' "$tmp/perturbed.log") with N_E * (1 + 1e-9)"
