# Sourced by the study checks (tests/cli/check_study*.sh) after they set LVSIM and SRC: a scratch
# directory $W (removed on exit), fail, same (two study files hold the same numbers: every dataset
# and attribute except CPU times and the invocation's provenance), and bad (bad input is one line
# naming the key, exit 2, and leaves nothing behind).
PY=/usr/bin/python3
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
same() { $PY "$SRC/tests/support/study_same.py" "$1" "$2" || fail "$1 and $2 differ"; }
bad() {  # bad KIND NAME EXPECTED-FRAGMENT [multiline]: lvsim study KIND $W/NAME.toml must fail so
  local kind=$1 name=$2 expect=$3 lines=${4:-one} out=$W/bad_$2
  "$LVSIM" study "$kind" "$W/$name.toml" -o "$out" --no-report > /dev/null 2> "$W/$name.err"
  local rc=$?
  [ $rc -eq 2 ] || fail "$name: exit $rc, expected 2"
  [ "$lines" = multiline ] || [ "$(wc -l < "$W/$name.err")" -eq 1 ] || { cat "$W/$name.err"; fail "$name: not one line"; }
  grep -q -- "$expect" "$W/$name.err" || { cat "$W/$name.err"; fail "$name: message lacks '$expect'"; }
  [ -e "$out" ] && fail "$name: $out was written"
  return 0
}
