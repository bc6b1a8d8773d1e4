#!/usr/bin/env bash
# Issue 5: the full S-IC flight of the reference case (stop not reached) by the two paths, RKG on the
# 1967 cascade (exact coefficients) at dt = 1 ms and CVODE Adams at rtol 1e-10, agree on every state
# to 1e-6 of that state's peak; lvsim compare's exit code is the test. Adams, not BDF: BDF's order
# 3-5 methods damp the lightly damped bending modes (their eigenvalues lie outside the A(alpha)
# sectors, equations-notes §7); at rtol 1e-12 BDF is still 2e-5 off in the bending rates.
set -u
lvsim=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
case=$src/configs/saturn_v_as506_case.toml
"$lvsim" run "$case" -o "$tmp/rkg.h5" --solver rkg --dt 0.001 > /dev/null || exit 1
"$lvsim" run "$case" -o "$tmp/adams.h5" --solver cvode --method adams --rtol 1e-10 > /dev/null || exit 1
states=$(/usr/bin/python3 -c "
import h5py, sys
v = h5py.File(sys.argv[1], 'r')['events/state'].attrs['names']
print((v.decode() if isinstance(v, bytes) else v).replace(' ', ','))" "$tmp/adams.h5") || exit 1
"$lvsim" compare "$tmp/rkg.h5" "$tmp/adams.h5" --vars "$states" --tol 1e-6
