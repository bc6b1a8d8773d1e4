#!/usr/bin/env bash
# `lvsim case-keys` prints the key tables docs/case-format.md holds (scripts/update_case_docs.py
# leaves the docs unchanged), names a table alone, and rejects an unknown one (exit 2, one line).
# `lvsim run --solver rkg` on a CVODE case with CVODE options: one warning line on stderr naming
# them (-q too: a warning is never silenced), recorded in the run file's root attribute `warnings`.
set -u
lvsim=$1; src=$2
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

cp "$src/docs/case-format.md" "$tmp/case-format.md"
$py "$src/scripts/update_case_docs.py" "$lvsim" "$tmp/case-format.md" > "$tmp/log" || fail "update_case_docs.py: $(cat "$tmp/log")"
cmp -s "$src/docs/case-format.md" "$tmp/case-format.md" || fail "docs/case-format.md differs from lvsim case-keys (run scripts/update_case_docs.py)"
"$lvsim" case-keys solver.rkg > "$tmp/rkg.md" || fail "case-keys solver.rkg"
grep -q '^| `dt` | s, > 0 | required |' "$tmp/rkg.md" || fail "solver.rkg table: $(cat "$tmp/rkg.md")"
"$lvsim" case-keys solver.lsoda > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && [ "$(wc -l < "$tmp/err")" -eq 1 ] && grep -q "solver.lsoda: no such table" "$tmp/err" \
  || fail "case-keys with an unknown table: rc $rc: $(cat "$tmp/err")"

warning="case_small.toml: solver.atol, solver.rtol: cvode options, not used by --solver rkg"
"$lvsim" run "$src/tests/data/case_small.toml" -o "$tmp/rkg.h5" --solver rkg --dt 0.002 > /dev/null 2> "$tmp/err" \
  || fail "rkg run: $(cat "$tmp/err")"
[ "$(grep -c "warning: .*$warning" "$tmp/err")" -eq 1 ] || fail "no warning line on stderr: $(cat "$tmp/err")"
"$lvsim" run "$src/tests/data/case_small.toml" -o "$tmp/rkg_q.h5" --solver rkg --dt 0.002 -q 2> "$tmp/err_q" \
  || fail "rkg run -q"
for f in rkg rkg_q; do
  $py - "$tmp/$f.h5" "$warning" <<'PY' || fail "$f.h5: warnings attribute"
import sys, h5py
f = h5py.File(sys.argv[1], "r")
w = f.attrs["warnings"]
w = w.decode() if isinstance(w, bytes) else str(w)
assert sys.argv[2] in w, w
PY
done
# The same integrator as the case's: no warning, an empty attribute.
"$lvsim" run "$src/tests/data/case_small.toml" -o "$tmp/cvode.h5" --solver cvode > /dev/null 2> "$tmp/err" || fail "cvode run"
grep -q "not used by" "$tmp/err" && fail "warning without a change of integrator: $(cat "$tmp/err")"
$py -c 'import sys, h5py; w = h5py.File(sys.argv[1], "r").attrs["warnings"]; assert (w.decode() if isinstance(w, bytes) else str(w)) == "", w' \
  "$tmp/cvode.h5" || fail "cvode.h5: warnings not empty"
echo "ok"
