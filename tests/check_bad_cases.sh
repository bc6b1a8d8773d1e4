#!/usr/bin/env bash
# Every malformed case in tests/bad_cases/ must make `lvsim run` fail with a one-line error that names
# the file (and contains the fragment from the file's "# expect:" line), a non-zero exit, and no output.
set -u
lvsim=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0; n=0
for f in "$src"/tests/bad_cases/*.toml; do
  n=$((n + 1))
  expect=$(sed -n '1s/^# expect: //p' "$f")
  out="$tmp/out.h5"; rm -f "$tmp"/out.h5*
  "$lvsim" run "$f" -o "$out" > /dev/null 2> "$tmp/err"; rc=$?
  lines=$(wc -l < "$tmp/err")
  msg=$(cat "$tmp/err")
  if [ $rc -eq 0 ]; then echo "FAIL $f: exit 0"; fail=1; continue; fi
  if [ "$lines" -ne 1 ]; then echo "FAIL $f: $lines lines of error: $msg"; fail=1; continue; fi
  case "$msg" in *"$(basename "$f")"*) ;; *) echo "FAIL $f: message does not name the file: $msg"; fail=1; continue;; esac
  if [ -n "$expect" ]; then case "$msg" in *"$expect"*) ;; *) echo "FAIL $f: expected '$expect' in: $msg"; fail=1; continue;; esac; fi
  if ls "$tmp" | grep -q "out.h5"; then echo "FAIL $f: output file left behind"; fail=1; continue; fi
  echo "ok   $(basename "$f"): $msg"
done
[ $n -ge 15 ] || { echo "FAIL: only $n bad cases"; fail=1; }
exit $fail
