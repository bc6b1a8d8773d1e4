#!/bin/bash
# Regenerates docs/studies/ (reports and figures) from the shipped studies on the reference case.
# Usage: bash validation/run_studies.sh [BUILD_DIR [JOBS [NAME...]]]   (accuracy: about 8 minutes with
# 2 jobs, stiffness: about 5). NAMEs (e.g. events rkg_order_stop) regenerate only those reports.
# The study directories are kept under $LVSIM_STUDY_DIR (default /tmp/lvsim-studies; a rerun resumes them).
set -euo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
BUILD=$(cd "${1:-$SRC/build}" && pwd)
JOBS=${2:-2}
shift $(($# < 2 ? $# : 2))
ONLY=" $* "
OUT=${LVSIM_STUDY_DIR:-/tmp/lvsim-studies}
mkdir -p "$OUT" "$SRC/docs/studies/img"
cd "$SRC"  # relative paths: the study's settings file records them as written
# study file (configs/studies/NAME.toml) : KIND
for entry in accuracy:accuracy reference_stop:accuracy reference_aero:accuracy rkg_order_stop:rkg-order \
    rkg_order_smooth:rkg-order events:events events_aero:events stiffness:stiffness; do
  name=${entry%%:*} kind=${entry##*:}
  [ "$ONLY" = "  " ] || [[ "$ONLY" == *" $name "* ]] || continue
  "$BUILD/lvsim" study "$kind" "configs/studies/$name.toml" -o "$OUT/$name" -j "$JOBS"
  for png in "$OUT/$name"/*.png; do cp "$png" "$SRC/docs/studies/img/${name}_$(basename "$png")"; done
  sed -E "s#\]\(([a-z_0-9]+\.png)\)#](img/${name}_\1)#" "$OUT/$name/report.md" > "$SRC/docs/studies/$name.md"
  echo "docs/studies/$name.md"
done
