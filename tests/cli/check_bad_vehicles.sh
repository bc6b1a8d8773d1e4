#!/usr/bin/env bash
# Every malformed vehicle in tests/bad_vehicles/ (at least 20): one-line error naming the file, the
# key or line and what is wrong; a non-zero exit; no output file (tests/support/bad_input_corpus.sh).
set -u
lvsim=$1; src=$2
. "$src/tests/support/bad_input_corpus.sh"
check_corpus data "$src/tests/bad_vehicles" 20
