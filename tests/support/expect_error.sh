# Sourced by the command-level checks (tests/cli/check_trim_cli.sh, check_linearize_cli.sh); uses their
# $lvsim, $tmp and fail().
expect_error() {  # expect_error NAME FRAGMENT... -- ARGS: exit 2, one line with every fragment, no file
  local name=$1; shift; local frags=()
  while [ "$1" != "--" ]; do frags+=("$1"); shift; done; shift
  rm -f "$tmp/bad.h5"
  "$lvsim" "$@" -o "$tmp/bad.h5" > /dev/null 2> "$tmp/err"; local rc=$?
  [ $rc -eq 2 ] || fail "$name: exit $rc (expected 2): $(cat "$tmp/err")"
  [ "$(wc -l < "$tmp/err")" -eq 1 ] || fail "$name: message is not one line: $(cat "$tmp/err")"
  for f in "${frags[@]}"; do grep -qF -- "$f" "$tmp/err" || fail "$name: no '$f' in: $(cat "$tmp/err")"; done
  [ -z "$(ls "$tmp" | grep bad.h5)" ] || fail "$name: an output file was left"
}
