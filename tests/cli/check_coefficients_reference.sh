#!/usr/bin/env bash
# The reference vehicle's coefficients (configs/saturn_v_as506.toml, 218 nodes) against the stored
# output of the previous Data Program (dense double eigensolver; tests/support/same_coefficients.py).
# That reference's modes err by 2.8e-11 (vectors) and 1.1e-10 (eigenvalues) against a long-double
# dense decomposition at every 20th node (the Lanczos modes by 2.6e-14 and 1.1e-13;
# docs/performance.md). The coefficients differ by up to 1.4e-9 of their peak (N_bl_13), the
# cascade sets by 2.0e-9 (Q2): more than four-fold products of those mode errors explain, so the
# bound 5e-9 is the measured difference with a 2.5x margin, not a derived one (see the performance
# notes). Slow label (the reference vehicle's Data Program under ASan takes a minute).
set -u
lvsim=$1; src=$(cd "$2" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$lvsim" data "$src/configs/saturn_v_as506.toml" -o "$tmp/c.h5" > /dev/null || fail "lvsim data"
/usr/bin/python3 "$src/tests/support/same_coefficients.py" "$tmp/c.h5" "$src/tests/data/reference/coeffs_dense_as506.h5" \
  5e-9 5e-9 || fail "coefficients differ from the previous Data Program's beyond its own error"
echo PASS
