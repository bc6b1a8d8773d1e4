#!/bin/bash
# lvsim study events, end to end on the reduced grid (configs/studies/events_small.toml: the stop
# case cut at 4.8 s, three contacts and three releases on both stops): -j 1 and -j 2 give
# bitwise-identical study files; the reference's two event lists agree; every CVODE run finds every
# event; event-time errors fall with rtol; the RKG located rule beats the held rule; bad input is one
# line naming the key, exit 2, nothing written.
# Usage: bash check_study_events.sh LVSIM_BINARY SOURCE_DIR
set -u
LVSIM=$1
SRC=$2
STUDY=$SRC/configs/studies/events_small.toml
. "$SRC/tests/support/study_check.sh"

"$LVSIM" study events "$STUDY" -o "$W/j1" -j 1 --no-report 2> "$W/j1.err" || { cat "$W/j1.err"; fail "-j 1 study"; }
grep -q "reference events: 6, max |t_b - t_a|" "$W/j1.err" || { cat "$W/j1.err"; fail "reference event agreement not printed"; }
grep -q "10/10 runs, elapsed" "$W/j1.err" || fail "no progress line"
"$LVSIM" study events "$STUDY" -o "$W/j2" -j 2 --no-report 2> /dev/null || fail "-j 2 study"
same "$W/j1/study.h5" "$W/j2/study.h5"

$PY - "$W/j1/study.h5" <<'PYEOF' || fail "event metrics"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
ref, c, r = f["reference"], f["cvode"], f["rkg"]
kinds = ref["event_t"].attrs["kinds"].split()
assert kinds.count(b"release") == 3 and kinds.count(b"stick_neg") == 2 and kinds.count(b"stick_pos") == 1, kinds
# Both reference solutions (CVODE Adams rtol 1e-15, ARKODE Verner 6(5) rtol 1e-14) locate every
# event, to 1e-12 s (measured 1.6e-13 s here, 4.3e-13 s on the full case): the refusal rule for
# event times, agreement <= 1/10 of the smallest event-time error reported, holds for every run.
assert ref.attrs["event_agreement_count_diff"] == 0
agree = ref.attrs["event_agreement_max"]
assert agree <= 1e-12 and agree <= ref.attrs["event_resolve"] / 10, agree
errs = np.concatenate([g["event_err_" + k][()].ravel() for g in (c, r) for k in ("contact", "release", "aero")])
assert np.all(errs[np.isfinite(errs)] >= ref.attrs["event_resolve"]), errs
assert agree <= np.nanmin(errs) / 10, (agree, np.nanmin(errs))
assert np.all(c["status"][()] == 1) and np.all(c["event_count_diff"][()] == 0)
assert np.all(c["root_evals"][()] > 0) and np.all(c["segments"][()] >= 7) and np.all(c["chatter"][()] == 0)
e = c["event_err_max"][()]  # [config, rtol 1e-4 1e-6 1e-8]
# Four decades of rtol buy at least two of event time (errors are O(rtol^(q/(q+1))) or better).
assert np.all(e[:, 2] < e[:, 0] / 100), e
# The located rule finds the crossing inside the step (4th order); held decides at step boundaries.
rules = [r["rule"].attrs["flag_meanings"].split()[k] for k in r["rule"][()]]
held, located = r["event_err_max"][rules.index(b"held"), :], r["event_err_max"][rules.index(b"located"), :]
assert np.all(located < held / 10), (held, located)
assert np.all(r["event_count_diff"][()] == 0)
PYEOF

sed "s#case = \"#case = \"$SRC/configs/studies/#" "$STUDY" > "$W/base.toml"
{ cat "$W/base.toml"; echo "contacts = 3"; } > "$W/unknown.toml"
sed 's/^dt = .*/dt = []/' "$W/base.toml" > "$W/empty.toml"
bad events unknown "contacts"
grep -v '^event_resolve' "$W/base.toml" > "$W/noresolve.toml"
bad events noresolve "reference.event_resolve: missing key"
# BDF at rtol 1e-13 passes the state check (1.7e-9 of peak <= resolve/10) but its event times are
# 1.5e-11 s off: refused by the event rule.
sed 's/^b = .*/b = { solver = "cvode", method = "bdf", rtol = 1e-13 }/' "$W/base.toml" > "$W/bdfref.toml"
bad events bdfref "reference.event_resolve: the two reference solutions' event times differ by" multiline
bad events empty "rkg.dt: empty list"
echo "check_study_events: ok"
