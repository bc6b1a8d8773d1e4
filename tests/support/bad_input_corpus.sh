# Sourced by the check_bad_*.sh scripts. check_corpus "SUBCOMMAND [OPTION]" DIR MIN [GLOB [ARGS...]]:
# every file in DIR matching GLOB (default *.toml) must make `lvsim SUBCOMMAND [OPTION] FILE ARGS
# -o OUT` fail within 20 s with exit 2 (bad input, README "Exit codes"), a one-line error that
# names the file (and contains the fragment of the file's "# expect:" line), no sanitizer report,
# and no output or temporary file.
check_corpus() {
  local cmd=$1 dir=$2 min=$3 glob=${4:-*.toml} tmp fail=0 n=0 f expect rc lines msg
  shift $(( $# < 4 ? $# : 4 ))
  tmp=$(mktemp -d)
  for f in "$dir"/$glob; do
    n=$((n + 1))
    expect=$(sed -n '1s/^# expect: //p' "$f")
    rm -f "$tmp"/out.h5*
    # shellcheck disable=SC2086  # cmd is "subcommand [option]"
    timeout 20 "$lvsim" $cmd "$f" "$@" -o "$tmp/out.h5" > /dev/null 2> "$tmp/err"; rc=$?
    lines=$(wc -l < "$tmp/err")
    msg=$(cat "$tmp/err")
    if [ $rc -eq 124 ]; then echo "FAIL $f: hang (killed after 20 s)"; fail=1; continue; fi
    if [ $rc -ne 2 ]; then echo "FAIL $f: exit $rc, expected 2: $msg"; fail=1; continue; fi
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
