# Sourced by check_bad_vehicles.sh and check_bad_cases.sh. check_corpus SUBCOMMAND DIR MIN: every
# file in DIR must make `lvsim SUBCOMMAND FILE -o OUT` fail with a one-line error that names the file
# (and contains the fragment of the file's "# expect:" line), a non-zero exit, and no output file.
check_corpus() {
  local cmd=$1 dir=$2 min=$3 tmp fail=0 n=0 f expect rc lines msg
  tmp=$(mktemp -d)
  for f in "$dir"/*.toml; do
    n=$((n + 1))
    expect=$(sed -n '1s/^# expect: //p' "$f")
    rm -f "$tmp"/out.h5*
    "$lvsim" "$cmd" "$f" -o "$tmp/out.h5" > /dev/null 2> "$tmp/err"; rc=$?
    lines=$(wc -l < "$tmp/err")
    msg=$(cat "$tmp/err")
    if [ $rc -eq 0 ]; then echo "FAIL $f: exit 0"; fail=1; continue; fi
    if [ "$lines" -ne 1 ]; then echo "FAIL $f: $lines lines of error: $msg"; fail=1; continue; fi
    case "$msg" in *"$(basename "$f")"*) ;; *) echo "FAIL $f: message does not name the file: $msg"; fail=1; continue;; esac
    if [ -n "$expect" ]; then case "$msg" in *"$expect"*) ;; *) echo "FAIL $f: expected '$expect' in: $msg"; fail=1; continue;; esac; fi
    if ls "$tmp" | grep -q "out.h5"; then echo "FAIL $f: output file left behind"; fail=1; continue; fi
    echo "ok   $(basename "$f"): $msg"
  done
  rm -rf "$tmp"
  [ $n -ge "$min" ] || { echo "FAIL: only $n files in $dir (need $min)"; fail=1; }
  return $fail
}
