#!/usr/bin/env bash
# On demand (about 10 CPU-minutes): ARKODE against CVODE Adams over the whole reference flight
# (configs/saturn_v_as506_case.toml, t0 .. t_final), the check tests/io/test_arkode.cpp makes on
# 70-75 s only. A first pass (Adams, rtol 1e-8) gives each state's peak; then Adams, an explicit
# RK of order 5 (Dormand-Prince 7-4-5) and an ESDIRK of order 5 (Kvaerno 7-4-5) run at rtol 1e-12 with
# atol_i = 1e-12 max(peak_i, 1e-6 max peak) on every state, and each ARKODE run is compared with
# Adams (lvsim compare): the bound is 1e-8 of peak on every state (docs/case-format.md has the figures).
#   bash validation/arkode_full_flight.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
lvsim=${1:-build}/lvsim
out=${2:-/tmp/lvsim-arkode-full-flight}
py=/usr/bin/python3
mkdir -p "$out"
case_file=configs/saturn_v_as506_case.toml

mapfile -t states < <("$lvsim" run "$case_file" --list-states | awk '$1 == "state" {print $2}')
"$lvsim" run -q "$case_file" --method adams --rtol 1e-8 -o "$out/pass1.h5"
# The case with the scaled atol vector (its file paths made absolute: the copy lives in OUT_DIR).
$py - "$case_file" "$out/pass1.h5" "$out/tight.toml" "$PWD/configs" "${states[@]}" <<'PY'
import re, sys, h5py, numpy as np
case, pass1, out, configs = sys.argv[1:5]
names = sys.argv[5:]
f = h5py.File(pass1, "r")
peak = np.array([np.max(np.abs(f["trajectory"][n][:])) for n in names])
atol = 1e-12 * np.maximum(peak, 1e-6 * peak.max())
text = open(case).read()
for key in ("vehicle", "profile"):  # the files the case names, relative to its directory
    text = re.sub(rf'^{key} = "(.*?)"', lambda m: f'{key} = "{configs}/{m.group(1)}"', text, flags=re.M)
text = re.sub(r'^atol = .*$', "atol = [" + ", ".join(repr(float(a)) for a in atol) + "]", text, flags=re.M)
open(out, "w").write(text)
print(f"scaled atol on {len(names)} states, {atol.min():.3e} .. {atol.max():.3e}")
PY
"$lvsim" run -q "$out/tight.toml" --method adams --rtol 1e-12 -o "$out/adams.h5"
status=0
for table in ARKODE_DORMAND_PRINCE_7_4_5 ARKODE_KVAERNO_7_4_5; do
  "$lvsim" run -q "$out/tight.toml" --solver arkode --table "$table" --rtol 1e-12 -o "$out/$table.h5"
  "$lvsim" compare "$out/$table.h5" "$out/adams.h5" --vars "${states[@]}" --csv "$out/$table.csv" > "$out/$table.txt" || true
  $py - "$out/$table.csv" "$table" <<'PY' || status=1
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["record"] == "variable"]
worst = max(rows, key=lambda r: float(r["max_rel_peak"]))
events = [abs(float(r["dt"])) for r in csv.DictReader(open(sys.argv[1])) if r["record"] == "event" and r["dt"]]
print(f"{sys.argv[2]}: largest difference {float(worst['max_rel_peak']):.3e} of peak ({worst['name']}), "
      f"event times within {max(events, default=0):.2e} s")
sys.exit(0 if float(worst["max_rel_peak"]) <= 1e-8 else 1)
PY
done
exit $status
