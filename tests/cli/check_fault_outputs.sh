#!/usr/bin/env bash
# Output faults (issue 13): a full disk (a small tmpfs; needs root to mount), SIGINT and SIGTERM
# while the output is being written, a non-regular -o target (/dev/null, a FIFO), ulimit -f
# (SIGXFSZ). Each must leave no temporary file, no partial file under the requested name, and
# the previous file intact (byte for byte); the exit code says what happened (4: I/O failure,
# killed by the signal otherwise).
set -u
lvsim=$1; src=$2
tmp=$(mktemp -d); mnt=$tmp/mnt
cleanup() { mountpoint -q "$mnt" 2>/dev/null && umount "$mnt"; rm -rf "$tmp"; }
trap cleanup EXIT
fail=0
bad() { echo "FAIL: $*"; fail=1; }
cp "$src/tests/data/vehicle_small.toml" "$tmp/"
# A run with 10 001 samples (~6 MB): the write takes long enough to be interrupted.
sed 's/dt_out = 0.01/dt_out = 0.001/' "$src/tests/data/case_small.toml" > "$tmp/case.toml"

# clean DIR NAME: no temporary file of NAME left in DIR.
clean() { if ls "$1" | grep -q "^$2\.tmp"; then bad "$3: temporary file left: $(ls "$1" | grep "^$2\.tmp")"; fi; }
# intact FILE: the previous content is still there.
intact() { [ "$(cat "$1")" = "previous" ] || bad "$2: previous $1 not intact"; }

# --- full disk: tmpfs of 256 KiB, the run file (~6 MB), the Data Program listing and the wind CSV.
mkdir -p "$mnt"
if mount -t tmpfs -o size=256k tmpfs "$mnt" 2> /dev/null; then
  for out in out.h5 coeffs.h5; do echo previous > "$mnt/$out"; done
  "$lvsim" run "$tmp/case.toml" -o "$mnt/out.h5" -q > /dev/null 2> "$tmp/err"; rc=$?
  [ $rc -eq 4 ] || bad "full disk (run): exit $rc, expected 4: $(cat "$tmp/err")"
  [ "$(wc -l < "$tmp/err")" -eq 1 ] || bad "full disk (run): not one line: $(cat "$tmp/err")"
  clean "$mnt" out.h5 "full disk (run)"; intact "$mnt/out.h5" "full disk (run)"
  # The text outputs are small: fill the disk first.
  dd if=/dev/zero of="$mnt/filler" bs=1k count=1024 2> /dev/null
  "$lvsim" data "$tmp/vehicle_small.toml" -o "$tmp/coeffs.h5" --listing "$mnt/listing.txt" > /dev/null 2> "$tmp/err"; rc=$?
  [ $rc -eq 4 ] || bad "full disk (listing): exit $rc, expected 4: $(cat "$tmp/err")"
  clean "$mnt" listing.txt "full disk (listing)"; [ -e "$mnt/listing.txt" ] && bad "full disk: partial listing"
  "$lvsim" wind --profile "$src/configs/wind/example_measured_synthetic.csv" -o "$mnt/wind.csv" > /dev/null 2> "$tmp/err"; rc=$?
  [ $rc -eq 4 ] || bad "full disk (wind -o): exit $rc, expected 4: $(cat "$tmp/err")"
  clean "$mnt" wind.csv "full disk (wind)"; [ -e "$mnt/wind.csv" ] && bad "full disk: partial wind.csv"
  intact "$mnt/out.h5" "full disk (text outputs)"
  umount "$mnt"
  echo "ok   full disk: exit 4, one line, nothing left behind, previous file intact"
else
  echo "SKIP full disk: cannot mount a tmpfs (not root)"
fi

# --- SIGINT, SIGTERM while the temporary file exists (polled, then signalled at once).
for sig in INT TERM; do
  echo previous > "$tmp/out.h5"
  /usr/bin/python3 - "$lvsim" "$tmp" "$sig" <<'PY' || fail=1
