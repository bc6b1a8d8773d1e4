"""The coefficients of `lvsim data` against the stored output of the previous Data Program (dense
double-precision eigensolver, main 54390ca; tests/data/reference/coeffs_dense_*.h5: per group one
2-D dataset `values`, rows named by the attribute `names`, columns the nodes).

usage: same_coefficients.py NEW.h5 REFERENCE.h5 TOL_SECTION2 TOL_CASCADE
Each dataset's largest difference relative to its peak must stay within the group's bound
(section2 and physical: TOL_SECTION2; cascade_free, cascade_locked: TOL_CASCADE). The bounds are the
reference's own error, not ours: see the calling script."""
import sys

import h5py
import numpy as np

new, ref = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
tol = {"section2": float(sys.argv[3]), "physical": float(sys.argv[3]),
       "cascade_free": float(sys.argv[4]), "cascade_locked": float(sys.argv[4])}
compared, bad = 0, []
for group, bound in tol.items():
    names = ref[group].attrs["names"]
    names = (names.decode() if isinstance(names, bytes) else names).split("\n")
    values = ref[group]["values"][()]
    assert np.array_equal(ref[group]["time"][()], new[group]["time"][()]), group + ": other nodes"
    worst = (0.0, "")
    for row, name in zip(values, names):
        now = new[group][name][()]
        peak = np.abs(row).max()
        d = np.abs(now - row).max() / peak if peak > 0 else np.abs(now).max()
        worst = max(worst, (d, name))
        compared += 1
        if not d <= bound:
            bad.append("%s/%s: %.3e of its peak (bound %.0e)" % (group, name, d, bound))
    print("%-15s largest difference %.2e of the peak (%s), bound %.0e" % (group, worst[0], worst[1], bound))
assert compared > 300, compared
assert not bad, "; ".join(bad[:5])
