#!/usr/bin/env bash
# usage: bash tests/cli/check_python_reader.sh LVSIM_BINARY SOURCE_DIR
# The Python package (python/lvsim) under pytest on real files the binary writes (tests/python/).
set -u
[ $# -eq 2 ] || { echo "usage: bash $0 LVSIM_BINARY SOURCE_DIR"; exit 2; }
lvsim=$(realpath "$1"); src=$(realpath "$2")
cd "$src/tests/python" || exit 1
# -p no:cacheprovider: no .pytest_cache in the source tree.
/usr/bin/python3 -m pytest -q -p no:cacheprovider --lvsim "$lvsim" .
rc=$?
[ $rc -eq 5 ] && { echo "FAIL: pytest collected no tests in $src/tests/python"; exit 1; }
exit $rc