import os, signal, subprocess, sys, time
lvsim, d, sig = sys.argv[1], sys.argv[2], getattr(signal, "SIG" + sys.argv[3])
p = subprocess.Popen([lvsim, "run", os.path.join(d, "case.toml"), "-o", os.path.join(d, "out.h5")],
                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
seen = False
while p.poll() is None:
    if any(n.startswith("out.h5.tmp") for n in os.listdir(d)):
        os.kill(p.pid, sig); seen = True; break
rc = p.wait()
if not seen: print("FAIL SIG%s: the temporary file was never seen (run too fast?)" % sys.argv[3]); sys.exit(1)
if rc != -sig: print("FAIL SIG%s: exit %d, expected death by the signal" % (sys.argv[3], rc)); sys.exit(1)
PY
  clean "$tmp" out.h5 "SIG$sig"; intact "$tmp/out.h5" "SIG$sig"
done
echo "ok   SIGINT, SIGTERM during the write: killed by the signal, nothing left behind, previous file intact"

# --- ulimit -f: the run file exceeds 1 MiB, SIGXFSZ.
echo previous > "$tmp/out.h5"
( ulimit -f 1024; exec "$lvsim" run "$tmp/case.toml" -o "$tmp/out.h5" ) > /dev/null 2>&1; rc=$?
[ $rc -eq $((128 + 25)) ] || bad "ulimit -f: exit $rc, expected $((128 + 25)) (SIGXFSZ)"
clean "$tmp" out.h5 "ulimit -f"; intact "$tmp/out.h5" "ulimit -f"
echo "ok   ulimit -f: SIGXFSZ, nothing left behind, previous file intact"

# --- non-regular -o targets: a FIFO and /dev/null (root could replace it by the rename).
mkfifo "$tmp/fifo"
for target in "$tmp/fifo" /dev/null; do
  "$lvsim" data "$tmp/vehicle_small.toml" -o "$target" > /dev/null 2> "$tmp/err"; rc=$?
  [ $rc -eq 4 ] || bad "-o $target: exit $rc, expected 4"
  grep -q "not a regular file" "$tmp/err" || bad "-o $target: message: $(cat "$tmp/err")"
  "$lvsim" wind --profile "$src/configs/wind/example_measured_synthetic.csv" -o "$target" > /dev/null 2>&1; rc=$?
  [ $rc -eq 4 ] || bad "wind -o $target: exit $rc, expected 4"
done
[ -p "$tmp/fifo" ] || bad "the FIFO was replaced"
[ -c /dev/null ] || bad "/dev/null was replaced"
clean "$tmp" fifo "-o fifo"; ls /dev | grep -q "^null\.tmp" && bad "temporary file left in /dev"
echo "ok   non-regular -o targets refused (exit 4), left as they were"
# --- an input over 64 KiB (the input text is a dataset, not an attribute of the 64 KiB header).
{ cat "$tmp/vehicle_small.toml"; for i in $(seq 1 1500); do echo "# padding line $i: the input text must be kept whole, whatever its size"; done; } > "$tmp/big.toml"
"$lvsim" data "$tmp/big.toml" -o "$tmp/big.h5" > /dev/null 2> "$tmp/err" || bad "input over 64 KiB: $(cat "$tmp/err")"
/usr/bin/python3 - "$tmp/big.h5" "$tmp/big.toml" <<'PY' || fail=1
import sys, h5py
text = h5py.File(sys.argv[1], "r")["input_text"][()]
text = text.decode() if isinstance(text, bytes) else text
if text != open(sys.argv[2]).read() or len(text) <= 65536:
    print("FAIL: input_text dataset (%d characters) is not the whole input" % len(text)); sys.exit(1)
print("ok   input over 64 KiB: input_text dataset of %d characters, identical to the file" % len(text))
PY
exit $fail
