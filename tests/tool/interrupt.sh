#!/usr/bin/env bash
# `laserseq plan` interrupted by a signal: SIGINT (or SIGTERM) during the run ends it cleanly — a message on
# stderr naming the signal and the step, exit code 130, and with --out the best checked plan so far,
# marked incomplete when it leaves contours out (no file when nothing was planned yet).
#   interrupt.sh TOOL WORKDIR SIGNAL DELAY_S
set -u
tool=$1 work=$2 sig=$3 delay=$4
mkdir -p "$work"
out="$work/interrupted-$sig.json"
rm -f "$out"
"$tool" plan --out "$out" > "$work/interrupt-$sig.stdout" 2> "$work/interrupt-$sig.stderr" &
pid=$!
sleep "$delay"
kill "-$sig" "$pid"
wait "$pid"
rc=$?
cat "$work/interrupt-$sig.stderr" >&2
fail() { echo "FAIL: $*" >&2; exit 1; }
[ "$rc" -eq 130 ] || fail "exit code $rc, expected 130"
grep -q "interrupted by SIG$sig during the .* step" "$work/interrupt-$sig.stderr" || fail "no message naming SIG$sig"
if [ -e "$out" ]; then
  # A plan that leaves contours out is marked incomplete; one stopped in the solve or the decoding has
  # every contour (the best tour found by then) and is complete.
  if grep -q '"complete": false' "$out"; then
    echo "a plan marked incomplete was written"
  elif grep -q "during the \(E-GTSP solve\|decode\) step" "$work/interrupt-$sig.stderr"; then
    echo "a plan of every contour (the best tour found before SIG$sig) was written"
  else
    fail "the plan written after SIG$sig is not marked incomplete"
  fi
else
  echo "nothing planned yet: no plan written"
fi
echo "PASS: SIG$sig → exit 130"
