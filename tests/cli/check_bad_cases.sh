#!/usr/bin/env bash
# Every malformed case in tests/bad_cases/ (at least 15) makes `lvsim run` fail with a one-line error
# naming the file, exit 2, and no output file (tests/support/bad_input_corpus.sh); so does every case in
# tests/bad_runs/ (errors of the run set-up rather than of the reader).
set -u
lvsim=$1; src=$2
. "$src/tests/support/bad_input_corpus.sh"
rc=0
check_corpus run "$src/tests/bad_cases" 15 || rc=1
# Errors found when the run is set up, after the case reader (tests/bad_runs/: the vehicle's time
# range, the content of the wind profile the case names).
check_corpus run "$src/tests/bad_runs" 2 || rc=1
exit $rc
