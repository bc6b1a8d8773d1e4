#!/usr/bin/env bash
# Every malformed vehicle in tests/bad_vehicles/ must give a one-line error that names the file
# (and the expected fragment from the file's "# expect:" line), a non-zero exit, and no output.
set -u
lvsim=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0; n=0
for f in "$src"/tests/bad_vehicles/*.toml; do
  n=$((n + 1))
  expect=$(sed -n '1s/^# expect: //p' "$f")
  out="$tmp/out.h5"; rm -f "$tmp"/out.h5*
  "$lvsim" data "$f" -o "$out" > /dev/null 2> "$tmp/err"; rc=$?
  lines=$(wc -l < "$tmp/err")
  msg=$(cat "$tmp/err")
  if [ $rc -eq 0 ]; then echo "FAIL $f: exit 0"; fail=1; continue; fi
  if [ "$lines" -ne 1 ]; then echo "FAIL $f: $lines lines of error: $msg"; fail=1; continue; fi
  case "$msg" in *"$(basename "$f")"*) ;; *) echo "FAIL $f: message does not name the file: $msg"; fail=1; continue;; esac
  if [ -n "$expect" ]; then case "$msg" in *"$expect"*) ;; *) echo "FAIL $f: expected '$expect' in: $msg"; fail=1; continue;; esac; fi
  if ls "$tmp" | grep -q "out.h5"; then echo "FAIL $f: output file left behind"; fail=1; continue; fi
  echo "ok   $(basename "$f"): $msg"
done
[ $n -ge 20 ] || { echo "FAIL: only $n bad vehicles"; fail=1; }
exit $fail
