#!/bin/bash
# Regenerates docs/studies/ (reports and figures) from the shipped studies on the reference case.
# Usage: bash validation/run_studies.sh [BUILD_DIR [JOBS]]   (accuracy: about 8 minutes with 2 jobs)
# The study directories are kept under /tmp/lvsim-studies (a rerun resumes them).
set -euo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
BUILD=$(cd "${1:-$SRC/build}" && pwd)
JOBS=${2:-2}
OUT=/tmp/lvsim-studies
mkdir -p "$OUT" "$SRC/docs/studies/img"
cd "$SRC"  # relative paths: the study's settings file records them as written
for kind in accuracy; do
  "$BUILD/lvsim" study "$kind" "configs/studies/$kind.toml" -o "$OUT/$kind" -j "$JOBS"
  for png in "$OUT/$kind"/*.png; do cp "$png" "$SRC/docs/studies/img/${kind}_$(basename "$png")"; done
  sed -E "s#\]\(([a-z_]+\.png)\)#](img/${kind}_\1)#" "$OUT/$kind/report.md" > "$SRC/docs/studies/$kind.md"
  echo "docs/studies/$kind.md"
done
