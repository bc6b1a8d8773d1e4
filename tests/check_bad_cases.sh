#!/usr/bin/env bash
# Every malformed case in tests/bad_cases/ (at least 15) makes `lvsim run` fail with a one-line error
# naming the file, a non-zero exit, and no output file (tests/bad_input_corpus.sh).
set -u
lvsim=$1; src=$2
. "$src/tests/bad_input_corpus.sh"
check_corpus run "$src/tests/bad_cases" 15
