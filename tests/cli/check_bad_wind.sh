#!/usr/bin/env bash
# Malformed wind inputs (issue 13): every synthetic wind data file in tests/bad_wind/ (at least 8)
# and every measured-profile CSV in tests/bad_csv/ (at least 10) makes `lvsim wind --profile F`
# fail with a one-line error naming the file, exit 2, and no output file (tests/support/bad_input_corpus.sh).
set -u
lvsim=$1; src=$2
. "$src/tests/support/bad_input_corpus.sh"
rc=0
check_corpus "wind --profile" "$src/tests/bad_wind" 8 "*.toml" --h-ref-km 10 || rc=1
check_corpus "wind --profile" "$src/tests/bad_csv" 10 "*.csv" --azimuth 90 || rc=1
exit $rc
