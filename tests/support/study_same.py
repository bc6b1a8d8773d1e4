#!/usr/bin/python3
"""Same numbers in two study files: every dataset and every attribute, except CPU times and the
invocation's provenance (tests/check_study*.sh). Usage: study_same.py A.h5 B.h5"""
import sys, h5py, numpy as np
SKIP_ATTRS = {"command_line", "created", "date_created", "history"}
def items(f):
    out = {}
    def visit(name, obj):
        if isinstance(obj, h5py.Dataset) and not name.endswith("cpu_s"):
            v = obj[()]  # a scalar string (the stored input texts) comes back as bytes
            out["D " + name] = v if isinstance(v, bytes) else np.asarray(v).tobytes()
        for k, v in obj.attrs.items():
            if k not in SKIP_ATTRS and k != "DIMENSION_LIST" and k != "REFERENCE_LIST":
                out["A %s@%s" % (name, k)] = np.asarray(v).tobytes()
    visit("/", f)
    f.visititems(visit)
    return out
a, b = items(h5py.File(sys.argv[1], "r")), items(h5py.File(sys.argv[2], "r"))
bad = [k for k in set(a) | set(b) if a.get(k) != b.get(k)]
if bad:
    print("differ:", sorted(bad)[:10]); sys.exit(1)
print("identical: %d datasets and attributes" % len(a))
